//! The engine crate's one error type.

/// Errors of world building, stepping and validation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The robot cannot be put in the engine as it is.
    #[error("cannot build the physics world: {detail}")]
    Build {
        /// What is wrong.
        detail: String,
    },
    /// An invalid engine or scene setting.
    #[error("invalid setting `{field}`: {detail}")]
    InvalidConfig {
        /// Field path.
        field: String,
        /// What is wrong.
        detail: String,
    },
    /// The state became non-finite or left the allowed envelope.
    #[error("run diverged at t = {time:.3} s: {reason}")]
    Diverged {
        /// Simulation time (s).
        time: f64,
        /// Why (NaN, ground crash, attitude).
        reason: String,
    },
    /// An error of the analytic model.
    #[error(transparent)]
    Model(#[from] uam_model::ModelError),
}
