//! The magnetometer: the Earth's field in the body frame, sampled at its own rate and
//! delivered after its latency ([`super::schedule`]).
//!
//! A sample reads `y = S R_b^T m_w + b + n` (uT, body frame):
//! - `m_w` the reference field in uam's world frame (`field`, uT). uam's world is z up
//!   (docs/modelling-choices.md); for the magnetometer its x axis is taken as east and y as
//!   north (ENU, the convention of Gazebo's worlds). The default is the SDFormat
//!   specification's default world `<magnetic_field>` (sdformat's `world.sdf`, the value
//!   every Gazebo world starts from: 5.5645e-6, 22.8758e-6, -42.3884e-6 T, ENU), a
//!   mid-latitude northern field: 48.5 uT in all, dipping 61.0 deg below the horizon, 13.7
//!   deg east of north. The specification does not name the place or the model epoch; a
//!   scene for a real site sets `field` from NOAA's WMM calculator;
//! - `S` the soft-iron matrix (`soft_iron`, row-major, the identity by default);
//! - `b` the hard-iron bias (`hard_iron`, uT, body frame, zero by default: a calibrated
//!   sensor), constant over the run;
//! - `n` white noise, `N(0, noise_std)` per axis (uT).
//!
//! The defaults of the noise and rate are an ST LIS3MDL's (datasheet DocID024204, table 3:
//! RMS noise 3.2 mgauss on x and y and 4.1 mgauss on z at +-4 gauss in ultra-high-performance
//! mode; the worse, 0.41 uT, is taken on every axis; output data rate 80 Hz). The estimator
//! is told the reference field and the noise, not the hard- and soft-iron errors: set them to
//! see what an uncalibrated sensor does to the estimate.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::bounds::{MAX_MAGNETIC_FIELD, MAX_MAGNETIC_NOISE_STD, MIN_MAGNETIC_FIELD};
use super::schedule::{Schedule, invalid, validate_std, validate_timing};
use super::sensor::{Column, OnboardSensor, Registration, Truth, each, nans};
use crate::error::ModelError;
use std::any::Any;

use crate::readings::{MagnetometerSample, Readings, Sample};
use crate::rng::Rng;

/// SDFormat's default world field, in uam's world frame as ENU (uT).
pub const ZURICH_FIELD_ENU: [f64; 3] = [5.5645, 22.8758, -42.3884];

/// The LIS3MDL's RMS noise on its z axis at +-4 gauss, ultra-high-performance mode (uT).
pub const LIS3MDL_NOISE_STD: f64 = 0.41;

/// A three-axis magnetometer (the `[sensors.magnetometer]` table). Defaults: see the
/// module doc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagnetometerConfig {
    /// Sample rate (Hz), at most the control rate.
    pub rate: f64,
    /// Delay from taking a sample to its arrival (s), shorter than the run.
    pub latency: f64,
    /// The reference field `m_w` (uT, world frame: x east, y north, z up).
    pub field: [f64; 3],
    /// White-noise std per axis (uT).
    pub noise_std: f64,
    /// Hard-iron bias (uT, body frame).
    pub hard_iron: [f64; 3],
    /// Soft-iron matrix `S` (row-major, dimensionless).
    pub soft_iron: [[f64; 3]; 3],
}

