//! The onboard sensors as one open set: the [`OnboardSensor`] trait every sensor implements
//! (its samples each period, each stamped with the time it was taken), the [`Registration`]
//! that names it (its `[sensors.<key>]` table, its seeded stream, its validation, its CSV
//! columns and Rerun series and their values), and the one list of them, [`REGISTRY`].
//!
//! A new sensor is one file (its config, its state, its `impl OnboardSensor` and its
//! `pub const REGISTRATION`) plus its registration: a line in [`REGISTRY`], its field in
//! [`SensorsConfig`], and, where it delivers a new kind of sample, a [`Sample`] variant (an
//! estimator that fuses it adds its update). Everything else (building the sensors, reading
//! them each period in registration order, validating a scene's `[sensors]`, the CSV's
//! onboard columns and the Rerun series) iterates over [`REGISTRY`] and names no sensor.

use std::any::Any;
use std::fmt::Debug;

use nalgebra::{Matrix3, Vector2, Vector3};

use super::SensorsConfig;
use crate::error::ModelError;
use crate::readings::{Readings, Sample};
use crate::record::OnboardFrame;
use crate::rng::Rng;

/// The true state a sensor samples in one control period (what the sense stage evaluates
/// once for all of them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// The period's start (s).
    pub time: f64,
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// `R_b` (world <- body).
    pub rotation: Matrix3<f64>,
    /// Body angular velocity (rad/s, body).
    pub omega_b: Vector3<f64>,
    /// Specific force `R_b^T (a - g_vec)` (m/s^2, body).
    pub specific_force: Vector3<f64>,
    /// Joint angles `[theta1, theta2]` (rad).
    pub joints: Vector2<f64>,
}

/// One onboard sensor's state (its schedule, delay line and noise stream). Called once per
/// control period, in time order.
pub trait OnboardSensor: Debug + Send {
    /// Takes a sample if one is due at `truth.time` and adds what arrives now to `readings`:
    /// the IMU sets [`Readings::imu`], every other sensor pushes at most one [`Sample`]
    /// (stamped with the time it was taken) onto [`Readings::samples`].
    fn sample(&mut self, truth: &Truth, readings: &mut Readings);
    /// Itself, for a caller that needs the concrete sensor (the IMU's true biases).
    fn as_any(&self) -> &dyn Any;
}

/// One CSV column (and Rerun series) of a sensor: its name and unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// The column's name in `timeseries.csv` (`meas_mag_x`).
    pub name: &'static str,
    /// Its unit (`uT`).
    pub unit: &'static str,
}

/// How a sensor is named, checked, built and logged: one per sensor, in its own file, listed
/// in [`REGISTRY`].
#[derive(Clone, Copy)]
pub struct Registration {
    /// Its table under `[sensors]` (`magnetometer`).
    pub key: &'static str,
    /// Its noise stream's tag ([`Rng::stream`]): fixed per sensor, so adding a sensor does
    /// not change another's noise.
    pub stream: u64,
    /// Whether `config` sets it (the IMU and the encoders always are).
    pub configured: fn(&SensorsConfig) -> bool,
    /// Checks its config against a run's duration and control period (s); the error names
    /// the field (`sensors.magnetometer.rate`). `Ok` where it is not configured.
    pub validate: fn(&SensorsConfig, f64, f64) -> Result<(), ModelError>,
    /// The sensor for a valid `config` on a control grid of period `control_dt` (s), its
    /// noise drawn from `rng`; `None` where it is not configured.
    pub build: fn(&SensorsConfig, f64, Rng) -> Option<Box<dyn OnboardSensor>>,
    /// Its CSV columns (the onboard columns of a run that configures it), which are also its
    /// Rerun series (`plots/readings/<name>`).
    pub columns: &'static [Column],
    /// Gives `f` its columns' values at a logged frame: from `latest`, its latest sample
    /// received so far (`None` before the first: NaN, an empty cell), or from the frame.
    pub values: fn(&OnboardFrame, Option<&Sample>, &mut dyn FnMut(f64)),
}

impl Debug for Registration {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Registration")
            .field("key", &self.key)
            .finish()
    }
}

/// Every onboard sensor, in the order they are read each period, their samples listed and
/// fused (so mocap before GNSS) and their CSV columns written.
pub const REGISTRY: [Registration; 6] = [
    super::imu::REGISTRATION,
    super::pose_source::MOCAP,
    super::pose_source::GNSS,
    super::encoders::REGISTRATION,
    super::magnetometer::REGISTRATION,
    super::barometer::REGISTRATION,
];

const _: () = assert!(REGISTRY.len() <= crate::readings::MAX_SAMPLES);

/// Which registered sensors a run configures: a set of indices into [`REGISTRY`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct SensorSet(u8);

impl SensorSet {
    /// No sensor.
    pub const EMPTY: Self = Self(0);

    /// The set holding the sensor at `index` in [`REGISTRY`] too.
    pub fn with(self, index: usize) -> Self {
        Self(self.0 | (1 << index))
    }

    /// Whether it holds the sensor at `index` in [`REGISTRY`].
    pub fn contains(self, index: usize) -> bool {
        index < 8 && self.0 & (1 << index) != 0
    }

    /// The registrations it holds, in [`REGISTRY`]'s order, with their indices.
    pub fn iter(self) -> impl Iterator<Item = (usize, &'static Registration)> {
        REGISTRY
            .iter()
            .enumerate()
            .filter(move |(k, _)| self.contains(*k))
    }

    /// The set of the sensors whose first column is among `names` (a CSV header's).
    pub fn from_columns(names: &[&str]) -> Self {
        REGISTRY
            .iter()
            .enumerate()
            .filter(|(_, r)| r.columns.first().is_some_and(|c| names.contains(&c.name)))
            .fold(Self::default(), |set, (k, _)| set.with(k))
    }

    /// Its sensors' columns, in order.
    pub fn columns(self) -> impl Iterator<Item = &'static Column> {
        self.iter().flat_map(|(_, r)| r.columns.iter())
    }
}

/// Gives `f` `n` NaNs (the empty cells of a sample not yet received).
pub fn nans(n: usize, f: &mut dyn FnMut(f64)) {
    (0..n).for_each(|_| f(f64::NAN));
}

/// Gives `f` every value of `values`.
pub fn each(values: impl IntoIterator<Item = f64>, f: &mut dyn FnMut(f64)) {
    values.into_iter().for_each(f);
}
