//! The estimator's configuration: the IMU's noise model as the filter assumes it, the initial
//! uncertainty, the delay horizon, the encoder filter's parameters and the validity rule.
//!
//! Every struct reads from TOML with unknown keys refused; a missing key keeps its default.
//! [`EstimatorConfig::validate`] checks every field before an estimator is built, and its
//! error names the field (`estimator.horizon`).

use serde::{Deserialize, Serialize};

use crate::error::EstimateError;
use crate::px4_params::Px4Params;

/// The RotorS ADIS16448 gyro noise density, `2 * 35 / 3600 / 180 * pi` (rad/s/sqrt(Hz)).
pub const DEFAULT_GYRO_NOISE_DENSITY: f64 = 2.0 * 35.0 / 3600.0 / 180.0 * std::f64::consts::PI;
/// The RotorS ADIS16448 gyro bias random walk, `2 * 4 / 3600 / 180 * pi` (rad/s^2/sqrt(Hz)).
pub const DEFAULT_GYRO_BIAS_WALK: f64 = 2.0 * 4.0 / 3600.0 / 180.0 * std::f64::consts::PI;
/// The RotorS ADIS16448 accelerometer noise density, `2 * 2e-3` (m/s^2/sqrt(Hz)).
pub const DEFAULT_ACCEL_NOISE_DENSITY: f64 = 2.0 * 2.0e-3;
/// The RotorS ADIS16448 accelerometer bias random walk, `2 * 3e-3` (m/s^3/sqrt(Hz)).
pub const DEFAULT_ACCEL_BIAS_WALK: f64 = 2.0 * 3.0e-3;

/// The IMU's noise as the filter models it: white noise on each reading and a random walk on
/// each bias, per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuNoise {
    /// Gyro white-noise density (rad/s/sqrt(Hz)).
    pub gyro_noise_density: f64,
    /// Gyro bias random walk (rad/s^2/sqrt(Hz)).
    pub gyro_bias_walk: f64,
    /// Accelerometer white-noise density (m/s^2/sqrt(Hz)).
    pub accel_noise_density: f64,
    /// Accelerometer bias random walk (m/s^3/sqrt(Hz)).
    pub accel_bias_walk: f64,
}

impl Default for ImuNoise {
    /// The RotorS ADIS16448 values (the `DEFAULT_*` constants).
    fn default() -> Self {
        Self {
            gyro_noise_density: DEFAULT_GYRO_NOISE_DENSITY,
            gyro_bias_walk: DEFAULT_GYRO_BIAS_WALK,
            accel_noise_density: DEFAULT_ACCEL_NOISE_DENSITY,
            accel_bias_walk: DEFAULT_ACCEL_BIAS_WALK,
        }
    }
}

/// The standard deviations of the initial state's errors, the same on every axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialStd {
    /// Position (m).
    pub position: f64,
    /// Velocity (m/s).
    pub velocity: f64,
    /// Attitude (rad, about each body axis).
    pub attitude: f64,
    /// Gyro bias (rad/s); the default is the ADIS16448's turn-on bias std, 0.5 deg/s.
    pub gyro_bias: f64,
    /// Accelerometer bias (m/s^2); the default is the ADIS16448's turn-on bias std, 20 mg
    /// with g = 9.8.
    pub accel_bias: f64,
    /// The barometer's bias (m); the default is the barometer's default `bias_std`, 0.1 m.
    /// Without a barometer nothing observes it and it keeps this std.
    pub baro_bias: f64,
}

impl Default for InitialStd {
    fn default() -> Self {
        Self {
            position: 0.1,
            velocity: 0.1,
            attitude: 0.05,
            gyro_bias: 0.5 / 180.0 * std::f64::consts::PI,
            accel_bias: 20.0e-3 * 9.8,
            baro_bias: 0.1,
        }
    }
}

/// The encoder filter's parameters (one constant-velocity Kalman filter per joint).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointFilterConfig {
    /// The white joint acceleration the model allows, as a density (rad/s^2/sqrt(Hz)): the
    /// larger, the faster the filter follows a change of rate and the noisier its rate. The
    /// default, 1, with a 12-bit encoder read at 1 kHz gave a rate error of 0.027 rad/s RMS on
    /// a ramp (`tests/joint_filter.rs`).
    pub acceleration_density: f64,
    /// Encoder noise beyond the quantisation (rad, std); the quantisation itself adds
    /// `resolution^2 / 12` to the measurement variance.
    pub noise_std: f64,
    /// The initial joint rate's std (rad/s); the initial angle's std is the first reading's
    /// measurement std.
    pub initial_rate_std: f64,
}

