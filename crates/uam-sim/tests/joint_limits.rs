//! Joint limits hold in the engine. They are switched on only while a joint is beyond them
//! (`robot_world::update_joint_limits`), so these tests drive joints into their limits and check
//! that they stop there.

use std::sync::Arc;

use uam_model::{RobotModel, Vector6, Vector8, bundled_robot_path};
use uam_sim::config::{GripperConfig, PhysicsConfig};
use uam_sim::rapier_plant::{RapierPlant, RapierSetup};
use uam_sim::robot_world::FingerMode;
use uam_sim::{GripperCommand, Plant, PlantInput};

fn plant(robot: &RobotModel, command: GripperCommand) -> RapierPlant {
    let mut q0 = Vector8::zeros();
    q0[2] = 5.0;
    q0[6] = std::f64::consts::FRAC_PI_2;
    RapierPlant::new(RapierSetup {
        robot: &Arc::new(robot.clone()),
        q0,
        physics: PhysicsConfig::default(),
        stands: &[],
        payload: None,
        gripper: GripperConfig::default(),
        gripper_command: command,
        fingers: FingerMode::Free,
        gravity: false,
    })
    .unwrap()
}

#[test]
fn fingers_closing_on_nothing_stop_at_their_lower_limit() {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let lower = robot.joints[robot.gripper.joints[0]].limit.unwrap().lower;
    let mut p = plant(&robot, GripperCommand::Open);
    p.command_gripper(GripperCommand::Close);
    let input = PlantInput {
        u: Vector6::zeros(),
        wind: nalgebra::Vector3::zeros(),
    };
    let mut lowest = f64::INFINITY;
    for _ in 0..500 {
        p.step(&input, 1e-3).unwrap();
        lowest = lowest.min(p.gripper());
    }
    // The servo pushes with its full force towards the limit itself.
    assert!(
        lowest > lower - 5e-4,
        "overshot to {lowest} (limit {lower})"
    );
    assert!(
        (p.gripper() - lower).abs() < 5e-4,
        "rests at {}",
        p.gripper()
    );
}

#[test]
fn the_arm_driven_by_its_full_torque_stops_at_its_limit() {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let limit = robot.arm_limits()[1];
    let mut p = plant(&robot, GripperCommand::Close);
    let input = PlantInput {
        u: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, limit.effort),
        wind: nalgebra::Vector3::zeros(),
    };
    let mut highest = f64::NEG_INFINITY;
    for _ in 0..1000 {
        p.step(&input, 1e-3).unwrap();
        highest = highest.max(p.q()[7]);
    }
    // Rapier's limits are soft (a spring-like correction): hit at full torque, joint 2
    // overshoots by ~0.05 rad before it is pushed back (the same with every limit always on).
    assert!(
        highest < limit.upper + 0.06,
        "overshot to {highest} (limit {})",
        limit.upper
    );
    assert!(
        (p.q()[7] - limit.upper).abs() < 0.02,
        "rests at {}",
        p.q()[7]
    );
}
