//! Onboard sensing's seam: the raw readings the onboard sensors deliver in one control period,
//! each stamped with the time it was **taken** (not the time it arrived), and the
//! [`StateEstimator`] trait that turns them into the [`Measurement`] a controller reads.
//!
//! In `sensing = "paper"` (the paper's model, [`crate::sensors`]) none of this is used: the
//! controller reads every signal, velocity included, with additive noise. In
//! `sensing = "onboard"` the sensors ([`crate::onboard`]) deliver [`Readings`] and an
//! estimator (the `uam-estimate` crate) fuses them; nothing but a GNSS receiver configured
//! with a `velocity_std` measures the body's velocity.
//!
//! Frames and units: the IMU's readings are in the body frame (gyro rad/s, accelerometer
//! specific force `R_b^T (a - g_vec)` m/s^2); poses are in the world frame (m; attitude as
//! the rotation `R_b` world <- body), a GNSS velocity too (m/s); the magnetometer's field is
//! in the body frame (uT), the barometer's height along world z (m); joint angles in rad.

use nalgebra::{Matrix3, UnitQuaternion, Vector2, Vector3};

use crate::interface::Measurement;

/// One IMU sample (gyro and accelerometer together), taken at `time`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// When it was taken (s).
    pub time: f64,
    /// Body angular velocity with the gyro's noise, bias, scale error and saturation (rad/s).
    pub gyro: Vector3<f64>,
    /// Specific force with the accelerometer's errors (m/s^2, body frame).
    pub accel: Vector3<f64>,
}

/// Which kind of pose source took a [`PoseSample`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseSourceKind {
    /// Motion capture: position and attitude.
    Mocap,
    /// GNSS: position only.
    Gnss,
}

/// A GNSS fix's type, as receivers and PX4's `sensor_gps.fix_type` report it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum GnssFix {
    /// A 2-D fix (no height).
    #[serde(rename = "2d")]
    Fix2d,
    /// A 3-D fix (standalone).
    #[default]
    #[serde(rename = "3d")]
    Fix3d,
    /// A differential (SBAS or DGPS) fix.
    #[serde(rename = "dgps")]
    Dgps,
    /// RTK with float ambiguities.
    #[serde(rename = "rtk-float")]
    RtkFloat,
    /// RTK with fixed ambiguities.
    #[serde(rename = "rtk-fixed")]
    RtkFixed,
}

impl GnssFix {
    /// PX4's number for it (`sensor_gps.fix_type`: 2 2-D, 3 3-D, 4 DGPS, 5 RTK float, 6 RTK
    /// fixed), also the CSV's `meas_gnss_fix`.
    pub fn px4_fix_type(self) -> u8 {
        match self {
            GnssFix::Fix2d => 2,
            GnssFix::Fix3d => 3,
            GnssFix::Dgps => 4,
            GnssFix::RtkFloat => 5,
            GnssFix::RtkFixed => 6,
        }
    }
}

/// The quality fields a GNSS receiver reports with each fix (its declared accuracies are the
/// sample's stds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssQuality {
    /// The fix's type.
    pub fix: GnssFix,
    /// Satellites used in the fix.
    pub satellites: u8,
    /// Position dilution of precision.
    pub pdop: f64,
}

/// One pose sample, taken at `time` and delivered at `arrival` (`arrival - time` is the
/// source's latency: an estimator must fuse it at `time`, not at `arrival`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSample {
    /// The source that took it.
    pub source: PoseSourceKind,
    /// When it was taken (s).
    pub time: f64,
    /// When it reached the estimator (s), `>= time`.
    pub arrival: f64,
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// The position noise's standard deviation per axis (m), as the source is configured.
    pub position_std: Vector3<f64>,
    /// Body attitude `R_b` (world <- body); `None` for a position-only source (GNSS).
    pub attitude: Option<UnitQuaternion<f64>>,
    /// The attitude noise's standard deviation per axis (rad, a small rotation about the
    /// body axes: `R_measured = R_b Exp(delta)`); zero where there is no attitude.
    pub attitude_std: Vector3<f64>,
    /// Body velocity (m/s, world) where the source measures it (GNSS with a
    /// `velocity_std`); `None` otherwise.
    pub velocity: Option<Vector3<f64>>,
    /// The velocity noise's standard deviation per axis (m/s); zero where there is no
    /// velocity.
    pub velocity_std: Vector3<f64>,
    /// A GNSS fix's quality fields; `None` for mocap.
    pub quality: Option<GnssQuality>,
}

