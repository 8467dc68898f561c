//! The IMU: a three-axis gyro and a three-axis accelerometer sampled every control period.
//!
//! Each axis of each sensor reads `y = (1 + s) x + b_0 + b_k + n_k`, then is clipped to
//! `[-range, range]`:
//! - `x` is the true signal (gyro: body angular velocity, rad/s; accelerometer: specific force
//!   `R_b^T (a + g e_z)`, m/s^2, body frame);
//! - `s` the scale error (a fraction, the same on every axis);
//! - `b_0` the turn-on bias, drawn once per axis from `N(0, turn_on_bias_std)`;
//! - `b_k` the in-run bias: a first-order Gauss-Markov process with correlation time `tau`,
//!   `b_k = phi b_{k-1} + sigma_bd w_k`, `phi = exp(-dt / tau)`,
//!   `sigma_bd = random_walk * sqrt(tau / 2 * (1 - exp(-2 dt / tau)))` (the exact discrete
//!   covariance); without a correlation time (or an infinite one) it is a random walk, `phi = 1`,
//!   `sigma_bd = random_walk * sqrt(dt)`. It starts at 0;
//! - `n_k` white noise with the per-sample std `noise_density / sqrt(dt)`.
//!
//! This is the model of the RotorS simulator's IMU plugin (ethz-asl/rotors_simulator,
//! `rotors_gazebo_plugins/src/gazebo_imu_plugin.cpp`), whose defaults for the ADIS16448
//! (`rotors_gazebo_plugins/include/rotors_gazebo_plugins/gazebo_imu_plugin.h`,
//! `kDefaultAdis*`) are this module's defaults ([`ImuConfig::default`]); the scale error
//! and the range are additions (off by default, as in RotorS).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::bounds::{
    MAX_ACCEL_BIAS_STD, MAX_ACCEL_NOISE_DENSITY, MAX_ACCEL_RANDOM_WALK, MAX_GYRO_BIAS_STD,
    MAX_GYRO_NOISE_DENSITY, MAX_GYRO_RANDOM_WALK, MAX_SCALE_ERROR,
};
use super::schedule::{invalid, validate_std};
use super::sensor::{Column, OnboardSensor, Registration, Truth, each};
use crate::error::ModelError;
use std::any::Any;

use crate::readings::{ImuSample, Readings};
use crate::rng::Rng;

/// RotorS's ADIS16448 gyro noise density, `2 * 35 / 3600 / 180 * pi` (rad/s/sqrt(Hz)).
pub const ADIS16448_GYRO_NOISE_DENSITY: f64 = 2.0 * 35.0 / 3600.0 / 180.0 * std::f64::consts::PI;
/// RotorS's ADIS16448 gyro bias random walk, `2 * 4 / 3600 / 180 * pi` (rad/s^2/sqrt(Hz)).
pub const ADIS16448_GYRO_RANDOM_WALK: f64 = 2.0 * 4.0 / 3600.0 / 180.0 * std::f64::consts::PI;
/// RotorS's ADIS16448 gyro bias correlation time (s).
pub const ADIS16448_GYRO_BIAS_CORRELATION_TIME: f64 = 1.0e3;
/// RotorS's ADIS16448 gyro turn-on bias std, 0.5 deg/s (rad/s).
pub const ADIS16448_GYRO_TURN_ON_BIAS_STD: f64 = 0.5 / 180.0 * std::f64::consts::PI;
/// RotorS's ADIS16448 accelerometer noise density, `2 * 2e-3` (m/s^2/sqrt(Hz)).
pub const ADIS16448_ACCEL_NOISE_DENSITY: f64 = 2.0 * 2.0e-3;
/// RotorS's ADIS16448 accelerometer bias random walk, `2 * 3e-3` (m/s^3/sqrt(Hz)).
pub const ADIS16448_ACCEL_RANDOM_WALK: f64 = 2.0 * 3.0e-3;
/// RotorS's ADIS16448 accelerometer bias correlation time (s).
pub const ADIS16448_ACCEL_BIAS_CORRELATION_TIME: f64 = 300.0;
/// RotorS's ADIS16448 accelerometer turn-on bias std, 20 mg with g = 9.8 (m/s^2).
pub const ADIS16448_ACCEL_TURN_ON_BIAS_STD: f64 = 20.0e-3 * 9.8;

