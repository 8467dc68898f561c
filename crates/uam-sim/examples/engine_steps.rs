//! Runs engine control periods of the bench states for a profiler (perf, valgrind's callgrind):
//! `cargo run --release -p uam-sim --example engine_steps -- flying|grasping [steps]`.
#![allow(missing_docs)]

use nalgebra::{Vector3, Vector4};
use uam_model::{RobotModel, Vector6, Vector8, bundled_robot_path};
use uam_sim::config::{GripperConfig, PayloadConfig, PhysicsConfig, StandConfig};
use uam_sim::robot_world::FingerMode;
use uam_sim::{GripperCommand, Plant, PlantInput, RapierPlant, RapierSetup};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let grasping = args.get(1).is_some_and(|a| a == "grasping");
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let robot = RobotModel::load(bundled_robot_path()).expect("bundled robot");
    let stands = [StandConfig {
        name: "a".into(),
        top: [0.0, 0.0, 0.5],
        width: [0.03, 0.03],
    }];
    let payload = PayloadConfig {
        mass: 0.15,
        size: 0.04,
        stand: 0,
        target_stand: 0,
        yaw: 0.0,
    };
    let q0 = Vector8::from_column_slice(&[
        0.0,
        0.045805088114434206,
        0.698_077_324_066_951_3,
        0.0,
        0.0,
        0.0,
        1.2708,
        0.0,
    ]);
    let f = robot.rotors.allocate(&Vector4::new(
        robot.total_mass() * robot.gravity,
        0.0,
        0.0,
        0.0,
    ));
    let input = PlantInput {
        u: Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0),
        wind: Vector3::zeros(),
    };
    let mut plant = RapierPlant::new(RapierSetup {
        robot: &robot,
        q0,
        physics: PhysicsConfig::default(),
        stands: if grasping { &stands } else { &[] },
        payload: grasping.then_some(&payload),
        gripper: GripperConfig::default(),
        gripper_command: if grasping {
            GripperCommand::Close
        } else {
            GripperCommand::Open
        },
        fingers: FingerMode::Free,
        gravity: true,
    })
    .expect("world");
    for _ in 0..200 + steps {
        plant.step(&input, 1e-3).expect("step");
    }
    println!("q after {} steps: {}", 200 + steps, plant.q().transpose());
}
