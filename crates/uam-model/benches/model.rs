//! Criterion benchmarks of the analytic model: FK, IK, the tool Jacobian (alone, and with its
//! bias acceleration), M + C qd + G, forward dynamics and one
//! 1 ms RK4 step of the analytic plant.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use uam_model::plant::AnalyticPlant;
use uam_model::{
    Dynamics, RobotModel, Vector6, Vector8, bundled_robot_path, forward_kinematics,
    inverse_kinematics, tool_differential, tool_jacobian,
};

fn benches(c: &mut Criterion) {
    let robot = RobotModel::load(bundled_robot_path()).unwrap();
    let dynamics = Dynamics::new(&robot);
    let q = Vector8::from_column_slice(&[0.3, -0.2, 1.1, 0.4, 0.05, -0.03, 1.4, 0.3]);
    let qd = Vector8::from_column_slice(&[0.1, 0.2, -0.1, 0.3, -0.2, 0.1, 0.5, -0.4]);
    let pose = forward_kinematics(&robot, &q);
    c.bench_function("forward_kinematics", |b| {
        b.iter(|| forward_kinematics(black_box(&robot), black_box(&q)))
    });
    c.bench_function("inverse_kinematics", |b| {
        b.iter(|| {
            inverse_kinematics(
                black_box(&robot),
                black_box(&pose.position),
                black_box(&pose.rotation),
            )
        })
    });
    c.bench_function("tool_jacobian", |b| {
        b.iter(|| tool_jacobian(black_box(&robot), black_box(&q)))
    });
    c.bench_function("tool_differential", |b| {
        b.iter(|| tool_differential(black_box(&robot), black_box(&q), black_box(&qd)))
    });
    c.bench_function("dynamics_terms_m_cqd_g", |b| {
        b.iter(|| dynamics.terms(black_box(&q), black_box(&qd)))
    });
    c.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            dynamics.accelerations(black_box(&q), black_box(&qd), black_box(&Vector8::zeros()))
        })
    });
    // One RK4 step at hover (arm hanging): the state stays put, so every iteration times the
    // same work.
    let mut hover = Vector8::zeros();
    hover[2] = 1.0;
    hover[6] = std::f64::consts::FRAC_PI_2;
    let w = nalgebra::Vector4::new(robot.total_mass() * robot.gravity, 0.0, 0.0, 0.0);
    let f = robot.rotors.allocate(&w);
    let u = Vector6::new(f[0], f[1], f[2], f[3], 0.0, 0.0);
    let mut plant = AnalyticPlant::new(&robot, hover);
    c.bench_function("analytic_plant_step", |b| {
        b.iter(|| plant.step(black_box(&u), black_box(&Vector8::zeros()), 1e-3))
    });
}

criterion_group!(model, benches);
criterion_main!(model);
