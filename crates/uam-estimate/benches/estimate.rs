//! The estimator's hot paths: one IMU propagation step of the 15-state filter (nominal state
//! and 15x15 covariance) and one pose update (position + attitude, Joseph form).

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;
use uam_estimate::ImuNoise;
use uam_estimate::eskf::{Covariance, FilterState, ImuInput, Nominal};
use uam_estimate::pose_update::{fuse_pose, fuse_position};

fn state() -> FilterState {
    let nominal = Nominal {
        position: Vector3::new(1.0, 2.0, 3.0),
        velocity: Vector3::new(0.1, -0.2, 0.05),
        attitude: UnitQuaternion::from_euler_angles(0.05, -0.03, 0.4),
        gyro_bias: Vector3::new(1e-3, -2e-3, 5e-4),
        accel_bias: Vector3::new(0.02, -0.01, 0.03),
    };
    let mut p = Covariance::identity() * 1e-2;
    for i in 0..15 {
        for k in 0..15 {
            if i != k {
                p[(i, k)] = 1e-4 / (1.0 + (i as f64 - k as f64).abs());
            }
        }
    }
    FilterState::new(0.0, nominal, p)
}

fn bench(c: &mut Criterion) {
    let noise = ImuNoise::default();
    let input = ImuInput {
        gyro: Vector3::new(0.1, -0.2, 0.3),
        accel: Vector3::new(0.2, -0.1, 9.8),
    };
    c.bench_function("imu_propagation_step", |b| {
        let s0 = state();
        b.iter(|| {
            let mut s = s0;
            s.propagate(black_box(&input), black_box(1e-3), &noise, 9.81);
            s
        })
    });
    let z = state().nominal.position + Vector3::new(0.01, -0.01, 0.02);
    let q =
        state().nominal.attitude * UnitQuaternion::from_scaled_axis(Vector3::new(0.01, 0.0, -0.01));
    let std_p = Vector3::repeat(0.005);
    let std_q = Vector3::repeat(0.01);
    c.bench_function("pose_update_position_attitude", |b| {
        let s0 = state();
        b.iter(|| {
            let mut s = s0;
            black_box(fuse_pose(&mut s, black_box(&z), &std_p, black_box(&q), &std_q).ok());
            s
        })
    });
    c.bench_function("pose_update_position", |b| {
        let s0 = state();
        b.iter(|| {
            let mut s = s0;
            black_box(fuse_position(&mut s, black_box(&z), &std_p).ok());
            s
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
