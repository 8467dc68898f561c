//! How well the onboard estimator did (`sensing = "onboard"`), accumulated every control
//! period while its estimate is valid: RMS errors per estimated state against the truth, the
//! mean normalised estimation error squared (NEES) of the position/velocity block (6 dof) and
//! of the attitude (3 dof), and the mean normalised innovation squared (NIS) per dof of the
//! pose updates. For a consistent filter the mean NEES is near its dof and the mean NIS per
//! dof near 1.
//!
//! The attitude error is `delta = Log(R_est^T R_true)` (rad, body axes: the estimator's error
//! convention, [`uam_model::readings::Estimate::attitude_std`]).

use nalgebra::{Matrix3, Matrix6, Vector2, Vector3, Vector6};
use uam_model::estimation_error::attitude_error;
use uam_model::readings::{Estimate, Innovation};

/// Names of the estimated states whose errors are accumulated, in the order of
/// [`EstimationStats::rms`] (the model's list, with their units there).
pub use uam_model::estimation_error::ESTIMATED;

/// The true values an estimate is compared with at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthForEstimate {
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// `R_b`.
    pub rotation: Matrix3<f64>,
    /// The gyro's bias (rad/s, body).
    pub gyro_bias: Vector3<f64>,
    /// The accelerometer's bias (m/s^2, body).
    pub accel_bias: Vector3<f64>,
    /// Joint angles (rad).
    pub joint_positions: Vector2<f64>,
    /// Joint rates (rad/s).
    pub joint_velocities: Vector2<f64>,
}

/// The estimator's statistics so far.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimationStats {
    /// The estimator's name.
    pub estimator: String,
    /// Periods counted in all.
    pub periods: usize,
    /// Periods with a valid estimate (the ones the errors and NEES are over).
    pub valid_periods: usize,
    /// The first time the estimate was valid (s; negative: during the ground pre-roll).
    pub valid_from: Option<f64>,
    /// How long the ground pre-roll before t = 0 ran (s; 0: none). The errors, NEES and NIS
    /// cover the run only.
    pub pre_roll: f64,
    /// Sum of squared errors per state of [`ESTIMATED`].
    pub sum_sq: [f64; 19],
    /// Sum of the position/velocity NEES, and the periods it was defined in.
    pub nees_pos_vel: (f64, usize),
    /// Sum of the attitude NEES, and the periods it was defined in.
    pub nees_attitude: (f64, usize),
    /// Sum of the pose updates' NIS per dof, and the updates.
    pub nis_per_dof: (f64, usize),
}

impl EstimationStats {
    /// Empty statistics of the estimator `name`.
    pub fn new(name: &str) -> Self {
        Self {
            estimator: name.to_string(),
            periods: 0,
            valid_periods: 0,
            valid_from: None,
            pre_roll: 0.0,
            sum_sq: [0.0; 19],
            nees_pos_vel: (0.0, 0),
            nees_attitude: (0.0, 0),
            nis_per_dof: (0.0, 0),
        }
    }

    /// Adds one period: the estimate after its update, the truth then, and the pose updates
    /// fused in it.
    pub fn add(&mut self, e: &Estimate, truth: &TruthForEstimate, innovations: &[Innovation]) {
        self.periods += 1;
        for i in innovations {
            if i.dim > 0 && i.nis.is_finite() {
                self.nis_per_dof.0 += i.nis / i.dim as f64;
                self.nis_per_dof.1 += 1;
            }
        }
        if !e.valid {
            return;
        }
        self.valid_periods += 1;
        self.valid_from.get_or_insert(e.time);
        let dp = truth.position - e.position;
        let dv = truth.velocity - e.velocity;
        let dtheta = attitude_error(&e.attitude, &truth.rotation);
        let dbg = truth.gyro_bias - e.gyro_bias;
        let dba = truth.accel_bias - e.accel_bias;
        let dj = truth.joint_positions - e.joint_positions;
        let dw = truth.joint_velocities - e.joint_velocities;
        let errors = dp
            .iter()
            .chain(dv.iter())
            .chain(dtheta.iter())
            .chain(dbg.iter())
            .chain(dba.iter())
            .chain(dj.iter())
            .chain(dw.iter());
        for (s, x) in self.sum_sq.iter_mut().zip(errors) {
            *s += x * x;
        }
        let pv = Matrix6::from_fn(|i, j| e.pv_covariance[i][j]);
        let epv = Vector6::new(dp.x, dp.y, dp.z, dv.x, dv.y, dv.z);
        if let Some(c) = pv.cholesky() {
            let nees = epv.dot(&c.solve(&epv));
            if nees.is_finite() {
                self.nees_pos_vel.0 += nees;
                self.nees_pos_vel.1 += 1;
            }
        }
        if let Some(c) = e.attitude_covariance.cholesky() {
            let nees = dtheta.dot(&c.solve(&dtheta));
            if nees.is_finite() {
                self.nees_attitude.0 += nees;
                self.nees_attitude.1 += 1;
            }
        }
    }

    /// RMS error per state of [`ESTIMATED`] over the valid periods (NaN without any).
    pub fn rms(&self) -> [f64; 19] {
        let n = self.valid_periods as f64;
        self.sum_sq.map(|s| (s / n).sqrt())
    }

    /// Mean position/velocity NEES (6 dof; NaN without any period).
    pub fn mean_nees_pos_vel(&self) -> f64 {
        self.nees_pos_vel.0 / self.nees_pos_vel.1 as f64
    }

    /// Mean attitude NEES (3 dof; NaN without any period).
    pub fn mean_nees_attitude(&self) -> f64 {
        self.nees_attitude.0 / self.nees_attitude.1 as f64
    }

    /// Mean NIS per dof of the pose updates (NaN without any).
    pub fn mean_nis_per_dof(&self) -> f64 {
        self.nis_per_dof.0 / self.nis_per_dof.1 as f64
    }
}
