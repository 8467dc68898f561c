//! The onboard estimator's error against the truth, in one convention for every output that
//! reports it (the summary's RMS errors and NEES, the estimate plots, the Rerun recording):
//! truth minus estimate per state, the attitude error as the body-axis rotation vector
//! `delta = Log(R_est^T R_true)` (rad; the error convention of
//! [`crate::readings::Estimate::attitude_std`]), and the 3-sigma bounds from the estimate's
//! standard deviations.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::readings::Estimate;

/// Names of the estimated states: position (m), velocity (m/s), attitude error about the body
/// axes (rad), gyro bias (rad/s), accelerometer bias (m/s^2), joint angles (rad), joint rates
/// (rad/s). The first [`BOUNDED`] have a standard deviation in the [`Estimate`].
pub const ESTIMATED: [&str; 19] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "att_x",
    "att_y",
    "att_z",
    "gyro_bias_x",
    "gyro_bias_y",
    "gyro_bias_z",
    "accel_bias_x",
    "accel_bias_y",
    "accel_bias_z",
    "theta1",
    "theta2",
    "theta1_rate",
    "theta2_rate",
];

/// Units of [`ESTIMATED`], in its order.
pub const ESTIMATED_UNITS: [&str; 19] = [
    "m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad", "rad/s", "rad/s", "rad/s", "m/s^2",
    "m/s^2", "m/s^2", "rad", "rad", "rad/s", "rad/s",
];

/// How many of [`ESTIMATED`] (the first ones: position, velocity, attitude, gyro and
/// accelerometer biases) the estimator gives a standard deviation for.
pub const BOUNDED: usize = 15;

/// The attitude error `Log(R_est^T R_true)` (rad, about the estimate's body axes).
pub fn attitude_error(estimate: &UnitQuaternion<f64>, truth: &Matrix3<f64>) -> Vector3<f64> {
    let r_true = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*truth));
    (estimate.inverse() * r_true).scaled_axis()
}

/// The true values of the [`BOUNDED`] states at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundedTruth {
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// `R_b` (world <- body).
    pub rotation: Matrix3<f64>,
    /// The gyro's bias (rad/s, body).
    pub gyro_bias: Vector3<f64>,
    /// The accelerometer's bias (m/s^2, body).
    pub accel_bias: Vector3<f64>,
}

/// The errors (truth minus estimate) of the [`BOUNDED`] states and their 3-sigma bounds, in
/// the order of [`ESTIMATED`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundedErrors {
    /// Truth minus estimate (the attitude by [`attitude_error`]).
    pub error: [f64; BOUNDED],
    /// Three standard deviations of each error (positive).
    pub three_sigma: [f64; BOUNDED],
}

/// The errors of `estimate` against `truth`, with its 3-sigma bounds.
pub fn bounded_errors(estimate: &Estimate, truth: &BoundedTruth) -> BoundedErrors {
    let e = estimate;
    let parts = [
        truth.position - e.position,
        truth.velocity - e.velocity,
        attitude_error(&e.attitude, &truth.rotation),
        truth.gyro_bias - e.gyro_bias,
        truth.accel_bias - e.accel_bias,
    ];
    let stds = [
        e.position_std,
        e.velocity_std,
        e.attitude_std,
        e.gyro_bias_std,
        e.accel_bias_std,
    ];
    let mut out = BoundedErrors {
        error: [0.0; BOUNDED],
        three_sigma: [0.0; BOUNDED],
    };
    for (k, (p, s)) in parts.iter().zip(&stds).enumerate() {
        for i in 0..3 {
            out.error[3 * k + i] = p[i];
            out.three_sigma[3 * k + i] = 3.0 * s[i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_rotation_about_body_x_is_an_error_about_x() {
        let est = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let truth = (est * UnitQuaternion::from_scaled_axis(Vector3::new(0.01, 0.0, 0.0)))
            .to_rotation_matrix()
            .into_inner();
        let d = attitude_error(&est, &truth);
        assert!((d - Vector3::new(0.01, 0.0, 0.0)).norm() < 1e-12, "{d}");
    }
}
