//! With no noise, no bias and no latency the estimate is the truth: the propagation
//! integrates a constant body rate and specific force exactly, and exact pose samples leave
//! it unchanged. The truth is the closed form of a spinning, accelerating body
//! ([`common::Spin`]), independent of the filter's series for `J` and `H`.

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Spin, Trajectory};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use uam_estimate::{EstimatorConfig, ImuNoise, InitialState, OnboardEstimator};
use uam_model::math::euler_zyx;
use uam_model::readings::StateEstimator;

fn spin() -> Spin {
    Spin {
        p0: Vector3::new(1.0, -2.0, 3.0),
        v0: Vector3::new(0.2, 0.1, -0.3),
        r0: UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
        omega: Vector3::new(0.3, -0.5, 0.8),
        f: Vector3::new(0.5, -0.2, 9.5),
    }
}

fn run(schedule: PoseSchedule, steps: usize) -> f64 {
    let trajectory = spin();
    let dt = 1e-3;
    let mut sensors = Sensors::new(&trajectory, dt, SensorNoise::ZERO, schedule, 1);
    let config = EstimatorConfig {
        imu: ImuNoise {
            gyro_noise_density: 0.0,
            gyro_bias_walk: 0.0,
            accel_noise_density: 0.0,
            accel_bias_walk: 0.0,
        },
        ..EstimatorConfig::default()
    };
    let t0 = trajectory.at(0.0);
    let initial = InitialState {
        time: 0.0,
        position: t0.position,
        velocity: t0.velocity,
        attitude: t0.attitude,
        joint_positions: Vector2::zeros(),
    };
    let mut est = OnboardEstimator::new(&config, &initial, G).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=steps {
        let readings = sensors.readings(k);
        let m = est.update(&readings);
        let truth = trajectory.at(readings.time);
        let e = est.estimate();
        let euler = euler_zyx(&truth.attitude.to_rotation_matrix().into_inner());
        let errors = [
            (e.position - truth.position).amax(),
            (e.velocity - truth.velocity).amax(),
            e.attitude.angle_to(&truth.attitude),
            e.gyro_bias.amax(),
            e.accel_bias.amax(),
            (m.position - truth.position).amax(),
            (m.velocity - truth.velocity).amax(),
            (m.euler - Vector3::from(euler)).amax(),
            (m.gyro - truth.gyro).amax(),
            (m.specific_force - truth.specific_force).amax(),
        ];
        for err in errors {
            worst = worst.max(err);
        }
    }
    worst
}

#[test]
fn without_noise_the_estimate_is_the_truth_with_mocap() {
    let schedule = PoseSchedule {
        every: 10,
        latency: 0,
        with_attitude: true,
        declared_position_std: 0.01,
        declared_attitude_std: 0.01,
    };
    let worst = run(schedule, 3000);
    println!("worst error with mocap: {worst:.3e}");
    assert!(worst < 1e-9, "{worst:.3e}");
}

#[test]
fn without_noise_the_estimate_is_the_truth_with_gnss() {
    let schedule = PoseSchedule {
        every: 100,
        latency: 0,
        with_attitude: false,
        declared_position_std: 0.5,
        declared_attitude_std: 0.0,
    };
    let worst = run(schedule, 3000);
    println!("worst error with gnss: {worst:.3e}");
    assert!(worst < 1e-9, "{worst:.3e}");
}

#[test]
fn without_noise_a_delayed_sample_changes_nothing() {
    // Exact samples delivered 20 ms late: fused in the past, the IMU propagated again.
    let schedule = PoseSchedule {
        every: 10,
        latency: 20,
        with_attitude: true,
        declared_position_std: 0.01,
        declared_attitude_std: 0.01,
    };
    let worst = run(schedule, 3000);
    println!("worst error with 20 ms latency: {worst:.3e}");
    assert!(worst < 1e-9, "{worst:.3e}");
}