impl Default for JointFilterConfig {
    fn default() -> Self {
        Self {
            acceleration_density: 1.0,
            noise_std: 0.0,
            initial_rate_std: 1.0,
        }
    }
}

/// Which estimator a run flies (`[estimator] type`): uam's own error-state EKF, or PX4's
/// EKF2 (compiled in with the cargo feature `px4-ekf2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EstimatorKind {
    /// The error-state EKF of this crate ([`crate::OnboardEstimator`]).
    #[default]
    Eskf,
    /// PX4's EKF2 through the `ekf2` crate (`crate::px4::Px4Ekf2`).
    Px4Ekf2,
}

impl EstimatorKind {
    /// The name a scene gives it (`eskf`, `px4-ekf2`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Eskf => "eskf",
            Self::Px4Ekf2 => "px4-ekf2",
        }
    }

    /// The cargo feature of `uam-estimate` it needs, if any.
    pub fn feature(self) -> Option<&'static str> {
        match self {
            Self::Eskf => None,
            Self::Px4Ekf2 => Some("px4-ekf2"),
        }
    }

    /// Whether this build has it.
    pub fn compiled_in(self) -> bool {
        match self {
            Self::Eskf => true,
            Self::Px4Ekf2 => cfg!(feature = "px4-ekf2"),
        }
    }

    fn is_eskf(&self) -> bool {
        *self == Self::Eskf
    }

    /// The check of `estimator.type`: refused where the build lacks it (`compiled_in`, this
    /// build's [`EstimatorKind::compiled_in`] in [`EstimatorConfig::validate`]), naming the
    /// cargo feature to enable.
    pub fn check(self, compiled_in: bool) -> Result<(), EstimateError> {
        match self.feature() {
            Some(feature) if !compiled_in => Err(invalid(
                "type",
                format!(
                    "\"{}\" is not compiled into this build: build with the cargo feature `{feature}` (uam-estimate/{feature}; on in uam-cli's and the Python package's default features)",
                    self.name()
                ),
            )),
            _ => Ok(()),
        }
    }
}

/// The onboard estimator's configuration (the `[estimator]` table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorConfig {
    /// Which estimator (`type`, default `eskf`). With `px4-ekf2` only `joints` of the keys
    /// below is read (EKF2 runs on PX4's default parameters, `crate::px4`).
    #[serde(rename = "type", skip_serializing_if = "EstimatorKind::is_eskf")]
    pub kind: EstimatorKind,
    /// The IMU's noise model.
    pub imu: ImuNoise,
    /// The initial state's uncertainty.
    pub initial_std: InitialStd,
    /// How far back a delayed pose sample can be fused at its time (s): the filter keeps
    /// this much history of states, covariances and IMU samples. A sample taken earlier than
    /// the oldest kept state is dropped (and counted), so the horizon should exceed the
    /// largest pose latency by at least one IMU period.
    pub horizon: f64,
    /// The encoder filter.
    pub joints: JointFilterConfig,
    /// The validity rule's position bound (m): the estimate is valid once a pose sample has
    /// been fused and every position std is below this.
    pub valid_position_std: f64,
    /// The validity rule's attitude bound (rad): every attitude std must also be below this.
    pub valid_attitude_std: f64,
    /// The ground pre-roll (s, default 0: none): for this long before the run's `t = 0` the
    /// vehicle rests at its initial pose and every onboard sensor, with its noise, biases and
    /// latency, feeds the estimator, which starts at `-pre_roll` (its alignment on the
    /// ground). With `px4-ekf2` it replaces EKF2's own pre-roll of exact samples.
    #[serde(skip_serializing_if = "is_zero")]
    pub pre_roll: f64,
    /// PX4's EKF2 parameters the scene sets (`[estimator.px4]`, by PX4's names); read only
    /// with `type = "px4-ekf2"`.
    #[serde(skip_serializing_if = "Px4Params::is_empty")]
    pub px4: Px4Params,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        Self {
            kind: EstimatorKind::Eskf,
            imu: ImuNoise::default(),
            initial_std: InitialStd::default(),
            horizon: 0.25,
            joints: JointFilterConfig::default(),
            valid_position_std: 0.05,
            valid_attitude_std: 0.05,
            pre_roll: 0.0,
            px4: Px4Params::default(),
        }
    }
}

