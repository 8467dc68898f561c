//! The outdoor sensors read what they are configured to: over a long static hold the
//! magnetometer's samples have the configured noise about `S R^T m_w + b`, the barometer's
//! successive differences the variance its noise and bias walk give, GNSS its velocity noise;
//! each samples at its own rate; a zero field and a negative rate are refused, naming the key.

use nalgebra::{Matrix3, Rotation3, Vector3};
use uam_model::onboard::{
    Barometer, BarometerConfig, GnssConfig, Magnetometer, MagnetometerConfig, PoseSource,
};
use uam_model::rng::Rng;

const DT: f64 = 1e-3;

/// The sample mean and std of `xs`.
fn mean_std(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

#[test]
fn a_static_magnetometer_reads_the_rotated_field_with_its_noise_bias_and_soft_iron() {
    let config = MagnetometerConfig {
        hard_iron: [3.0, -2.0, 1.0],
        soft_iron: [[1.05, 0.02, 0.0], [0.02, 0.97, 0.0], [0.0, 0.0, 1.0]],
        ..MagnetometerConfig::default()
    };
    let mut m = Magnetometer::new(&config, Rng::stream(9, 1));
    let r = Rotation3::from_euler_angles(0.1, -0.2, 1.3).into_inner();
    let expected = config.soft_iron_matrix() * (r.transpose() * Vector3::from(config.field))
        + Vector3::from(config.hard_iron);
    let steps = 250_000; // 250 s at 80 Hz: 20,000 samples
    let mut axes = [Vec::new(), Vec::new(), Vec::new()];
    for k in 0..steps {
        if let Some(s) = m.read(k as f64 * DT, &r) {
            for (i, a) in axes.iter_mut().enumerate() {
                a.push(s.field[i]);
            }
        }
    }
    assert_eq!(axes[0].len(), 20_000, "80 Hz over 250 s");
    for (i, a) in axes.iter().enumerate() {
        let (mean, std) = mean_std(a);
        let n = a.len() as f64;
        // The mean within 4 standard errors, the std within 4 % (its standard error is
        // std / sqrt(2 n), 0.5 % here).
        assert!(
            (mean - expected[i]).abs() < 4.0 * config.noise_std / n.sqrt(),
            "axis {i}: mean {mean} vs {}",
            expected[i]
        );
        assert!(
            (std / config.noise_std - 1.0).abs() < 0.04,
            "axis {i}: std {std} vs {}",
            config.noise_std
        );
    }
}

#[test]
fn a_static_barometer_has_its_noise_and_bias_walk() {
    let config = BarometerConfig::default();
    let mut b = Barometer::new(&config, Rng::stream(4, 2));
    let height = 2.0;
    let mut h = Vec::new();
    for k in 0..400_000 {
        if let Some(s) = b.read(k as f64 * DT, height) {
            h.push(s.height);
        }
    }
    assert_eq!(h.len(), 20_000, "50 Hz over 400 s");
    // h_k - h_{k-1} = n_k - n_{k-1} + w_k: variance 2 sigma^2 + walk^2 / rate.
    let d: Vec<f64> = h.windows(2).map(|w| w[1] - w[0]).collect();
    let (mean, std) = mean_std(&d);
    let expected = (2.0 * config.noise_std.powi(2) + config.bias_walk.powi(2) / config.rate).sqrt();
    assert!(
        mean.abs() < 4.0 * expected / (d.len() as f64).sqrt(),
        "{mean}"
    );
    assert!((std / expected - 1.0).abs() < 0.04, "{std} vs {expected}");
    // The height less the (known) bias is the true height with the white noise.
    let last = *h.last().unwrap();
    assert!((last - height - b.bias()).abs() < 5.0 * config.noise_std);
}

#[test]
fn the_ground_effect_error_applies_below_its_height_only() {
    let config = BarometerConfig {
        noise_std: 0.0,
        bias_std: 0.0,
        bias_walk: 0.0,
        ground_effect_error: -0.7,
        ground_effect_height: 0.5,
        latency: 0.0,
        ..BarometerConfig::default()
    };
    let mut b = Barometer::new(&config, Rng::new(1));
    let low = b.read(0.0, 0.3).unwrap().height;
    let high = b.read(0.02, 1.2).unwrap().height;
    assert!((low - (0.3 - 0.7)).abs() < 1e-12, "{low}");
    assert!((high - 1.2).abs() < 1e-12, "{high}");
}

#[test]
fn gnss_reads_velocity_with_its_noise_when_configured() {
    let config = GnssConfig {
        velocity_std: Some(0.05),
        latency: 0.0,
        ..GnssConfig::default()
    };
    let mut g = PoseSource::gnss(&config, Rng::new(3));
    let v = Vector3::new(1.0, -0.5, 0.2);
    let mut xs = Vec::new();
    for k in 0..300_000 {
        let t = k as f64 * DT;
        if let Some(s) = g.read(t, &Vector3::zeros(), &v, &Matrix3::identity()) {
            let sv = s.velocity.expect("velocity configured");
            assert_eq!(s.velocity_std, Vector3::repeat(0.05));
            xs.push(sv.x - v.x);
        }
    }
    let (mean, std) = mean_std(&xs);
    assert_eq!(xs.len(), 3000);
    assert!(mean.abs() < 4.0 * 0.05 / (xs.len() as f64).sqrt(), "{mean}");
    assert!((std / 0.05 - 1.0).abs() < 0.1, "{std}");
    // Without the key, no velocity is read.
    let mut g = PoseSource::gnss(&GnssConfig::default(), Rng::new(3));
    let s = g
        .read(0.0, &Vector3::zeros(), &v, &Matrix3::identity())
        .or_else(|| g.read(0.2, &Vector3::zeros(), &v, &Matrix3::identity()))
        .unwrap();
    assert_eq!(s.velocity, None);
}

#[test]
fn a_zero_field_and_a_negative_rate_are_refused_by_name() {
    let zero = MagnetometerConfig {
        field: [0.0; 3],
        ..MagnetometerConfig::default()
    };
    let e = zero.validate(10.0, DT).unwrap_err().to_string();
    assert!(e.contains("sensors.magnetometer.field"), "{e}");
    let negative = BarometerConfig {
        rate: -5.0,
        ..BarometerConfig::default()
    };
    let e = negative.validate(10.0, DT).unwrap_err().to_string();
    assert!(e.contains("sensors.barometer.rate"), "{e}");
    assert!(MagnetometerConfig::default().validate(10.0, DT).is_ok());
    assert!(BarometerConfig::default().validate(10.0, DT).is_ok());
}

/// Every fix carries the receiver's quality fields as configured (mocap's samples none);
/// out-of-range values are refused by name.
#[test]
fn gnss_fixes_carry_their_quality_fields() {
    use uam_model::readings::GnssFix;
    let config = GnssConfig {
        fix: GnssFix::RtkFixed,
        satellites: 23,
        pdop: 1.4,
        velocity_std: Some(0.02),
        horizontal_std: 0.02,
        vertical_std: 0.04,
        latency: 0.0,
        ..GnssConfig::default()
    };
    let mut g = PoseSource::gnss(&config, Rng::new(5));
    let s = g
        .read(
            0.0,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Matrix3::identity(),
        )
        .expect("a fix at t = 0");
    let q = s.quality.expect("a GNSS fix has quality fields");
    assert_eq!((q.fix, q.satellites, q.pdop), (GnssFix::RtkFixed, 23, 1.4));
    // Mocap has none.
    let mut m = PoseSource::mocap(&uam_model::onboard::MocapConfig::default(), Rng::new(5));
    let s = m
        .read(
            0.0,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Matrix3::identity(),
        )
        .or_else(|| {
            m.read(
                0.02,
                &Vector3::zeros(),
                &Vector3::zeros(),
                &Matrix3::identity(),
            )
        })
        .expect("a mocap sample");
    assert_eq!(s.quality, None);
    for (bad, field) in [
        (
            GnssConfig {
                satellites: 65,
                ..GnssConfig::default()
            },
            "sensors.gnss.satellites",
        ),
        (
            GnssConfig {
                pdop: 0.0,
                ..GnssConfig::default()
            },
            "sensors.gnss.pdop",
        ),
        (
            GnssConfig {
                pdop: f64::NAN,
                ..GnssConfig::default()
            },
            "sensors.gnss.pdop",
        ),
    ] {
        let e = bad.validate(10.0, DT).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}
