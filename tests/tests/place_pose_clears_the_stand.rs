//! The place pose keeps the fingers off the place stand. In `scenes/paper.toml` the fingers
//! reach past the payload's bottom face (their lowest corner is about 9 mm below it at the
//! place orientation), and the place stand (30 mm) is narrower than the payload (40 mm): a
//! place pose that puts the payload's bottom just above the stand lowers the fingers past the
//! stand's top, with 5 mm between a finger and the stand's side. A tool that stood more than
//! 5 mm off along the fingers' closing direction (DOb-FLC with default gains: 5.2 to 7.2 mm)
//! set a finger down on the stand's edge; the robot leaned about 4 N of its weight on it until
//! the fingers opened, slid off, and the transient swept a finger into the falling payload:
//! 17 of 100 seeds lost it off the stand (docs/studies.md, "The dropped payloads"). This test
//! fails if a scene's release pose brings that back.

use uam_model::kinematics::link_poses;
use uam_model::math::{Transform, Vector8, rotation_zyx};
use uam_model::robot::Shape;
use uam_run::scene::Scene;
use uam_sim::plant::GripperCommand;

mod common;

/// Lowest z (m, world) of the fingers' collision boxes with the tool at `tool` (world) and
/// the gripper closed on the payload (finger joints at zero).
fn lowest_finger_point(model: &uam_model::RobotModel, tool: &Transform) -> f64 {
    let poses = link_poses(model, &Vector8::zeros(), 0.0);
    let tool_inv = poses[model.end_effector_link].inverse();
    let mut lowest = f64::INFINITY;
    for &j in &model.gripper.joints {
        let link = model.joints[j].child;
        let in_tool = tool_inv.compose(&poses[link]);
        for c in &model.links[link].collisions {
            let Shape::Box { size } = c.shape else {
                panic!("finger collisions are boxes in the bundled robot");
            };
            let t = tool.compose(&in_tool).compose(&c.origin);
            for i in 0..8 {
                let sign = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
                let corner = [size[0] * sign(1), size[1] * sign(2), size[2] * sign(4)];
                let c = t.compose(&Transform::from_xyz_rpy(corner, [0.0; 3]));
                lowest = lowest.min(c.p.z);
            }
        }
    }
    lowest
}

#[test]
fn the_paper_scenes_release_pose_keeps_the_fingers_above_the_place_stand() {
    let r = common::root();
    let path = r.join("scenes/paper.toml");
    let scene = Scene::load(&path).unwrap();
    let model = uam_model::RobotModel::load(r.join("robot/aerial_manipulator.urdf")).unwrap();
    let payload = scene
        .payload
        .as_ref()
        .expect("the paper scene has a payload");
    let stand = &scene.stands[payload.target_stand];
    let open = scene
        .gripper_events
        .iter()
        .find(|g| g.action == GripperCommand::Open)
        .expect("the payload is released")
        .time;
    // the tool holds still through the release: the waypoints before and after it agree
    let before = scene
        .waypoints
        .iter()
        .rev()
        .find(|w| w.time <= open)
        .unwrap();
    let after = scene.waypoints.iter().find(|w| w.time > open).unwrap();
    assert_eq!(before.position, after.position);
    assert_eq!(before.euler_zyx, after.euler_zyx);
    let [psi, theta, phi] = before.euler_zyx;
    let mut tool = Transform::from_xyz_rpy(before.position, [0.0; 3]);
    tool.r = rotation_zyx(psi, theta, phi);
    let lowest = lowest_finger_point(&model, &tool);
    // Margin for the tool's height error at the place pose: it stood 1.7 mm below its
    // reference where no finger touched the stand (DOb-FLC, default gains).
    let margin = 0.003;
    assert!(
        lowest >= stand.top[2] + margin,
        "at the release ({open} s) the fingers reach z = {lowest:.4} m, below the place \
         stand's top ({} m) + {margin} m",
        stand.top[2]
    );
}

/// Seed 16 set a finger on the stand's edge and lost the payload off the stand with the old
/// place pose (1 cm lower); with the fingers clear of the stand it stays where it is put.
#[test]
fn a_seed_that_dropped_the_payload_now_leaves_it_on_the_place_stand() {
    let o = uam_run::simulate::Overrides {
        seed: Some(16),
        ..Default::default()
    };
    let (prep, out, _) = common::run_scene("paper.toml", o);
    assert_eq!(prep.controller.kind.name(), "dob-flc");
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let p = out.payload;
    assert!(p.held && p.placed, "{p:?}");
    assert!(p.placement_error_mm.unwrap() < 15.0, "{p:?}");
}