/// The IMU's error model (units per field; gyro in rad/s, accelerometer in m/s^2). Every key
/// is optional in a scene; a missing one keeps its ADIS16448 default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuConfig {
    /// Gyro white-noise density (rad/s/sqrt(Hz)).
    pub gyro_noise_density: f64,
    /// Gyro bias random walk (rad/s^2/sqrt(Hz)).
    pub gyro_random_walk: f64,
    /// Gyro bias correlation time (s); `None` or infinite (`inf` in a scene) for a pure random
    /// walk.
    pub gyro_bias_correlation_time: Option<f64>,
    /// Gyro turn-on bias std per axis (rad/s).
    pub gyro_turn_on_bias_std: f64,
    /// Gyro scale error (fraction: 0.01 reads 1 % high).
    pub gyro_scale_error: f64,
    /// Gyro range (rad/s): readings are clipped to `[-range, range]`; `None` for no limit.
    pub gyro_range: Option<f64>,
    /// Accelerometer white-noise density (m/s^2/sqrt(Hz)).
    pub accel_noise_density: f64,
    /// Accelerometer bias random walk (m/s^3/sqrt(Hz)).
    pub accel_random_walk: f64,
    /// Accelerometer bias correlation time (s); `None` or infinite for a pure random walk.
    pub accel_bias_correlation_time: Option<f64>,
    /// Accelerometer turn-on bias std per axis (m/s^2).
    pub accel_turn_on_bias_std: f64,
    /// Accelerometer scale error (fraction).
    pub accel_scale_error: f64,
    /// Accelerometer range (m/s^2); `None` for no limit.
    pub accel_range: Option<f64>,
}

impl Default for ImuConfig {
    /// RotorS's ADIS16448 defaults (the `ADIS16448_*` constants), no scale error, no range.
    fn default() -> Self {
        Self {
            gyro_noise_density: ADIS16448_GYRO_NOISE_DENSITY,
            gyro_random_walk: ADIS16448_GYRO_RANDOM_WALK,
            gyro_bias_correlation_time: Some(ADIS16448_GYRO_BIAS_CORRELATION_TIME),
            gyro_turn_on_bias_std: ADIS16448_GYRO_TURN_ON_BIAS_STD,
            gyro_scale_error: 0.0,
            gyro_range: None,
            accel_noise_density: ADIS16448_ACCEL_NOISE_DENSITY,
            accel_random_walk: ADIS16448_ACCEL_RANDOM_WALK,
            accel_bias_correlation_time: Some(ADIS16448_ACCEL_BIAS_CORRELATION_TIME),
            accel_turn_on_bias_std: ADIS16448_ACCEL_TURN_ON_BIAS_STD,
            accel_scale_error: 0.0,
            accel_range: None,
        }
    }
}

impl ImuConfig {
    /// An ideal IMU: no noise, no bias, no scale error, no range.
    pub const IDEAL: Self = Self {
        gyro_noise_density: 0.0,
        gyro_random_walk: 0.0,
        gyro_bias_correlation_time: None,
        gyro_turn_on_bias_std: 0.0,
        gyro_scale_error: 0.0,
        gyro_range: None,
        accel_noise_density: 0.0,
        accel_random_walk: 0.0,
        accel_bias_correlation_time: None,
        accel_turn_on_bias_std: 0.0,
        accel_scale_error: 0.0,
        accel_range: None,
    };

    /// Checks every field; the error names it (`sensors.imu.gyro_noise_density`).
    pub fn validate(&self) -> Result<(), ModelError> {
        const P: &str = "sensors.imu";
        for (field, v, max, unit) in [
            (
                "gyro_noise_density",
                self.gyro_noise_density,
                MAX_GYRO_NOISE_DENSITY,
                "rad/s/sqrt(Hz)",
            ),
            (
                "gyro_random_walk",
                self.gyro_random_walk,
                MAX_GYRO_RANDOM_WALK,
                "rad/s^2/sqrt(Hz)",
            ),
            (
                "gyro_turn_on_bias_std",
                self.gyro_turn_on_bias_std,
                MAX_GYRO_BIAS_STD,
                "rad/s",
            ),
            (
                "accel_noise_density",
                self.accel_noise_density,
                MAX_ACCEL_NOISE_DENSITY,
                "m/s^2/sqrt(Hz)",
            ),
            (
                "accel_random_walk",
                self.accel_random_walk,
                MAX_ACCEL_RANDOM_WALK,
                "m/s^3/sqrt(Hz)",
            ),
            (
                "accel_turn_on_bias_std",
                self.accel_turn_on_bias_std,
                MAX_ACCEL_BIAS_STD,
                "m/s^2",
            ),
        ] {
            validate_std(P, field, v, max, unit)?;
        }
        for (field, v) in [
            ("gyro_scale_error", self.gyro_scale_error),
            ("accel_scale_error", self.accel_scale_error),
        ] {
            if !(v.is_finite() && v > -1.0 && v <= MAX_SCALE_ERROR) {
                return Err(invalid(
                    P,
                    field,
                    format!(
                        "{v} must be finite and > -1, at most {MAX_SCALE_ERROR} (a physical bound, docs/scenes.md)"
                    ),
                ));
            }
        }
        for (field, v) in [
            (
                "gyro_bias_correlation_time",
                self.gyro_bias_correlation_time,
            ),
            (
                "accel_bias_correlation_time",
                self.accel_bias_correlation_time,
            ),
        ] {
            if let Some(v) = v
                && (v.is_nan() || v <= 0.0)
            {
                return Err(invalid(
                    P,
                    field,
                    format!("{v} s must be > 0 (inf: a random walk)"),
                ));
            }
        }
        for (field, v) in [
            ("gyro_range", self.gyro_range),
            ("accel_range", self.accel_range),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(invalid(P, field, format!("{v} must be finite and > 0")));
            }
        }
        Ok(())
    }
}