impl Default for MagnetometerConfig {
    fn default() -> Self {
        Self {
            rate: 80.0,
            latency: 0.0,
            field: ZURICH_FIELD_ENU,
            noise_std: LIS3MDL_NOISE_STD,
            hard_iron: [0.0; 3],
            soft_iron: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }
}

impl MagnetometerConfig {
    /// Checks every field (`sensors.magnetometer.field`); see
    /// [`super::MocapConfig::validate`]. The field's length must be within the Earth's
    /// range ([`MIN_MAGNETIC_FIELD`] to [`MAX_MAGNETIC_FIELD`]): a zero field observes no
    /// heading.
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "sensors.magnetometer";
        validate_timing(P, self.rate, self.latency, duration, control_dt)?;
        let m = Vector3::from(self.field);
        let norm = m.norm();
        if !(norm.is_finite() && (MIN_MAGNETIC_FIELD..=MAX_MAGNETIC_FIELD).contains(&norm)) {
            return Err(invalid(
                P,
                "field",
                format!(
                    "its length {norm} uT must be between {MIN_MAGNETIC_FIELD} and {MAX_MAGNETIC_FIELD} uT (the Earth's field is 22 to 67 uT; a zero field observes no heading)"
                ),
            ));
        }
        validate_std(P, "noise_std", self.noise_std, MAX_MAGNETIC_NOISE_STD, "uT")?;
        if !self
            .hard_iron
            .iter()
            .all(|b| b.is_finite() && b.abs() <= MAX_MAGNETIC_FIELD)
        {
            return Err(invalid(
                P,
                "hard_iron",
                format!("each entry must be finite, within +-{MAX_MAGNETIC_FIELD} uT"),
            ));
        }
        let s = self.soft_iron_matrix();
        let singular = s.determinant().abs() < 1e-3;
        if !s.iter().all(|x| x.is_finite() && x.abs() <= 10.0) || singular {
            return Err(invalid(
                P,
                "soft_iron",
                "must be finite, entries within +-10, and invertible (|det| >= 1e-3)".into(),
            ));
        }
        Ok(())
    }

    /// The soft-iron matrix `S`.
    pub fn soft_iron_matrix(&self) -> Matrix3<f64> {
        let r = &self.soft_iron;
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        )
    }
}

/// The magnetometer's state: its grid, delay line and stream.
#[derive(Debug, Clone)]
pub struct Magnetometer {
    reference: Vector3<f64>,
    noise_std: f64,
    hard_iron: Vector3<f64>,
    soft_iron: Matrix3<f64>,
    schedule: Schedule<Vector3<f64>>,
    rng: Rng,
}

impl Magnetometer {
    /// A magnetometer with `config` (valid), its noise drawn from `rng`.
    pub fn new(config: &MagnetometerConfig, rng: Rng) -> Self {
        Self {
            reference: Vector3::from(config.field),
            noise_std: config.noise_std,
            hard_iron: Vector3::from(config.hard_iron),
            soft_iron: config.soft_iron_matrix(),
            schedule: Schedule::new(config.rate, config.latency),
            rng,
        }
    }

    /// One control period at `time` (s) with the true `R_b`: takes a sample if one is due,
    /// returns the one that arrives now, if any.
    pub fn read(&mut self, time: f64, rotation: &Matrix3<f64>) -> Option<MagnetometerSample> {
        if self.schedule.due(time) {
            let s = self.noise_std;
            let noise = Vector3::from_fn(|_, _| s * self.rng.standard_normal());
            let field =
                self.soft_iron * (rotation.transpose() * self.reference) + self.hard_iron + noise;
            self.schedule.push(time, field);
        }
        let (taken, field) = self.schedule.arrived(time)?;
        Some(MagnetometerSample {
            time: taken,
            arrival: time,
            field,
            reference: self.reference,
            noise_std: self.noise_std,
        })
    }
}

impl OnboardSensor for Magnetometer {
    fn sample(&mut self, truth: &Truth, readings: &mut Readings) {
        if let Some(m) = self.read(truth.time, &truth.rotation) {
            let _ = readings.samples.push(Sample::Magnetometer(m));
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

const fn column(name: &'static str, unit: &'static str) -> Column {
    Column { name, unit }
}

/// The magnetometer's registration: `[sensors.magnetometer]`; its columns are the latest
/// sample's stamp and field (`meas_mag_time, meas_mag_x..z`, uT, body frame).
pub const REGISTRATION: Registration = Registration {
    key: "magnetometer",
    stream: 0x4D_4147, // "MAG"
    configured: |c| c.magnetometer.is_some(),
    validate: |c, duration, dt| c.magnetometer.map_or(Ok(()), |m| m.validate(duration, dt)),
    build: |c, _, rng| {
        c.magnetometer
            .map(|m| Box::new(Magnetometer::new(&m, rng)) as Box<dyn OnboardSensor>)
    },
    columns: &[
        column("meas_mag_time", "s"),
        column("meas_mag_x", "uT"),
        column("meas_mag_y", "uT"),
        column("meas_mag_z", "uT"),
    ],
    values: |_, latest, f| match latest {
        Some(Sample::Magnetometer(m)) => {
            f(m.time);
            each(m.field.iter().copied(), f);
        }
        _ => nans(4, f),
    },
};
