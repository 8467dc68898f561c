//! Onboard sensing (`sensing = "onboard"`): the sensors as components, each with its own rate,
//! latency and noise model, one per file, delivering [`Readings`] once per control period:
//!
//! - [`imu`]: gyro and accelerometer every period (white noise, bias instability, turn-on
//!   bias, scale error, range; RotorS's ADIS16448 defaults);
//! - [`pose_source`]: motion capture (position and attitude) or GNSS (position, and velocity
//!   where configured), at their rate, delayed by their latency;
//! - [`encoders`]: the joint angles, quantised;
//! - [`magnetometer`]: the Earth's field in the body frame (a heading source outdoors);
//! - [`barometer`]: pressure altitude;
//! - [`force_sensor`]: the wrist force sensor (the contact force on the tool), which runs
//!   with either sensing model;
//! - [`schedule`]: when a periodic sensor takes a sample on the control grid and when it
//!   arrives.
//!
//! Each sensor draws from its own seeded stream ([`Rng::stream`] with a tag per sensor), so a
//! run is reproducible from its seed and adding a sensor does not change another's noise. The
//! paper's sensor model ([`crate::sensors`]) is untouched by this module.

pub mod barometer;
pub mod bounds;
pub mod encoders;
pub mod force_sensor;
pub mod imu;
pub mod magnetometer;
pub mod pose_source;
pub mod schedule;

use nalgebra::{Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

pub use barometer::{Barometer, BarometerConfig};
pub use encoders::{EncoderConfig, Encoders};
pub use force_sensor::{ForceSensor, ForceSensorConfig, SensorFrame, Wrench};
pub use imu::{Imu, ImuConfig};
pub use magnetometer::{Magnetometer, MagnetometerConfig};
pub use pose_source::{GnssConfig, MocapConfig, PoseSource};

use crate::error::ModelError;
use crate::readings::Readings;
use crate::rng::Rng;
use crate::sensors::TrueState;

/// The IMU's stream tag ("IMU").
const IMU_STREAM: u64 = 0x0049_4D55;
/// The mocap's stream tag ("MOCAP").
const MOCAP_STREAM: u64 = 0x4D_4F43_4150;
/// The GNSS receiver's stream tag ("GNSS").
const GNSS_STREAM: u64 = 0x474E_5353;
/// The magnetometer's stream tag ("MAG").
const MAGNETOMETER_STREAM: u64 = 0x4D_4147;
/// The barometer's stream tag ("BARO").
const BAROMETER_STREAM: u64 = 0x4241_524F;

/// The onboard sensors of a run (the scene's `[sensors]` tables). Default: the ADIS16448-class
/// IMU, 12-bit encoders every period, no pose source.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {
    /// The IMU.
    pub imu: ImuConfig,
    /// A motion-capture pose source.
    pub mocap: Option<MocapConfig>,
    /// A GNSS pose source (at most one pose source per run).
    pub gnss: Option<GnssConfig>,
    /// The joint encoders.
    pub encoders: EncoderConfig,
    /// A magnetometer (a heading source).
    pub magnetometer: Option<MagnetometerConfig>,
    /// A barometer.
    pub barometer: Option<BarometerConfig>,
}

impl SensorsConfig {
    /// Checks every sensor against the run's `duration` (s) and control period `control_dt`
    /// (s), and that at most one pose source is set; the error names the field
    /// (`sensors.mocap.latency`).
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        if !(control_dt.is_finite() && control_dt > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "control_dt".into(),
                detail: format!("{control_dt} s must be finite and > 0"),
            });
        }
        self.imu.validate()?;
        if let Some(m) = &self.mocap {
            m.validate(duration, control_dt)?;
        }
        if let Some(g) = &self.gnss {
            g.validate(duration, control_dt)?;
        }
        if self.mocap.is_some() && self.gnss.is_some() {
            return Err(ModelError::InvalidParameter {
                name: "sensors.gnss".into(),
                detail: "only one pose source per run, and sensors.mocap is set".into(),
            });
        }
        if let Some(m) = &self.magnetometer {
            m.validate(duration, control_dt)?;
        }
        if let Some(b) = &self.barometer {
            b.validate(duration, control_dt)?;
        }
        self.encoders.validate(duration, control_dt)
    }

    /// Checks that what an estimator is given observes the heading: GNSS (position, and
    /// velocity) leaves yaw unobserved without a magnetometer or mocap. The error names
    /// `sensors.gnss`.
    pub fn validate_heading(&self) -> Result<(), ModelError> {
        if self.gnss.is_some() && self.mocap.is_none() && self.magnetometer.is_none() {
            return Err(ModelError::InvalidParameter {
                name: "sensors.gnss".into(),
                detail: "has no heading source: GNSS does not observe yaw; add [sensors.magnetometer] (or use [sensors.mocap])".into(),
            });
        }
        Ok(())
    }

    /// Whether a pose source (mocap or GNSS) is configured.
    pub fn has_pose_source(&self) -> bool {
        self.mocap.is_some() || self.gnss.is_some()
    }
}

