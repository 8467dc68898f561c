//! The validity rule as documented on `OnboardEstimator`: invalid until a pose sample has
//! been fused and the position and attitude stds are below their bounds; invalid again once
//! the poses stop long enough for a std to grow past its bound.

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Sway, Trajectory};
use nalgebra::{Vector2, Vector3};
use uam_estimate::{EstimatorConfig, InitialState, OnboardEstimator};
use uam_model::readings::StateEstimator;

#[test]
fn the_estimate_is_valid_only_while_poses_keep_it_certain() {
    let config = EstimatorConfig::default();
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.0));
    let noise = SensorNoise {
        gyro_noise_density: config.imu.gyro_noise_density,
        gyro_bias_walk: config.imu.gyro_bias_walk,
        accel_noise_density: config.imu.accel_noise_density,
        accel_bias_walk: config.imu.accel_bias_walk,
        gyro_bias_std: config.initial_std.gyro_bias,
        accel_bias_std: config.initial_std.accel_bias,
        position_std: 0.005,
        attitude_std: 0.01,
    };
    let schedule = PoseSchedule {
        every: 10,
        latency: 10,
        with_attitude: true,
        declared_position_std: 0.005,
        declared_attitude_std: 0.01,
    };
    let mut sensors = Sensors::new(&trajectory, 1e-3, noise, schedule, 5);
    let t0 = trajectory.at(0.0);
    let initial = InitialState {
        time: 0.0,
        position: t0.position,
        velocity: t0.velocity,
        attitude: t0.attitude,
        joint_positions: Vector2::zeros(),
    };
    let mut est = OnboardEstimator::new(&config, &initial, G).unwrap();
    let (mut first_valid, mut invalid_again) = (None, None);
    let poses_until = 2000;
    for k in 0..6000 {
        let mut r = sensors.readings(k);
        if k >= poses_until {
            r = common::without(&r, common::is_pose);
        }
        est.update(&r);
        let e = est.estimate();
        let certain = e.position_std.max() < config.valid_position_std
            && e.attitude_std.max() < config.valid_attitude_std;
        assert_eq!(e.valid, est.poses_fused() > 0 && certain, "step {k}");
        if e.valid && first_valid.is_none() {
            first_valid = Some(k);
        }
        if k >= poses_until && !e.valid && invalid_again.is_none() {
            invalid_again = Some(k);
        }
    }
    // The first sample (taken at step 0) arrives at step 10; the initial stds (0.1 m, 0.05
    // rad) are above the bounds (0.05 m, 0.05 rad) until it is fused.
    let first = first_valid.expect("valid with poses");
    println!("valid from step {first}; invalid again at step {invalid_again:?}");
    assert!(first >= 10);
    let again = invalid_again.expect("invalid again without poses");
    assert!(again > poses_until);
}
