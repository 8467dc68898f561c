//! The estimator's hot paths: one IMU propagation step of the 16-state filter (nominal state
//! and 16x16 covariance; the barometer's bias uncoupled, as in a run without a barometer), one
//! pose update (position + attitude, and position only; Joseph form), and one whole period of
//! the estimator (with and without a delayed pose sample). Their instructions per call before
//! and after the propagation's rewrite are in `docs/performance.md` ("The ESKF's cost").

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;
use uam_estimate::eskf::{Covariance, FilterState, ImuInput, Nominal};
use uam_estimate::pose_update::{fuse_pose, fuse_position};
use uam_estimate::{EstimatorConfig, ImuNoise, InitialState, OnboardEstimator};
use uam_model::readings::{
    ImuSample, PoseSample, PoseSourceKind, Readings, Sample, StateEstimator,
};

fn state() -> FilterState {
    let nominal = Nominal {
        position: Vector3::new(1.0, 2.0, 3.0),
        velocity: Vector3::new(0.1, -0.2, 0.05),
        attitude: UnitQuaternion::from_euler_angles(0.05, -0.03, 0.4),
        gyro_bias: Vector3::new(1e-3, -2e-3, 5e-4),
        accel_bias: Vector3::new(0.02, -0.01, 0.03),
        baro_bias: 0.0,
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

/// One whole period of the estimator: an IMU sample alone, and an IMU sample with a motion
/// capture sample taken 10 periods earlier (fused in the past, 10 IMU samples propagated again).
fn bench_period(c: &mut Criterion) {
    let initial = InitialState {
        time: 0.0,
        position: Vector3::new(0.0, 0.0, 1.0),
        velocity: Vector3::zeros(),
        attitude: UnitQuaternion::identity(),
        joint_positions: Vector2::zeros(),
    };
    let dt = 1e-3;
    let imu = |k: usize| ImuSample {
        time: k as f64 * dt,
        gyro: Vector3::new(1e-3, -2e-3, 5e-4),
        accel: Vector3::new(0.01, -0.02, 9.81),
    };
    let readings = |k: usize, late: bool| {
        let r = Readings::new(k as f64 * dt, imu(k));
        if !late {
            return r;
        }
        r.with(Sample::Pose(PoseSample {
            source: PoseSourceKind::Mocap,
            time: (k - 10) as f64 * dt,
            arrival: k as f64 * dt,
            position: Vector3::new(0.0, 0.0, 1.0),
            position_std: Vector3::repeat(0.005),
            attitude: Some(UnitQuaternion::identity()),
            attitude_std: Vector3::repeat(0.01),
            velocity: None,
            velocity_std: Vector3::zeros(),
            quality: None,
        }))
    };
    // A warm estimator with a full history.
    let mut warm = OnboardEstimator::new(&EstimatorConfig::default(), &initial, 9.81).unwrap();
    let warm_steps = 400;
    for k in 0..warm_steps {
        warm.update(&readings(k, k >= 10 && k.is_multiple_of(10)));
    }
    c.bench_function("estimator_period_imu_only", |b| {
        let mut est = warm.clone();
        let mut k = warm_steps;
        b.iter(|| {
            k += 1;
            black_box(est.update(&readings(k, false)))
        })
    });
    c.bench_function("estimator_period_with_mocap_10_periods_late", |b| {
        let mut est = warm.clone();
        let mut k = warm_steps;
        b.iter(|| {
            k += 1;
            black_box(est.update(&readings(k, true)))
        })
    });
}

criterion_group!(benches, bench, bench_period);
criterion_main!(benches);
