//! The analytic model against the engine, on the same URDF.
//!
//! At random states (fingers locked, so both see the rigid gripper of the 8-DoF model):
//! 1. the engine's generalized mass matrix (its LU of `M + armature` at `dt = 0`, rebuilt as
//!    `P^-1 L U`) against `M(q)` mapped into the engine's coordinates `nu = T q_dot` (velocity
//!    of the root body's centre of mass `c = R c0`, world angular velocity, joint rates):
//!    `T = [[I, -[c]x R W, 0], [0, R W, 0], [0, 0, I]]`, `M_model = T^T M_engine T`;
//! 2. the engine's free accelerations under random inputs (rotor thrusts, drag and gyroscopic
//!    torques, joint torques, wind, gravity; a physics step of 1e-8 s so Rapier's semi-implicit
//!    terms vanish) against `M^-1 (B u + tau_gyro + f_wind - C q_dot - G)`, the forces from the
//!    analytic plant's force model (`uam_model::forces`), mapped as
//!    `nu_dot = T q_dd + b` with `b_w = R W_dot Phi_dot` and
//!    `b_v = -c x b_w + omega x (omega x c)`;
//! 3. a 1 s open-loop flight of both from the same state with the same constant inputs
//!    (engine at its scene step, RK4 analytic plant at 1 ms), reporting how far they drift apart.

use std::sync::Arc;

use nalgebra::Vector3;
use uam_model::actuation::base_force_forces;
use uam_model::forces::InputForces;
use uam_model::math::{
    Matrix8, Vector8, euler_rates_to_body, euler_rates_to_body_dot, rotation_zyx, skew, wrap_angle,
};
use uam_model::plant::AnalyticPlant;
use uam_model::rng::Rng;
use uam_model::{Dynamics, RobotModel, SharedRobot, Vector6};

use crate::config::{GripperConfig, PhysicsConfig};
use crate::error::SimError;
use crate::plant::{GripperCommand, Plant, PlantInput};
use crate::rapier_plant::{RapierPlant, RapierSetup};
use crate::robot_world::{FingerMode, set_state};

/// Goal for the mass-matrix comparison (max |dM| / max |M|).
pub const MASS_MATRIX_TOLERANCE: f64 = 1e-9;
/// Goal for the acceleration comparison (max |d nu_dot| / max(1, max |nu_dot|)).
pub const ACCELERATION_TOLERANCE: f64 = 1e-6;

/// The result of [`validate`].
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    /// Random states compared.
    pub samples: usize,
    /// Largest relative mass-matrix error.
    pub mass_matrix_max_rel_error: f64,
    /// Largest relative acceleration error.
    pub acceleration_max_rel_error: f64,
    /// Largest absolute acceleration error (m/s^2 or rad/s^2).
    pub acceleration_max_abs_error: f64,
    /// Open-loop comparison.
    pub trajectory: TrajectoryDivergence,
}

impl ValidationReport {
    /// Whether both tolerances hold.
    pub fn passed(&self) -> bool {
        self.mass_matrix_max_rel_error <= MASS_MATRIX_TOLERANCE
            && self.acceleration_max_rel_error <= ACCELERATION_TOLERANCE
    }
}

/// How far an open-loop flight of the engine and of the analytic plant drift apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryDivergence {
    /// Flight time (s).
    pub duration: f64,
    /// Engine physics step (s).
    pub engine_dt: f64,
    /// Largest distance between the two body positions (m).
    pub max_position_error_m: f64,
    /// Largest difference of any angle (rad).
    pub max_angle_error_rad: f64,
    /// Distance travelled by the body (m), for scale.
    pub distance_travelled_m: f64,
}

fn engine(
    robot: &Arc<RobotModel>,
    physics: PhysicsConfig,
    q0: Vector8,
) -> Result<RapierPlant, SimError> {
    RapierPlant::new(RapierSetup {
        robot,
        q0,
        physics,
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: GripperCommand::Close,
        fingers: FingerMode::Locked,
        gravity: true,
    })
}

/// `T`: generalized velocities to the engine's (root CoM velocity, world angular velocity,
/// joint rates); `c0` is the root body's centre of mass in its frame.
fn velocity_map(q: &Vector8, c0: &Vector3<f64>) -> Matrix8 {
    let mut t = Matrix8::identity();
    let r = rotation_zyx(q[3], q[4], q[5]);
    let rw = r * euler_rates_to_body(q[4], q[5]);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(&rw);
    t.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-skew(&(r * c0)) * rw));
    t
}

fn random_state(rng: &mut Rng, robot: &RobotModel) -> (Vector8, Vector8) {
    let [l1, l2] = robot.arm_limits();
    let q = Vector8::from_column_slice(&[
        rng.uniform_in(-1.0, 1.0),
        rng.uniform_in(-1.0, 1.0),
        rng.uniform_in(8.0, 12.0),
        rng.uniform_in(-3.0, 3.0),
        rng.uniform_in(-0.8, 0.8),
        rng.uniform_in(-0.8, 0.8),
        rng.uniform_in(l1.lower + 0.2, l1.upper - 0.2),
        rng.uniform_in(l2.lower + 0.2, l2.upper - 0.2),
    ]);
    let qd = Vector8::from_fn(|_, _| rng.uniform_in(-1.0, 1.0));
    (q, qd)
}

