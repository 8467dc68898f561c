//! The true lumped disturbance that a disturbance observer estimates, measured by the engine,
//! and the statistics of an estimate's error against it (`[outputs] disturbance = true`).
//!
//! The hybrid DOB (paper Eq. 38-40) models every coordinate as `M_n,i q_dd,i = tau_i - d_i`
//! with a constant nominal inertia `M_n,i`: all that the nominal model leaves out (the true
//! `M(q) - M_n`, Coriolis, gravity, the rotors' gyroscopic torque, wind, a held payload or a
//! contact, an actuator loss) is the lumped disturbance
//!
//! `d = B(q) u - M_n q_dd`        (N for x, y, z; N m for the Euler angles and the joints)
//!
//! with `B(q) u` the generalized force of the commanded inputs at nominal effectiveness (the
//! force the controller believes it applies) at the true attitude. Over one control period of
//! length `T` the engine knows the states at its ends, the inputs held and the mean
//! acceleration `(q_dot(t + T) - q_dot(t)) / T` (the same mean the accelerometer reads); `B u`
//! is taken as the mean of its values at the two ends (trapezoid, exact to `O(T^2)`), so `d`
//! is the period's mean disturbance. By the true dynamics
//! `M q_dd + C q_dot + G = B u + f_ext` this is `(M - M_n) q_dd + C q_dot + G - f_ext`; the test
//! `disturbance_truth` checks it against that sum from the analytic model.

use uam_model::Vector8;
use uam_model::actuation::generalized_forces_in;
use uam_model::interface::ControlOutput;
use uam_model::kinematics::StateFrames;
use uam_model::rotor::RotorSet;

/// The lumped disturbance of one control period of length `dt` (s) with nominal inertias
/// `nominal` (kg, kg m^2): inputs `u` held from the state `start` to the state `end` (each its
/// velocities and frames). N, N m; dim 8, in the order of `q`.
pub fn lumped_disturbance(
    rotors: &RotorSet,
    nominal: &Vector8,
    u: &uam_model::Vector6,
    start: (&Vector8, &StateFrames),
    end: (&Vector8, &StateFrames),
    dt: f64,
) -> Vector8 {
    let force = |f: &StateFrames| {
        generalized_forces_in(rotors, &f.rotation, &f.attitude.rates_to_body(), u, 1.0)
    };
    let applied = (force(start.1) + force(end.1)) / 2.0;
    applied - nominal.component_mul(&((end.0 - start.0) / dt))
}

/// The error statistics of an estimate against the true lumped disturbance: per coordinate,
/// over every control period that had a true value before it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisturbanceStats {
    /// Periods counted.
    pub periods: usize,
    sum: Vector8,
    sum_sq: Vector8,
    /// Largest |estimate - truth| of each coordinate (N, N m).
    pub peak: Vector8,
}

impl DisturbanceStats {
    /// Adds one period's error `estimate - truth` (N, N m).
    pub fn add(&mut self, error: &Vector8) {
        self.periods += 1;
        self.sum += error;
        self.sum_sq += error.component_mul(error);
        self.peak = self.peak.zip_map(error, |p, e| p.max(e.abs()));
    }

    /// RMS error of each coordinate (N, N m); NaN before the first period.
    pub fn rms(&self) -> Vector8 {
        let n = self.periods as f64;
        self.sum_sq.map(|s| (s / n).sqrt())
    }

    /// Mean error (the estimate's bias) of each coordinate (N, N m); NaN before the first.
    pub fn mean(&self) -> Vector8 {
        self.sum / self.periods as f64
    }
}

/// The engine's measurement of the lumped disturbance over a run: the last period's value and
/// the estimate's error statistics.
#[derive(Debug, Clone)]
pub struct DisturbanceTruth {
    rotors: RotorSet,
    nominal: Vector8,
    last: Option<Vector8>,
    stats: DisturbanceStats,
}

impl DisturbanceTruth {
    /// For a robot's `rotors` and an observer's nominal inertias `nominal` (kg, kg m^2).
    pub fn new(rotors: RotorSet, nominal: Vector8) -> Self {
        Self {
            rotors,
            nominal,
            last: None,
            stats: DisturbanceStats::default(),
        }
    }

    /// The true disturbance over the last period (`None` before the first).
    pub fn last(&self) -> Option<Vector8> {
        self.last
    }

    /// Compares the controller's estimate at the start of a period with the true value of the
    /// period before it (what that estimate was computed from).
    pub fn compare(&mut self, c: &ControlOutput) {
        if let Some(d) = &self.last {
            self.stats.add(&(c.diagnostics.disturbance - d));
        }
    }

    /// Measures the period of length `dt` (s) just simulated with inputs `u`, from the state
    /// `start` to the state `end` (each its velocities and frames).
    pub fn measure(
        &mut self,
        u: &uam_model::Vector6,
        start: (&Vector8, &StateFrames),
        end: (&Vector8, &StateFrames),
        dt: f64,
    ) {
        self.last = Some(lumped_disturbance(
            &self.rotors,
            &self.nominal,
            u,
            start,
            end,
            dt,
        ));
    }

    /// The statistics so far.
    pub fn stats(&self) -> &DisturbanceStats {
        &self.stats
    }
}
