//! The hybrid disturbance observer of paper Sec. 5.1 (Eq. 38-40), without numerical
//! differentiation or integration of any measurement.
//!
//! - Acceleration loop (x, y, z): `tau_dis_hat = Q (tau - M_n q_dd_meas)` with the world
//!   acceleration from the IMU (`R_b f + g_vec`).
//! - Velocity loop (psi, theta, phi, theta1, theta2): `Q (tau - M_n s q_dot)` is realised as
//!   `tau_dis_hat = Q [tau + g M_n q_dot] - g M_n q_dot` (docs/modelling-choices.md), with the Euler rates from the
//!   gyro and the joint rates from the encoders.
//!
//! `Q = g / (s + g)` per coordinate, discretised by Tustin at the control period T:
//! `y_k = a y_(k-1) + b (x_k + x_(k-1))`, `a = (2 - g T) / (2 + g T)`, `b = g T / (2 + g T)`.
//! Tustin keeps the velocity loop's ramp lag exactly `1/g`, so a constant disturbance is
//! estimated without bias. The observer is fed the generalized force actually applied after
//! saturation, so it cannot wind up.

use uam_model::Vector8;

use crate::config::QFilter;
use crate::observer_ramp::RampObserver;

/// Which loop a coordinate uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loop {
    /// Measured acceleration (x, y, z).
    Acceleration,
    /// Measured velocity (angles and joints).
    Velocity,
}

/// The loop of each coordinate of `q`.
pub const LOOPS: [Loop; 8] = [
    Loop::Acceleration,
    Loop::Acceleration,
    Loop::Acceleration,
    Loop::Velocity,
    Loop::Velocity,
    Loop::Velocity,
    Loop::Velocity,
    Loop::Velocity,
];

/// The observer's state: one first-order filter per coordinate.
#[derive(Debug, Clone)]
pub struct DisturbanceObserver {
    bandwidth: Vector8,
    nominal: Vector8,
    a: Vector8,
    b: Vector8,
    filter: Vector8,
    last_input: Vector8,
    estimate: Vector8,
    initialised: bool,
}

impl DisturbanceObserver {
    /// An observer with bandwidths `g_i` (rad/s), nominal inertias `M_n,i` and period `dt` (s).
    pub fn new(bandwidth: Vector8, nominal: Vector8, dt: f64) -> Self {
        Self {
            a: bandwidth.map(|g| (2.0 - g * dt) / (2.0 + g * dt)),
            b: bandwidth.map(|g| g * dt / (2.0 + g * dt)),
            bandwidth,
            nominal,
            filter: Vector8::zeros(),
            last_input: Vector8::zeros(),
            estimate: Vector8::zeros(),
            initialised: false,
        }
    }

    /// Forgets all history.
    pub fn reset(&mut self) {
        self.filter = Vector8::zeros();
        self.last_input = Vector8::zeros();
        self.estimate = Vector8::zeros();
        self.initialised = false;
    }

    /// Starts the filters at a known disturbance (e.g. gravity at hover) so the first steps do
    /// not see a transient.
    pub fn preset(&mut self, disturbance: &Vector8, qd: &Vector8) {
        for i in 0..8 {
            self.filter[i] = match LOOPS[i] {
                Loop::Acceleration => disturbance[i],
                Loop::Velocity => disturbance[i] + self.bandwidth[i] * self.nominal[i] * qd[i],
            };
        }
        self.last_input = self.filter;
        self.estimate = *disturbance;
        self.initialised = true;
    }

    /// Nominal inertias `M_n` (diagonal).
    pub fn nominal(&self) -> &Vector8 {
        &self.nominal
    }

    /// The current estimate `tau_dis_hat` (N, N m).
    pub fn estimate(&self) -> &Vector8 {
        &self.estimate
    }

    /// One update with the generalized force applied over the last period `applied`, the
    /// measured accelerations `qdd` (only x, y, z are read) and velocities `qd` (only the
    /// velocity-loop coordinates are read). Returns the new estimate.
    pub fn update(&mut self, applied: &Vector8, qdd: &Vector8, qd: &Vector8) -> &Vector8 {
        for i in 0..8 {
            let (g, m) = (self.bandwidth[i], self.nominal[i]);
            let input = match LOOPS[i] {
                Loop::Acceleration => applied[i] - m * qdd[i],
                Loop::Velocity => applied[i] + g * m * qd[i],
            };
            self.filter[i] = if self.initialised {
                self.a[i] * self.filter[i] + self.b[i] * (input + self.last_input[i])
            } else {
                input
            };
            self.last_input[i] = input;
            self.estimate[i] = match LOOPS[i] {
                Loop::Acceleration => self.filter[i],
                Loop::Velocity => self.filter[i] - g * m * qd[i],
            };
        }
        self.initialised = true;
        &self.estimate
    }
}

/// The observer a controller runs: the Q-filter of `[controller.observer] q_filter`.
// One per controller, held inline so that a step follows no pointer; the ramp filter's
// variant is the larger (two states per coordinate), which costs under 1 kB once.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Observer {
    /// `Q = g/(s + g)` (the paper's; this file).
    FirstOrder(DisturbanceObserver),
    /// `Q = (2 g s + g^2)/(s + g)^2` ([`crate::observer_ramp`]).
    Ramp(RampObserver),
}

impl Observer {
    /// The observer of `filter` with bandwidths `g_i` (rad/s), nominal inertias `M_n,i` and
    /// period `dt` (s).
    pub fn new(filter: QFilter, bandwidth: Vector8, nominal: Vector8, dt: f64) -> Self {
        match filter {
            QFilter::FirstOrder => {
                Self::FirstOrder(DisturbanceObserver::new(bandwidth, nominal, dt))
            }
            QFilter::Ramp => Self::Ramp(RampObserver::new(bandwidth, nominal, dt)),
        }
    }

    /// Forgets all history.
    pub fn reset(&mut self) {
        match self {
            Self::FirstOrder(o) => o.reset(),
            Self::Ramp(o) => o.reset(),
        }
    }

    /// Starts the filters at a known disturbance held with velocities `qd`.
    pub fn preset(&mut self, disturbance: &Vector8, qd: &Vector8) {
        match self {
            Self::FirstOrder(o) => o.preset(disturbance, qd),
            Self::Ramp(o) => o.preset(disturbance, qd),
        }
    }

    /// One update (see [`DisturbanceObserver::update`]); the new estimate (N, N m).
    pub fn update(&mut self, applied: &Vector8, qdd: &Vector8, qd: &Vector8) -> &Vector8 {
        match self {
            Self::FirstOrder(o) => o.update(applied, qdd, qd),
            Self::Ramp(o) => o.update(applied, qdd, qd),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_disturbance_is_estimated_exactly_in_steady_state() {
        // Plant M q_dd = tau - d with d constant; hold tau, feed consistent measurements.
        let nominal = Vector8::repeat(2.0);
        let mut obs = DisturbanceObserver::new(Vector8::repeat(50.0), nominal, 1e-3);
        let d = Vector8::from_fn(|i, _| 0.1 * i as f64 - 0.3);
        let tau = Vector8::repeat(1.0);
        let mut qd = Vector8::zeros();
        let dt = 1e-3;
        for _ in 0..2000 {
            let qdd = (tau - d).component_div(&nominal);
            qd += qdd * dt;
            obs.update(&tau, &qdd, &qd);
        }
        // The observer estimates the part of tau not producing nominal acceleration: d.
        assert!((obs.estimate() - d).norm() < 1e-3, "{}", obs.estimate());
    }
}
