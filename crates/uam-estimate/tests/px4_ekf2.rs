//! PX4's EKF2 behind uam's estimator seam (feature `px4-ekf2`): it aligns on a static
//! pre-roll, and with near-perfect sensors its position is the truth's, for a motion-capture
//! and a GNSS pose source; with GNSS the pre-roll ends once GNSS is fused and the run's clock
//! follows it without a gap (GNSS fusion does not time out at the start). The truth is the closed form of the synthetic trajectories the
//! ESKF's tests use ([`common`]), independent of either filter.
#![cfg(feature = "px4-ekf2")]

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Sway, Trajectory, Truth};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use uam_estimate::px4::{Px4Ekf2, Px4Sensors};
use uam_estimate::{EstimatorConfig, EstimatorKind, InitialState};
use uam_model::onboard::MagnetometerConfig;
use uam_model::readings::{MagnetometerSample, PoseSourceKind, Sample, StateEstimator};

const DT: f64 = 1e-3;

/// A body at rest at `position` with attitude `attitude`: no rate, the specific force is
/// gravity's reaction.
struct Rest {
    position: Vector3<f64>,
    attitude: UnitQuaternion<f64>,
}

impl Trajectory for Rest {
    fn at(&self, _t: f64) -> Truth {
        Truth {
            position: self.position,
            velocity: Vector3::zeros(),
            attitude: self.attitude,
            gyro: Vector3::zeros(),
            specific_force: self.attitude.inverse() * Vector3::new(0.0, 0.0, G),
        }
    }
}

fn mocap(latency_steps: usize, std: f64) -> PoseSchedule {
    PoseSchedule {
        every: 8,
        latency: latency_steps,
        with_attitude: true,
        declared_position_std: std,
        declared_attitude_std: std,
    }
}

fn tiny(std: f64) -> SensorNoise {
    SensorNoise {
        position_std: std,
        attitude_std: std,
        ..SensorNoise::ZERO
    }
}

/// The reference field of the tests' magnetometer (uT, ENU): uam's default, 48.5 uT dipping
/// 61 deg, 13.7 deg east of north.
fn field() -> Vector3<f64> {
    MagnetometerConfig::default().field.into()
}

fn estimator(
    t0: &Truth,
    schedule: &PoseSchedule,
    pose: PoseSourceKind,
    in_air: bool,
    pre_roll: f64,
) -> Px4Ekf2 {
    let config = EstimatorConfig {
        kind: EstimatorKind::Px4Ekf2,
        ..EstimatorConfig::default()
    };
    let initial = InitialState {
        time: 0.0,
        position: t0.position,
        velocity: t0.velocity,
        attitude: t0.attitude,
        joint_positions: Vector2::zeros(),
    };
    let sensors = Px4Sensors {
        period: DT,
        max_latency: schedule.latency as f64 * DT,
        pose: Some(pose),
        gnss_velocity: false,
        magnetometer_field: (pose == PoseSourceKind::Gnss).then(field),
        position_std: Vector3::repeat(schedule.declared_position_std),
        attitude_std: Vector3::repeat(schedule.declared_attitude_std),
        velocity_std: Vector3::zeros(),
        gnss_quality: uam_estimate::px4::ekf2::DEFAULT_GNSS_QUALITY,
        barometer: false,
        barometer_std: None,
        // PX4's defaults (EKF2_GBIAS_INIT, EKF2_ABIAS_INIT).
        gyro_bias_std: 0.1,
        accel_bias_std: 0.2,
        in_air,
        pre_roll,
        gravity: G,
    };
    Px4Ekf2::new(&config, &initial, &sensors).expect("valid EKF2 set-up")
}

/// Runs `steps` periods; returns the time EKF2's attitude first became valid, the time the
/// estimate first became valid, and the largest position error (m) once valid.
fn run<T: Trajectory>(
    trajectory: &T,
    schedule: PoseSchedule,
    noise: SensorNoise,
    steps: usize,
    in_air: bool,
    pre_roll: f64,
) -> (Option<f64>, Option<f64>, f64) {
    let mut sensors = Sensors::new(trajectory, DT, noise, schedule, 7);
    let pose = if schedule.with_attitude {
        PoseSourceKind::Mocap
    } else {
        PoseSourceKind::Gnss
    };
    let mut est = estimator(&trajectory.at(0.0), &schedule, pose, in_air, pre_roll);
    let (mut att_from, mut valid_from, mut worst) = (None, None, 0.0f64);
    for k in 0..=steps {
        let mut r = sensors.readings(k);
        if pose == PoseSourceKind::Gnss && k % 12 == 0 {
            // An exact magnetometer (GNSS alone does not observe yaw).
            let truth = trajectory.at(r.time);
            let fitted = r.samples.push(Sample::Magnetometer(MagnetometerSample {
                time: r.time,
                arrival: r.time,
                field: truth.attitude.inverse() * field(),
                reference: field(),
                noise_std: 0.1,
            }));
            assert!(fitted, "the readings' list is full");
        }
        est.update(&r);
        if att_from.is_none() && est.flags().0 {
            att_from = Some(r.time);
        }
        let e = est.estimate();
        if e.valid {
            valid_from.get_or_insert(r.time);
            let truth = trajectory.at(r.time);
            worst = worst.max((e.position - truth.position).amax());
        }
    }
    (att_from, valid_from, worst)
}

