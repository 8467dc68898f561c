//! # uam-control: the hybrid disturbance observer and fuzzy controller of the paper
//!
//! - [`observer`]: the hybrid DOB (acceleration loop for x, y, z; velocity loop for the angles
//!   and joints), Eq. 38-40, and [`observer::Observer`], the Q-filter a scene chooses;
//! - [`observer_ramp`]: the same observer with a type-2 (ramp-tracking) Q-filter;
//! - [`fuzzy`]: the Mamdani FLC of Sec. 5.2 and Table 1, with an exact centroid;
//! - [`attitude`]: Eq. 33-34 and the attitude command filter;
//! - [`allocation`]: `B = H N` with thrust-first saturation;
//! - [`allocation_wls`]: allocation with limits for any rotor layout (prioritised
//!   box-constrained least squares on a [`uam_model::rotor_set::RotorSet`]; not used by the
//!   controllers yet);
//! - [`any_robot`]: [`any_robot::AnyRobotController`], DOb-PD for any aerial robot (any
//!   joints, any rotor layout; the cascade or the direct wrench chosen from the effectiveness
//!   matrix), not used by the run loop yet;
//! - [`controller`]: [`DobController`], the DOb-FLC, the DOb-PD baseline and DOb-Task,
//!   implementing [`uam_model::Controller`];
//! - [`task_space`]: DOb-Task's outer law, the tool pose through the differential kinematics
//!   at the measured attitude;
//! - [`trajectory`]: minimum-jerk end-effector paths mapped by the IK to joint references;
//! - [`path`]: task-space tool paths (line, arc, circle, figure-eight segments from
//!   [`path_segment`], timed by [`time_scaling`]), sampled as pose, twist and acceleration;
//! - [`config`]: typed, validated settings with stated defaults.
//!
//! Depends on the model crate only; knows nothing of the physics engine or any visualizer.

pub mod allocation;
pub mod allocation_wls;
pub mod any_robot;
pub mod attitude;
pub mod config;
pub mod controller;
pub mod error;
pub mod force_control;
pub mod fuzzy;
pub mod observer;
pub mod observer_ramp;
pub mod path;
pub mod path_segment;
pub mod task_space;
#[cfg(feature = "test-controllers")]
pub mod test_controllers;
pub mod time_scaling;
pub mod trajectory;

pub use config::{ControllerConfig, ControllerKind};
pub use controller::DobController;
pub use error::ControlError;
pub use path::TaskPath;
pub use path_segment::{PathSegment, ToolOrientation};
pub use trajectory::{JointTrajectory, TaskTrajectory, Waypoint};
