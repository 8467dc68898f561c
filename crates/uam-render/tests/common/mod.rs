//! Shared fixtures: a hovering robot, a small scene layout, and an MP4 reader.
#![allow(dead_code, unreachable_pub)]

pub mod mp4;

use nalgebra::{Vector3, Vector6};
use uam_model::record::{BoxItem, Frame, SceneLayout};
use uam_model::{RobotModel, Transform, Vector8};

/// The bundled robot.
pub fn robot() -> RobotModel {
    RobotModel::load(uam_model::bundled_robot_path()).expect("the bundled robot loads")
}

/// Hover at `z = 1 m` with the arm hanging (`q = [0, 0, 1, 0, 0, 0, pi/2, 0]`), gripper half
/// open, each rotor carrying a quarter of the weight, no wind, at `time`.
pub fn hover_frame(robot: &RobotModel, time: f64) -> Frame {
    let q = Vector8::from_column_slice(&[
        0.0,
        0.0,
        1.0,
        0.0,
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
    ]);
    let thrust = robot.total_mass() * robot.gravity / 4.0;
    let ee = uam_model::forward_kinematics(robot, &q);
    Frame {
        time,
        q,
        q_des: q,
        gripper: 0.01,
        ee_position: ee.position,
        ee_euler: Vector3::from(ee.euler_zyx),
        ee_position_des: ee.position,
        ee_euler_des: Vector3::from(ee.euler_zyx),
        u: Vector6::new(thrust, thrust, thrust, thrust, 0.0, 0.0),
        disturbance: Vector8::zeros(),
        disturbance_true: None,
        wind_force: Vector3::zeros(),
        payload: None,
        contact_force: Some(0.0),
        saturated: false,
        measured: Default::default(),
        onboard: None,
        rotor_speeds: None,
        force: None,
    }
}

/// `hover_frame` moved to `position` (m) with yaw `yaw` (rad).
pub fn frame_at(robot: &RobotModel, time: f64, position: [f64; 3], yaw: f64) -> Frame {
    let mut f = hover_frame(robot, time);
    f.q[0] = position[0];
    f.q[1] = position[1];
    f.q[2] = position[2];
    f.q[3] = yaw;
    f
}

/// A stand with the 40 mm payload cube on it, 1.5 m in front of the drone.
pub fn layout() -> SceneLayout {
    let stand = BoxItem {
        name: "stand".into(),
        pose: Transform::from_xyz_rpy([1.5, 0.0, 0.25], [0.0; 3]),
        size: [0.3, 0.3, 0.5],
        color: [0.55, 0.42, 0.30, 1.0],
    };
    let payload = BoxItem {
        name: "payload".into(),
        pose: Transform::from_xyz_rpy([1.5, 0.0, 0.52], [0.0; 3]),
        size: [0.04, 0.04, 0.04],
        color: [0.85, 0.15, 0.55, 1.0],
    };
    SceneLayout {
        ground_z: 0.0,
        stands: vec![stand],
        payload: Some(payload),
    }
}

/// A slow climb and turn: `n` frames over `duration` s.
pub fn flight(robot: &RobotModel, n: usize, duration: f64) -> Vec<Frame> {
    (0..n)
        .map(|k| {
            let s = k as f64 / (n.max(2) - 1) as f64;
            let mut f = frame_at(
                robot,
                s * duration,
                [0.6 * s, 0.2 * s, 1.0 + 0.3 * s],
                0.4 * s,
            );
            f.wind_force = Vector3::new(0.0, 1.5 * s, 0.0);
            f
        })
        .collect()
}
