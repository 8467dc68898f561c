//! Outdoors: the filter fusing GNSS (position and velocity, 10 Hz, 100 ms late), the
//! magnetometer and the barometer (uam-model's own sensors, on the swaying hover's truth)
//! is consistent, observes yaw through the magnetometer, and fuses a late magnetometer or
//! barometer sample as if it had come on time.
//!
//! Independent facts: the run-averaged NEES (position+velocity, 6 dof; attitude, 3 dof) and
//! the mean NIS of each kind of update lie in their chi-square 95 % bands (statrs's inverse
//! CDF, as `consistency.rs`); without a magnetometer the yaw's std stays near its initial
//! value (nothing else observes it in a hover), so the shrink is the magnetometer's doing.

mod common;

use common::{G, PoseSchedule, SensorNoise, Sensors, Sway, Trajectory, chi_square_band};
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector2, Vector3, Vector6};
use uam_estimate::{EstimatorConfig, InitialState, OnboardEstimator};
use uam_model::onboard::{
    Barometer, BarometerConfig, GnssConfig, Magnetometer, MagnetometerConfig, OnboardSensor,
    PoseSource, Truth,
};
use uam_model::readings::{PoseSourceKind, Readings, Sample, StateEstimator};
use uam_model::rng::Rng;

const DT: f64 = 1e-3;
/// GNSS's velocity noise (m/s).
const GNSS_VELOCITY_STD: f64 = 0.05;

/// GNSS at 10 Hz, 100 ms late, 0.5 m per axis.
fn gnss() -> PoseSchedule {
    PoseSchedule {
        every: 100,
        latency: 100,
        with_attitude: false,
        declared_position_std: 0.5,
        declared_attitude_std: 0.0,
    }
}

/// The filter's default IMU noise and initial bias stds as the simulated sensors' truth.
fn imu_noise(position_std: f64) -> SensorNoise {
    let c = EstimatorConfig::default();
    SensorNoise {
        gyro_noise_density: c.imu.gyro_noise_density,
        gyro_bias_walk: c.imu.gyro_bias_walk,
        accel_noise_density: c.imu.accel_noise_density,
        accel_bias_walk: c.imu.accel_bias_walk,
        gyro_bias_std: c.initial_std.gyro_bias,
        accel_bias_std: c.initial_std.accel_bias,
        position_std,
        attitude_std: 0.0,
    }
}

/// The outdoor sensors: the test's IMU and GNSS position, GNSS velocity added to each GNSS
/// sample (the truth at its time plus noise), and uam-model's magnetometer and barometer.
struct Outdoor<'a> {
    trajectory: &'a Sway,
    sensors: Sensors<'a, Sway>,
    magnetometer: Option<Magnetometer>,
    barometer: Option<Barometer>,
    rng: Rng,
}

impl<'a> Outdoor<'a> {
    fn new(trajectory: &'a Sway, seed: u64, with_magnetometer: bool) -> Self {
        let sensors = Sensors::new(trajectory, DT, imu_noise(0.5), gnss(), seed);
        Self {
            trajectory,
            sensors,
            magnetometer: with_magnetometer
                .then(|| Magnetometer::new(&MagnetometerConfig::default(), Rng::stream(seed, 11))),
            barometer: Some(Barometer::new(
                &BarometerConfig::default(),
                Rng::stream(seed, 12),
            )),
            rng: Rng::stream(seed, 13),
        }
    }

    fn readings(&mut self, k: usize) -> Readings {
        let mut r = self.sensors.readings(k);
        for s in r.samples.iter_mut() {
            if let Sample::Pose(p) = s {
                let v = self.trajectory.at(p.time).velocity;
                let rng = &mut self.rng;
                p.velocity = Some(v + Vector3::from_fn(|_, _| rng.normal(0.0, GNSS_VELOCITY_STD)));
                p.velocity_std = Vector3::repeat(GNSS_VELOCITY_STD);
            }
        }
        // The magnetometer and the barometer through the sensor trait, as the sense stage
        // reads them.
        let at = self.trajectory.at(r.time);
        let truth = Truth {
            time: r.time,
            position: at.position,
            velocity: at.velocity,
            rotation: at.attitude.to_rotation_matrix().into_inner(),
            omega_b: at.gyro,
            specific_force: at.specific_force,
            joints: Vector2::zeros(),
        };
        if let Some(m) = &mut self.magnetometer {
            m.sample(&truth, &mut r);
        }
        if let Some(b) = &mut self.barometer {
            b.sample(&truth, &mut r);
        }
        r
    }
}

