//! The onboard sensors ([`uam_model::onboard`]) against independent facts: the IMU's Allan
//! variance of a static record is the configured `N^2 / tau + K^2 tau / 3`; a Gauss-Markov
//! bias settles at `K^2 tau_c / 2`; a pose source takes its samples where `floor(t * rate)`
//! increments and delivers them exactly `latency` later; encoder readings are multiples of the
//! resolution within half a step of the truth; the dropout fraction lies in its binomial
//! band; equal seeds give equal readings; ideal sensors read the truth exactly.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use uam_model::Vector8;
use uam_model::math::{euler_rates_to_body, rotation_zyx};
use uam_model::onboard::{
    EncoderConfig, GnssConfig, Imu, ImuConfig, MocapConfig, OnboardSensors, SensorsConfig,
};
use uam_model::readings::{PoseSourceKind, Readings};
use uam_model::rng::Rng;
use uam_model::sensors::TrueState;

const DT: f64 = 1e-3;
const G: f64 = 9.81;

/// A moving state at period `k`: every coordinate and rate a distinct function of time.
fn moving(k: usize) -> (TrueState, Matrix3<f64>, Vector3<f64>) {
    let t = k as f64 * DT;
    let q = Vector8::from_column_slice(&[
        t,
        -0.5 * t,
        1.0 + 0.1 * t,
        0.3 * t.sin(),
        0.1 * t.cos(),
        -0.05 * t,
        0.2 * t,
        -0.3 * t.sin(),
    ]);
    let qd = Vector8::from_column_slice(&[
        1.0,
        -0.5,
        0.1,
        0.3 * t.cos(),
        -0.1 * t.sin(),
        -0.05,
        0.2,
        -0.3 * t.cos(),
    ]);
    let truth = TrueState {
        time: t,
        q,
        qd,
        acceleration: Vector3::new(0.2 * t.sin(), 0.0, -0.1),
    };
    let r = rotation_zyx(q[3], q[4], q[5]);
    let w = euler_rates_to_body(q[4], q[5]) * Vector3::new(qd[3], qd[4], qd[5]);
    (truth, r, w)
}

fn record(config: &SensorsConfig, seed: u64, periods: usize) -> Vec<Readings> {
    let mut s = OnboardSensors::new(config, G, DT, seed).unwrap();
    (0..periods)
        .map(|k| {
            let (t, r, w) = moving(k);
            s.read(&t, &r, &w)
        })
        .collect()
}

/// Non-overlapping Allan variance of `x` (one sample per `DT`) at cluster length `m` samples.
fn allan_variance(x: &[f64], m: usize) -> f64 {
    let means: Vec<f64> = x
        .chunks_exact(m)
        .map(|c| c.iter().sum::<f64>() / m as f64)
        .collect();
    let d: Vec<f64> = means.windows(2).map(|w| (w[1] - w[0]).powi(2)).collect();
    d.iter().sum::<f64>() / (2.0 * d.len() as f64)
}

#[test]
fn the_imu_allan_variance_is_the_configured_noise_density_and_bias_walk() {
    // The ADIS16448 noise densities with walks large enough that a 2000 s record shows them
    // (with RotorS's walks the crossover lies near 15 s for the gyro).
    let config = ImuConfig {
        gyro_random_walk: 1e-2,
        gyro_bias_correlation_time: None,
        accel_random_walk: 5e-2,
        accel_bias_correlation_time: None,
        ..ImuConfig::default()
    };
    let mut imu = Imu::new(&config, DT, Rng::new(11));
    let n = 2_000_000;
    let mut gyro = (0..3)
        .map(|_| Vec::with_capacity(n))
        .collect::<Vec<Vec<f64>>>();
    let mut accel = (0..3)
        .map(|_| Vec::with_capacity(n))
        .collect::<Vec<Vec<f64>>>();
    let still = Vector3::zeros();
    let level = Vector3::new(0.0, 0.0, G);
    for k in 0..n {
        let s = imu.read(k as f64 * DT, &still, &level);
        for i in 0..3 {
            gyro[i].push(s.gyro[i]);
            accel[i].push(s.accel[i]);
        }
    }
    for (name, axes, density, walk) in [
        (
            "gyro",
            &gyro,
            config.gyro_noise_density,
            config.gyro_random_walk,
        ),
        (
            "accel",
            &accel,
            config.accel_noise_density,
            config.accel_random_walk,
        ),
    ] {
        // tau = 10 ms: white noise dominates; tau = 5 s: the bias walk dominates.
        for m in [10usize, 5000] {
            let tau = m as f64 * DT;
            let expected = density.powi(2) / tau + walk.powi(2) * tau / 3.0;
            let measured = (0..3).map(|i| allan_variance(&axes[i], m)).sum::<f64>() / 3.0;
            let ratio = (measured / expected).sqrt();
            eprintln!("{name}: Allan deviation at tau = {tau} s: {ratio:.4} x configured");
            assert!(
                (ratio - 1.0).abs() < 0.10,
                "{name}: Allan deviation at tau = {tau} s is {} x the configured one",
                ratio
            );
        }
    }
}

