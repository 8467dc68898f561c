//! The world the engine benches and the profiling example share: the bundled robot above a
//! stand with the paper's 150 g cube, the tool point at the cube's centre, and hover thrust.
#![allow(dead_code, unreachable_pub)]

use std::sync::Arc;

use nalgebra::{Vector3, Vector4};
use uam_model::{RobotModel, Vector6, Vector8, bundled_robot_path};
use uam_sim::PlantInput;
use uam_sim::config::{PayloadConfig, StandConfig};

/// The bench world.
pub struct BenchWorld {
    /// The bundled robot, shared.
    pub robot: Arc<RobotModel>,
    /// One stand under the cube.
    pub stands: Vec<StandConfig>,
    /// The 150 g, 40 mm cube on it.
    pub payload: PayloadConfig,
    /// The start: the tool point at the cube's centre (theta1 = 1.2708, as in the scenes).
    pub q0: Vector8,
    /// Hover thrust on every rotor, no joint torque, no wind.
    pub hover: PlantInput,
}

/// The bench world.
pub fn bench_world() -> BenchWorld {
    let robot = RobotModel::load(bundled_robot_path()).expect("bundled robot");
    let f = robot.rotors.allocate(&Vector4::new(
        robot.total_mass() * robot.gravity,
        0.0,
        0.0,
        0.0,
    ));
    BenchWorld {
        stands: vec![StandConfig {
            name: "a".into(),
            top: [0.0, 0.0, 0.5],
            width: [0.03, 0.03],
            friction: None,
            normal: None,
            depth: None,
        }],
        payload: PayloadConfig {
            mass: 0.15,
            size: 0.04,
            stand: 0,
            target_stand: 0,
            yaw: 0.0,
        },
        q0: Vector8::from_column_slice(&[
            0.0,
            0.045805088114434206,
            0.698_077_324_066_951_3,
            0.0,
            0.0,
            0.0,
            1.2708,
            0.0,
        ]),
        hover: PlantInput {
            u: Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0),
            wind: Vector3::zeros(),
        },
        robot: Arc::new(robot),
    }
}
