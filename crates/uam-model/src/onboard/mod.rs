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
//! Every sensor implements [`OnboardSensor`] and is listed once in [`REGISTRY`]
//! ([`sensor`]): building them, reading them each period, validating `[sensors]` and the CSV's
//! onboard columns iterate over that list. Each sensor draws from its own seeded stream
//! ([`Rng::stream`] with its registration's tag), so a run is reproducible from its seed and
//! adding a sensor does not change another's noise. The paper's sensor model
//! ([`crate::sensors`]) is untouched by this module.

pub mod barometer;
pub mod bounds;
pub mod encoders;
pub mod force_sensor;
pub mod imu;
pub mod magnetometer;
pub mod pose_source;
pub mod schedule;
pub mod sensor;

use nalgebra::{Matrix3, Vector2, Vector3};

use serde::{Deserialize, Serialize};

pub use barometer::{Barometer, BarometerConfig};
pub use encoders::{EncoderConfig, Encoders};
pub use force_sensor::{ForceSensor, ForceSensorConfig, SensorFrame, Wrench};
pub use imu::{Imu, ImuConfig};
pub use magnetometer::{Magnetometer, MagnetometerConfig};
pub use pose_source::{GnssConfig, MocapConfig, PoseSource};
pub use sensor::{Column, OnboardSensor, REGISTRY, Registration, SensorSet, Truth};

use crate::error::ModelError;
use crate::readings::{ImuSample, MAX_SAMPLES, Readings, Sample};
use crate::rng::Rng;
use crate::sensors::TrueState;

/// The onboard sensors of a run (the scene's `[sensors]` tables). Default: the ADIS16448-class
/// IMU, 12-bit encoders every period, no pose source.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsConfig {
    /// The IMU.
    pub imu: ImuConfig,
    /// A motion-capture pose source.
    pub mocap: Option<MocapConfig>,
    /// A GNSS pose source (with or without mocap).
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
    /// (s), each by its registration's validator ([`REGISTRY`]); the error names the field
    /// (`sensors.mocap.latency`). Any mix of pose sources is allowed.
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        if !(control_dt.is_finite() && control_dt > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "control_dt".into(),
                detail: format!("{control_dt} s must be finite and > 0"),
            });
        }
        REGISTRY
            .iter()
            .try_for_each(|r| (r.validate)(self, duration, control_dt))
    }

    /// The registered sensors this config sets.
    pub fn configured(&self) -> SensorSet {
        REGISTRY
            .iter()
            .enumerate()
            .filter(|(_, r)| (r.configured)(self))
            .fold(SensorSet::default(), |set, (k, _)| set.with(k))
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

/// The onboard sensors' state: read once per control period, in [`REGISTRY`]'s order.
#[derive(Debug)]
pub struct OnboardSensors {
    gravity: f64,
    /// The configured sensors with their indices in [`REGISTRY`].
    sensors: Vec<(usize, Box<dyn OnboardSensor>)>,
    /// The latest sample each registered sensor delivered (by its index in [`REGISTRY`]).
    latest: [Option<Sample>; MAX_SAMPLES],
    set: SensorSet,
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
        let sensors = REGISTRY
            .iter()
            .enumerate()
            .filter_map(|(k, r)| {
                (r.build)(config, control_dt, Rng::stream(seed, r.stream)).map(|s| (k, s))
            })
            .collect();
        Ok(Self {
            gravity,
            sensors,
            latest: [None; MAX_SAMPLES],
            set: config.configured(),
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
        let truth = Truth {
            time: t,
            position: Vector3::new(q[0], q[1], q[2]),
            velocity: Vector3::new(truth.qd[0], truth.qd[1], truth.qd[2]),
            rotation: *rotation,
            omega_b: *omega_b,
            specific_force: rotation.transpose()
                * (truth.acceleration + Vector3::new(0.0, 0.0, self.gravity)),
            joints: Vector2::new(q[6], q[7]),
        };
        let imu = ImuSample {
            time: t,
            gyro: Vector3::zeros(),
            accel: Vector3::zeros(),
        };
        let mut readings = Readings::new(t, imu);
        for (k, sensor) in &mut self.sensors {
            let before = readings.samples.len();
            sensor.sample(&truth, &mut readings);
            if readings.samples.len() > before {
                self.latest[*k] = readings.samples.last().copied();
            }
        }
        readings
    }

    /// The configured sensors.
    pub fn set(&self) -> SensorSet {
        self.set
    }

    /// The latest sample each registered sensor delivered so far, by its index in
    /// [`REGISTRY`] (`None` before its first, or where it is not configured).
    pub fn latest(&self) -> &[Option<Sample>; MAX_SAMPLES] {
        &self.latest
    }

    /// The configured sensor of type `T`, if any (the first, in [`REGISTRY`]'s order).
    fn find<T: 'static>(&self) -> Option<&T> {
        self.sensors
            .iter()
            .find_map(|(_, s)| s.as_any().downcast_ref::<T>())
    }

    /// The IMU (its true biases, for comparing an estimate with them).
    pub fn imu(&self) -> &Imu {
        self.find::<Imu>()
            .expect("the IMU is always configured (its registration says so)")
    }

    /// The barometer, if any (its bias now).
    pub fn barometer(&self) -> Option<&Barometer> {
        self.find::<Barometer>()
    }

    /// The pose sources (mocap, then GNSS; their sample counts).
    pub fn pose_sources(&self) -> impl Iterator<Item = &PoseSource> {
        self.sensors
            .iter()
            .filter_map(|(_, s)| s.as_any().downcast_ref::<PoseSource>())
    }

    /// The first pose source, if any (mocap where both are set).
    pub fn pose_source(&self) -> Option<&PoseSource> {
        self.find::<PoseSource>()
    }
}
