//! The estimator crate's one error type.

/// Everything that can go wrong while building an estimator (all checked before it runs).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    /// A configuration field is out of its range; `field` is its full name
    /// (`estimator.horizon`).
    #[error("{field}: {problem}")]
    InvalidConfig {
        /// The field's full name, e.g. `estimator.imu.gyro_noise_density`.
        field: String,
        /// What is wrong with its value.
        problem: String,
    },
    /// A field of the initial state is not finite; `field` names it (`initial.position`).
    #[error("{field}: {problem}")]
    InvalidInitialState {
        /// The field's name, e.g. `initial.velocity`.
        field: String,
        /// What is wrong with its value.
        problem: String,
    },
    /// Gravity (m/s^2) must be finite and > 0.
    #[error("gravity: {value} m/s^2 must be finite and > 0")]
    InvalidGravity {
        /// The value given.
        value: f64,
    },
}