/// The initial state drawn from the filter's initial covariance about the truth.
fn initial(trajectory: &Sway, config: &EstimatorConfig, seed: u64) -> InitialState {
    let mut rng = Rng::stream(seed, 7);
    let mut draw = |std: f64| Vector3::from_fn(|_, _| rng.normal(0.0, std));
    let t0 = trajectory.at(0.0);
    let s = &config.initial_std;
    InitialState {
        time: 0.0,
        position: t0.position + draw(s.position),
        velocity: t0.velocity + draw(s.velocity),
        attitude: t0.attitude * UnitQuaternion::from_scaled_axis(draw(s.attitude)),
        joint_positions: Vector2::zeros(),
    }
}

/// The estimator's configuration for these runs: GNSS's accuracy as the initial position
/// std.
fn config() -> EstimatorConfig {
    let mut c = EstimatorConfig::default();
    c.initial_std.position = 0.5;
    c
}

/// 20 runs of 4 s: NEES and NIS of each update kind inside their 95 % bands.
#[test]
fn gnss_magnetometer_and_barometer_fuse_consistently() {
    const RUNS: usize = 20;
    const STEPS: usize = 4000;
    const CHECK_EVERY: usize = 250;
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.5));
    let config = config();
    let checkpoints = STEPS / CHECK_EVERY;
    let mut nees_pv = vec![0.0; checkpoints];
    let mut nees_att = vec![0.0; checkpoints];
    // NIS sums and counts by dimension: 1 barometer, 3 magnetometer, 6 GNSS.
    let mut nis = [(0.0, 0usize); 7];
    for run in 0..RUNS {
        let seed = 3000 + run as u64;
        let mut sensors = Outdoor::new(&trajectory, seed, true);
        let mut est =
            OnboardEstimator::new(&config, &initial(&trajectory, &config, seed), G).unwrap();
        for k in 0..STEPS {
            let r = sensors.readings(k);
            est.update(&r);
            for i in est.innovations() {
                nis[i.dim].0 += i.nis;
                nis[i.dim].1 += 1;
            }
            if (k + 1).is_multiple_of(CHECK_EVERY) {
                let e = est.estimate();
                let truth = trajectory.at(r.time);
                let dp = e.position - truth.position;
                let dv = e.velocity - truth.velocity;
                let x = Vector6::new(dp.x, dp.y, dp.z, dv.x, dv.y, dv.z);
                let p = Matrix6::from_fn(|i, j| e.pv_covariance[i][j]);
                let c = (k + 1) / CHECK_EVERY - 1;
                nees_pv[c] += x.dot(&(p.try_inverse().unwrap() * x));
                let dth = (e.attitude.inverse() * truth.attitude).scaled_axis();
                let pa: Matrix3<f64> = e.attitude_covariance;
                nees_att[c] += dth.dot(&(pa.try_inverse().unwrap() * dth));
            }
        }
        // The GNSS, magnetometer and barometer samples taken at the start time only: the
        // history fuses a sample after its anchor, the initial state.
        assert_eq!(est.poses_dropped(), 3, "run {run}");
    }
    for (name, sums, dof) in [("p+v", &nees_pv, 6), ("attitude", &nees_att, 3)] {
        let (lo, hi) = chi_square_band(RUNS, dof);
        let means: Vec<f64> = sums.iter().map(|s| s / RUNS as f64).collect();
        let inside = means.iter().filter(|m| (lo..=hi).contains(*m)).count();
        let mean_all = means.iter().sum::<f64>() / means.len() as f64;
        println!(
            "NEES {name}: band [{lo:.3}, {hi:.3}]; checkpoint means {means:.2?}; overall {mean_all:.3}; {inside}/{} inside",
            means.len()
        );
        // Checkpoints are correlated in time, so a few may miss: 80 %, as consistency.rs.
        assert!(
            inside * 10 >= means.len() * 8,
            "NEES {name}: {inside} inside"
        );
        // The run- and time-averaged NEES: its spread is below one checkpoint's, so the
        // checkpoint's band holds it with room.
        assert!(
            (lo..=hi).contains(&mean_all),
            "mean NEES {name} {mean_all:.3}"
        );
    }
    for (name, dim) in [("barometer", 1), ("magnetometer", 3), ("GNSS", 6)] {
        let (sum, count) = nis[dim];
        assert!(count > 0, "no {name} update");
        let (lo, hi) = chi_square_band(count, dim);
        let mean = sum / count as f64;
        println!("NIS {name}: mean {mean:.4} over {count} updates, band [{lo:.4}, {hi:.4}]");
        assert!((lo..=hi).contains(&mean), "NIS {name} {mean:.4}");
    }
}