/// Compares the analytic model with the engine at `samples` random states (seeded).
pub fn validate(
    robot: impl SharedRobot,
    samples: usize,
    seed: u64,
    physics: &PhysicsConfig,
) -> Result<ValidationReport, SimError> {
    let robot = &robot.shared();
    let dynamics = Dynamics::new(robot);
    let mut rng = Rng::new(seed);
    let q_start = Vector8::from_column_slice(&[
        0.0,
        0.0,
        10.0,
        0.0,
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
    ]);
    let tiny = PhysicsConfig {
        dt: 1e-8,
        ..physics.clone()
    };
    let mut plant = engine(robot, tiny.clone(), q_start)?;
    let (mut m_err, mut a_rel, mut a_abs) = (0.0_f64, 0.0_f64, 0.0_f64);
    let r = &robot.rotors;
    for _ in 0..samples {
        let (q, qd) = random_state(&mut rng, robot);
        {
            let (world, robot, bodies) = plant.parts_mut();
            set_state(world, robot, bodies, &q, &qd, 0.0);
        }
        plant.refresh();
        // 1. mass matrix
        let m_engine = plant.engine_mass_matrix();
        if m_engine.nrows() != 8 {
            return Err(SimError::Build {
                detail: format!(
                    "engine has {} DoFs with locked fingers, expected 8",
                    m_engine.nrows()
                ),
            });
        }
        let c0 = robot.bodies[0].com;
        let t = velocity_map(&q, &c0);
        let m_e = Matrix8::from_fn(|i, j| m_engine[(i, j)]);
        let m_from_engine = t.transpose() * m_e * t;
        let m_model = dynamics.mass_matrix(&q);
        m_err = m_err.max((m_from_engine - m_model).amax() / m_model.amax());

        // 2. accelerations
        let u = Vector6::from_fn(|i, _| match i {
            0..=3 => rng.uniform_in(r.thrust_min, r.thrust_max),
            4 => rng.uniform_in(-0.7, 0.7),
            _ => rng.uniform_in(-0.4, 0.4),
        });
        let wind = Vector3::new(rng.uniform_in(-0.5, 0.5), rng.uniform_in(-0.5, 0.5), 0.0);
        plant.step(&PlantInput { u, wind }, tiny.dt)?;
        let nu_dot_engine = plant.engine_acceleration();
        let evaluation = dynamics.evaluate(&q, &qd)?;
        let omega_b = *evaluation.body_angular_velocity();
        // The analytic plant's own force model, the wind as a force at the body origin.
        let qdd =
            InputForces::new(r, &u, &base_force_forces(&wind), 1.0).accelerations(&evaluation);
        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let bias: Vector3<f64> = rotation_zyx(q[3], q[4], q[5])
            * euler_rates_to_body_dot(q[4], q[5], qd[4], qd[5])
            * rates;
        let mut nu_dot = t * qdd;
        let c = rotation_zyx(q[3], q[4], q[5]) * c0;
        let omega_w = rotation_zyx(q[3], q[4], q[5]) * omega_b;
        let bias_v = -c.cross(&bias) + omega_w.cross(&omega_w.cross(&c));
        for i in 0..3 {
            nu_dot[i] += bias_v[i];
            nu_dot[3 + i] += bias[i];
        }
        let scale = nu_dot.amax().max(1.0);
        let diff = (0..8)
            .map(|i| (nu_dot[i] - nu_dot_engine[i]).abs())
            .fold(0.0, f64::max);
        a_abs = a_abs.max(diff);
        a_rel = a_rel.max(diff / scale);
    }
    let trajectory = compare_flight(robot, physics, 1.0)?;
    Ok(ValidationReport {
        samples,
        mass_matrix_max_rel_error: m_err,
        acceleration_max_rel_error: a_rel,
        acceleration_max_abs_error: a_abs,
        trajectory,
    })
}

/// Flies the engine and the analytic plant open loop for `duration` (s) from the same state with
/// the same inputs (hover thrust plus a small roll/pitch imbalance and joint torques).
pub fn compare_flight(
    robot: impl SharedRobot,
    physics: &PhysicsConfig,
    duration: f64,
) -> Result<TrajectoryDivergence, SimError> {
    let robot = &robot.shared();
    let q0 = Vector8::from_column_slice(&[0.0, 0.0, 10.0, 0.3, 0.0, 0.0, 1.2, 0.3]);
    let mut e = engine(robot, physics.clone(), q0)?;
    let mut a = AnalyticPlant::new(robot, q0);
    let w = nalgebra::Vector4::new(robot.total_mass() * robot.gravity, 0.002, -0.003, 0.001);
    let f = robot.rotors.allocate(&w);
    let u = Vector6::new(f[0], f[1], f[2], f[3], 0.01, -0.005);
    let dt = 1e-3;
    let steps = (duration / dt).round() as usize;
    let (mut pos, mut ang) = (0.0_f64, 0.0_f64);
    for _ in 0..steps {
        e.step(
            &PlantInput {
                u,
                wind: Vector3::zeros(),
            },
            dt,
        )?;
        a.step(&u, &Vector8::zeros(), dt)?;
        let (qe, qa) = (e.q(), a.q());
        pos = pos.max((qe.fixed_rows::<3>(0) - qa.fixed_rows::<3>(0)).norm());
        for i in 3..8 {
            ang = ang.max(wrap_angle(qe[i] - qa[i]).abs());
        }
    }
    let travelled = (a.q().fixed_rows::<3>(0) - q0.fixed_rows::<3>(0)).norm();
    Ok(TrajectoryDivergence {
        duration,
        engine_dt: physics.dt,
        max_position_error_m: pos,
        max_angle_error_rad: ang,
        distance_travelled_m: travelled,
    })
}