/// One magnetometer sample, taken at `time` and delivered at `arrival`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetometerSample {
    /// When it was taken (s).
    pub time: f64,
    /// When it reached the estimator (s), `>= time`.
    pub arrival: f64,
    /// The field in the body frame with the sensor's errors (uT).
    pub field: Vector3<f64>,
    /// The reference field the sensor is configured with (uT, world frame), what an
    /// estimator compares `R_b^T m_w` with.
    pub reference: Vector3<f64>,
    /// The white noise's standard deviation per axis (uT).
    pub noise_std: f64,
}

/// One barometer sample, taken at `time` and delivered at `arrival`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarometerSample {
    /// When it was taken (s).
    pub time: f64,
    /// When it reached the estimator (s), `>= time`.
    pub arrival: f64,
    /// Pressure altitude: the body's height (world z) with the sensor's noise, bias and
    /// ground-effect error (m).
    pub height: f64,
    /// The white noise's standard deviation (m).
    pub noise_std: f64,
    /// The bias random walk's density (m/sqrt(s)), for an estimator's bias state.
    pub bias_walk: f64,
}

/// One joint-encoder sample, taken at `time`, delivered at `arrival`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncoderSample {
    /// When it was taken (s).
    pub time: f64,
    /// When it reached the estimator (s), `>= time`.
    pub arrival: f64,
    /// Quantised joint angles `[theta1, theta2]` (rad).
    pub angles: Vector2<f64>,
    /// The quantisation step (rad): the reading is a multiple of it.
    pub resolution: f64,
}

/// That the vehicle is known to rest (on its pad, before take-off: the ground pre-roll), at
/// `time`: a zero-velocity pseudo-measurement that no sensor takes, with the std an
/// estimator is to give it. PX4's EKF2 fuses the same at rest (its zero-velocity update).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationarySample {
    /// When it holds (s).
    pub time: f64,
    /// When it reached the estimator (s), `>= time`.
    pub arrival: f64,
    /// The std of the zero velocity per axis (m/s): what the rest allows (vibration, wind).
    pub velocity_std: f64,
}

/// One sample of an onboard sensor other than the IMU, as it arrives: what a
/// [`Readings`] list holds. A new kind of sample is a variant here (with its arms in
/// [`Sample::time`], [`Sample::arrival`] and [`Sample::set_time`]); an estimator that fuses it
/// adds its update, nothing else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    /// A pose source's sample (mocap, GNSS; [`PoseSample::source`] says which).
    Pose(PoseSample),
    /// A joint-encoder sample.
    Encoders(EncoderSample),
    /// A magnetometer sample.
    Magnetometer(MagnetometerSample),
    /// A barometer sample.
    Barometer(BarometerSample),
    /// The vehicle rests (the ground pre-roll's pseudo-measurement, from no sensor).
    Stationary(StationarySample),
}

impl Sample {
    /// When it was taken (s).
    pub fn time(&self) -> f64 {
        match self {
            Sample::Pose(s) => s.time,
            Sample::Encoders(s) => s.time,
            Sample::Magnetometer(s) => s.time,
            Sample::Barometer(s) => s.time,
            Sample::Stationary(s) => s.time,
        }
    }

