//! Which value each URDF joint takes: the arm joints from q, the finger joints from the gripper
//! opening through their mimic relation to the driving finger, fixed joints zero; the link
//! poses follow exactly these values.

mod common;

use uam_model::kinematics::link_poses;
use uam_model::robot::JointKind;
use uam_model::{RobotModel, Vector8, bundled_robot_path};

fn with_mimic(multiplier: &str, offset: &str) -> RobotModel {
    let urdf = std::fs::read_to_string(bundled_robot_path()).unwrap();
    let data = std::fs::read_to_string(bundled_robot_path().with_extension("toml")).unwrap();
    let edited = urdf.replace(
        "<mimic joint=\"finger_left_joint\" multiplier=\"1\" offset=\"0\"/>",
        &format!(
            "<mimic joint=\"finger_left_joint\" multiplier=\"{multiplier}\" offset=\"{offset}\"/>"
        ),
    );
    assert_ne!(edited, urdf, "the bundled URDF has the mimic tag");
    RobotModel::from_strs(&edited, &data).unwrap()
}

#[test]
fn arm_joints_take_q_and_fingers_the_opening_through_their_mimic() {
    let r = with_mimic("0.5", "0.002");
    let q = Vector8::from_column_slice(&[0.1, 0.2, 1.0, 0.3, 0.0, 0.0, 0.7, -0.4]);
    let [driver, follower] = r.gripper.joints[..] else {
        panic!("two fingers")
    };
    assert_eq!(r.finger_relation(driver), (1.0, 0.0));
    assert_eq!(r.finger_relation(follower), (0.5, 0.002));
    assert_eq!(r.joint_value(r.arm[0].joint, &q, 0.01), 0.7);
    assert_eq!(r.joint_value(r.arm[1].joint, &q, 0.01), -0.4);
    assert_eq!(r.joint_value(driver, &q, 0.01), 0.01);
    assert_eq!(r.joint_value(follower, &q, 0.01), 0.5 * 0.01 + 0.002);
    for (k, j) in r.joints.iter().enumerate() {
        if j.kind == JointKind::Fixed {
            assert_eq!(r.joint_value(k, &q, 0.01), 0.0, "{}", j.name);
        }
    }
    let poses = link_poses(&r, &q, 0.01);
    for (k, j) in r.joints.iter().enumerate() {
        let expected = poses[j.parent].compose(&j.transform(r.joint_value(k, &q, 0.01)));
        assert_eq!(poses[j.child], expected, "{}", j.name);
    }
}

#[test]
fn the_gripper_range_inverts_the_mimic_relation() {
    // follower = 2 driver + 0.004 within [-0.012, 0.020]: driver within [-0.008, 0.008].
    let r = with_mimic("2", "0.004");
    let (lower, upper) = r.gripper_range();
    assert!((lower + 0.008).abs() < 1e-15 && (upper - 0.008).abs() < 1e-15);
}
