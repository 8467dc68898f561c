//! DOb-Task for any robot (`uam_control::any_robot::task_space`, `OuterLaw::Task`) flies the
//! slow 10 cm circle in the Rapier world of any robot (`uam_sim::aerial_world::AerialWorld`,
//! the controller at the engine's rate on its true state): the plain hexarm (under-actuated)
//! and the tilted one (fully actuated), every joint within its URDF range. The same flights
//! on the analytic plant are uam-control's `tests/any_robot_task.rs`.

use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, Vector3};
use uam_control::any_robot::{
    AnyReference, AnyRobotConfig, AnyRobotController, OuterLaw, TaskOptions,
};
use uam_model::aerial_robot::AerialRobot;
use uam_model::multibody::{forward_kinematics, frame_placement};
use uam_sim::aerial_world::{AerialWorld, AerialWorldOptions};

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot")
}

/// A horizontal circle of radius 0.1 m, 20 s a lap, from 3 s, its phase rate rising over a
/// 4 s ramp: the body's reference goes round it with the arm at its home (the tool's
/// reference is its forward kinematics).
fn circle(home: &AnyReference, t: f64) -> AnyReference {
    let (radius, ramp, start) = (0.1, 4.0, 3.0);
    let w = 2.0 * std::f64::consts::PI / 20.0;
    let tau = t - start;
    let (s, sd, sdd) = if tau <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if tau < ramp {
        let u = tau / ramp;
        (
            w * ramp * (u.powi(3) - 0.5 * u.powi(4)),
            w * (3.0 * u * u - 2.0 * u.powi(3)),
            w * (6.0 * u - 6.0 * u * u) / ramp,
        )
    } else {
        (w * (0.5 * ramp + tau - ramp), w, 0.0)
    };
    let mut r = home.clone();
    r.q[0] += radius * (s.cos() - 1.0);
    r.q[1] += radius * s.sin();
    r.qd[0] = -radius * s.sin() * sd;
    r.qd[1] = radius * s.cos() * sd;
    r.qdd[0] = -radius * (s.cos() * sd * sd + s.sin() * sdd);
    r.qdd[1] = radius * (-s.sin() * sd * sd + s.cos() * sdd);
    r
}

/// Flies the circle for 24 s; the tool's position and orientation RMS from 3 s on (m, rad),
/// and whether every joint stayed within its URDF range.
fn fly_circle(robot: &AerialRobot) -> (f64, f64, bool) {
    let model = &robot.model;
    let frame = model.frame_index("tool_frame").unwrap();
    let nv = model.nv();
    let probe =
        AnyRobotController::new(robot, &vec![0.0; nv], &AnyRobotConfig::default(), 1e-3).unwrap();
    let home = probe.hover_reference(Vector3::new(0.0, 0.0, 2.0), 0.0);
    let q0: Vec<f64> = home.q.iter().copied().collect();
    let options = AerialWorldOptions::default();
    let dt = options.physics.dt;
    let mut world = AerialWorld::new(robot, &q0, &options).unwrap();
    let config = AnyRobotConfig {
        outer: OuterLaw::Task(TaskOptions::new(frame)),
        ..AnyRobotConfig::default()
    };
    let mut c = AnyRobotController::new(robot, &q0, &config, dt).unwrap();
    // The engine's joints in its link order, each driven by its coordinate's effort.
    let links = world.coordinate_links().to_vec();
    let mut efforts = vec![0.0; world.links().len() - 1];
    let mut data = model.data();
    let (mut sum_p, mut sum_o, mut n) = (0.0, 0.0, 0usize);
    let mut within = true;
    for k in 0..(24.0 / dt).round() as usize {
        let t = k as f64 * dt;
        let r = circle(&home, t);
        let (q, qd) = world.state();
        for (i, l) in model.limits().iter().enumerate().skip(6) {
            if let Some(l) = l {
                within &= l.contains(q[i], 0.0);
            }
        }
        if t >= 3.0 {
            forward_kinematics(model, &mut data, r.q.as_slice());
            let goal = frame_placement(model, &data, frame);
            forward_kinematics(model, &mut data, &q);
            let now = frame_placement(model, &data, frame);
            sum_p += (goal.p - now.p).norm_squared();
            sum_o += Rotation3::from_matrix_unchecked(goal.r * now.r.transpose())
                .angle()
                .powi(2);
            n += 1;
        }
        c.step(&q, &qd, &r);
        efforts.fill(0.0);
        for (j, &link) in links.iter().enumerate() {
            efforts[link - 1] = c.joint_efforts()[j];
        }
        world.apply_inputs(c.thrusts(), &efforts);
        world.step();
    }
    ((sum_p / n as f64).sqrt(), (sum_o / n as f64).sqrt(), within)
}

/// The slow circle in the engine: the tool's RMS within twice the analytic plant's on each
/// hexarm (0.50 mm plain, 0.027 mm tilted there; docs/control.md), the fully actuated one's
/// below a fifth of the plain one's, no joint leaving its range.
#[test]
fn the_tool_tracks_the_slow_circle_in_the_engine() {
    let d = robot_dir();
    let urdf = d.join("hexarm.urdf");
    let plain = AerialRobot::load(&urdf, None).unwrap();
    let tilted = AerialRobot::load(&urdf, Some(&d.join("hexarm_tilted.toml"))).unwrap();
    let (p_plain, o_plain, w_plain) = fly_circle(&plain);
    let (p_tilted, o_tilted, w_tilted) = fly_circle(&tilted);
    eprintln!(
        "rapier circle: hexarm {:.4} mm {:.3} mrad, hexarm_tilted {:.4} mm {:.3} mrad",
        p_plain * 1e3,
        o_plain * 1e3,
        p_tilted * 1e3,
        o_tilted * 1e3
    );
    assert!(w_plain && w_tilted);
    assert!(p_plain < 1e-3, "{p_plain}");
    assert!(p_tilted < 0.06e-3, "{p_tilted}");
    assert!(p_tilted < 0.2 * p_plain);
}
