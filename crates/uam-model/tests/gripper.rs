//! The gripper's geometry from the URDF: finger joint zero closes the fingers on the 40 mm
//! payload cube (docs/robot.md), both fingers open together through the mimic relation, and the
//! usable range of the driving joint is the intersection of the finger joints' limits.

mod common;

use uam_model::kinematics::finger_gap;

#[test]
fn finger_joint_zero_closes_on_the_40_mm_cube() {
    let r = common::robot();
    let gap = finger_gap(&r, 0.0).expect("two box fingers");
    assert!((gap - 0.040).abs() < 1e-12, "gap at zero {gap}");
}

#[test]
fn both_fingers_open_together_so_the_gap_grows_twice_as_fast() {
    let r = common::robot();
    for s in [-0.01, 0.005, 0.015, 0.02] {
        let gap = finger_gap(&r, s).unwrap();
        assert!((gap - (0.040 + 2.0 * s)).abs() < 1e-12, "gap at {s}: {gap}");
    }
}

#[test]
fn the_gripper_range_is_the_finger_joints_limits() {
    let r = common::robot();
    let (lower, upper) = r.gripper_range();
    assert_eq!((lower, upper), (-0.012, 0.020));
    // Widest: 80 mm; fully closed: 16 mm.
    assert!((finger_gap(&r, upper).unwrap() - 0.080).abs() < 1e-12);
    assert!((finger_gap(&r, lower).unwrap() - 0.016).abs() < 1e-12);
}