#[test]
fn a_gauss_markov_bias_settles_at_its_stationary_variance() {
    // Var(b) = K^2 tau_c / 2 for b' = -b / tau_c + K w.
    let (walk, tau_c) = (0.1, 1.0);
    let config = ImuConfig {
        gyro_random_walk: walk,
        gyro_bias_correlation_time: Some(tau_c),
        ..ImuConfig::IDEAL
    };
    let mut imu = Imu::new(&config, DT, Rng::new(5));
    let mut b = Vec::new();
    for k in 0..2_000_000 {
        imu.read(k as f64 * DT, &Vector3::zeros(), &Vector3::zeros());
        if k % 100 == 0 {
            b.push(imu.gyro_bias());
        }
    }
    let var = (0..3)
        .map(|i| b.iter().map(|v| v[i] * v[i]).sum::<f64>() / b.len() as f64)
        .sum::<f64>()
        / 3.0;
    let ratio = (var / (walk * walk * tau_c / 2.0)).sqrt();
    eprintln!("Gauss-Markov bias std: {ratio:.4} x stationary");
    assert!(
        (ratio - 1.0).abs() < 0.10,
        "bias std is {ratio} x the stationary one"
    );
}

#[test]
fn turn_on_biases_have_the_configured_spread() {
    let config = ImuConfig {
        gyro_turn_on_bias_std: 0.01,
        accel_turn_on_bias_std: 0.2,
        ..ImuConfig::IDEAL
    };
    let (mut g2, mut a2, n) = (0.0, 0.0, 2000);
    for seed in 0..n {
        let imu = Imu::new(&config, DT, Rng::new(seed));
        g2 += imu.gyro_bias().norm_squared() / 3.0;
        a2 += imu.accel_bias().norm_squared() / 3.0;
    }
    // 6000 draws each: the sample std is within 3 % of the true one at > 99.9 %.
    let g = (g2 / n as f64).sqrt() / 0.01;
    let a = (a2 / n as f64).sqrt() / 0.2;
    assert!((g - 1.0).abs() < 0.03 && (a - 1.0).abs() < 0.03, "{g} {a}");
}

#[test]
fn mocap_takes_samples_where_floor_t_rate_increments_and_delivers_them_after_the_latency() {
    let config = SensorsConfig {
        imu: ImuConfig::IDEAL,
        mocap: Some(MocapConfig {
            rate: 120.0,
            latency: 0.01,
            position_std: 0.0,
            attitude_std: 0.0,
            dropout: 0.0,
        }),
        ..SensorsConfig::default()
    };
    let periods = 10_000;
    let readings = record(&config, 1, periods);
    let arrivals: Vec<(usize, f64, f64, Vector3<f64>)> = readings
        .iter()
        .enumerate()
        .filter_map(|(k, r)| r.pose().map(|p| (k, p.time, p.arrival, p.position)))
        .collect();
    // Sample n is taken in period ceil(n * 1000 / 120) and arrives 10 periods later; the last
    // that arrives before period 10 000 is the one taken at or before period 9989.
    let taken_in = |n: usize| (n * 1000).div_ceil(120);
    let expected: Vec<usize> = (0..)
        .map(taken_in)
        .take_while(|&k| k + 10 < periods)
        .collect();
    assert_eq!(arrivals.len(), expected.len());
    assert_eq!(arrivals.len(), 1199);
    for ((k, time, arrival, position), k_taken) in arrivals.into_iter().zip(expected) {
        assert_eq!(k, k_taken + 10);
        assert_eq!(time, k_taken as f64 * DT);
        assert_eq!(arrival, k as f64 * DT);
        // What it reads is the truth when it was taken, not when it arrived.
        assert_eq!(
            position,
            moving(k_taken).0.q.fixed_rows::<3>(0).into_owned()
        );
    }
}

