//! # uam-estimate: onboard state estimation
//!
//! Turns the onboard sensors' readings ([`uam_model::readings::Readings`]) into what a
//! controller reads ([`uam_model::Measurement`]), through the
//! [`uam_model::readings::StateEstimator`] trait. It depends on the model crate only (never
//! on the engine or the controllers).
//!
//! One algorithm per module:
//! - [`eskf`]: the 15-state error-state (multiplicative) EKF and its IMU propagation;
//! - [`pose_update`]: position and position+attitude updates (Joseph form, NIS);
//! - [`delayed`]: fusion of a delayed pose sample at the time it was taken, with the IMU
//!   samples since propagated again;
//! - [`joints`]: the encoder filter (angle and rate per joint);
//! - [`onboard`]: all of them behind [`uam_model::readings::StateEstimator`];
//! - [`config`] and [`error`]: the configuration and the error type.

pub mod config;
pub mod delayed;
pub mod error;
pub mod eskf;
pub mod joints;
pub mod onboard;
pub mod pose_update;

pub use config::{EstimatorConfig, ImuNoise, InitialStd, JointFilterConfig};
pub use error::EstimateError;
pub use onboard::{InitialState, OnboardEstimator};
