//! # uam-estimate: onboard state estimation
//!
//! Turns the onboard sensors' readings ([`uam_model::readings::Readings`]) into what a
//! controller reads ([`uam_model::Measurement`]), through the
//! [`uam_model::readings::StateEstimator`] trait. It depends on the model crate only (never
//! on the engine or the controllers).
//!
//! One algorithm per module:
//! - [`eskf`]: the 16-state error-state (multiplicative) EKF (the IMU's states and the
//!   barometer's bias) and its IMU propagation;
//! - [`pose_update`]: position, position+velocity (GNSS) and position+attitude updates
//!   (Joseph form, NIS);
//! - [`aiding_update`]: the magnetometer's field and the barometer's height updates;
//! - [`delayed`]: fusion of a delayed sample (pose, magnetometer, barometer) at the time it
//!   was taken, with the IMU samples since propagated again;
//! - [`joints`]: the encoder filter (angle and rate per joint);
//! - [`onboard`]: all of them behind [`uam_model::readings::StateEstimator`];
//! - [`config`] and [`error`]: the configuration and the error type;
//! - [`estimator`]: the one registration point, [`new_estimator`], making the estimator a
//!   scene's `[estimator] type` names ([`EstimatorKind`]);
//! - `px4` (cargo feature `px4-ekf2`): PX4's EKF2 (the `ekf2` crate, a safe wrapper over
//!   PX4's C++ through `ekf2-sys`, whose bindings need libclang to build) behind the same
//!   trait: the frame adapter, the GNSS fixes' geodetic conversion and the estimator with its
//!   pre-roll. It is single precision and fuses late samples on its own delayed horizon, so
//!   no test holds it to the ESKF's 1e-9; each can be checked against the other;
//! - [`px4_params`]: the EKF2 parameters a scene sets by PX4's names (`[estimator.px4]`),
//!   known in every build.

pub mod aiding_update;
pub mod config;
pub mod delayed;
pub mod error;
pub mod eskf;
pub mod estimator;
pub mod joints;
pub mod onboard;
pub mod pose_update;
#[cfg(feature = "px4-ekf2")]
pub mod px4;
pub mod px4_params;

pub use config::{EstimatorConfig, EstimatorKind, ImuNoise, InitialStd, JointFilterConfig};
pub use error::EstimateError;
pub use estimator::new_estimator;
pub use onboard::{InitialState, OnboardEstimator};
pub use px4_params::Px4Params;