#[test]
fn encoder_readings_are_multiples_of_the_resolution_within_half_a_step() {
    let res = 0.01;
    let config = SensorsConfig {
        encoders: EncoderConfig {
            resolution: res,
            rate: Some(250.0),
            latency: 0.002,
        },
        ..SensorsConfig::default()
    };
    let readings = record(&config, 3, 4000);
    let mut count = 0;
    for (k, r) in readings.iter().enumerate() {
        let Some(e) = r.encoders().copied() else {
            continue;
        };
        count += 1;
        let k_taken = (e.time / DT).round() as usize;
        assert_eq!(k - k_taken, 2, "latency 2 ms = 2 periods");
        let truth = moving(k_taken).0.q;
        for (j, a) in e.angles.iter().enumerate() {
            let steps = a / res;
            assert!(
                (steps - steps.round()).abs() < 1e-9,
                "{a} is not a multiple of {res}"
            );
            assert!((a - truth[6 + j]).abs() <= res / 2.0 + 1e-12);
        }
    }
    // 250 Hz over 4 s: samples in periods 0, 4, ..., 3996; the last arrives in period 3998.
    assert_eq!(count, 1000);
}

#[test]
fn the_dropout_fraction_lies_in_its_binomial_band() {
    let p = 0.2;
    let config = SensorsConfig {
        mocap: Some(MocapConfig {
            dropout: p,
            ..MocapConfig::default()
        }),
        ..SensorsConfig::default()
    };
    let mut s = OnboardSensors::new(&config, G, DT, 9).unwrap();
    let mut delivered = 0u64;
    for k in 0..100_000 {
        let (t, r, w) = moving(k);
        delivered += u64::from(s.read(&t, &r, &w).pose().is_some());
    }
    let source = s.pose_source().unwrap();
    let (n, dropped) = (source.taken() as f64, source.dropped() as f64);
    assert_eq!(n, 12_000.0);
    // Two-sided 99.9 % band: n p +- 3.29 sqrt(n p (1 - p)).
    let half = 3.29 * (n * p * (1.0 - p)).sqrt();
    eprintln!("dropped {dropped} of {n} (band {} +- {half:.1})", n * p);
    assert!((dropped - n * p).abs() < half, "dropped {dropped} of {n}");
    // The rest arrive, except those still on the delay line at the end (10 ms = 1 or 2).
    let in_flight = source.taken() - source.dropped() - delivered;
    assert!(in_flight <= 2, "{in_flight} in flight");
}

#[test]
fn gnss_reads_position_only_with_its_horizontal_and_vertical_spread() {
    let config = SensorsConfig {
        gnss: Some(GnssConfig::default()),
        ..SensorsConfig::default()
    };
    let readings = record(&config, 4, 400_000);
    let mut err = Vec::new();
    for r in &readings {
        if let Some(p) = r.pose().copied() {
            assert_eq!(p.source, PoseSourceKind::Gnss);
            assert!(p.attitude.is_none());
            let k_taken = (p.time / DT).round() as usize;
            err.push(p.position - moving(k_taken).0.q.fixed_rows::<3>(0));
        }
    }
    assert_eq!(err.len(), 3999);
    let std = |i: usize| (err.iter().map(|e| e[i] * e[i]).sum::<f64>() / err.len() as f64).sqrt();
    // ~4000 draws: the sample std is within 5 % of the true one at > 99.9 %.
    let c = GnssConfig::default();
    for (i, want) in [
        (0, c.horizontal_std),
        (1, c.horizontal_std),
        (2, c.vertical_std),
    ] {
        assert!(
            (std(i) / want - 1.0).abs() < 0.05,
            "axis {i}: {} vs {want}",
            std(i)
        );
    }
}

