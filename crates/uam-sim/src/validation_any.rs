//! The generic multibody model against the engine, on any aerial robot ([`AerialRobot`]):
//! [`validation`](crate::validation)'s first two comparisons, generalized.
//!
//! At random states (the root anywhere at 8-12 m up, yaw within +-3 rad, pitch and roll
//! within +-0.8 rad; each joint inside its limits, 10 % of its range off each end, a
//! continuous one within +-pi; every velocity within +-1), in an [`AerialWorld`] without
//! colliders:
//! 1. the engine's generalized mass matrix `M_e` (its LU of `M + armature` at `dt = 0`) against
//!    [`multibody::crba`] through the velocity map `nu = T q_dot`
//!    ([`AerialWorld::velocity_map`]: the root body's CoM offset `c = R c0`, the Euler-rate map,
//!    each mimic joint's multiplier): `M_model = T^T M_e T`;
//! 2. the engine's free accelerations under random rotor thrusts (within their limits) and
//!    joint efforts (within +-0.5 N m or N, or the joint's effort limit where lower), gravity
//!    on, one physics step of 1e-8 s (so Rapier's semi-implicit terms vanish), against
//!    [`multibody::forward_dynamics`] with the generalized forces of the same inputs: the
//!    rotors' base wrench ([`uam_model::rotor_set::RotorSet::wrench`], base frame about its
//!    origin) through the root frame's Jacobian ([`multibody::add_frame_wrench`]), each
//!    joint's effort times its multiplier on its coordinate. Mapped as
//!    `nu_dot = T q_dd + b`, `b_w = R W_dot Phi_dot`, `b_v = -c x b_w + omega x (omega x c)`
//!    (a mimic joint's rate is its coordinate's times a constant, so it adds no bias).
//!    Rapier's free accelerations leave out the mimic couplings (its solver enforces them as
//!    velocity constraints in the step); where the robot has mimic joints the engine's
//!    accelerations are taken on the coupling's manifold, `a_c = T y + b` with
//!    `y = (T^T M_e T)^-1 T^T M_e (a_free - b)` (the constraint forces are orthogonal to `T`'s
//!    range), which is `a_free` itself for a robot without them.
//!
//! The open-loop flight of [`crate::validation::compare_flight`] is not part of this check
//! yet: the generic analytic plant is not there to fly against.

use nalgebra::{DVector, Vector3};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{euler_rates_to_body, euler_rates_to_body_dot, rotation_zyx};
use uam_model::multibody::{self, BASE_BODY, Model};
use uam_model::rng::Rng;

use crate::aerial_world::{AerialWorld, AerialWorldOptions};
use crate::config::PhysicsConfig;
use crate::error::SimError;
pub use crate::validation::{ACCELERATION_TOLERANCE, MASS_MATRIX_TOLERANCE};

/// The physics step of the acceleration comparison (s).
const TINY_DT: f64 = 1e-8;

/// The largest joint effort drawn (N m or N), below the joint's own effort limit.
const MAX_EFFORT: f64 = 0.5;

/// The result of [`validate_robot`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobotValidationReport {
    /// The robot's name (its URDF's).
    pub robot: String,
    /// The model's coordinates, by name.
    pub coordinates: Vec<String>,
    /// The engine's generalized velocities (6 + one per moving joint, mimic joints included).
    pub engine_dofs: usize,
    /// Random states compared.
    pub samples: usize,
    /// Largest relative mass-matrix error (max |dM| / max |M|).
    pub mass_matrix_max_rel_error: f64,
    /// Largest relative acceleration error (max |d nu_dot| / max(1, max |nu_dot|)).
    pub acceleration_max_rel_error: f64,
    /// Largest absolute acceleration error (m/s^2 or rad/s^2).
    pub acceleration_max_abs_error: f64,
}

impl RobotValidationReport {
    /// Whether both tolerances hold.
    pub fn passed(&self) -> bool {
        self.mass_matrix_max_rel_error <= MASS_MATRIX_TOLERANCE
            && self.acceleration_max_rel_error <= ACCELERATION_TOLERANCE
    }
}

/// A random state of `model` (see the module docs).
fn random_state(rng: &mut Rng, model: &Model) -> (Vec<f64>, Vec<f64>) {
    let nv = model.nv();
    let mut q = vec![
        rng.uniform_in(-1.0, 1.0),
        rng.uniform_in(-1.0, 1.0),
        rng.uniform_in(8.0, 12.0),
        rng.uniform_in(-3.0, 3.0),
        rng.uniform_in(-0.8, 0.8),
        rng.uniform_in(-0.8, 0.8),
    ];
    for c in 6..nv {
        q.push(match model.limits()[c] {
            Some(l) => {
                let margin = 0.1 * (l.upper - l.lower);
                rng.uniform_in(l.lower + margin, l.upper - margin)
            }
            None => rng.uniform_in(-std::f64::consts::PI, std::f64::consts::PI),
        });
    }
    let qd = (0..nv).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
    (q, qd)
}

