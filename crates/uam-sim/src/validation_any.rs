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
//!    origin) and their gyroscopic torque `-omega_b x h` (`omega_b` from the Euler rates, `h`
//!    [`uam_model::aerial_plant::angular_momentum`]; the engine takes `omega` from its own
//!    body) through the root frame's Jacobian ([`multibody::add_frame_wrench`]), each
//!    joint's effort times its multiplier on its coordinate. Mapped as
//!    `nu_dot = T q_dd + b`, `b_w = R W_dot Phi_dot`, `b_v = -c x b_w + omega x (omega x c)`
//!    (a mimic joint's rate is its coordinate's times a constant, so it adds no bias).
//!    Rapier's free accelerations leave out the mimic couplings (its solver enforces them as
//!    velocity constraints in the step); where the robot has mimic joints the engine's
//!    accelerations are taken on the coupling's manifold, `a_c = T y + b` with
//!    `y = (T^T M_e T)^-1 T^T M_e (a_free - b)` (the constraint forces are orthogonal to `T`'s
//!    range), which is `a_free` itself for a robot without them.
//!
//!
//! Then [`compare_flight_robot`], [`crate::validation::compare_flight`] generalized: a 1 s
//! open-loop flight of the engine's world (colliders off, at the physics step) and of the
//! generic analytic plant ([`AerialPlant`], RK4 at 1 ms) from the same state under the same
//! constant inputs, reporting how far they drift apart (reported, not a tolerance, as for the
//! paper robot).

use std::sync::Arc;

use nalgebra::{DVector, Vector3};
use uam_model::aerial_plant::{AerialInput, AerialPlant, angular_momentum};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{euler_rates_to_body, euler_rates_to_body_dot, rotation_zyx, wrap_angle};
use uam_model::multibody::{self, BASE_BODY, JointMotion, Model};
use uam_model::rng::Rng;

use crate::aerial_world::{AerialWorld, AerialWorldOptions};
use crate::config::PhysicsConfig;
use crate::error::SimError;
pub use crate::validation::{ACCELERATION_TOLERANCE, MASS_MATRIX_TOLERANCE, TrajectoryDivergence};

/// The physics step of the acceleration comparison (s).
const TINY_DT: f64 = 1e-8;

/// The open-loop flight's push on each revolute joint beyond holding it against gravity, as an
/// angular acceleration of the joint alone (rad/s^2): times its diagonal inertia `M_cc`, so a
/// light wrist is pushed as gently as a heavy shoulder and no joint reaches a limit in the
/// flight's second (the constant 0.01 N m tried first took the hextilt's last wrist joint past
/// its limit in 0.06 s).
const NUDGE: f64 = 0.1;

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
    /// The open-loop flight of [`compare_flight_robot`].
    pub trajectory: TrajectoryDivergence,
    /// Where the analytic plant's flight took a joint past one of its limits (the engine
    /// stops there, the plant does not): from then on the flight's figures measure that, not
    /// the model. `None` where every joint stayed within its limits.
    pub flight_limit: Option<LimitReached>,
}

/// A joint that passed one of its limits in [`compare_flight_robot`]'s analytic flight.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReached {
    /// The joint's coordinate, by name.
    pub coordinate: String,
    /// When it first passed the limit (s from the flight's start).
    pub time: f64,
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
    // A moving link that is no coordinate's own joint is a mimic joint.
    let mimic = joints.len() > world.coordinate_links().len();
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
        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let w = robot.rotors.wrench(&thrusts);
        // The rotors' gyroscopic torque, base frame: -omega_b x h.
        let omega_b = euler_rates_to_body(q[4], q[5]) * rates;
        let gyro = -omega_b.cross(&angular_momentum(
            &robot.rotors,
            robot.rotor_inertia,
            &thrusts,
        ));
        let force = r * Vector3::new(w[0], w[1], w[2]);
        let torque = r * (Vector3::new(w[3], w[4], w[5]) + gyro);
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
    let (trajectory, flight_limit) = compare_flight_robot(robot, physics, 1.0)?;
    Ok(RobotValidationReport {
        robot: model.name().to_owned(),
        coordinates: model.coordinates().names().to_vec(),
        engine_dofs: world.engine_dofs(),
        samples,
        mass_matrix_max_rel_error: m_err,
        acceleration_max_rel_error: a_rel,
        acceleration_max_abs_error: a_abs,
        trajectory,
        flight_limit,
    })
}