    /// When it reached the estimator (s), `>= time`.
    pub fn arrival(&self) -> f64 {
        match self {
            Sample::Pose(s) => s.arrival,
            Sample::Encoders(s) => s.arrival,
            Sample::Magnetometer(s) => s.arrival,
            Sample::Barometer(s) => s.arrival,
            Sample::Stationary(s) => s.arrival,
        }
    }

    /// Sets the time it was taken (s): an estimator snapping a stamp within rounding of an
    /// IMU sample's onto it.
    pub fn set_time(&mut self, time: f64) {
        match self {
            Sample::Pose(s) => s.time = time,
            Sample::Encoders(s) => s.time = time,
            Sample::Magnetometer(s) => s.time = time,
            Sample::Barometer(s) => s.time = time,
            Sample::Stationary(s) => s.time = time,
        }
    }
}

/// The most samples one period's [`Readings`] holds (each sensor delivers at most one per
/// period; [`crate::onboard::REGISTRY`] has fewer sensors than this).
pub const MAX_SAMPLES: usize = 8;

/// The samples that arrived in one period, in the order of the sensors' registration
/// ([`crate::onboard::REGISTRY`]): a fixed-capacity list, so a period allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Samples {
    items: [Option<Sample>; MAX_SAMPLES],
    len: usize,
}

impl Default for Samples {
    fn default() -> Self {
        Self {
            items: [None; MAX_SAMPLES],
            len: 0,
        }
    }
}

impl Samples {
    /// Appends `sample`; whether it was added (not if the list already holds
    /// [`MAX_SAMPLES`]).
    pub fn push(&mut self, sample: Sample) -> bool {
        if self.len == MAX_SAMPLES {
            return false;
        }
        self.items[self.len] = Some(sample);
        self.len += 1;
        true
    }

    /// How many samples it holds.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The samples, in arrival order.
    pub fn iter(&self) -> impl Iterator<Item = &Sample> {
        self.items[..self.len].iter().flatten()
    }

    /// The samples, in arrival order, to change.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut Sample> {
        self.items[..self.len].iter_mut().flatten()
    }

    /// The last sample pushed, if any.
    pub fn last(&self) -> Option<&Sample> {
        self.len.checked_sub(1).and_then(|k| self.items[k].as_ref())
    }

    /// Keeps only the samples for which `keep` is true, in order.
    pub fn retain(&mut self, mut keep: impl FnMut(&Sample) -> bool) {
        let mut n = 0;
        for k in 0..self.len {
            if let Some(s) = self.items[k].take()
                && keep(&s)
            {
                self.items[n] = Some(s);
                n += 1;
            }
        }
        self.len = n;
    }
}

/// What the onboard sensors deliver at the start of one control period (at `time`): the IMU
/// every period, and the list of the other sensors' samples that arrived now (a pose, encoder,
/// magnetometer or barometer sample only in the periods one arrives; any mix of pose sources).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    /// The period's start (s).
    pub time: f64,
    /// The IMU sample taken now.
    pub imu: ImuSample,
    /// The samples that arrived now (each taken its sensor's latency earlier).
    pub samples: Samples,
}

impl Readings {
    /// The readings of the period at `time` (s) with the IMU sample `imu` and no other sample.
    pub fn new(time: f64, imu: ImuSample) -> Self {
        Self {
            time,
            imu,
            samples: Samples::default(),
        }
    }

    /// These readings with `sample` added (see [`Samples::push`]: one past [`MAX_SAMPLES`]
    /// is left out).
    pub fn with(mut self, sample: Sample) -> Self {
        let _ = self.samples.push(sample);
        self
    }

    /// The pose samples that arrived now, in arrival order (mocap before GNSS).
    pub fn poses(&self) -> impl Iterator<Item = &PoseSample> {
        self.samples.iter().filter_map(|s| match s {
            Sample::Pose(p) => Some(p),
            _ => None,
        })
    }

    /// The first pose sample that arrived now, if any.
    pub fn pose(&self) -> Option<&PoseSample> {
        self.poses().next()
    }