/// The yaw's 3-sigma bound falls from 0.15 rad (the default initial attitude std, 0.05 rad)
/// below 0.1 rad within 1 s and below 0.07 rad (4 deg) within 5 s with the magnetometer;
/// without it the bound stays above 0.14 rad over the same 5 s (GNSS's position and velocity
/// hardly observe yaw in a hover). The field's 61 deg dip ties the yaw to the tilt, which the
/// accelerometer's bias leaves uncertain (about 0.02 rad), so the bound shrinks no faster.
#[test]
fn the_magnetometer_makes_yaw_observable() {
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.5));
    let config = config();
    // The yaw's 3-sigma bound (rad) after 1 s and after 5 s.
    let yaw_3sigma = |with_magnetometer: bool| {
        let mut sensors = Outdoor::new(&trajectory, 77, with_magnetometer);
        let mut est =
            OnboardEstimator::new(&config, &initial(&trajectory, &config, 77), G).unwrap();
        let mut at = [0.0; 2];
        for k in 0..5000 {
            est.update(&sensors.readings(k));
            // The attitude error is about the body axes; near hover body z is the yaw axis.
            match k + 1 {
                1000 => at[0] = 3.0 * est.estimate().attitude_std.z,
                5000 => at[1] = 3.0 * est.estimate().attitude_std.z,
                _ => {}
            }
        }
        at
    };
    let with = yaw_3sigma(true);
    let without = yaw_3sigma(false);
    println!(
        "yaw 3 sigma after 1 s and 5 s: {with:.4?} rad with the magnetometer, {without:.4?} without"
    );
    assert!(with[0] < 0.1 && with[1] < 0.07, "{with:?}");
    assert!(without[0] > 0.14 && without[1] > 0.14, "{without:?}");
}

/// The same samples delivered on time and 30 ms late give the same estimate once the late ones
/// have arrived: the magnetometer's and the barometer's (sensors read through the trait), and
/// then every aiding sample at once (GNSS position and velocity too), each replayed at its
/// time whatever its kind.
#[test]
fn a_late_sample_of_any_kind_is_fused_at_its_time() {
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.5));
    let config = config();
    let mut sensors = Outdoor::new(&trajectory, 5, true);
    let steps = 600;
    let on_time: Vec<Readings> = (0..steps).map(|k| sensors.readings(k)).collect();
    let latency = 30;
    let mag_or_baro = |s: &Sample| matches!(s, Sample::Magnetometer(_) | Sample::Barometer(_));
    let any = |_: &Sample| true;
    for (which, late_kinds) in [
        (&mag_or_baro as &dyn Fn(&Sample) -> bool, "mag+baro"),
        (&any, "all"),
    ] {
        let late = common::delayed(&on_time, latency, which);
        // Only the samples that arrive in both: cut the on-time stream's last `latency` steps.
        let mut a = OnboardEstimator::new(&config, &initial(&trajectory, &config, 5), G).unwrap();
        let mut b = a.clone();
        for (k, r) in on_time.iter().enumerate() {
            let r = if k + latency >= steps {
                common::without(r, which)
            } else {
                *r
            };
            a.update(&r);
        }
        let mut fused_late = 0;
        for r in &late {
            b.update(r);
            fused_late += b.innovations().len();
        }
        assert!(fused_late > 40, "{late_kinds}: {fused_late}");
        let (ea, eb) = (a.estimate(), b.estimate());
        let d = (ea.position - eb.position).norm()
            + (ea.velocity - eb.velocity).norm()
            + ea.attitude.angle_to(&eb.attitude);
        println!("{late_kinds} on time vs late: difference {d:.2e}");
        assert!(d < 1e-9, "{late_kinds}: {d:e}");
        let dp = (a.filter_state().covariance - b.filter_state().covariance).norm();
        assert!(dp < 1e-12, "{late_kinds}: {dp:e}");
        assert!(
            (a.filter_state().nominal.baro_bias - b.filter_state().nominal.baro_bias).abs() < 1e-12
        );
        // The late stream was late: it differs from the on-time one before the end.
        assert_ne!(late[steps / 2], on_time[steps / 2], "{late_kinds}");
    }
}

