//! The barometer: pressure altitude, sampled at its own rate and delivered after its
//! latency ([`super::schedule`]).
//!
//! A sample reads `h = z + b_k + e_ground + n` (m):
//! - `z` the body's true height (world z, m);
//! - `b_k` the bias: drawn once from `N(0, bias_std)` (what is left of the zeroing on the
//!   ground), then a random walk with density `bias_walk` (m/sqrt(s)), a thermal drift,
//!   stepped at every sample by `bias_walk * sqrt(1 / rate)`;
//! - `e_ground` the rotor-downwash (ground-effect) error: `ground_effect_error` (m) while the
//!   body is below `ground_effect_height` (m), zero above. PX4 documents this error (the
//!   rotors' wash raising the static pressure near the ground, so the barometer reads low)
//!   and handles it with a dead zone on the barometer's innovation while the vehicle is
//!   below `EKF2_GND_MAX_HGT` (default 0.5 m, PX4's EKF2 parameter reference; the dead zone is
//!   `EKF2_GND_EFF_DZ`, default 4 m). uam models it as that constant offset below that height,
//!   off by default (`ground_effect_error = 0`: PX4 documents no magnitude, only a bound); the
//!   estimator does not model it;
//! - `n` white noise, `N(0, noise_std)`.
//!
//! The noise and rate defaults are a TE MS5611's (datasheet: resolution RMS 0.012 mbar at
//! OSR 4096, about 0.10 m of altitude at sea level; conversion time 9.04 ms, so 50 Hz with
//! the temperature read between pressures and one conversion, 10 ms, of latency). The bias
//! figures are this simulator's choice (0.1 m left after zeroing, 0.01 m/sqrt(s) of drift):
//! the datasheet specifies only the long-term stability.

use serde::{Deserialize, Serialize};

use super::bounds::{MAX_BARO_BIAS_WALK, MAX_POSITION_STD};
use super::schedule::{Schedule, invalid, validate_std, validate_timing};
use super::sensor::{Column, OnboardSensor, Registration, Truth, each, nans};
use crate::error::ModelError;
use std::any::Any;

use crate::readings::{BarometerSample, Readings, Sample};
use crate::rng::Rng;

/// The MS5611's RMS resolution at OSR 4096 as altitude (m).
pub const MS5611_NOISE_STD: f64 = 0.1;

/// A barometer (the `[sensors.barometer]` table). Defaults: see the module doc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BarometerConfig {
    /// Sample rate (Hz), at most the control rate.
    pub rate: f64,
    /// Delay from taking a sample to its arrival (s), shorter than the run.
    pub latency: f64,
    /// White-noise std (m).
    pub noise_std: f64,
    /// The initial bias's std (m).
    pub bias_std: f64,
    /// The bias random walk's density (m/sqrt(s)).
    pub bias_walk: f64,
    /// The ground-effect error (m, signed) below `ground_effect_height`.
    pub ground_effect_error: f64,
    /// The height below which the ground-effect error applies (m, world z).
    pub ground_effect_height: f64,
}

impl Default for BarometerConfig {
    fn default() -> Self {
        Self {
            rate: 50.0,
            latency: 0.01,
            noise_std: MS5611_NOISE_STD,
            bias_std: 0.1,
            bias_walk: 0.01,
            ground_effect_error: 0.0,
            ground_effect_height: 0.5,
        }
    }
}

impl BarometerConfig {
    /// Checks every field (`sensors.barometer.rate`); see [`super::MocapConfig::validate`].
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "sensors.barometer";
        validate_timing(P, self.rate, self.latency, duration, control_dt)?;
        validate_std(P, "noise_std", self.noise_std, MAX_POSITION_STD, "m")?;
        validate_std(P, "bias_std", self.bias_std, MAX_POSITION_STD, "m")?;
        validate_std(
            P,
            "bias_walk",
            self.bias_walk,
            MAX_BARO_BIAS_WALK,
            "m/sqrt(s)",
        )?;
        if !(self.ground_effect_error.is_finite()
            && self.ground_effect_error.abs() <= MAX_POSITION_STD)
        {
            return Err(invalid(
                P,
                "ground_effect_error",
                format!(
                    "{} m must be finite, within +-{MAX_POSITION_STD} m",
                    self.ground_effect_error
                ),
            ));
        }
        validate_std(
            P,
            "ground_effect_height",
            self.ground_effect_height,
            MAX_POSITION_STD,
            "m",
        )
    }
}

/// The barometer's state: its bias, grid, delay line and stream.
#[derive(Debug, Clone)]
pub struct Barometer {
    config: BarometerConfig,
    bias: f64,
    step_std: f64,
    schedule: Schedule<f64>,
    rng: Rng,
}

impl Barometer {
    /// A barometer with `config` (valid), its initial bias and noise drawn from `rng`.
    pub fn new(config: &BarometerConfig, mut rng: Rng) -> Self {
        let bias = config.bias_std * rng.standard_normal();
        Self {
            config: *config,
            bias,
            step_std: config.bias_walk * (1.0 / config.rate).sqrt(),
            schedule: Schedule::new(config.rate, config.latency),
            rng,
        }
    }

    /// The bias now (m), for comparing an estimate with it.
    pub fn bias(&self) -> f64 {
        self.bias
    }

    /// One control period at `time` (s) with the body's true height `height` (m, world z):
    /// takes a sample if one is due, returns the one that arrives now, if any.
    pub fn read(&mut self, time: f64, height: f64) -> Option<BarometerSample> {
        if self.schedule.due(time) {
            let c = &self.config;
            let ground = if height < c.ground_effect_height {
                c.ground_effect_error
            } else {
                0.0
            };
            let noise = c.noise_std * self.rng.standard_normal();
            self.schedule
                .push(time, height + self.bias + ground + noise);
            self.bias += self.step_std * self.rng.standard_normal();
        }
        let (taken, h) = self.schedule.arrived(time)?;
        Some(BarometerSample {
            time: taken,
            arrival: time,
            height: h,
            noise_std: self.config.noise_std,
            bias_walk: self.config.bias_walk,
        })
    }
}

impl OnboardSensor for Barometer {
    fn sample(&mut self, truth: &Truth, readings: &mut Readings) {
        if let Some(b) = self.read(truth.time, truth.position.z) {
            let _ = readings.samples.push(Sample::Barometer(b));
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

const fn column(name: &'static str, unit: &'static str) -> Column {
    Column { name, unit }
}

/// The barometer's registration: `[sensors.barometer]`; its columns are the latest sample's
/// stamp and pressure altitude (`meas_baro_time, meas_baro_height`, m).
pub const REGISTRATION: Registration = Registration {
    key: "barometer",
    stream: 0x4241_524F, // "BARO"
    configured: |c| c.barometer.is_some(),
    validate: |c, duration, dt| c.barometer.map_or(Ok(()), |b| b.validate(duration, dt)),
    build: |c, _, rng| {
        c.barometer
            .map(|b| Box::new(Barometer::new(&b, rng)) as Box<dyn OnboardSensor>)
    },
    columns: &[
        column("meas_baro_time", "s"),
        column("meas_baro_height", "m"),
    ],
    values: |_, latest, f| match latest {
        Some(Sample::Barometer(b)) => each([b.time, b.height], f),
        _ => nans(2, f),
    },
};
