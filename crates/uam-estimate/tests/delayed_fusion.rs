//! A delayed pose sample is fused at the time it was taken: once it has arrived, the filter
//! that got it late holds the same state as a filter that got the same sample on time (the
//! history really propagates the stored IMU samples again), and a sample older than the
//! horizon is dropped, not fused as if fresh.

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Sway, Trajectory, is_pose, without};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use uam_estimate::{EstimatorConfig, InitialState, OnboardEstimator};
use uam_model::readings::{Readings, StateEstimator};

const DT: f64 = 1e-3;

/// Noisy readings with every pose sample on time, for `steps` steps; samples are taken every
/// `every` steps until step `last_pose`.
fn readings(steps: usize, every: usize, last_pose: usize) -> Vec<Readings> {
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.0));
    let c = EstimatorConfig::default();
    let noise = SensorNoise {
        gyro_noise_density: c.imu.gyro_noise_density,
        gyro_bias_walk: c.imu.gyro_bias_walk,
        accel_noise_density: c.imu.accel_noise_density,
        accel_bias_walk: c.imu.accel_bias_walk,
        gyro_bias_std: c.initial_std.gyro_bias,
        accel_bias_std: c.initial_std.accel_bias,
        position_std: 0.005,
        attitude_std: 0.01,
    };
    let schedule = PoseSchedule {
        every,
        latency: 0,
        with_attitude: true,
        declared_position_std: 0.005,
        declared_attitude_std: 0.01,
    };
    let mut sensors = Sensors::new(&trajectory, DT, noise, schedule, 42);
    (0..steps)
        .map(|k| {
            let mut r = sensors.readings(k);
            if k > last_pose {
                r = without(&r, is_pose);
            }
            r
        })
        .collect()
}

/// The same readings with each pose sample delivered `latency` steps after it was taken.
fn delayed(on_time: &[Readings], latency: usize) -> Vec<Readings> {
    common::delayed(on_time, latency, is_pose)
}

fn estimator() -> OnboardEstimator {
    let t0 = Sway::gentle(Vector3::new(0.0, 0.0, 1.0)).at(0.0);
    let initial = InitialState {
        time: 0.0,
        position: t0.position + Vector3::new(0.05, -0.03, 0.02),
        velocity: t0.velocity,
        attitude: t0.attitude * UnitQuaternion::from_scaled_axis(Vector3::new(0.02, -0.01, 0.03)),
        joint_positions: Vector2::zeros(),
    };
    OnboardEstimator::new(&EstimatorConfig::default(), &initial, G).unwrap()
}

/// The largest difference between two filters' nominal states and covariances.
fn difference(a: &OnboardEstimator, b: &OnboardEstimator) -> f64 {
    let (sa, sb) = (a.filter_state(), b.filter_state());
    let (na, nb) = (&sa.nominal, &sb.nominal);
    [
        (na.position - nb.position).amax(),
        (na.velocity - nb.velocity).amax(),
        (na.attitude.coords - nb.attitude.coords).amax(),
        (na.gyro_bias - nb.gyro_bias).amax(),
        (na.accel_bias - nb.accel_bias).amax(),
        (sa.covariance - sb.covariance).amax(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn one_delayed_sample_gives_the_on_time_state_once_it_arrives() {
    // One sample, taken at step 500, delivered 37 steps late.
    let all = readings(800, 500, 500);
    let mut on_time = all.clone();
    for (k, r) in on_time.iter_mut().enumerate() {
        if k != 500 {
            *r = without(r, is_pose);
        }
    }
    let late = delayed(&on_time, 37);
    let none: Vec<Readings> = on_time.iter().map(|r| without(r, is_pose)).collect();
    let (mut a, mut b, mut c) = (estimator(), estimator(), estimator());
    let mut worst_after: f64 = 0.0;
    for k in 0..800 {
        a.update(&on_time[k]);
        b.update(&late[k]);
        c.update(&none[k]);
        if k < 537 {
            // Before it arrives the late filter has not used it.
            assert_eq!(difference(&b, &c), 0.0, "step {k}");
        } else {
            worst_after = worst_after.max(difference(&a, &b));
            // And it mattered: the filter without it differs.
            assert!(difference(&b, &c) > 1e-6, "step {k}");
        }
    }
    println!("largest on-time vs delayed difference after arrival: {worst_after:.3e}");
    assert!(worst_after < 1e-12, "{worst_after:.3e}");
    assert_eq!(b.innovations().len(), 0);
    assert_eq!(b.poses_fused(), 1);
}

#[test]
fn a_stream_of_delayed_samples_gives_the_on_time_state_once_all_arrived() {
    // Samples every 10 steps until step 1500, each 35 steps late: several are in flight at
    // once, and each late one is fused before the ones already fused after it.
    let on_time = readings(2000, 10, 1500);
    let late = delayed(&on_time, 35);
    let (mut a, mut b) = (estimator(), estimator());
    let mut nis_a = Vec::new();
    let mut nis_b = Vec::new();
    for k in 0..2000 {
        a.update(&on_time[k]);
        b.update(&late[k]);
        nis_a.extend(a.innovations().iter().map(|i| (i.time, i.nis)));
        nis_b.extend(b.innovations().iter().map(|i| (i.time, i.nis)));
    }
    let d = difference(&a, &b);
    println!("on-time vs delayed difference at the end: {d:.3e}");
    assert!(d < 1e-12, "{d:.3e}");
    assert_eq!(a.poses_fused(), b.poses_fused());
    // The samples are stamped the same; the late filter fused each one first against a
    // prior that lacked none of the earlier samples, so the NIS agree too.
    assert_eq!(nis_a.len(), nis_b.len());
    for ((ta, na), (tb, nb)) in nis_a.iter().zip(&nis_b) {
        assert_eq!(ta, tb);
        assert!((na - nb).abs() < 1e-9 * na.max(1.0), "{ta}: {na} vs {nb}");
    }
}

#[test]
fn a_sample_older_than_the_horizon_is_dropped() {
    let on_time = readings(1000, 400, 400);
    let horizon_steps = (EstimatorConfig::default().horizon / DT).round() as usize;
    let late = delayed(&on_time, horizon_steps + 5);
    let none: Vec<Readings> = on_time.iter().map(|r| without(r, is_pose)).collect();
    let (mut b, mut c) = (estimator(), estimator());
    for k in 0..1000 {
        b.update(&late[k]);
        c.update(&none[k]);
    }
    // Samples at steps 0 and 400 both arrive later than the horizon allows.
    assert_eq!((b.poses_fused(), b.poses_dropped()), (0, 2));
    assert_eq!(difference(&b, &c), 0.0);
}
