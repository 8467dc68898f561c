//! A generic multibody model of a floating-base robot, built from any URDF tree: Pinocchio's
//! split of an immutable [`Model`] and a preallocated [`Data`] workspace, one algorithm per
//! file, f64 throughout, no allocation in an evaluation.
//!
//! - [`model`](mod@model): the [`Model`] (bodies, frames, [`Coordinates`]) built from a URDF
//!   ([`ModelOptions`]: the root, the frozen joints, gravity);
//! - [`data`](mod@data): the [`Data`] workspace;
//! - [`spatial`](mod@spatial): the spatial algebra (twists, wrenches, inertias);
//! - [`forward_kinematics`](mod@forward_kinematics): every body's and frame's pose and twist;
//! - [`jacobian`](mod@jacobian): frame Jacobians and their time derivative (and the bias
//!   `J_dot q_dot`);
//! - [`crba`](mod@crba): the mass matrix (alone, or with the nonlinear effects on one
//!   kinematic pass);
//! - [`rnea`](mod@rnea): inverse dynamics, the nonlinear effects `C q_dot + G` and `G`;
//! - [`coriolis`](mod@coriolis): the Coriolis matrix (`M_dot - 2 C` skew);
//! - [`forward_dynamics`](mod@forward_dynamics): `q_ddot` by a Cholesky factorisation of `M`;
//! - [`center_of_mass`](mod@center_of_mass) and [`energy`](mod@energy): the centre of mass,
//!   the kinetic and potential energies;
//! - [`generalized_forces`](mod@generalized_forces): a wrench at a frame as generalized forces
//!   (`J^T w`);
//! - [`inverse_kinematics`](mod@inverse_kinematics): a frame's pose by damped least squares
//!   (Levenberg-Marquardt) within the joint limits, from several starts.
//!
//! Coordinates ([`Coordinates`]): `q = [x, y, z, psi, theta, phi, joints...]`, the root link's
//! position and ZYX Euler angles (`R = Rz(psi) Ry(theta) Rx(phi)`), then the moving joints;
//! `q_dot` their time derivatives (Euler rates, not the body twist), so the base block of `M`
//! is `S^T M_twist S` with `S` the Euler-rate Jacobian, and generalized forces are conjugate
//! to `q`. On the bundled robot with its fingers frozen ([`Model::paper_options`]) these are
//! the closed form's eight, and every algorithm equals it ([`crate::dynamics`],
//! [`crate::kinematics`], [`crate::differential_kinematics`], [`crate::actuation`]).
//!
//! Used by `uam robot` (through [`crate::aerial_robot`]), by the paper loader's rotor-set
//! check (the centre of mass at rest), by the generic analytic plant
//! ([`crate::aerial_plant`]) and as the reference of the engine's world of any robot
//! (`uam_sim::validation_any`, `uam validate-dynamics --robot`) and `uam-control`'s
//! `any_robot` controller; not yet by the paper's controllers or the run loop's engines.

pub mod center_of_mass;
pub mod coordinates;
pub mod coriolis;
pub mod crba;
pub mod data;
pub mod energy;
pub mod error;
pub mod forward_dynamics;
pub mod forward_kinematics;
pub mod generalized_forces;
pub mod inverse_kinematics;
pub mod jacobian;
pub mod model;
pub mod rnea;
pub mod spatial;

pub use center_of_mass::center_of_mass;
pub use coordinates::Coordinates;
pub use coriolis::coriolis_matrix;
pub use crba::{crba, crba_and_nonlinear_effects};
pub use data::Data;
pub use energy::{kinetic_energy, potential_energy};
pub use error::MultibodyError;
pub use forward_dynamics::forward_dynamics;
pub use forward_kinematics::{
    forward_kinematics, forward_velocities, frame_placement, frame_velocity,
};
pub use generalized_forces::add_frame_wrench;
pub use inverse_kinematics::{IkOptions, IkSolution, inverse_kinematics, refine};
pub use jacobian::{frame_bias_acceleration, frame_jacobian, frame_jacobian_time_variation};
pub use model::{BASE_BODY, Body, Frame, JointMotion, Model, ModelOptions};
pub use rnea::{gravity_forces, nonlinear_effects, rnea};
pub use spatial::{Force, Motion};
