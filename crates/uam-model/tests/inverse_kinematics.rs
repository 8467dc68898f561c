//! Inverse kinematics (Eq. 7-14): FK(IK(pose)) = pose in all three cases, the original q is
//! among the solutions, and malformed poses are typed errors.

mod common;

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use uam_model::math::{rot_x, rot_z, rotation_zyx, wrap_angle};
use uam_model::rng::Rng;
use uam_model::{IkCase, ModelError, Vector8, forward_kinematics, inverse_kinematics};

fn same_angle(a: f64, b: f64) -> bool {
    wrap_angle(a - b).abs() < 1e-9
}

#[test]
fn case_1_round_trips_and_contains_the_original_q() {
    let robot = common::robot();
    let mut rng = Rng::new(11);
    for _ in 0..2000 {
        let mut q = common::random_q(&mut rng);
        q[4] = 0.0;
        q[5] = 0.0;
        let fk = forward_kinematics(&robot, &q);
        let sol = inverse_kinematics(&robot, &fk.position, &fk.rotation).unwrap();
        assert_eq!(sol.case, IkCase::General);
        assert_eq!(sol.as_slice().len(), 2);
        for s in sol.as_slice() {
            let back = forward_kinematics(&robot, &s.q);
            assert!((back.position - fk.position).norm() < 1e-12);
            assert!((back.rotation - fk.rotation).norm() < 1e-12);
            assert_eq!((s.q[4], s.q[5]), (0.0, 0.0));
        }
        let found = sol.as_slice().iter().any(|s| {
            (0..3).all(|i| (s.q[i] - q[i]).abs() < 1e-9)
                && [3, 6, 7].iter().all(|&i| same_angle(s.q[i], q[i]))
        });
        assert!(found, "original {q:?} not among {:?}", sol.as_slice());
    }
}

#[test]
fn case_2_and_3_round_trip_with_psi_zero() {
    let robot = common::robot();
    let mut rng = Rng::new(12);
    for _ in 0..500 {
        let alpha = rng.uniform_in(-PI, PI);
        let p = Vector3::new(
            rng.uniform_in(-1.0, 1.0),
            rng.uniform_in(-1.0, 1.0),
            rng.uniform_in(0.0, 2.0),
        );
        for (r, case, theta1) in [
            (rot_z(alpha), IkCase::ThetaOneZero, 0.0),
            (rot_z(alpha) * rot_x(PI), IkCase::ThetaOnePi, PI),
        ] {
            let sol = inverse_kinematics(&robot, &p, &r).unwrap();
            assert_eq!(sol.case, case);
            assert_eq!(sol.as_slice().len(), 1);
            let s = sol.as_slice()[0];
            assert_eq!(s.q[3], 0.0);
            assert!(same_angle(s.q[6], theta1));
            let back = forward_kinematics(&robot, &s.q);
            assert!((back.position - p).norm() < 1e-12);
            assert!((back.rotation - r).norm() < 1e-12);
        }
    }
}

#[test]
fn every_euler_pose_is_reachable_and_solutions_are_flagged_not_dropped() {
    let robot = common::robot();
    let mut rng = Rng::new(13);
    let mut flagged = 0;
    for _ in 0..1000 {
        let e = [
            rng.uniform_in(-PI, PI),
            rng.uniform_in(-1.5, 1.5),
            rng.uniform_in(-PI, PI),
        ];
        let r = rotation_zyx(e[0], e[1], e[2]);
        let p = Vector3::new(0.1, 0.2, 1.0);
        let sol = inverse_kinematics(&robot, &p, &r).unwrap();
        for s in sol.as_slice() {
            let back = forward_kinematics(&robot, &s.q);
            assert!((back.rotation - r).norm() < 1e-11);
            let [l1, l2] = robot.arm_limits();
            let inside = l1.contains(s.q[6], 1e-12) && l2.contains(s.q[7], 1e-12);
            assert_eq!(inside, s.within_limits);
            flagged += usize::from(!s.within_limits);
        }
    }
    assert!(
        flagged > 0,
        "some random poses must need joint angles outside the limits"
    );
}

#[test]
fn angles_are_shifted_by_two_pi_into_the_joint_limits() {
    // theta1 = 3.3 rad is inside joint 1's limits [-0.2, 3.3416] but atan2 returns -2.98.
    let robot = common::robot();
    let q = Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.4, 0.0, 0.0, 3.3, 0.3]);
    let fk = forward_kinematics(&robot, &q);
    let sol = inverse_kinematics(&robot, &fk.position, &fk.rotation).unwrap();
    assert!(
        sol.as_slice()
            .iter()
            .any(|s| s.within_limits && (s.q[6] - 3.3).abs() < 1e-9)
    );
}

#[test]
fn malformed_poses_are_typed_errors() {
    let robot = common::robot();
    let p = Vector3::new(0.0, 0.0, 1.0);
    let scaled = Matrix3::identity() * 1.1;
    assert!(matches!(
        inverse_kinematics(&robot, &p, &scaled),
        Err(ModelError::NotOrthonormal { .. })
    ));
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    assert!(matches!(
        inverse_kinematics(&robot, &p, &mirror),
        Err(ModelError::NotOrthonormal { .. })
    ));
    let nan = Vector3::new(f64::NAN, 0.0, 1.0);
    assert!(matches!(
        inverse_kinematics(&robot, &nan, &Matrix3::identity()),
        Err(ModelError::NonFinite { .. })
    ));
}
