//! # uam-sim: the physics engine and the run loop
//!
//! - [`robot_world`]: the URDF as a Rapier (f64) multibody, the robot state in the paper's
//!   coordinates;
//! - [`environment`]: ground, stands and the payload cube;
//! - [`rapier_plant`]: [`RapierPlant`], forces applied every physics step, contact forces;
//! - [`analytic_engine`]: [`AnalyticEngine`], the model's RK4 plant with a mass-step payload;
//! - [`plant`]: the [`Plant`] trait both implement;
//! - [`actuated_plant`]: [`ActuatedPlant`], rotor-speed and servo dynamics and a command delay
//!   in front of either engine;
//! - [`run_types`]: what a run is given ([`RunConfig`]), how it is watched and stopped
//!   ([`run_types::RunObserver`]) and what it produced ([`RunOutput`]);
//! - [`episode`]: one run a control period at a time, each stage a method:
//!   events -> sense -> reference, then the caller's control, then record -> actuate +
//!   integrate -> check;
//! - [`runner`]: the loop over it, poll -> sense -> control -> act, with a controller or any
//!   fallible control;
//! - [`sensing`]: the sense stage's two models, the paper's sensors or onboard sensors with
//!   an estimator (any [`uam_model::readings::StateEstimator`]);
//! - [`metrics`]: tracking statistics and the payload's lift-off, slip and placement;
//! - [`estimation_metrics`]: the onboard estimator's RMS errors, NEES and NIS;
//! - [`force_metrics`]: a contact task's force error, peak, contact losses and slip;
//! - `wrist`: the wrist force/torque sensor in the run loop (the true wrench in the sensor's
//!   frame, the reading back in the world's by the measured pose);
//! - [`disturbance`]: the true lumped disturbance a disturbance observer estimates
//!   (`B(q) u - M_n q_dd` per period) and the estimate's error statistics;
//! - [`thrust_scaled`]: [`thrust_scaled::ThrustScaled`], an engine whose rotors' thrust
//!   coefficients differ from the nominal ones (domain randomization);
//! - [`aerial_world`]: [`aerial_world::AerialWorld`], any aerial robot (a generic multibody
//!   model and its rotors) as a Rapier multibody, its state in the model's coordinates;
//! - [`aerial_engine`]: the engine seam of any aerial robot, [`aerial_engine::AerialEngine`],
//!   over the generic analytic plant and the robot's Rapier world;
//! - [`aerial_run`]: the run loop of any aerial robot (any [`uam_model::interface::AerialController`]),
//!   body waypoints by minimum jerk, the arm at its home;
//! - [`validation`]: the analytic dynamics against the engine;
//! - [`validation_any`]: the generic multibody model against the engine, on any robot;
//! - [`config`]: typed settings of the `[physics]`, `[payload]`, `[[stands]]` and `[gripper]`
//!   scene sections.
//!
//! Depends on the model crate (shared types, the `Controller` trait) and Rapier; never on the
//! control crate or any visualizer. The glam <-> nalgebra conversion lives in one module.

pub mod actuated_plant;
pub mod aerial_engine;
pub mod aerial_run;
pub mod aerial_world;
pub mod analytic_engine;
pub mod config;
mod convert;
pub mod disturbance;
pub mod environment;
pub mod episode;
pub mod error;
pub mod estimation_metrics;
pub mod force_metrics;
pub mod metrics;
pub mod plant;
pub mod rapier_plant;
pub mod robot_world;
pub mod run_types;
pub mod runner;
pub mod sensing;
pub mod thrust_scaled;
pub mod validation;
pub mod validation_any;
mod wrist;

pub use actuated_plant::{ActuatedPlant, ActuatorModel};
pub use analytic_engine::AnalyticEngine;
pub use error::SimError;
pub use plant::{GripperCommand, Plant, PlantInput, PlantState};
pub use rapier_plant::{RapierPlant, RapierSetup};
pub use run_types::{RunConfig, RunOutput};
pub use runner::run;
