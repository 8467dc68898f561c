//! The wrist force sensor: the engine's contact force on the tool (the fingers and the palm;
//! N, world frame) with white Gaussian noise on each axis, sampled at its own rate on the
//! control grid and delivered after a latency ([`super::schedule`]); between samples the last
//! delivered reading is held (zero before the first). Its noise draws from its own seeded
//! stream, so adding it changes no other sensor's noise. Unlike the other onboard sensors it
//! runs with either sensing model: a force controller reads it (`Measurement::wrist_force`).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::bounds::MAX_FORCE_STD;
use super::schedule::{Schedule, validate_std, validate_timing};
use crate::error::ModelError;
use crate::rng::Rng;

/// The force sensor's stream tag ("WRIST").
pub const FORCE_STREAM: u64 = 0x57_5249_5354;

/// The wrist force sensor (the scene's `[force_sensor]`). Defaults: every control period, no
/// latency, 0.05 N noise per axis (a small six-axis load cell's resolution class).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceSensorConfig {
    /// Sample rate (Hz), at most the control rate; `None` samples every control period.
    pub rate: Option<f64>,
    /// Delay from taking a sample to its arrival (s).
    pub latency: f64,
    /// Standard deviation of the white noise on each axis (N, >= 0; 0 reads the truth).
    pub noise_std: f64,
}

impl Default for ForceSensorConfig {
    fn default() -> Self {
        Self {
            rate: None,
            latency: 0.0,
            noise_std: 0.05,
        }
    }
}

impl ForceSensorConfig {
    /// Checks every field against the run's `duration` and control period `control_dt` (s);
    /// the error names the field (`force_sensor.latency`).
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "force_sensor";
        validate_std(P, "noise_std", self.noise_std, MAX_FORCE_STD, "N")?;
        validate_timing(
            P,
            self.rate.unwrap_or(1.0 / control_dt),
            self.latency,
            duration,
            control_dt,
        )
    }
}

/// The wrist force sensor's state.
#[derive(Debug, Clone)]
pub struct ForceSensor {
    noise_std: f64,
    schedule: Schedule<Vector3<f64>>,
    rng: Rng,
    held: Vector3<f64>,
    samples: u64,
}

impl ForceSensor {
    /// The sensor with `config` (valid) on a control grid of period `control_dt` (s), its noise
    /// from `seed`'s [`FORCE_STREAM`].
    pub fn new(config: &ForceSensorConfig, control_dt: f64, seed: u64) -> Self {
        Self {
            noise_std: config.noise_std,
            schedule: Schedule::new(config.rate.unwrap_or(1.0 / control_dt), config.latency),
            rng: Rng::stream(seed, FORCE_STREAM),
            held: Vector3::zeros(),
            samples: 0,
        }
    }

    /// One control period at `time` (s) with the true contact force on the tool `force` (N,
    /// world): takes a noisy sample if one is due, and returns the latest reading delivered
    /// by now (held between arrivals; zero before the first arrival).
    pub fn read(&mut self, time: f64, force: &Vector3<f64>) -> Vector3<f64> {
        if self.schedule.due(time) {
            let noisy = if self.noise_std > 0.0 {
                force.map(|f| f + self.rng.normal(0.0, self.noise_std))
            } else {
                *force
            };
            self.schedule.push(time, noisy);
            self.samples += 1;
        }
        if let Some((_, f)) = self.schedule.arrived(time) {
            self.held = f;
        }
        self.held
    }

    /// Samples taken so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no noise the reading is the truth, delayed by exactly the latency in whole control
    /// periods (a ramp read back shifted by 3 periods).
    #[test]
    fn an_ideal_sensor_reads_the_truth_its_latency_late_in_whole_periods() {
        let dt = 1e-3;
        let c = ForceSensorConfig {
            rate: None,
            latency: 3e-3,
            noise_std: 0.0,
        };
        let mut s = ForceSensor::new(&c, dt, 1);
        for k in 0..50 {
            let t = k as f64 * dt;
            let truth = Vector3::new(k as f64, -2.0 * k as f64, 0.5);
            let r = s.read(t, &truth);
            if k < 3 {
                assert_eq!(r, Vector3::zeros(), "period {k}");
            } else {
                let j = (k - 3) as f64;
                assert_eq!(r, Vector3::new(j, -2.0 * j, 0.5), "period {k}");
            }
        }
        assert_eq!(s.samples(), 50);
    }

    /// The noise's sample mean and standard deviation match the configured ones (0 and
    /// `noise_std`) within their sampling error over 20,000 samples, on each axis; a reading
    /// is held between samples at a rate below the control rate.
    #[test]
    fn the_noise_has_the_configured_std_and_readings_are_held_between_samples() {
        let dt = 1e-3;
        let std = 0.2;
        let c = ForceSensorConfig {
            rate: Some(250.0),
            latency: 0.0,
            noise_std: std,
        };
        let mut s = ForceSensor::new(&c, dt, 7);
        let truth = Vector3::new(1.0, 2.0, 3.0);
        let n = 80_000;
        let mut sum = Vector3::zeros();
        let mut sq = Vector3::zeros();
        let mut last = Vector3::zeros();
        for k in 0..n {
            let r = s.read(k as f64 * dt, &truth);
            if k % 4 == 0 {
                let e = r - truth;
                sum += e;
                sq += e.component_mul(&e);
            } else {
                assert_eq!(r, last, "held between samples (period {k})");
            }
            last = r;
        }
        let m = (n / 4) as f64;
        assert_eq!(s.samples(), n as u64 / 4);
        for i in 0..3 {
            let mean = sum[i] / m;
            let sd = (sq[i] / m - mean * mean).sqrt();
            assert!(mean.abs() < 4.0 * std / m.sqrt(), "axis {i}: mean {mean}");
            assert!(
                (sd - std).abs() < 4.0 * std / (2.0 * m).sqrt(),
                "axis {i}: std {sd}"
            );
        }
    }

    /// Every field is checked, the error naming it.
    #[test]
    fn bad_settings_name_their_field() {
        let bad = ForceSensorConfig {
            noise_std: -1.0,
            ..Default::default()
        };
        let e = bad.validate(1.0, 1e-3).unwrap_err().to_string();
        assert!(e.contains("force_sensor.noise_std"), "{e}");
        let bad = ForceSensorConfig {
            latency: 2.0,
            ..Default::default()
        };
        let e = bad.validate(1.0, 1e-3).unwrap_err().to_string();
        assert!(e.contains("force_sensor.latency"), "{e}");
    }
}