#[test]
fn equal_seeds_give_equal_readings_and_other_seeds_other_readings() {
    let config = SensorsConfig {
        mocap: Some(MocapConfig::default()),
        ..SensorsConfig::default()
    };
    let a = record(&config, 42, 2000);
    let b = record(&config, 42, 2000);
    let c = record(&config, 43, 2000);
    assert_eq!(a, b);
    assert_ne!(a[100].imu, c[100].imu);
}

#[test]
fn ideal_sensors_without_latency_read_the_truth_exactly() {
    let config = SensorsConfig {
        imu: ImuConfig::IDEAL,
        mocap: Some(MocapConfig {
            rate: 1000.0,
            latency: 0.0,
            position_std: 0.0,
            attitude_std: 0.0,
            dropout: 0.0,
        }),
        gnss: None,
        encoders: EncoderConfig {
            resolution: 0.0,
            rate: None,
            latency: 0.0,
        },
        magnetometer: None,
        barometer: None,
    };
    let readings = record(&config, 7, 500);
    for (k, r) in readings.iter().enumerate() {
        let (t, rot, w) = moving(k);
        assert_eq!(r.time, t.time);
        assert_eq!(r.imu.gyro, w);
        assert_eq!(
            r.imu.accel,
            rot.transpose() * (t.acceleration + Vector3::new(0.0, 0.0, G))
        );
        let p = r.pose().expect("a sample every period");
        assert_eq!((p.time, p.arrival), (t.time, t.time));
        assert_eq!(p.position, t.q.fixed_rows::<3>(0).into_owned());
        let q = p.attitude.unwrap();
        assert_eq!(
            q,
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot))
        );
        assert!((q.to_rotation_matrix().matrix() - rot).norm() < 1e-14);
        let e = r.encoders().expect("every period");
        assert_eq!(e.angles, nalgebra::Vector2::new(t.q[6], t.q[7]));
    }
}

#[test]
fn bad_sensor_settings_are_refused_naming_the_field() {
    let name = |c: SensorsConfig| match c.validate(10.0, DT) {
        Err(uam_model::ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    let mocap = |m: MocapConfig| SensorsConfig {
        mocap: Some(m),
        ..SensorsConfig::default()
    };
    let base = MocapConfig::default();
    assert_eq!(
        name(mocap(MocapConfig { rate: -1.0, ..base })),
        "sensors.mocap.rate"
    );
    assert_eq!(
        name(mocap(MocapConfig {
            rate: 2000.0,
            ..base
        })),
        "sensors.mocap.rate"
    );
    assert_eq!(
        name(mocap(MocapConfig {
            latency: 10.0,
            ..base
        })),
        "sensors.mocap.latency"
    );
    assert_eq!(
        name(mocap(MocapConfig {
            dropout: 1.0,
            ..base
        })),
        "sensors.mocap.dropout"
    );
    assert_eq!(
        name(mocap(MocapConfig {
            position_std: f64::NAN,
            ..base
        })),
        "sensors.mocap.position_std"
    );
    let imu = SensorsConfig {
        imu: ImuConfig {
            gyro_noise_density: f64::NAN,
            ..ImuConfig::default()
        },
        ..SensorsConfig::default()
    };
    assert_eq!(name(imu), "sensors.imu.gyro_noise_density");
    let both = SensorsConfig {
        mocap: Some(base),
        gnss: Some(GnssConfig::default()),
        ..SensorsConfig::default()
    };
    // Any mix of pose sources is valid (the estimator fuses both); mocap is a heading source.
    assert!(both.validate(10.0, DT).is_ok());
    assert!(both.validate_heading().is_ok());
    let gnss_only = SensorsConfig {
        mocap: None,
        ..both
    };
    assert!(matches!(
        gnss_only.validate_heading(),
        Err(uam_model::ModelError::InvalidParameter { name, .. }) if name == "sensors.gnss"
    ));
    let enc = SensorsConfig {
        encoders: EncoderConfig {
            resolution: -1.0,
            ..EncoderConfig::default()
        },
        ..SensorsConfig::default()
    };
    assert_eq!(name(enc), "sensors.encoders.resolution");
    assert!(SensorsConfig::default().validate(10.0, DT).is_ok());
}
