//! The onboard estimator: the error-state filter with delayed pose fusion and the encoder
//! filter behind [`StateEstimator`].
//!
//! Each [`StateEstimator::update`] propagates the filter to the period's IMU sample, fuses
//! the pose, magnetometer and barometer samples that arrived (each at the time it was taken,
//! [`crate::delayed`]; on the ground pre-roll also the stationary sample, a zero-velocity
//! update, [`crate::aiding_update`]) and the encoder sample ([`crate::joints`]), and returns the controller's [`Measurement`]: the
//! estimated position, ZYX Euler attitude `[psi, theta, phi]` (`R_b = Rz(psi) Ry(theta)
//! Rx(phi)`), velocity, the IMU sample's readings less the estimated biases, and the
//! filtered joint angles and rates.
//!
//! **Validity** ([`Estimate::valid`]): the estimate is valid from the first update after
//! which at least one pose sample has been fused and every position std is below
//! [`crate::EstimatorConfig::valid_position_std`] and every attitude std below
//! [`crate::EstimatorConfig::valid_attitude_std`]; it becomes invalid again whenever a std
//! exceeds its bound.
//!
//! **Health** ([`StateEstimator::failure`]): after every update the filter's covariance is
//! checked; once an entry is not finite or a variance (a diagonal entry) is not > 0 the
//! estimator has failed for good: its estimate is never valid again and
//! [`StateEstimator::failure`] says where and when (a run then stops as diverged).

use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};
use uam_model::interface::Measurement;
use uam_model::math::euler_zyx;
use uam_model::readings::{Estimate, Innovation, Readings, Sample, StateEstimator};

use crate::config::EstimatorConfig;
use crate::delayed::{History, PoseOutcome};
use crate::error::EstimateError;
use crate::eskf::{ATT, BA, BG, BH, Covariance, FilterState, Nominal, POS, VEL};
use crate::joints::JointFilter;

/// Where the estimator starts: the state it is told at `time` (its errors have the
/// configured initial stds; the biases start at zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// The initial time (s).
    pub time: f64,
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Body attitude `R_b` (world <- body).
    pub attitude: UnitQuaternion<f64>,
    /// Joint angles `[theta1, theta2]` (rad), held until the first encoder reading.
    pub joint_positions: Vector2<f64>,
}

impl InitialState {
    pub(crate) fn validate(&self) -> Result<(), EstimateError> {
        let bad = |field: &str| EstimateError::InvalidInitialState {
            field: format!("initial.{field}"),
            problem: "must be finite".to_string(),
        };
        if !self.time.is_finite() {
            return Err(bad("time"));
        }
        if !self.position.iter().all(|x| x.is_finite()) {
            return Err(bad("position"));
        }
        if !self.velocity.iter().all(|x| x.is_finite()) {
            return Err(bad("velocity"));
        }
        if !self.attitude.coords.iter().all(|x| x.is_finite()) {
            return Err(bad("attitude"));
        }
        if !self.joint_positions.iter().all(|x| x.is_finite()) {
            return Err(bad("joint_positions"));
        }
        Ok(())
    }
}

/// The onboard estimator (see the module doc).
#[derive(Debug, Clone)]
pub struct OnboardEstimator {
    config: EstimatorConfig,
    history: History,
    joints: JointFilter,
    innovations: Vec<Innovation>,
    poses_fused: usize,
    valid: bool,
    time: f64,
    /// Why the filter failed its health check, once it has.
    failure: Option<String>,
}

impl OnboardEstimator {
    /// An estimator with `config`, starting from `initial`, with gravity `gravity` (m/s^2,
    /// along -z). Every input is checked first.
    pub fn new(
        config: &EstimatorConfig,
        initial: &InitialState,
        gravity: f64,
    ) -> Result<Self, EstimateError> {
        config.validate()?;
        initial.validate()?;
        if !(gravity.is_finite() && gravity > 0.0) {
            return Err(EstimateError::InvalidGravity { value: gravity });
        }
        let s = &config.initial_std;
        let mut p = Covariance::zeros();
        for (first, std) in [
            (POS, s.position),
            (VEL, s.velocity),
            (ATT, s.attitude),
            (BG, s.gyro_bias),
            (BA, s.accel_bias),
        ] {
            for k in first..first + 3 {
                p[(k, k)] = std * std;
            }
        }
        p[(BH, BH)] = s.baro_bias * s.baro_bias;
        let nominal = Nominal {
            position: initial.position,
            velocity: initial.velocity,
            attitude: initial.attitude,
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        };
        let state = FilterState::new(initial.time, nominal, p);
        Ok(Self {
            config: *config,
            history: History::new(state, config.horizon, config.imu, gravity),
            joints: JointFilter::new(&config.joints, &initial.joint_positions),
            innovations: Vec::with_capacity(8),
            poses_fused: 0,
            valid: false,
            time: initial.time,
            failure: None,
        })
    }