/// Flies the engine's world of `robot` (colliders off, the step of `physics`) and the generic
/// analytic plant (RK4 at 1 ms) open loop for `duration` (s) from the same state: the root
/// 10 m up, level, with a yaw of 0.3 rad, every joint at the middle of its limits (0 where it
/// has none), at rest. The same constant inputs: the rotors' hover thrusts for that pose's
/// centre of mass ([`uam_model::rotor_set::RotorSet::best_hover`]) plus a small imbalance
/// (+-0.005 N, alternating by rotor, and 0.003 N on rotor 1), and on each joint's coordinate
/// the effort that holds it against gravity at the start (`G(q0)`), plus, on a revolute one,
/// [`NUDGE`] times its diagonal inertia, of alternating sign (mimic joints follow their coordinate unforced). So the
/// joints stay away from their limits, which the engine enforces and the plant does not (a
/// prismatic joint pushed by a constant 0.01 N more reached its limit on the hexarm within
/// the second, and the two then differed by 9 mm whatever the engine's step). The position error is
/// the root's distance and any prismatic joint's difference (m), the angle error any Euler
/// angle's or revolute joint's (rad). With it, the first joint the plant took past a limit
/// ([`LimitReached`]), if any.
pub fn compare_flight_robot(
    robot: &AerialRobot,
    physics: &PhysicsConfig,
    duration: f64,
) -> Result<(TrajectoryDivergence, Option<LimitReached>), SimError> {
    let model = &robot.model;
    let nv = model.nv();
    let mut q0 = vec![0.0; nv];
    for (c, value) in q0.iter_mut().enumerate().skip(6) {
        if let Some(l) = model.limits()[c] {
            *value = 0.5 * (l.lower + l.upper);
        }
    }
    let mut data = model.data();
    let com = multibody::center_of_mass(model, &mut data, &q0);
    let gravity = multibody::gravity_forces(model, &mut data, &q0).clone();
    let inertia: Vec<f64> = {
        let m = multibody::crba(model, &mut data, &q0);
        (0..nv).map(|c| m[(c, c)]).collect()
    };
    let hover = robot
        .rotors
        .best_hover(model.total_mass() * model.gravity(), &com)
        .map_err(|e| SimError::Build {
            detail: format!("hover thrusts for the open-loop flight: {e}"),
        })?;
    q0[2] = 10.0;
    q0[3] = 0.3;
    let options = AerialWorldOptions {
        physics: physics.clone(),
        colliders: false,
        ..AerialWorldOptions::default()
    };
    let mut world = AerialWorld::new(robot, &q0, &options)?;
    let plant_error = |e: uam_model::aerial_plant::AerialPlantError| SimError::Build {
        detail: format!("the generic analytic plant: {e}"),
    };
    let mut plant = AerialPlant::new(Arc::new(robot.clone()), &q0).map_err(plant_error)?;
    let thrusts: Vec<f64> = hover
        .thrusts
        .iter()
        .zip(robot.rotors.rotors())
        .enumerate()
        .map(|(j, (f, r))| {
            let imbalance =
                if j % 2 == 0 { 0.005 } else { -0.005 } + if j == 0 { 0.003 } else { 0.0 };
            (f + imbalance).clamp(r.thrust_min, r.thrust_max)
        })
        .collect();
    let bodies = model.bodies();
    // Which joint coordinates are lengths (a prismatic joint's): their differences count as
    // positions, the others' as angles.
    let mut prismatic = vec![false; nv];
    for b in bodies {
        if b.coordinate >= 6 && matches!(b.motion, JointMotion::Prismatic(_)) {
            prismatic[b.coordinate] = true;
        }
    }
    let joints: Vec<f64> = (6..nv)
        .map(|c| match (prismatic[c], c % 2) {
            (true, _) => gravity[c],
            (false, 0) => gravity[c] + NUDGE * inertia[c],
            (false, _) => gravity[c] - NUDGE * inertia[c],
        })
        .collect();
    let dt = 1e-3;
    let substeps = ((dt / physics.dt).round() as usize).max(1);
    let steps = (duration / dt).round() as usize;
    let (mut pos, mut ang) = (0.0_f64, 0.0_f64);
    let mut limit: Option<LimitReached> = None;
    for k in 0..steps {
        for _ in 0..substeps {
            world.apply_coordinate_inputs(&thrusts, &joints);
            world.step();
        }
        plant
            .step(
                &AerialInput {
                    thrusts: &thrusts,
                    joints: &joints,
                    external: None,
                    base_wrench: None,
                },
                dt,
            )
            .map_err(plant_error)?;
        let (qe, _) = world.state();
        let qa = plant.q();
        if limit.is_none() {
            limit = (6..nv)
                .find(|&c| model.limits()[c].is_some_and(|l| !(l.lower..=l.upper).contains(&qa[c])))
                .map(|c| LimitReached {
                    coordinate: model.coordinates().names()[c].clone(),
                    time: (k + 1) as f64 * dt,
                });
        }
        let d = Vector3::new(qe[0] - qa[0], qe[1] - qa[1], qe[2] - qa[2]);
        pos = pos.max(d.norm());
        for i in 3..nv {
            if prismatic[i] {
                pos = pos.max((qe[i] - qa[i]).abs());
            } else {
                ang = ang.max(wrap_angle(qe[i] - qa[i]).abs());
            }
        }
    }
    let qa = plant.q();
    let travelled = Vector3::new(qa[0] - q0[0], qa[1] - q0[1], qa[2] - q0[2]).norm();
    Ok((
        TrajectoryDivergence {
            duration,
            engine_dt: physics.dt,
            max_position_error_m: pos,
            max_angle_error_rad: ang,
            distance_travelled_m: travelled,
        },
        limit,
    ))
}