/// The onboard sensors' state: read once per control period.
#[derive(Debug, Clone)]
pub struct OnboardSensors {
    gravity: f64,
    imu: Imu,
    pose: Option<PoseSource>,
    encoders: Encoders,
    magnetometer: Option<Magnetometer>,
    barometer: Option<Barometer>,
}

impl OnboardSensors {
    /// Sensors with `config` for a run with gravity `gravity` (m/s^2) and control period
    /// `control_dt` (s), seeded from `seed`. Checks the config's fields (not its timing
    /// against a run's duration: that is [`SensorsConfig::validate`]'s).
    pub fn new(
        config: &SensorsConfig,
        gravity: f64,
        control_dt: f64,
        seed: u64,
    ) -> Result<Self, ModelError> {
        config.validate(f64::INFINITY, control_dt)?;
        let pose = match (&config.mocap, &config.gnss) {
            (Some(m), _) => Some(PoseSource::mocap(m, Rng::stream(seed, MOCAP_STREAM))),
            (None, Some(g)) => Some(PoseSource::gnss(g, Rng::stream(seed, GNSS_STREAM))),
            (None, None) => None,
        };
        Ok(Self {
            gravity,
            imu: Imu::new(&config.imu, control_dt, Rng::stream(seed, IMU_STREAM)),
            pose,
            encoders: Encoders::new(&config.encoders, control_dt),
            magnetometer: config
                .magnetometer
                .as_ref()
                .map(|m| Magnetometer::new(m, Rng::stream(seed, MAGNETOMETER_STREAM))),
            barometer: config
                .barometer
                .as_ref()
                .map(|b| Barometer::new(b, Rng::stream(seed, BAROMETER_STREAM))),
        })
    }

    /// Reads every sensor for the control period starting at `truth.time`, with the state's
    /// `R_b` (`rotation`) and body angular velocity `omega_b` (rad/s) already evaluated.
    /// Call once per period, in time order.
    pub fn read(
        &mut self,
        truth: &TrueState,
        rotation: &Matrix3<f64>,
        omega_b: &Vector3<f64>,
    ) -> Readings {
        let t = truth.time;
        let q = &truth.q;
        let specific =
            rotation.transpose() * (truth.acceleration + Vector3::new(0.0, 0.0, self.gravity));
        let imu = self.imu.read(t, omega_b, &specific);
        let position = Vector3::new(q[0], q[1], q[2]);
        let velocity = Vector3::new(truth.qd[0], truth.qd[1], truth.qd[2]);
        let pose = self
            .pose
            .as_mut()
            .and_then(|p| p.read(t, &position, &velocity, rotation));
        let encoders = self.encoders.read(t, &Vector2::new(q[6], q[7]));
        let magnetometer = self.magnetometer.as_mut().and_then(|m| m.read(t, rotation));
        let barometer = self.barometer.as_mut().and_then(|b| b.read(t, q[2]));
        Readings {
            time: t,
            imu,
            pose,
            encoders,
            magnetometer,
            barometer,
        }
    }

    /// The IMU (its true biases, for comparing an estimate with them).
    pub fn imu(&self) -> &Imu {
        &self.imu
    }

    /// The barometer, if any (its bias now).
    pub fn barometer(&self) -> Option<&Barometer> {
        self.barometer.as_ref()
    }

    /// The pose source, if any (its sample counts).
    pub fn pose_source(&self) -> Option<&PoseSource> {
        self.pose.as_ref()
    }
}