    /// How many samples (pose, magnetometer, barometer) were dropped (taken before the
    /// horizon, after the latest IMU sample, or too many in one IMU interval).
    pub fn poses_dropped(&self) -> usize {
        self.history.dropped()
    }

    /// How many pose samples were fused.
    pub fn poses_fused(&self) -> usize {
        self.poses_fused
    }

    /// The filter's state at the latest IMU sample (nominal state and full covariance).
    pub fn filter_state(&self) -> &FilterState {
        self.history.latest()
    }

    /// The health check of the covariance `p` at `time` (s): why it has failed, if it has
    /// (an entry not finite, or a variance not > 0).
    fn health(p: &Covariance, time: f64) -> Option<String> {
        if !all_finite(p.as_slice())
            && let Some(k) = p.iter().position(|x| !x.is_finite())
        {
            let (i, j) = (k % p.nrows(), k / p.nrows());
            return Some(format!(
                "its covariance is not finite at t = {time} s (P[{i}][{j}] = {})",
                p[(i, j)]
            ));
        }
        (0..p.nrows()).find(|&i| p[(i, i)] <= 0.0).map(|i| {
            format!(
                "its covariance is not positive at t = {time} s (the variance P[{i}][{i}] = {:e})",
                p[(i, i)]
            )
        })
    }

    fn stds(&self) -> [Vector3<f64>; 5] {
        let p = &self.history.latest().covariance;
        let block = |first: usize| {
            Vector3::new(
                p[(first, first)].max(0.0).sqrt(),
                p[(first + 1, first + 1)].max(0.0).sqrt(),
                p[(first + 2, first + 2)].max(0.0).sqrt(),
            )
        };
        [block(POS), block(VEL), block(ATT), block(BG), block(BA)]
    }
}

/// Whether every entry of `x` is finite, by their sum (four running sums, which the compiler
/// keeps in vector registers): a NaN or an infinity makes the sum NaN or infinite, so a finite
/// sum proves every entry finite. A sum that is not finite may also be an overflow of finite
/// entries, so `false` only says that the entry-by-entry scan must decide (and name the entry).
/// A tenth of the instructions of that scan, which the health check ran every period.
fn all_finite(x: &[f64]) -> bool {
    let mut sums = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().sum();
    for chunk in chunks {
        for (s, v) in sums.iter_mut().zip(chunk) {
            *s += v;
        }
    }
    (sums[0] + sums[1] + sums[2] + sums[3] + rest).is_finite()
}

impl StateEstimator for OnboardEstimator {
    fn name(&self) -> &str {
        "eskf"
    }

    fn update(&mut self, readings: &Readings) -> Measurement {
        self.innovations.clear();
        self.time = readings.time;
        // The propagation to the IMU sample waits for the samples: a late one re-propagates
        // from its time to now anyway (`History::push_imu`).
        self.history.push_imu(&readings.imu);
        // Every sample that arrived, in the registration order of the sensors: the encoders'
        // to the joint filter, every other (aiding) sample to the history, at its time.
        for sample in readings.samples.iter() {
            match sample {
                Sample::Encoders(enc) => self.joints.update(enc),
                aiding => {
                    let fused = self.history.add(aiding, &mut self.innovations);
                    if matches!(aiding, Sample::Pose(_)) && fused == PoseOutcome::Fused {
                        self.poses_fused += 1;
                    }
                }
            }
        }
        self.history.settle(&mut self.innovations);
        if self.failure.is_none() {
            self.failure = Self::health(&self.history.latest().covariance, readings.time);
        }
        let [pos_std, _, att_std, _, _] = self.stds();
        self.valid = self.failure.is_none()
            && self.poses_fused > 0
            && pos_std.max() < self.config.valid_position_std
            && att_std.max() < self.config.valid_attitude_std;

        let n = &self.history.latest().nominal;
        let [psi, theta, phi] = euler_zyx(&n.attitude.to_rotation_matrix().into_inner());
        let (joint_positions, joint_velocities) = self.joints.output(readings.time);
        Measurement {
            time: readings.time,
            position: n.position,
            euler: Vector3::new(psi, theta, phi),
            velocity: n.velocity,
            gyro: readings.imu.gyro - n.gyro_bias,
            specific_force: readings.imu.accel - n.accel_bias,
            joint_positions,
            joint_velocities,
            wrist_force: Vector3::zeros(),
            wrist_torque: Vector3::zeros(),
        }
    }

