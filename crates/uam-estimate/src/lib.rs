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
//! - [`config`] and [`error`]: the configuration and the error type.
//!
//! Why its own filter rather than PX4's EKF2 (the `ekf2` crate, 0.1.0, a safe wrapper over
//! PX4's C++ through `ekf2-sys`): that crate builds only where libclang is installed (its
//! bindings are generated at build time); it is single precision (`f32` states and
//! outputs), so no test can hold it to 1e-9; and it handles latency by running the filter on
//! a delayed time horizon, shifting each vision sample by a configured delay (PX4's
//! `EKF2_EV_DELAY`), with an output predictor for the present, rather than fusing a sample at
//! its own time stamp. It does take a simulated clock (every sample carries its time in us)
//! and exposes its covariance element by element, so it could sit behind the same trait
//! later, to be checked against this one.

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

pub use config::{EstimatorConfig, EstimatorKind, ImuNoise, InitialStd, JointFilterConfig};
pub use error::EstimateError;
pub use estimator::new_estimator;
pub use onboard::{InitialState, OnboardEstimator};
