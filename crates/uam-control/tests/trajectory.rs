//! Trajectories: minimum-jerk waypoint paths mapped by the IK to joint references whose
//! derivatives match finite differences, whose FK is the task path, and whose unreachable
//! waypoints are named.

mod common;

use uam_control::ControlError;
use uam_control::trajectory::{JointTrajectory, TaskTrajectory, Waypoint};
use uam_model::{Vector8, forward_kinematics};

fn waypoint(robot: &uam_model::RobotModel, time: f64, q: [f64; 8]) -> Waypoint {
    let p = forward_kinematics(robot, &Vector8::from_column_slice(&q));
    Waypoint {
        time,
        position: p.position.into(),
        euler_zyx: p.euler_zyx,
    }
}

fn path(robot: &uam_model::RobotModel) -> TaskTrajectory {
    let h = std::f64::consts::FRAC_PI_2;
    TaskTrajectory::new(vec![
        waypoint(robot, 0.0, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, h, 0.0]),
        waypoint(robot, 3.0, [0.5, -0.3, 1.2, 0.6, 0.0, 0.0, h - 0.5, 0.4]),
        waypoint(robot, 6.0, [0.8, 0.2, 0.9, -0.4, 0.0, 0.0, h + 0.6, -0.5]),
    ])
    .unwrap()
}

#[test]
fn derivatives_match_finite_differences() {
    let robot = common::robot();
    let mut traj = JointTrajectory::new(&robot, path(&robot)).unwrap();
    let h = 1e-5;
    let mut t = 0.05;
    while t < 6.0 {
        let (m, c, p) = (
            traj.sample(t - h).unwrap(),
            traj.sample(t).unwrap(),
            traj.sample(t + h).unwrap(),
        );
        let qd_fd = (p.reference.q - m.reference.q) / (2.0 * h);
        let qdd_fd = (p.reference.qd - m.reference.qd) / (2.0 * h);
        assert!(
            (qd_fd - c.reference.qd).norm() < 1e-6,
            "qd at {t}: {}",
            qd_fd - c.reference.qd
        );
        assert!(
            (qdd_fd - c.reference.qdd).norm() < 1e-6,
            "qdd at {t}: {}",
            qdd_fd - c.reference.qdd
        );
        t += 0.0731;
    }
}

#[test]
fn forward_kinematics_of_the_reference_is_the_task_path() {
    let robot = common::robot();
    let mut traj = JointTrajectory::new(&robot, path(&robot)).unwrap();
    for k in 0..=600 {
        let s = traj.sample(k as f64 * 0.01).unwrap();
        let fk = forward_kinematics(&robot, &s.reference.q);
        assert!((fk.position - s.task.position).norm() < 1e-12);
        assert!((fk.rotation - s.task.rotation).norm() < 1e-12);
        assert_eq!((s.reference.q[4], s.reference.q[5]), (0.0, 0.0));
    }
}

#[test]
fn orientation_follows_one_axis_between_waypoints() {
    let robot = common::robot();
    let task = path(&robot);
    let (a, b) = (task.sample(3.0), task.sample(6.0));
    let mid = task.sample(4.5);
    // the middle of a min-jerk segment is half the rotation: R_mid R_a^T and R_b R_mid^T agree
    let first = mid.rotation * a.rotation.transpose();
    let second = b.rotation * mid.rotation.transpose();
    assert!((first - second).norm() < 1e-12);
    assert!(mid.angular_velocity.norm() > 0.0 && mid.angular_acceleration.norm() < 1e-9);
}

#[test]
fn waypoints_are_reached_at_rest() {
    let robot = common::robot();
    let task = path(&robot);
    let mut traj = JointTrajectory::new(&robot, task.clone()).unwrap();
    for w in task.waypoints() {
        let s = traj.sample(w.time).unwrap();
        assert!((s.task.position - nalgebra::Vector3::from(w.position)).norm() < 1e-12);
        let r = uam_model::math::rotation_zyx(w.euler_zyx[0], w.euler_zyx[1], w.euler_zyx[2]);
        assert!((s.task.rotation - r).norm() < 1e-12);
        assert!(s.reference.qd.norm() < 1e-12 && s.reference.qdd.norm() < 1e-9);
    }
}

#[test]
fn an_unreachable_waypoint_is_named() {
    let robot = common::robot();
    let h = std::f64::consts::FRAC_PI_2;
    let task = TaskTrajectory::new(vec![
        waypoint(&robot, 0.0, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, h, 0.0]),
        // theta2 = 2.5 rad is beyond joint_2's +-2 rad, and the other IK branch needs theta1 < 0
        waypoint(&robot, 2.0, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 2.5]),
    ])
    .unwrap();
    match JointTrajectory::new(&robot, task) {
        Err(ControlError::UnreachableWaypoint { index, .. }) => assert_eq!(index, 1),
        other => panic!("expected an unreachable waypoint error, got {other:?}"),
    }
}

#[test]
fn malformed_waypoint_lists_are_rejected() {
    let w = Waypoint {
        time: 1.0,
        position: [0.0; 3],
        euler_zyx: [0.0; 3],
    };
    assert!(TaskTrajectory::new(vec![]).is_err());
    assert!(TaskTrajectory::new(vec![w, w]).is_err());
    let mut nan = w;
    nan.position[0] = f64::NAN;
    assert!(matches!(
        TaskTrajectory::new(vec![nan]),
        Err(ControlError::UnreachableWaypoint { index: 0, .. })
    ));
}