    fn estimate(&self) -> Estimate {
        let s = self.history.latest();
        let n = &s.nominal;
        let [
            position_std,
            velocity_std,
            attitude_std,
            gyro_bias_std,
            accel_bias_std,
        ] = self.stds();
        let mut pv = [[0.0; 6]; 6];
        for (i, row) in pv.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = s.covariance[(POS + i, POS + k)];
            }
        }
        let attitude_covariance: Matrix3<f64> = s.covariance.fixed_view::<3, 3>(ATT, ATT).into();
        let (joint_positions, joint_velocities) = self.joints.output(self.time);
        Estimate {
            time: s.time,
            valid: self.valid,
            position: n.position,
            velocity: n.velocity,
            attitude: n.attitude,
            gyro_bias: n.gyro_bias,
            accel_bias: n.accel_bias,
            position_std,
            velocity_std,
            attitude_std,
            gyro_bias_std,
            accel_bias_std,
            joint_positions,
            joint_velocities,
            pv_covariance: pv,
            attitude_covariance,
        }
    }

    fn innovations(&self) -> &[Innovation] {
        &self.innovations
    }

    fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eskf::DIM;

    /// The health check as it was before the finite sum: the entry-by-entry scan alone.
    fn health_by_scan(p: &Covariance, time: f64) -> Option<String> {
        if let Some(k) = p.iter().position(|x| !x.is_finite()) {
            let (i, j) = (k % p.nrows(), k / p.nrows());
            return Some(format!(
                "its covariance is not finite at t = {time} s (P[{i}][{j}] = {})",
                p[(i, j)]
            ));
        }
        (0..p.nrows()).find(|&i| p[(i, i)] <= 0.0).map(|i| {
            format!(
                "its covariance is not positive at t = {time} s (the variance P[{i}][{i}] = {:e})",
                p[(i, i)]
            )
        })
    }

    /// A covariance-like matrix: a positive diagonal, small symmetric entries off it.
    fn healthy() -> Covariance {
        Covariance::from_fn(|i, j| {
            if i == j {
                1e-3 * (1 + i) as f64
            } else {
                1e-6 * ((i * 7 + j * 3) % 11) as f64 - 5e-6
            }
        })
    }

    /// Every kind of entry the check must tell apart, at every position (and pairs of them),
    /// gives the scan's verdict and message: a finite sum is trusted, any other sum decides
    /// by the scan.
    #[test]
    fn the_finite_sum_check_gives_the_scans_verdict_and_message() {
        let bad = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            -1e-9,
            f64::MAX,
            -f64::MAX,
            5e-324,
        ];
        let mut checked = 0;
        assert_eq!(OnboardEstimator::health(&healthy(), 1.0), None);
        for k in 0..DIM * DIM {
            for &v in &bad {
                let mut p = healthy();
                p.as_mut_slice()[k] = v;
                assert_eq!(
                    OnboardEstimator::health(&p, 2.5),
                    health_by_scan(&p, 2.5),
                    "P[{k}] = {v}"
                );
                // A second entry: the first non-finite one is named, and finite entries
                // whose sum overflows (f64::MAX twice) are still healthy.
                for &w in &bad {
                    let mut q = p;
                    q.as_mut_slice()[(k * 37 + 11) % (DIM * DIM)] = w;
                    assert_eq!(
                        OnboardEstimator::health(&q, 2.5),
                        health_by_scan(&q, 2.5),
                        "P[{k}] = {v}, then {w}"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, DIM * DIM * bad.len() * bad.len());
        // The overflow of finite entries: the sum is infinite, every entry finite.
        let mut p = healthy();
        p[(0, 1)] = f64::MAX;
        p[(1, 0)] = f64::MAX;
        assert!(!all_finite(p.as_slice()));
        assert_eq!(OnboardEstimator::health(&p, 0.0), None);
    }

    #[test]
    fn all_finite_reads_every_entry_and_the_remainder() {
        for n in 0..11 {
            for k in 0..n {
                let mut x = vec![1.0; n];
                assert!(all_finite(&x));
                x[k] = f64::NAN;
                assert!(!all_finite(&x), "n = {n}, k = {k}");
                x[k] = f64::NEG_INFINITY;
                assert!(!all_finite(&x), "n = {n}, k = {k}");
            }
        }
    }
}