/// The longest horizon accepted (s), which bounds the history's memory.
pub const MAX_HORIZON: f64 = 10.0;

/// The longest ground pre-roll accepted (s), for either estimator: PX4's EKF2 needs about
/// 11 s to pass its GNSS checks, and its time stamps start 60 s before the run (`px4::ekf2`'s
/// `TIME_OFFSET_US`: a zero stamp means "no sample" to PX4).
pub const MAX_PRE_ROLL: f64 = 50.0;

impl EstimatorConfig {
    /// Checks every field; the error names it (`estimator.imu.gyro_noise_density`). Every
    /// noise and std has the upper bound of its quantity ([`uam_model::onboard::bounds`], the
    /// same as the sensors' keys of that quantity), so that no covariance the filter squares
    /// from it overflows.
    pub fn validate(&self) -> Result<(), EstimateError> {
        use uam_model::onboard::bounds::*;
        self.kind.check(self.kind.compiled_in())?;
        let non_negative = [
            (
                "imu.gyro_noise_density",
                self.imu.gyro_noise_density,
                MAX_GYRO_NOISE_DENSITY,
                "rad/s/sqrt(Hz)",
            ),
            (
                "imu.gyro_bias_walk",
                self.imu.gyro_bias_walk,
                MAX_GYRO_RANDOM_WALK,
                "rad/s^2/sqrt(Hz)",
            ),
            (
                "imu.accel_noise_density",
                self.imu.accel_noise_density,
                MAX_ACCEL_NOISE_DENSITY,
                "m/s^2/sqrt(Hz)",
            ),
            (
                "imu.accel_bias_walk",
                self.imu.accel_bias_walk,
                MAX_ACCEL_RANDOM_WALK,
                "m/s^3/sqrt(Hz)",
            ),
            (
                "joints.noise_std",
                self.joints.noise_std,
                MAX_JOINT_ANGLE_STD,
                "rad",
            ),
        ];
        for (name, value, max, unit) in non_negative {
            if !(value.is_finite() && (0.0..=max).contains(&value)) {
                return Err(invalid(
                    name,
                    format!(
                        "{value} must be finite and >= 0, at most {max} {unit} (a physical bound, docs/scenes.md)"
                    ),
                ));
            }
        }
        let positive = [
            (
                "initial_std.position",
                self.initial_std.position,
                MAX_POSITION_STD,
                "m",
            ),
            (
                "initial_std.velocity",
                self.initial_std.velocity,
                MAX_VELOCITY_STD,
                "m/s",
            ),
            (
                "initial_std.attitude",
                self.initial_std.attitude,
                MAX_ATTITUDE_STD,
                "rad",
            ),
            (
                "initial_std.gyro_bias",
                self.initial_std.gyro_bias,
                MAX_GYRO_BIAS_STD,
                "rad/s",
            ),
            (
                "initial_std.accel_bias",
                self.initial_std.accel_bias,
                MAX_ACCEL_BIAS_STD,
                "m/s^2",
            ),
            (
                "initial_std.baro_bias",
                self.initial_std.baro_bias,
                MAX_POSITION_STD,
                "m",
            ),
            (
                "joints.acceleration_density",
                self.joints.acceleration_density,
                MAX_JOINT_ACCELERATION_DENSITY,
                "rad/s^2/sqrt(Hz)",
            ),
            (
                "joints.initial_rate_std",
                self.joints.initial_rate_std,
                MAX_JOINT_RATE_STD,
                "rad/s",
            ),
            (
                "valid_position_std",
                self.valid_position_std,
                MAX_POSITION_STD,
                "m",
            ),
            (
                "valid_attitude_std",
                self.valid_attitude_std,
                MAX_ATTITUDE_STD,
                "rad",
            ),
        ];
        for (name, value, max, unit) in positive {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(invalid(
                    name,
                    format!(
                        "{value} must be finite and > 0, at most {max} {unit} (a physical bound, docs/scenes.md)"
                    ),
                ));
            }
        }
        if !(self.horizon.is_finite() && (0.0..=MAX_HORIZON).contains(&self.horizon)) {
            return Err(invalid(
                "horizon",
                format!("{} s must be in [0, {MAX_HORIZON}]", self.horizon),
            ));
        }
        self.px4.validate()?;
        if self.kind == EstimatorKind::Eskf && !self.px4.is_empty() {
            return Err(invalid(
                "px4",
                "is read only with type = \"px4-ekf2\" (PX4's parameters; the ESKF has its own keys)".into(),
            ));
        }
        if !(self.pre_roll.is_finite() && (0.0..=MAX_PRE_ROLL).contains(&self.pre_roll)) {
            return Err(invalid(
                "pre_roll",
                format!("{} s must be in [0, {MAX_PRE_ROLL}]", self.pre_roll),
            ));
        }
        Ok(())
    }
}