    /// The encoder sample that arrived now, if any.
    pub fn encoders(&self) -> Option<&EncoderSample> {
        self.samples.iter().find_map(|s| match s {
            Sample::Encoders(e) => Some(e),
            _ => None,
        })
    }

    /// The magnetometer sample that arrived now, if any.
    pub fn magnetometer(&self) -> Option<&MagnetometerSample> {
        self.samples.iter().find_map(|s| match s {
            Sample::Magnetometer(m) => Some(m),
            _ => None,
        })
    }

    /// The barometer sample that arrived now, if any.
    pub fn barometer(&self) -> Option<&BarometerSample> {
        self.samples.iter().find_map(|s| match s {
            Sample::Barometer(b) => Some(b),
            _ => None,
        })
    }
}

/// The estimator's state and its uncertainty at one instant, for outputs and consistency
/// checks (never for a controller: a controller gets the [`Measurement`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The time it refers to (s).
    pub time: f64,
    /// Whether the estimator considers itself aligned (its outputs usable).
    pub valid: bool,
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Body attitude `R_b`.
    pub attitude: UnitQuaternion<f64>,
    /// Gyro bias (rad/s, body).
    pub gyro_bias: Vector3<f64>,
    /// Accelerometer bias (m/s^2, body).
    pub accel_bias: Vector3<f64>,
    /// Standard deviations of the errors: position (m), velocity (m/s), attitude (rad, the
    /// error rotation's axes), gyro bias, accelerometer bias, each per axis.
    pub position_std: Vector3<f64>,
    /// See [`Estimate::position_std`].
    pub velocity_std: Vector3<f64>,
    /// See [`Estimate::position_std`].
    pub attitude_std: Vector3<f64>,
    /// See [`Estimate::position_std`].
    pub gyro_bias_std: Vector3<f64>,
    /// See [`Estimate::position_std`].
    pub accel_bias_std: Vector3<f64>,
    /// Joint angles `[theta1, theta2]` (rad) and rates (rad/s) from the encoder filter.
    pub joint_positions: Vector2<f64>,
    /// See [`Estimate::joint_positions`].
    pub joint_velocities: Vector2<f64>,
    /// The position/velocity block's error covariance (6x6 as rows: position then velocity),
    /// for NEES.
    pub pv_covariance: [[f64; 6]; 6],
    /// The attitude error's covariance (rad^2).
    pub attitude_covariance: Matrix3<f64>,
}

/// The normalised innovation of one update (a pose, magnetometer or barometer sample), for
/// NIS checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Innovation {
    /// The sample's time stamp (s).
    pub time: f64,
    /// `nu^T S^-1 nu`.
    pub nis: f64,
    /// The innovation's dimension (1: barometer; 3: position only, or the magnetometer's
    /// field; 6: position and attitude, or GNSS position and velocity).
    pub dim: usize,
}

/// Turns the onboard sensors' [`Readings`] into what a controller reads. Called once per
/// control period, in time order. `Send`, so an episode can run on a worker thread.
pub trait StateEstimator: Send {
    /// Short name (`eskf`).
    fn name(&self) -> &str;
    /// Takes one period's readings; returns the controller's measurement at `readings.time`:
    /// the estimated position, attitude (ZYX Euler) and velocity, the bias-corrected gyro and
    /// accelerometer readings, and the filtered joint angles and rates.
    fn update(&mut self, readings: &Readings) -> Measurement;
    /// The estimate at the last update (with its uncertainty).
    fn estimate(&self) -> Estimate;
    /// The pose updates fused during the last [`StateEstimator::update`] call (empty if none),
    /// with their normalised innovations.
    fn innovations(&self) -> &[Innovation];
    /// Why the estimator has failed, if it has (its own health check: a covariance that is
    /// not finite or not positive); from then on its estimate is never valid and a run stops
    /// as diverged. `None` by default: an estimator without such a check never fails.
    fn failure(&self) -> Option<&str> {
        None
    }
}
