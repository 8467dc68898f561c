//! The arm's joint encoders: the two joint angles quantised to the encoder's resolution
//! (rounded to the nearest multiple of it, so the error is within half a step), sampled at
//! their own rate and delivered after a latency ([`super::schedule`]). Joint rates are not
//! measured: an estimator differentiates or filters the angles.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::bounds::MAX_JOINT_ANGLE_STD;
use super::schedule::{Schedule, invalid, validate_timing};
use super::sensor::{Column, OnboardSensor, Registration, Truth, each, nans};
use crate::error::ModelError;
use std::any::Any;

use crate::readings::{EncoderSample, Readings, Sample};

/// A 12-bit absolute encoder's step: one turn in 4096 counts (rad).
pub const RESOLUTION_12_BIT: f64 = std::f64::consts::TAU / 4096.0;

/// The joint encoders. Defaults: 12-bit ([`RESOLUTION_12_BIT`]), every control period, no
/// latency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EncoderConfig {
    /// Quantisation step (rad, >= 0; 0 reads the angle exactly).
    pub resolution: f64,
    /// Sample rate (Hz), at most the control rate; `None` samples every control period.
    pub rate: Option<f64>,
    /// Delay from taking a sample to its arrival (s).
    pub latency: f64,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            resolution: RESOLUTION_12_BIT,
            rate: None,
            latency: 0.0,
        }
    }
}

impl EncoderConfig {
    /// Checks every field (`sensors.encoders.resolution`); see
    /// [`super::MocapConfig::validate`].
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "sensors.encoders";
        if !(self.resolution.is_finite() && (0.0..=MAX_JOINT_ANGLE_STD).contains(&self.resolution))
        {
            return Err(invalid(
                P,
                "resolution",
                format!(
                    "{} rad must be finite and >= 0, at most {MAX_JOINT_ANGLE_STD} rad (a physical bound, docs/scenes.md)",
                    self.resolution
                ),
            ));
        }
        validate_timing(
            P,
            self.rate.unwrap_or(1.0 / control_dt),
            self.latency,
            duration,
            control_dt,
        )
    }
}

/// The joint encoders' state.
#[derive(Debug, Clone)]
pub struct Encoders {
    resolution: f64,
    schedule: Schedule<Vector2<f64>>,
}

impl Encoders {
    /// Encoders with `config` (valid) on a control grid of period `control_dt` (s).
    pub fn new(config: &EncoderConfig, control_dt: f64) -> Self {
        Self {
            resolution: config.resolution,
            schedule: Schedule::new(config.rate.unwrap_or(1.0 / control_dt), config.latency),
        }
    }

    /// The angle (rad) as the encoder reads it: the nearest multiple of the resolution.
    pub fn quantise(&self, angle: f64) -> f64 {
        if self.resolution == 0.0 {
            angle
        } else {
            (angle / self.resolution).round() * self.resolution
        }
    }

    /// One control period at `time` (s) with the true joint angles `[theta1, theta2]` (rad):
    /// takes a sample if one is due, returns the one that arrives now, if any.
    pub fn read(&mut self, time: f64, angles: &Vector2<f64>) -> Option<EncoderSample> {
        if self.schedule.due(time) {
            let q = angles.map(|a| self.quantise(a));
            self.schedule.push(time, q);
        }
        let (taken, angles) = self.schedule.arrived(time)?;
        Some(EncoderSample {
            time: taken,
            arrival: time,
            angles,
            resolution: self.resolution,
        })
    }
}

impl OnboardSensor for Encoders {
    fn sample(&mut self, truth: &Truth, readings: &mut Readings) {
        if let Some(e) = self.read(truth.time, &truth.joints) {
            let _ = readings.samples.push(Sample::Encoders(e));
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

const fn column(name: &'static str, unit: &'static str) -> Column {
    Column { name, unit }
}

/// The encoders' registration: `[sensors.encoders]`, always configured (a draw-free stream:
/// quantisation only); its columns are the latest sample's stamp and angles
/// (`meas_enc_time, meas_enc_theta1, meas_enc_theta2`).
pub const REGISTRATION: Registration = Registration {
    key: "encoders",
    stream: 0x0045_4E43, // "ENC" (no draws today)
    configured: |_| true,
    validate: |c, duration, dt| c.encoders.validate(duration, dt),
    build: |c, dt, _| Some(Box::new(Encoders::new(&c.encoders, dt))),
    columns: &[
        column("meas_enc_time", "s"),
        column("meas_enc_theta1", "rad"),
        column("meas_enc_theta2", "rad"),
    ],
    values: |_, latest, f| match latest {
        Some(Sample::Encoders(e)) => each([e.time, e.angles.x, e.angles.y], f),
        _ => nans(3, f),
    },
};