/// Mocap and GNSS together (any mix of pose sources): the estimator fuses the samples of
/// both, each at its time (mocap 5 ms late, GNSS 100 ms late, read through the sensor trait),
/// and the normalised innovations of each source have about their dimension's mean.
#[test]
fn mocap_and_gnss_together_fuse_both() {
    let trajectory = Sway::gentle(Vector3::new(0.0, 0.0, 1.5));
    let mut config = EstimatorConfig::default();
    config.initial_std.position = 0.05;
    let mocap = PoseSchedule {
        every: 10,
        latency: 5,
        with_attitude: true,
        declared_position_std: 0.005,
        declared_attitude_std: 0.01,
    };
    let mut noise = imu_noise(0.005);
    noise.attitude_std = 0.01;
    let mut sensors = Sensors::new(&trajectory, DT, noise, mocap, 21);
    let gnss = GnssConfig {
        horizontal_std: 0.5,
        vertical_std: 0.5,
        ..GnssConfig::default()
    };
    let mut receiver = PoseSource::gnss(&gnss, Rng::stream(21, 0x474E_5353));
    let mut est = OnboardEstimator::new(&config, &initial(&trajectory, &config, 21), G).unwrap();
    // NIS per source: dimension 6 is mocap (position and attitude), 3 GNSS (position only).
    let (mut nis6, mut nis3) = (Vec::new(), Vec::new());
    let (mut mocap_samples, mut gnss_samples) = (0, 0);
    for k in 0..5000 {
        let mut r = sensors.readings(k);
        let at = trajectory.at(r.time);
        let truth = Truth {
            time: r.time,
            position: at.position,
            velocity: at.velocity,
            rotation: at.attitude.to_rotation_matrix().into_inner(),
            omega_b: at.gyro,
            specific_force: at.specific_force,
            joints: Vector2::zeros(),
        };
        receiver.sample(&truth, &mut r);
        for p in r.poses() {
            match p.source {
                PoseSourceKind::Mocap => mocap_samples += 1,
                PoseSourceKind::Gnss => gnss_samples += 1,
            }
        }
        est.update(&r);
        for i in est.innovations() {
            match i.dim {
                6 => nis6.push(i.nis),
                3 => nis3.push(i.nis),
                d => panic!("an innovation of dimension {d}"),
            }
        }
    }
    assert!(
        mocap_samples > 400 && gnss_samples > 40,
        "{mocap_samples} {gnss_samples}"
    );
    // Every sample fused but those taken at the initial time (before the history's first IMU
    // interval: mocap's and GNSS's first), each with its innovation.
    assert_eq!(
        est.poses_fused() + est.poses_dropped(),
        mocap_samples + gnss_samples
    );
    assert!(est.poses_dropped() <= 2, "{}", est.poses_dropped());
    assert_eq!(nis6.len() + nis3.len(), est.poses_fused());
    assert!(nis6.len() + 1 >= mocap_samples && nis3.len() + 1 >= gnss_samples);
    let mean = |v: &[f64], dim: f64| v.iter().sum::<f64>() / (v.len() as f64 * dim);
    let (m6, m3) = (mean(&nis6, 6.0), mean(&nis3, 3.0));
    println!(
        "mean NIS per dof: mocap {m6:.3} ({} samples), GNSS {m3:.3} ({})",
        nis6.len(),
        nis3.len()
    );
    // Loose bands about 1 (the chi-square mean per degree of freedom).
    assert!(m6 > 0.5 && m6 < 2.0, "mocap {m6}");
    assert!(m3 > 0.4 && m3 < 2.5, "GNSS {m3}");
    assert!(est.estimate().valid);
}
