//! The encoder filter follows a ramp without lag in steady state: a constant-velocity model
//! has no steady-state error on a ramp, and readings are fused at the time they were taken,
//! so the encoder's latency costs no lag either. The readings are quantised to a 12-bit
//! encoder's step and delivered 2 ms late.

mod common;

use common::{G, encoder};
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use uam_estimate::{EstimatorConfig, InitialState, OnboardEstimator};
use uam_model::readings::{ImuSample, Readings, Sample, StateEstimator};

const DT: f64 = 1e-3;

fn ramp(t: f64) -> Vector2<f64> {
    Vector2::new(0.2 + 0.5 * t, -0.1 - 0.3 * t)
}

const RATE: [f64; 2] = [0.5, -0.3];

/// Runs `steps` periods with an encoder reading taken every `every` steps and delivered
/// `latency` steps later; returns the mean and the largest |error| of the angle and the rate
/// over the last second, and the rate error's RMS, per joint.
fn run(config: &EstimatorConfig, steps: usize, every: usize, latency: usize) -> [[f64; 4]; 2] {
    let resolution = std::f64::consts::TAU / 4096.0;
    let initial = InitialState {
        time: 0.0,
        position: Vector3::zeros(),
        velocity: Vector3::zeros(),
        attitude: UnitQuaternion::identity(),
        joint_positions: Vector2::zeros(),
    };
    let mut est = OnboardEstimator::new(config, &initial, G).unwrap();
    let mut sums = [[0.0; 4]; 2];
    let mut n = 0;
    for k in 0..steps {
        let t = k as f64 * DT;
        let encoders = (k >= latency && (k - latency).is_multiple_of(every)).then(|| {
            let taken = (k - latency) as f64 * DT;
            encoder(taken, t, ramp(taken), resolution)
        });
        let mut readings = Readings::new(
            t,
            ImuSample {
                time: t,
                gyro: Vector3::zeros(),
                accel: Vector3::new(0.0, 0.0, G),
            },
        );
        if let Some(e) = encoders {
            readings = readings.with(Sample::Encoders(e));
        }
        let m = est.update(&readings);
        if k + 1000 >= steps {
            n += 1;
            let truth = ramp(t);
            for j in 0..2 {
                let ea = m.joint_positions[j] - truth[j];
                let er = m.joint_velocities[j] - RATE[j];
                sums[j][0] += ea;
                sums[j][1] = f64::max(sums[j][1], ea.abs());
                sums[j][2] += er;
                sums[j][3] += er * er;
            }
        }
    }
    for s in &mut sums {
        s[0] /= n as f64;
        s[2] /= n as f64;
        s[3] = (s[3] / n as f64).sqrt();
    }
    sums
}

#[test]
fn the_encoder_filter_follows_a_ramp_without_lag() {
    let resolution = std::f64::consts::TAU / 4096.0;
    let config = EstimatorConfig::default();
    for (every, latency) in [(1, 2), (5, 2), (10, 20)] {
        let r = run(&config, 4000, every, latency);
        for j in 0..2 {
            let [mean_angle, max_angle, mean_rate, rms_rate] = r[j];
            println!(
                "joint {j}, reading every {every} ms, {latency} ms late: angle error mean \
                 {mean_angle:.2e} rad (max {max_angle:.2e}), rate error mean {mean_rate:.2e} \
                 rad/s (RMS {rms_rate:.2e}); resolution {resolution:.2e} rad"
            );
            // A lag of one period at these rates would be a mean angle error of 3e-4 to
            // 5e-4 rad (0.3 to 0.5 rad/s x 1 ms).
            assert!(
                mean_angle.abs() < 0.05 * resolution,
                "joint {j}: {mean_angle:.2e}"
            );
            if every == 1 {
                // Read every period, the error stays within one quantisation step.
                assert!(max_angle < resolution, "joint {j}: {max_angle:.2e}");
            }
            assert!(
                mean_rate.abs() < 0.01 * RATE[j].abs(),
                "joint {j}: {mean_rate:.2e}"
            );
        }
    }
}
