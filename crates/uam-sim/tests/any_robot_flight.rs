//! DOb-PD for any aerial robot (`uam_control::any_robot`) flies closed loop on the Rapier
//! world of any robot (`uam_sim::aerial_world::AerialWorld`, 1 kHz, the controller at the
//! same rate on the engine's true state): the hexarm, the hexarm with tilted rotors and the
//! paper robot hover from an offset, and the tilted hexarm translates without tilting where
//! the plain one tilts; the hexarm holds its attitude with a rotor stopped. The same flights on the analytic plant are uam-control's
//! `tests/any_robot_flight.rs`.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use uam_control::any_robot::{AnyReference, AnyRobotConfig, AnyRobotController, OuterLoop};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::wrap_angle;
use uam_sim::aerial_world::{AerialWorld, AerialWorldOptions};

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot")
}

fn robots() -> [(&'static str, AerialRobot); 3] {
    let d = robot_dir();
    let urdf = d.join("hexarm.urdf");
    [
        ("hexarm", AerialRobot::load(&urdf, None).unwrap()),
        (
            "hexarm_tilted",
            AerialRobot::load(&urdf, Some(&d.join("hexarm_tilted.toml"))).unwrap(),
        ),
        (
            "paper",
            AerialRobot::load(&d.join("aerial_manipulator.urdf"), None).unwrap(),
        ),
    ]
}

fn hover_at(c: &AnyRobotController) -> AnyReference {
    c.hover_reference(Vector3::new(0.0, 0.0, 2.0), 0.0)
}

/// The hover reference at 2 m (the arm at its home), shifted by 5 cm, 0.05 rad and 0.05 on
/// each joint (alternating signs).
fn offset_start(robot: &AerialRobot) -> Vec<f64> {
    let nv = robot.model.nv();
    let probe =
        AnyRobotController::new(robot, &vec![0.0; nv], &AnyRobotConfig::default(), 1e-3).unwrap();
    let mut q: Vec<f64> = hover_at(&probe).q.iter().copied().collect();
    let off = [0.05, -0.04, 0.05, 0.05, -0.05, 0.05];
    for i in 0..6 {
        q[i] += off[i];
    }
    for (j, x) in q[6..].iter_mut().enumerate() {
        *x += if j % 2 == 0 { 0.05 } else { -0.05 };
    }
    q
}

#[derive(Debug, Default)]
struct Flight {
    /// Largest position, attitude (roll and pitch against the reference's or level, and yaw)
    /// and joint errors from `settle` on (m, rad, rad or m).
    position_error: f64,
    attitude_error: f64,
    joint_error: f64,
    /// Largest |roll| or |pitch| over the flight, and from `settle` on (rad).
    max_tilt: f64,
    tilt_after: f64,
    /// Every thrust within its rotor's limits (and the allocator's) at every step.
    thrusts_within_limits: bool,
    /// The final position (m).
    end: Vector3<f64>,
}

/// Flies `robot` in its Rapier world from `q0` toward `reference(t)` for `seconds`.
fn fly(
    robot: &AerialRobot,
    q0: &[f64],
    reference: &dyn Fn(f64, &AnyRobotController) -> AnyReference,
    seconds: f64,
    settle: f64,
    stop: Option<(f64, usize)>,
) -> (Flight, AnyRobotController) {
    let options = AerialWorldOptions::default();
    let dt = options.physics.dt;
    let mut world = AerialWorld::new(robot, q0, &options).unwrap();
    let mut c = AnyRobotController::new(robot, q0, &AnyRobotConfig::default(), dt).unwrap();
    // The engine's joints in its link order, each driven by its coordinate's effort.
    let bodies = robot.model.bodies();
    let mut seen = Vec::new();
    let joint_of_link: Vec<Option<usize>> = world.links()[1..]
        .iter()
        .map(|l| {
            let c = bodies[l.model_body].coordinate;
            (!seen.contains(&c)).then(|| {
                seen.push(c);
                c - 6
            })
        })
        .collect();
    let mut efforts = vec![0.0; joint_of_link.len()];
    let mut out = Flight {
        thrusts_within_limits: true,
        ..Flight::default()
    };
    let steps = (seconds / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        if let Some((ts, j)) = stop
            && (t - ts).abs() < dt / 2.0
        {
            c.stop_rotor(j).unwrap();
        }
        let r = reference(t, &c);
        let (q, qd) = world.state();
        c.step(&q, &qd, &r);
        for (j, (f, spec)) in c.thrusts().iter().zip(robot.rotors.rotors()).enumerate() {
            let (lo, hi) = c.allocator().limits(j);
            out.thrusts_within_limits &=
                *f >= spec.thrust_min.max(lo) - 1e-12 && *f <= spec.thrust_max.min(hi) + 1e-12;
        }
        let tilt = q[4].abs().max(q[5].abs());
        out.max_tilt = out.max_tilt.max(tilt);
        if t >= settle {
            out.tilt_after = out.tilt_after.max(tilt);
            let e = (0..3).map(|i| (r.q[i] - q[i]).powi(2)).sum::<f64>().sqrt();
            out.position_error = out.position_error.max(e);
            let (phi_r, theta_r) = match c.outer_loop() {
                OuterLoop::Wrench => (r.q[5], r.q[4]),
                OuterLoop::Cascade => (0.0, 0.0),
            };
            let att = wrap_angle(r.q[3] - q[3])
                .abs()
                .max((theta_r - q[4]).abs())
                .max((phi_r - q[5]).abs());
            out.attitude_error = out.attitude_error.max(att);
            for i in 6..q.len() {
                out.joint_error = out.joint_error.max((r.q[i] - q[i]).abs());
            }
        }
        for (e, j) in efforts.iter_mut().zip(&joint_of_link) {
            *e = j.map_or(0.0, |j| c.joint_efforts()[j]);
        }
        world.apply_inputs(c.thrusts(), &efforts);
        world.step();
    }
    let (q, _) = world.state();
    out.end = Vector3::new(q[0], q[1], q[2]);
    (out, c)
}

#[test]
fn every_robot_holds_a_hover_from_an_offset_in_the_engine() {
    for (label, robot) in robots() {
        let q0 = offset_start(&robot);
        let (f, _) = fly(&robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, None);
        eprintln!("rapier hover {label}: {f:?}");
        assert!(f.position_error < 0.01, "{label}: {f:?}");
        assert!(f.attitude_error < 0.01, "{label}: {f:?}");
        assert!(f.joint_error < 0.01, "{label}: {f:?}");
        assert!(f.thrusts_within_limits, "{label}: {f:?}");
    }
}

/// A minimum-jerk move of 0.5 m along y from t = 0.5 s over 2 s.
fn sideways(t: f64, c: &AnyRobotController) -> AnyReference {
    let (distance, duration) = (0.5, 2.0);
    let mut r = hover_at(c);
    let s = ((t - 0.5) / duration).clamp(0.0, 1.0);
    r.q[1] = distance * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5));
    if s > 0.0 && s < 1.0 {
        r.qd[1] = distance * (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / duration;
        r.qdd[1] = distance * (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / duration.powi(2);
    }
    r
}

#[test]
fn the_fully_actuated_hexarm_translates_level_in_the_engine_where_the_plain_one_tilts() {
    let [(_, plain), (_, tilted), _] = robots();
    let start = |robot: &AerialRobot| {
        let nv = robot.model.nv();
        let c = AnyRobotController::new(robot, &vec![0.0; nv], &AnyRobotConfig::default(), 1e-3)
            .unwrap();
        hover_at(&c).q.iter().copied().collect::<Vec<f64>>()
    };
    let (f, _) = fly(&tilted, &start(&tilted), &sideways, 4.0, 3.5, None);
    eprintln!("rapier tilted translation: {f:?}");
    assert!(f.max_tilt < 0.02, "{f:?}");
    assert!((f.end.y - 0.5).abs() < 0.01, "{f:?}");
    let (f, _) = fly(&plain, &start(&plain), &sideways, 4.0, 3.5, None);
    eprintln!("rapier plain translation: {f:?}");
    assert!(f.max_tilt > 0.05, "{f:?}");
    assert!((f.end.y - 0.5).abs() < 0.01, "{f:?}");
}

/// Rotor 1 stops 0.3 s into the recovery from the offset: roll and pitch within 0.1 rad
/// throughout and 0.01 rad after 3 s, yaw (served last) within 0.1 rad after 3 s, the
/// position within 1 cm; the stopped rotor's thrust 0 and no thrust beyond its limits.
#[test]
fn the_hexarm_holds_its_attitude_with_a_rotor_stopped_in_the_engine() {
    let [(_, robot), ..] = robots();
    let q0 = offset_start(&robot);
    let (f, c) = fly(&robot, &q0, &|_, c| hover_at(c), 4.0, 3.0, Some((0.3, 0)));
    eprintln!("rapier rotor stopped: {f:?}, thrusts {:?}", c.thrusts());
    assert!(f.thrusts_within_limits, "{f:?}");
    assert_eq!(c.thrusts()[0], 0.0);
    assert!(f.max_tilt < 0.1, "{f:?}");
    assert!(f.tilt_after < 0.01, "{f:?}");
    assert!(f.attitude_error < 0.1, "{f:?}");
    assert!(f.position_error < 0.01, "{f:?}");
}
