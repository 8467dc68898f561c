//! # uam-estimate: onboard state estimation
//!
//! Turns the onboard sensors' readings ([`uam_model::readings::Readings`]) into what a
//! controller reads ([`uam_model::Measurement`]), through the
//! [`uam_model::readings::StateEstimator`] trait. It depends on the model crate only (never
//! on the engine or the controllers).