/// One three-axis inertial sensor's error state (gyro or accelerometer).
#[derive(Debug, Clone)]
struct Axes {
    scale: f64,
    range: Option<f64>,
    turn_on: Vector3<f64>,
    bias: Vector3<f64>,
    phi: f64,
    bias_step_std: f64,
    noise_std: f64,
}

impl Axes {
    #[allow(clippy::too_many_arguments)]
    fn new(
        noise_density: f64,
        random_walk: f64,
        correlation_time: Option<f64>,
        turn_on_std: f64,
        scale_error: f64,
        range: Option<f64>,
        dt: f64,
        rng: &mut Rng,
    ) -> Self {
        let (phi, bias_step_std) = match correlation_time {
            Some(tau) if tau.is_finite() => (
                (-dt / tau).exp(),
                random_walk * (tau / 2.0 * -(-2.0 * dt / tau).exp_m1()).sqrt(),
            ),
            _ => (1.0, random_walk * dt.sqrt()),
        };
        let turn_on = Vector3::from_fn(|_, _| turn_on_std * rng.standard_normal());
        Self {
            scale: 1.0 + scale_error,
            range,
            turn_on,
            bias: Vector3::zeros(),
            phi,
            bias_step_std,
            noise_std: noise_density / dt.sqrt(),
        }
    }

    /// Steps the bias and reads `truth` once (draws 6 normals).
    fn read(&mut self, truth: &Vector3<f64>, rng: &mut Rng) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for i in 0..3 {
            self.bias[i] = self.phi * self.bias[i] + self.bias_step_std * rng.standard_normal();
            let y = self.scale * truth[i]
                + self.turn_on[i]
                + self.bias[i]
                + self.noise_std * rng.standard_normal();
            out[i] = match self.range {
                Some(r) => y.clamp(-r, r),
                None => y,
            };
        }
        out
    }

    fn total_bias(&self) -> Vector3<f64> {
        self.turn_on + self.bias
    }
}

/// A gyro and an accelerometer read once per control period (`dt`), seeded.
#[derive(Debug, Clone)]
pub struct Imu {
    gyro: Axes,
    accel: Axes,
    rng: Rng,
}

impl Imu {
    /// An IMU with `config` sampled every `dt` (s), its noise drawn from `rng` (the turn-on
    /// biases first: gyro x, y, z, then accelerometer). `config` must be valid
    /// ([`ImuConfig::validate`]).
    pub fn new(config: &ImuConfig, dt: f64, mut rng: Rng) -> Self {
        let c = config;
        let gyro = Axes::new(
            c.gyro_noise_density,
            c.gyro_random_walk,
            c.gyro_bias_correlation_time,
            c.gyro_turn_on_bias_std,
            c.gyro_scale_error,
            c.gyro_range,
            dt,
            &mut rng,
        );
        let accel = Axes::new(
            c.accel_noise_density,
            c.accel_random_walk,
            c.accel_bias_correlation_time,
            c.accel_turn_on_bias_std,
            c.accel_scale_error,
            c.accel_range,
            dt,
            &mut rng,
        );
        Self { gyro, accel, rng }
    }

    /// One sample at `time` (s) of the true body angular velocity `omega_b` (rad/s) and
    /// specific force `specific_force` (m/s^2, body frame); steps the biases by one period.
    pub fn read(
        &mut self,
        time: f64,
        omega_b: &Vector3<f64>,
        specific_force: &Vector3<f64>,
    ) -> ImuSample {
        let gyro = self.gyro.read(omega_b, &mut self.rng);
        let accel = self.accel.read(specific_force, &mut self.rng);
        ImuSample { time, gyro, accel }
    }

