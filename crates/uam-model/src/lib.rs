//! # uam-model: the analytic model of the uam aerial manipulator
//!
//! A quadrotor carrying a 2-DOF arm with a gripper (Khalifa, Shaaban and Khalifa 2025). Every
//! number comes from the URDF and its robot data file ([`RobotModel::load`]); this crate adds
//! the algorithms, one per module:
//!
//! - [`kinematics`]: forward kinematics, Eq. 1-3 (and Eq. 6 written out);
//! - [`inverse_kinematics`]: Eq. 7-14, all three cases;
//! - [`differential_kinematics`]: the tool's 6x8 geometric Jacobian `J(q)` (world-frame linear
//!   and angular velocity per `q_dot`) at any attitude, and its bias acceleration `J_dot q_dot`;
//! - [`dynamics`]: the exact Lagrangian M, C, G of Eq. 30, optionally with a payload, and
//!   forward dynamics ([`cholesky`]: the fixed-size factorisation of M);
//! - [`rotor`] and [`actuation`]: Eq. 23-29 and N, H, B of Eq. 31-32;
//! - [`rotor_set`]: rotors of any number, position and axis: the 6 x n effectiveness matrix,
//!   its rank, the wrench axes it reaches, hover thrusts within limits (not used by the
//!   controllers or engines yet), on [`box_lsq`], box-constrained least squares by an active set;
//! - [`aerial_robot`]: any robot from its URDF and robot data file: the multibody model, the
//!   rotors (by position and axis, or by URDF link) checked against it, the hover at rest;
//! - [`motor`], [`servo`] and [`command_delay`]: actuator dynamics (rotor speeds and joint
//!   torques that lag their commands, a command delay of whole periods), used only where a
//!   scene asks for them;
//! - [`wind`]: Eq. 35-37 with a seeded gust process;
//! - [`force_task`]: a contact task (push with a set normal force over a window);
//! - [`forces`]: the generalized forces of the inputs, the rotors' gyroscopic torque and
//!   external forces (the plant's force model);
//! - [`sensors`] and [`plant`]: the noisy sensors and the RK4-integrated analytic plant;
//! - [`onboard`]: onboard sensing's sensors (IMU, mocap or GNSS, encoders), each with its own
//!   rate, latency and noise;
//! - [`interface`]: the [`Controller`] trait and the signals it exchanges;
//! - [`readings`]: onboard sensing's seam: raw sensor readings and the [`readings::StateEstimator`]
//!   trait that turns them into a [`Measurement`];
//! - [`record`]: plain per-step records of a run, for plots, logs, rendering and recording;
//! - [`multibody`]: a generic multibody model of any floating-base URDF tree (Model/Data,
//!   forward kinematics, Jacobians, CRBA, RNEA, forward dynamics, energies), equal to the closed
//!   forms above on the bundled robot; not yet used by the controllers or the engine;
//! - [`input`] and [`fixed_len`]: reading an input file (regular files only, size-capped) and
//!   the fixed-size arrays of the file schemas (their length checked on both sides).
//!
//! Coordinates: `q = [x, y, z, psi, theta, phi, theta1, theta2]`, world z up, ZYX Euler angles
//! `R_b = Rz(psi) Ry(theta) Rx(phi)`. Generalized forces are conjugate to `q`.
//!
//! This crate does no I/O besides reading input files ([`input`]: the robot files here, and
//! the one reader the other crates use for theirs), and knows nothing of Rapier, wgpu or Rerun.

pub mod actuation;
pub mod aerial_plant;
pub mod aerial_robot;
pub mod box_lsq;
pub mod cholesky;
pub mod command_delay;
pub mod differential_kinematics;
pub mod dynamics;
pub mod error;
pub mod estimation_error;
pub mod fixed_len;
pub mod force_task;
pub mod forces;
pub mod input;
pub mod interface;
pub mod inverse_kinematics;
pub mod kinematics;
pub mod math;
pub mod motor;
pub mod multibody;
pub mod onboard;
pub mod plant;
pub mod readings;
pub mod record;
pub mod rng;
pub mod robot;
pub mod robot_data;
pub mod rotor;
pub mod rotor_set;
pub mod sensors;
pub mod servo;
pub mod wind;

pub use differential_kinematics::{Matrix6x8, ToolDifferential, tool_differential, tool_jacobian};
pub use dynamics::{Dynamics, DynamicsTerms, Evaluation, Payload};
pub use error::ModelError;
pub use interface::{ControlOutput, Controller, Diagnostics, Measurement, Reference};
pub use inverse_kinematics::{IkCase, IkSolution, IkSolutions, inverse_kinematics};
pub use kinematics::{EndEffectorPose, forward_kinematics};
pub use math::{Matrix8, Matrix8x6, Transform, Vector6, Vector8};
pub use robot::{
    BUNDLED_DATA, BUNDLED_LABEL, BUNDLED_URDF, RobotModel, SharedRobot, bundled_robot_path,
};
pub use robot_data::RobotDataError;
pub use rotor::RotorSet;
