//! DOb-PD and DOb-FLC for any aerial robot (issue 30, item 1): a controller sized by the robot's model,
//! `nv = 6 + joints` coordinates and `n` rotors of any layout
//! ([`uam_model::aerial_robot::AerialRobot`]), one algorithm per file:
//!
//! - [`observer`]: the disturbance observer on all nv coordinates (the paper's velocity loop,
//!   Eq. 38-40), its nominal inertia the **diagonal** of the multibody mass matrix at the start
//!   state (as [`crate::observer`] takes the diagonal of the paper's `M` at hover), or, with
//!   [`Nominal::Full`], the residual of the full model at the measured state;
//! - [`config`]: a closed-loop bandwidth per coordinate group (position, attitude, joints)
//!   from which the PD gains follow by the nominal inertia (`M_n w^2`, `2 zeta M_n w`), the
//!   observer's bandwidths, the cascade's tilt limit and command filter;
//! - [`fuzzy_loops`]: DOb-FLC's loops ([`OuterLaw::Fuzzy`]), the paper's fuzzy logic
//!   controller per coordinate, scaled so its small-signal slopes are the PD's of the same
//!   bandwidths and its output saturates at a largest acceleration per coordinate;
//! - [`gains`]: bandwidths keyed by group or by coordinate name, resolved against the robot
//!   (a name it lacks refused, naming it);
//! - [`wrench_map`]: the generalized forces on the base to the base wrench, the inverse of
//!   the map [`uam_model::aerial_plant`] applies (`[R F; W^T T]`, the base Jacobian's
//!   transpose);
//! - [`task_space`]: the task-space outer law ([`OuterLaw::Task`], DOb-Task for any robot):
//!   a frame's pose through the whole robot's Jacobian by damped least squares, a posture in
//!   its null space, within the joint limits of [`joint_limits`];
//! - [`tool_trajectory`]: the trajectory generator of any robot, tool waypoints and paths to a
//!   coordinate reference through the numerical inverse kinematics ([`ToolTrajectory`]);
//! - [`controller`]: [`AnyRobotController`], the step.
//!
//! One step, at the measured state (the true `q`, `q_dot` for now: no estimator or sensor
//! model sits in front of it yet):
//!
//! 1. the observer's estimate `d_hat` from the generalized force applied over the last period;
//! 2. PD per coordinate, `a_i = q_dd_ref,i + w_i^2 e_i + 2 zeta w_i e_dot_i` (angle errors
//!    wrapped), on the position, yaw and joints ([`OuterLaw::Joint`], the default); or the
//!    fuzzy loops' `a_i = q_dd_ref,i + K_u,i FLC(K_e,i e_i, K_de,i e_dot_i)` in its place
//!    ([`OuterLaw::Fuzzy`], [`fuzzy_loops`]; the cascade's roll and pitch loops too); or, with
//!    [`OuterLaw::Task`], the task-space law's accelerations of the same coordinates
//!    ([`task_space`]);
//! 3. the outer loop chosen from the effectiveness matrix
//!    ([`uam_model::rotor_set::RotorSet::fully_actuated`]):
//!    - under-actuated ([`OuterLoop::Cascade`], force only along the thrust, body z): the
//!      desired world force `F = M_n a_xyz + d_hat_xyz` (the diagonal mass, the robot's total,
//!      in place of the paper's) to a desired roll and pitch by Eq. 33-34
//!      ([`crate::attitude::desired_attitude`], tilt clamped), filtered
//!      ([`crate::attitude::CommandFilter`]) into the roll and pitch PD loops; the thrust
//!      `tau_z / R_22` along the body z;
//!    - fully actuated ([`OuterLoop::Wrench`]): roll and pitch tracked as the reference gives
//!      them (level by default), independently of the position, whose force goes along all
//!      three body axes, so the platform translates without tilting;
//! 4. `tau = M_n a + d_hat` (dim nv; with [`Nominal::Full`]
//!    `tau = M(q) a + C(q, q_dot) q_dot + G(q) + d_hat` at the measured state, by
//!    [`uam_model::multibody::crba_and_nonlinear_effects`] into a preallocated workspace, and
//!    the cascade's force the position rows of that sum without the roll and pitch
//!    accelerations); its base rows to the base wrench `F = R^T tau_xyz`,
//!    `T = W^-T tau_Phi` (base frame, about the base origin; [`wrench_map`]), allocated to the
//!    n thrusts by [`crate::allocation_wls::WlsAllocator`] (roll and pitch torque before thrust
//!    before yaw, limits never exceeded, stopped rotors' axes lost); its joint rows the joint
//!    efforts directly, clamped to the URDF's effort limits;
//! 5. the generalized force the achieved wrench and the efforts apply, for the next update.
//!
//! The reference ([`AnyReference`]) is the base position, the yaw (and roll and pitch for a
//! fully actuated robot, 0 by default) and the joint coordinates; the arm's home
//! ([`AnyRobotController::home`]) puts each joint at the midpoint of its limits (0 for a joint
//! without limits): on the paper robot that is the arm hanging down (`theta1 = pi/2`), its
//! hover configuration. A scene of any robot flies it (`uam run SCENE --robot URDF`:
//! `uam_run::any_run` on `uam_sim::aerial_run`, the reference from body waypoints or from a
//! [`ToolTrajectory`]); the tests fly it closed loop on
//! [`uam_model::aerial_plant::AerialPlant`] and on `uam_sim::aerial_world::AerialWorld`
//! (`tests/any_robot_flight.rs` of this crate and of uam-sim).

pub mod config;
pub mod controller;
pub mod fuzzy_loops;
pub mod gains;
pub mod joint_limits;
pub mod observer;
pub mod task_space;
pub mod tool_trajectory;
pub mod wrench_map;

pub use config::{AnyRobotConfig, Groups, Nominal, OuterLaw};
pub use controller::{AnyReference, AnyRobotController, OuterLoop};
pub use gains::NamedBandwidths;
pub use task_space::{TaskOptions, TaskReport};
pub use tool_trajectory::ToolTrajectory;