/// The root link's frame: a frame on the root body at its origin.
fn root_frame(model: &Model) -> Result<usize, SimError> {
    model
        .frames()
        .iter()
        .position(|f| f.body == BASE_BODY && f.placement == uam_model::Transform::identity())
        .ok_or_else(|| SimError::Build {
            detail: format!("robot `{}` has no root link frame", model.name()),
        })
}

/// Compares the generic multibody model of `robot` with the engine at `samples` random
/// states (seeded by `seed`; see the module docs), the engine's other settings from
/// `physics`.
pub fn validate_robot(
    robot: &AerialRobot,
    samples: usize,
    seed: u64,
    physics: &PhysicsConfig,
) -> Result<RobotValidationReport, SimError> {
    let model = &robot.model;
    let nv = model.nv();
    let options = AerialWorldOptions {
        physics: PhysicsConfig {
            dt: TINY_DT,
            ..physics.clone()
        },
        colliders: false,
        ..AerialWorldOptions::default()
    };
    let mut q_start = vec![0.0; nv];
    q_start[2] = 10.0;
    let mut world = AerialWorld::new(robot, &q_start, &options)?;
    let frame = root_frame(model)?;
    let mut data = model.data();
    let mut rng = Rng::new(seed);
    let bodies = model.bodies();
    let joints: Vec<usize> = world.links()[1..].iter().map(|l| l.model_body).collect();
    let mimic = joints
        .iter()
        .any(|&b| model.coordinates().names()[bodies[b].coordinate] != bodies[b].joint);
    let c0 = bodies[BASE_BODY].inertia.com;
    let (mut m_err, mut a_rel, mut a_abs) = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..samples {
        let (q, qd) = random_state(&mut rng, model);
        world.set_state(&q, &qd);

        // 1. mass matrix
        let m_e = world.mass_matrix();
        let t = world.velocity_map(&q);
        let m_from_engine = t.transpose() * &m_e * &t;
        let m_model = multibody::crba(model, &mut data, &q);
        m_err = m_err.max((&m_from_engine - m_model).amax() / m_model.amax());

        // 2. accelerations
        let thrusts: Vec<f64> = robot
            .rotors
            .rotors()
            .iter()
            .map(|r| rng.uniform_in(r.thrust_min, r.thrust_max))
            .collect();
        let efforts: Vec<f64> = joints
            .iter()
            .map(|&b| {
                let cap = model.limits()[bodies[b].coordinate]
                    .map_or(MAX_EFFORT, |l| l.effort.min(MAX_EFFORT));
                rng.uniform_in(-cap, cap)
            })
            .collect();
        world.apply_inputs(&thrusts, &efforts);
        world.step();
        let a_free = DVector::from_vec(world.free_acceleration());

        let r = rotation_zyx(q[3], q[4], q[5]);
        let w = robot.rotors.wrench(&thrusts);
        let force = r * Vector3::new(w[0], w[1], w[2]);
        let torque = r * Vector3::new(w[3], w[4], w[5]);
        let mut tau = DVector::zeros(nv);
        multibody::add_frame_wrench(model, &mut data, &q, frame, &force, &torque, &mut tau);
        for (&b, &effort) in joints.iter().zip(&efforts) {
            tau[bodies[b].coordinate] += bodies[b].multiplier * effort;
        }
        let qdd = multibody::forward_dynamics(model, &mut data, &q, &qd, tau.as_slice())
            .map_err(|e| SimError::Build {
                detail: format!("the model's forward dynamics: {e}"),
            })?
            .clone();

        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let b_w = r * euler_rates_to_body_dot(q[4], q[5], qd[4], qd[5]) * rates;
        let omega = r * euler_rates_to_body(q[4], q[5]) * rates;
        let c = r * c0;
        let b_v = -c.cross(&b_w) + omega.cross(&omega.cross(&c));
        let mut bias = DVector::zeros(world.engine_dofs());
        for i in 0..3 {
            bias[i] = b_v[i];
            bias[3 + i] = b_w[i];
        }
        let nu_dot = &t * &qdd + &bias;
        let a_engine = if mimic {
            let rhs = t.transpose() * &m_e * (&a_free - &bias);
            let y = m_from_engine
                .clone()
                .cholesky()
                .ok_or_else(|| SimError::Build {
                    detail: "the engine's mass matrix is not positive definite".into(),
                })?
                .solve(&rhs);
            &t * y + &bias
        } else {
            a_free
        };
        let scale = nu_dot.amax().max(1.0);
        let diff = (&nu_dot - &a_engine).amax();
        a_abs = a_abs.max(diff);
        a_rel = a_rel.max(diff / scale);
    }
    Ok(RobotValidationReport {
        robot: model.name().to_owned(),
        coordinates: model.coordinates().names().to_vec(),
        engine_dofs: world.engine_dofs(),
        samples,
        mass_matrix_max_rel_error: m_err,
        acceleration_max_rel_error: a_rel,
        acceleration_max_abs_error: a_abs,
    })
}