fn invalid(name: &str, problem: String) -> EstimateError {
    EstimateError::InvalidConfig {
        field: format!("estimator.{name}"),
        problem,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_valid() {
        assert_eq!(EstimatorConfig::default().validate(), Ok(()));
    }

    #[test]
    fn a_toml_table_reads_with_defaults_and_refuses_unknown_keys() {
        let c: EstimatorConfig =
            toml::from_str("horizon = 0.5\n[imu]\ngyro_bias_walk = 1e-4\n").expect("valid table");
        assert_eq!(c.horizon, 0.5);
        assert_eq!(c.imu.gyro_bias_walk, 1e-4);
        assert_eq!(c.imu.gyro_noise_density, DEFAULT_GYRO_NOISE_DENSITY);
        assert_eq!(c.joints, JointFilterConfig::default());
        let e = toml::from_str::<EstimatorConfig>("[imu]\ngyro_noise = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("gyro_noise"), "{e}");
    }

    #[test]
    fn a_bad_field_is_named() {
        let c = EstimatorConfig {
            horizon: -1.0,
            ..EstimatorConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(e.starts_with("estimator.horizon:"), "{e}");
        for bad in [-0.5, f64::NAN, MAX_PRE_ROLL + 1.0] {
            let c = EstimatorConfig {
                pre_roll: bad,
                ..EstimatorConfig::default()
            };
            let e = c.validate().unwrap_err().to_string();
            assert!(e.starts_with("estimator.pre_roll:"), "{e}");
        }
        let mut c = EstimatorConfig::default();
        c.imu.accel_bias_walk = f64::NAN;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.starts_with("estimator.imu.accel_bias_walk:"), "{e}");
        let mut c = EstimatorConfig::default();
        c.initial_std.attitude = 0.0;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.starts_with("estimator.initial_std.attitude:"), "{e}");
    }

    #[test]
    fn the_type_reads_from_toml_and_defaults_to_the_eskf() {
        let c: EstimatorConfig = toml::from_str("").expect("empty table");
        assert_eq!(c.kind, EstimatorKind::Eskf);
        let c: EstimatorConfig = toml::from_str("type = \"px4-ekf2\"\n").expect("px4-ekf2");
        assert_eq!(c.kind, EstimatorKind::Px4Ekf2);
        let e = toml::from_str::<EstimatorConfig>("type = \"ekf3\"\n").unwrap_err();
        assert!(e.to_string().contains("ekf3"), "{e}");
    }

    #[test]
    fn a_type_not_compiled_in_is_refused_naming_the_feature() {
        // What a build without the feature says (checked in every build: `check` takes the
        // build's answer as an argument).
        let e = EstimatorKind::Px4Ekf2.check(false).unwrap_err().to_string();
        assert!(e.starts_with("estimator.type:"), "{e}");
        assert!(
            e.contains("\"px4-ekf2\" is not compiled into this build"),
            "{e}"
        );
        assert!(e.contains("cargo feature `px4-ekf2`"), "{e}");
        assert_eq!(EstimatorKind::Px4Ekf2.check(true), Ok(()));
        assert_eq!(EstimatorKind::Eskf.check(false), Ok(()));
        // And this build's answer is the feature's.
        let c = EstimatorConfig {
            kind: EstimatorKind::Px4Ekf2,
            ..EstimatorConfig::default()
        };
        assert_eq!(c.validate().is_ok(), cfg!(feature = "px4-ekf2"));
    }
}
