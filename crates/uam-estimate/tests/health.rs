//! The estimator's health check as documented on `OnboardEstimator`: once the covariance is
//! not finite (or a variance not > 0) the estimator has failed for good: its estimate is never
//! valid again, whatever the readings after, and `failure` says when and what. A healthy run
//! never fails. And the configuration's physical bounds keep the covariance from
//! overflowing at the start.

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Sway, Trajectory};
use nalgebra::{Vector2, Vector3};
use uam_estimate::{EstimatorConfig, InitialState, OnboardEstimator};
use uam_model::readings::StateEstimator;

fn sensors<'a>(config: &EstimatorConfig, trajectory: &'a Sway) -> Sensors<'a, Sway> {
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
    Sensors::new(trajectory, 1e-3, noise, schedule, 5)
}

fn estimator(config: &EstimatorConfig, trajectory: &Sway) -> OnboardEstimator {
    let t0 = trajectory.at(0.0);
    let initial = InitialState {
        time: 0.0,
        position: t0.position,
        velocity: t0.velocity,
        attitude: t0.attitude,
        joint_positions: Vector2::zeros(),
    };
    OnboardEstimator::new(config, &initial, G).unwrap()
}

#[test]
fn a_covariance_that_overflows_ends_validity_for_good() {
    let config = EstimatorConfig::default();
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.0));
    let mut sensors = sensors(&config, &trajectory);
    let mut est = estimator(&config, &trajectory);
    for k in 0..500 {
        est.update(&sensors.readings(k));
    }
    assert!(est.estimate().valid, "valid before the fault");
    assert_eq!(est.failure(), None);
    // One accelerometer reading of 1e200 m/s^2: the propagation's Jacobian holds it, and the
    // covariance, its square, overflows.
    let mut r = sensors.readings(500);
    r.imu.accel = Vector3::new(1e200, 0.0, 0.0);
    est.update(&r);
    let p = &est.filter_state().covariance;
    assert!(p.iter().any(|x| !x.is_finite()), "the fault overflows P");
    let why = est.failure().expect("the health check fails").to_string();
    assert!(
        why.contains("not finite") && why.contains("t = 0.5"),
        "{why}"
    );
    assert!(!est.estimate().valid);
    // Good readings and poses after it do not bring validity back, and the failure stays the
    // first one.
    for k in 501..1500 {
        est.update(&sensors.readings(k));
        assert!(!est.estimate().valid, "step {k}");
    }
    assert_eq!(est.failure(), Some(why.as_str()));
}

#[test]
fn a_healthy_run_never_fails() {
    let config = EstimatorConfig::default();
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.0));
    let mut sensors = sensors(&config, &trajectory);
    let mut est = estimator(&config, &trajectory);
    for k in 0..3000 {
        est.update(&sensors.readings(k));
        assert_eq!(est.failure(), None, "step {k}");
    }
    assert!(est.estimate().valid);
}

/// A field's name and an edit that puts it above its bound.
type Edit = (&'static str, fn(&mut EstimatorConfig));

/// `initial_std.position = 1e160` squares to infinity: refused by its physical bound before
/// a filter is built, as every std whose square would overflow.
#[test]
fn stds_whose_square_overflows_are_refused_before_the_filter_starts() {
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.0));
    let t0 = trajectory.at(0.0);
    let initial = InitialState {
        time: 0.0,
        position: t0.position,
        velocity: t0.velocity,
        attitude: t0.attitude,
        joint_positions: Vector2::zeros(),
    };
    let edits: [Edit; 4] = [
        ("estimator.initial_std.position", |c| {
            c.initial_std.position = 1e160
        }),
        ("estimator.joints.initial_rate_std", |c| {
            c.joints.initial_rate_std = 1e300
        }),
        ("estimator.imu.accel_noise_density", |c| {
            c.imu.accel_noise_density = 1e200
        }),
        ("estimator.valid_position_std", |c| {
            c.valid_position_std = 1e300
        }),
    ];
    for (field, edit) in edits {
        let mut c = EstimatorConfig::default();
        edit(&mut c);
        let e = OnboardEstimator::new(&c, &initial, G)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&format!("{field}: ")), "{e}");
        assert!(e.contains("a physical bound"), "{e}");
    }
}