    /// The gyro's bias now, turn-on plus in-run (rad/s, body): the truth an estimator's bias
    /// estimate is compared with (the scale error and the range are not in it).
    pub fn gyro_bias(&self) -> Vector3<f64> {
        self.gyro.total_bias()
    }

    /// The accelerometer's bias now (m/s^2, body); see [`Imu::gyro_bias`].
    pub fn accel_bias(&self) -> Vector3<f64> {
        self.accel.total_bias()
    }
}

impl OnboardSensor for Imu {
    fn sample(&mut self, truth: &Truth, readings: &mut Readings) {
        readings.imu = self.read(truth.time, &truth.omega_b, &truth.specific_force);
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

const fn column(name: &'static str, unit: &'static str) -> Column {
    Column { name, unit }
}

/// The IMU's registration: `[sensors.imu]`, always configured; its columns are the true
/// biases now and the raw sample (`true_gyro_bias_x..z`, `true_accel_bias_x..z`,
/// `meas_imu_gyro_x..z`, `meas_imu_accel_x..z`).
pub const REGISTRATION: Registration = Registration {
    key: "imu",
    stream: 0x0049_4D55, // "IMU"
    configured: |_| true,
    validate: |c, _, _| c.imu.validate(),
    build: |c, dt, rng| Some(Box::new(Imu::new(&c.imu, dt, rng))),
    columns: &[
        column("true_gyro_bias_x", "rad/s"),
        column("true_gyro_bias_y", "rad/s"),
        column("true_gyro_bias_z", "rad/s"),
        column("true_accel_bias_x", "m/s^2"),
        column("true_accel_bias_y", "m/s^2"),
        column("true_accel_bias_z", "m/s^2"),
        column("meas_imu_gyro_x", "rad/s"),
        column("meas_imu_gyro_y", "rad/s"),
        column("meas_imu_gyro_z", "rad/s"),
        column("meas_imu_accel_x", "m/s^2"),
        column("meas_imu_accel_y", "m/s^2"),
        column("meas_imu_accel_z", "m/s^2"),
    ],
    values: |frame, _, f| {
        each(frame.gyro_bias.iter().copied(), f);
        each(frame.accel_bias.iter().copied(), f);
        each(frame.imu.gyro.iter().copied(), f);
        each(frame.imu.accel.iter().copied(), f);
    },
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_rotors_adis16448_values_in_si_units() {
        // RotorS writes them in deg/h and mg; these are the same numbers in SI units.
        let c = ImuConfig::default();
        assert!((c.gyro_noise_density - 3.3937e-4).abs() < 1e-8);
        assert!((c.gyro_random_walk - 3.8785e-5).abs() < 1e-9);
        assert!((c.gyro_turn_on_bias_std - 8.7266e-3).abs() < 1e-7);
        assert!((c.accel_turn_on_bias_std - 0.196).abs() < 1e-12);
        c.validate().unwrap();
    }

    #[test]
    fn an_infinite_correlation_time_is_a_random_walk() {
        let walk = |tau| ImuConfig {
            gyro_random_walk: 0.1,
            gyro_bias_correlation_time: tau,
            ..ImuConfig::IDEAL
        };
        let mut a = Imu::new(&walk(None), 1e-3, Rng::new(2));
        let mut b = Imu::new(&walk(Some(f64::INFINITY)), 1e-3, Rng::new(2));
        walk(Some(f64::INFINITY)).validate().unwrap();
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            let z = Vector3::zeros();
            assert_eq!(a.read(t, &z, &z), b.read(t, &z, &z));
        }
    }

    #[test]
    fn saturation_clips_at_the_range() {
        let c = ImuConfig {
            gyro_range: Some(1.0),
            accel_range: Some(2.0),
            ..ImuConfig::IDEAL
        };
        let mut imu = Imu::new(&c, 1e-3, Rng::new(1));
        let s = imu.read(
            0.0,
            &Vector3::new(5.0, -5.0, 0.5),
            &Vector3::new(3.0, 1.0, -9.0),
        );
        assert_eq!(s.gyro, Vector3::new(1.0, -1.0, 0.5));
        assert_eq!(s.accel, Vector3::new(2.0, 1.0, -2.0));
    }

    #[test]
    fn a_scale_error_scales_the_reading() {
        let c = ImuConfig {
            gyro_scale_error: 0.01,
            ..ImuConfig::IDEAL
        };
        let mut imu = Imu::new(&c, 1e-3, Rng::new(1));
        let s = imu.read(0.0, &Vector3::new(2.0, 0.0, 0.0), &Vector3::zeros());
        assert!((s.gyro.x - 2.02).abs() < 1e-15);
    }
}
