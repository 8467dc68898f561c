//! Criterion benchmarks: one FLC evaluation and one whole controller step per kind (DOB + the outer loops
//! + Eq. 33-34 + allocation).
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3};
use uam_control::{ControllerConfig, ControllerKind, DobController, fuzzy};
use uam_model::{Controller, Measurement, Reference, RobotModel, bundled_robot_path};

fn benches(c: &mut Criterion) {
    c.bench_function("fuzzy_evaluate", |b| {
        let mut x = 0.0_f64;
        b.iter(|| {
            x = (x + 0.123_456_7) % 2.0;
            fuzzy::evaluate(black_box(x - 1.0), black_box(0.37 - x * 0.5))
        })
    });
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let m = Measurement {
        time: 0.0,
        position: Vector3::new(0.01, -0.02, 1.0),
        euler: Vector3::new(0.05, 0.02, -0.01),
        velocity: Vector3::new(0.1, 0.0, -0.05),
        gyro: Vector3::new(0.01, -0.02, 0.03),
        specific_force: Vector3::new(0.1, -0.1, 9.8),
        joint_positions: Vector2::new(1.5, 0.1),
        joint_velocities: Vector2::new(0.2, -0.1),
        wrist_force: Vector3::zeros(),
    };
    let mut r = Reference::default();
    r.q[2] = 1.0;
    r.q[6] = 1.57;
    for kind in [
        ControllerKind::DobFlc,
        ControllerKind::DobPd,
        ControllerKind::DobTask,
    ] {
        let mut ctl = DobController::new(&robot, &ControllerConfig::new(kind), 1e-3).unwrap();
        c.bench_function(&format!("controller_step_{}", kind.name()), |b| {
            b.iter(|| ctl.step(black_box(&m), black_box(&r)))
        });
    }
}

criterion_group!(control, benches);
criterion_main!(control);
