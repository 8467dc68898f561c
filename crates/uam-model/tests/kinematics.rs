//! Forward kinematics: the URDF chain reproduces paper Eq. 2, 3 and 6 for every q.

mod common;

use nalgebra::Vector3;
use uam_model::kinematics::{base_transform, eq6_transform, link_poses};
use uam_model::math::{Transform, euler_zyx, rotation_zyx};
use uam_model::rng::Rng;
use uam_model::{Vector8, forward_kinematics};

/// Eq. 6 typed in from the paper once more, independently of the library's copy, for the
/// lengths of Table 2.
fn eq6_by_hand(q: &Vector8) -> (nalgebra::Matrix3<f64>, Vector3<f64>) {
    let (l0, l1, l2) = (0.030, 0.070, 0.085);
    let (s, c) = (f64::sin, f64::cos);
    let (ps, t1, t2) = (q[3], q[6], q[7]);
    let r = nalgebra::Matrix3::new(
        c(ps) * s(t2) + c(t1) * c(t2) * s(ps),
        c(ps) * c(t2) - c(t1) * s(ps) * s(t2),
        s(ps) * s(t1),
        s(ps) * s(t2) - c(ps) * c(t1) * c(t2),
        c(t2) * s(ps) + c(ps) * c(t1) * s(t2),
        -c(ps) * s(t1),
        -c(t2) * s(t1),
        s(t2) * s(t1),
        c(t1),
    );
    let p = Vector3::new(
        q[0] + l1 * c(t1) * s(ps) + l2 * c(ps) * s(t2) + l2 * c(t1) * c(t2) * s(ps),
        q[1] - l1 * c(ps) * c(t1) + l2 * s(ps) * s(t2) - l2 * c(ps) * c(t1) * c(t2),
        q[2] - l0 - l1 * s(t1) - l2 * c(t2) * s(t1),
    );
    (r, p)
}

#[test]
fn urdf_chain_equals_eq6_at_level_attitude() {
    let robot = common::robot();
    let mut rng = Rng::new(1);
    for _ in 0..500 {
        let mut q = common::random_q(&mut rng);
        q[4] = 0.0;
        q[5] = 0.0;
        let fk = forward_kinematics(&robot, &q);
        let (r, p) = eq6_by_hand(&q);
        assert!((fk.rotation - r).norm() < 1e-12, "rotation at {q:?}");
        assert!((fk.position - p).norm() < 1e-12, "position at {q:?}");
        let lib = eq6_transform(&robot.lengths, q[0], q[1], q[2], q[3], q[6], q[7]);
        assert!((lib.r - r).norm() < 1e-12 && (lib.p - p).norm() < 1e-12);
    }
}

#[test]
fn lengths_come_from_the_urdf_and_match_table_2() {
    let l = common::robot().lengths;
    assert!((l.l0 - 0.030).abs() < 1e-15);
    assert!((l.l1 - 0.070).abs() < 1e-15);
    assert!((l.l2 - 0.085).abs() < 1e-15);
}

#[test]
fn any_attitude_composes_eq2_and_eq3_with_eq6_at_zero_yaw() {
    // Eq. 6 at psi = 0 gives R_e^b and p_eb^b for any attitude (docs/modelling-choices.md).
    let robot = common::robot();
    let mut rng = Rng::new(2);
    for _ in 0..500 {
        let q = common::random_q(&mut rng);
        let mut q0 = Vector8::zeros();
        q0[6] = q[6];
        q0[7] = q[7];
        let (reb, peb) = eq6_by_hand(&q0);
        let rb = rotation_zyx(q[3], q[4], q[5]);
        let pb = Vector3::new(q[0], q[1], q[2]);
        let fk = forward_kinematics(&robot, &q);
        assert!((fk.position - (pb + rb * peb)).norm() < 1e-12); // Eq. 2
        assert!((fk.rotation - rb * reb).norm() < 1e-12); // Eq. 3
        let e = fk.euler_zyx;
        assert!((rotation_zyx(e[0], e[1], e[2]) - fk.rotation).norm() < 1e-9);
        assert_eq!(e, euler_zyx(&fk.rotation));
    }
}

#[test]
fn generic_urdf_traversal_agrees_with_the_reduced_chain() {
    let robot = common::robot();
    let mut rng = Rng::new(3);
    for _ in 0..200 {
        let q = common::random_q(&mut rng);
        let poses = link_poses(&robot, &q, 0.0);
        let fk = forward_kinematics(&robot, &q);
        let ee: &Transform = &poses[robot.end_effector_link];
        assert!((ee.p - fk.position).norm() < 1e-12);
        assert!((ee.r - fk.rotation).norm() < 1e-12);
        assert_eq!(poses[robot.base_link], base_transform(&q));
    }
}

#[test]
fn hanging_arm_points_straight_down_and_level_arm_along_minus_y() {
    let robot = common::robot();
    let mut q = Vector8::zeros();
    q[6] = std::f64::consts::FRAC_PI_2;
    let down = forward_kinematics(&robot, &q).position;
    assert!((down - Vector3::new(0.0, 0.0, -0.185)).norm() < 1e-12);
    q[6] = 0.0;
    let level = forward_kinematics(&robot, &q).position;
    assert!((level - Vector3::new(0.0, -0.155, -0.030)).norm() < 1e-12);
}

#[test]
fn fingers_open_symmetrically_about_the_tool_point() {
    let robot = common::robot();
    let mut q = Vector8::zeros();
    q[6] = std::f64::consts::FRAC_PI_2;
    let left = robot.link_index("finger_left").unwrap();
    let right = robot.link_index("finger_right").unwrap();
    for opening in [0.0, 0.01, 0.02] {
        let poses = link_poses(&robot, &q, opening);
        let ee = poses[robot.end_effector_link].p;
        let (l, r) = (poses[left].p, poses[right].p);
        assert!(((l + r) / 2.0 - ee).norm() < 1e-12);
        assert!(((l - r).norm() - 2.0 * (0.025 + opening)).abs() < 1e-12);
    }
}