#[test]
fn a_static_pre_roll_aligns_the_attitude() {
    let rest = Rest {
        position: Vector3::new(0.5, -1.0, 0.0),
        attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
    };
    let (att, valid, worst) = run(&rest, mocap(10, 1e-3), tiny(1e-4), 5000, false, 0.0);
    eprintln!(
        "static: attitude valid from {att:?} s, estimate valid from {valid:?} s, worst {worst} m"
    );
    let att = att.expect("attitude valid within 5 s");
    assert!(att <= 1.0, "attitude valid only at {att} s");
    let valid = valid.expect("estimate valid within 5 s");
    assert!(valid <= 1.0, "estimate valid only at {valid} s");
}

#[test]
fn with_near_perfect_mocap_the_position_is_the_truth() {
    let sway = Sway::gentle(Vector3::new(1.0, 2.0, 1.5));
    let (_, valid, worst) = run(&sway, mocap(10, 1e-3), tiny(1e-4), 10_000, true, 5.0);
    eprintln!("mocap: valid from {valid:?} s, worst {worst} m");
    assert!(valid.is_some());
    assert!(worst < 0.05, "worst position error {worst} m");
}

#[test]
fn with_near_perfect_gnss_the_position_is_the_truth() {
    let sway = Sway::gentle(Vector3::new(1.0, 2.0, 1.5));
    let schedule = PoseSchedule {
        every: 100,
        latency: 100,
        with_attitude: false,
        declared_position_std: 0.01,
        declared_attitude_std: 0.0,
    };
    let (_, valid, worst) = run(&sway, schedule, tiny(1e-3), 30_000, true, 30.0);
    eprintln!("gnss: valid from {valid:?} s, worst {worst} m");
    assert!(valid.is_some());
    assert!(worst < 0.2, "worst position error {worst} m");
}

/// PX4's `control_status` bit for GNSS position fusion (`GNSS_POS`, bit 2).
const GNSS_POS_BIT: u64 = 1 << 2;

#[test]
fn the_gnss_pre_roll_ends_with_gnss_fused_and_the_run_keeps_fusing_it() {
    let rest = Rest {
        position: Vector3::new(0.5, -1.0, 0.8),
        attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
    };
    let schedule = PoseSchedule {
        every: 100,
        latency: 100,
        with_attitude: false,
        declared_position_std: 0.5,
        declared_attitude_std: 0.0,
    };
    let mut est = estimator(&rest.at(0.0), &schedule, PoseSourceKind::Gnss, true, 30.0);
    // GNSS is fused after PX4's 10 s of passed checks; the pre-roll then runs one second
    // more and stops, well before its 30 s.
    let pre = est.pre_roll_time();
    assert!(
        est.control_status().bits() & GNSS_POS_BIT != 0,
        "GNSS not fused after the pre-roll"
    );
    assert!((10.0..25.0).contains(&pre), "pre-roll of {pre} s");
    // The run's clock follows the pre-roll's without a gap: GNSS fusion does not time out.
    let mut sensors = Sensors::new(&rest, DT, tiny(1e-3), schedule, 7);
    for k in 0..=3000 {
        let mut r = sensors.readings(k);
        if k % 12 == 0 {
            let fitted = r.samples.push(Sample::Magnetometer(MagnetometerSample {
                time: r.time,
                arrival: r.time,
                field: rest.attitude.inverse() * field(),
                reference: field(),
                noise_std: 0.1,
            }));
            assert!(fitted, "the readings' list is full");
        }
        est.update(&r);
        assert!(
            est.control_status().bits() & GNSS_POS_BIT != 0,
            "GNSS fusion stopped at t = {} s",
            r.time
        );
        assert!(est.estimate().valid, "invalid at t = {} s", r.time);
    }
}
