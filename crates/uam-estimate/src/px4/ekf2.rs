//! PX4's EKF2 behind [`StateEstimator`]: the same readings as the ESKF, fed to PX4's filter
//! (the `ekf2` crate, a safe wrapper over PX4's C++) through the frame adapter
//! ([`super::frames`]).
//!
//! **Clock.** EKF2 runs on the simulated clock: every sample is stamped with the time it was
//! **taken** (`time`, s) as an integer count of microseconds, `round(time * 1e6)` plus
//! [`TIME_OFFSET_US`] (PX4 reads a zero time stamp as "never"). The IMU's readings are held
//! over the period before them: the sample of period `k` is the delta angle `gyro dt` and the
//! delta velocity `accel dt` with `dt = t_k - t_(k-1)` (the configured control period for the
//! first), stamped `t_k`. EKF2 down-samples them to its own prediction rate
//! (`EKF2_PREDICT_US`, 10 ms: 100 Hz) and reports its state at the latest IMU sample through
//! its output predictor.
//!
//! **Delays.** EKF2 fuses every aiding sample on a delayed time horizon, from ring buffers,
//! at its (time-stamp) time; the horizon trails the latest IMU sample by `EKF2_DELAY_MAX`.
//! Because the samples carry their taken time, each sensor's own delay parameter
//! (`EKF2_EV_DELAY`, `EKF2_GPS_DELAY`, `EKF2_MAG_DELAY`, `EKF2_BARO_DELAY`) is set to 0, and
//! the horizon (`EkfConfig::delay_max_ms`, fixed when the filter is made) to the slowest
//! configured sensor's latency plus two prediction periods ([`Px4Sensors::delay_max_ms`]).
//!
//! **Inputs.** Mocap as external vision: position and attitude in NED with their configured
//! variances (no velocity: `EKF2_EV_CTRL` = horizontal and vertical position and yaw;
//! `EKF2_HGT_REF` = vision). GNSS through `set_gps_data`: the position as latitude, longitude
//! and altitude about [`super::geodetic::PX4_SITL_HOME`] (the filter's global origin, set
//! before the first fix), `hacc`/`vacc` the configured stds, the velocity where the receiver
//! has one (else `EKF2_GPS_CTRL` without velocity), and the fix's quality fields (by default
//! 16 satellites, PDOP 1, a 3-D fix; PX4 checks them against `EKF2_REQ_NSATS` and
//! `EKF2_REQ_PDOP` before it uses GNSS). The
//! magnetometer's field (uT to gauss, FLU to FRD), with `EKF2_DECL_TYPE` = 2 (the saved
//! declination) and
//! `EKF2_MAG_DECL` the declination of the scene's reference field (uam's world names no
//! place, so the world magnetic model's declination would not be this field's). The
//! barometer's height as the origin's altitude plus the height.
//!
//! **Parameters set from the scene's sensors**, as a PX4 user sets them for their hardware:
//! `EKF2_GBIAS_INIT` and `EKF2_ABIAS_INIT` from the IMU's turn-on bias stds (PX4's 0.1 rad/s
//! is eleven times the ADIS16448's 0.5 deg/s: with it, the magnetometer's fusion, which
//! updates every state but the tilt, poured heading innovations into the gyro biases and the
//! tilt drifted by 0.1 rad outdoors: with the two GNSS floors below, the cause of the
//! outdoor run's crash at 12.3 s), `EKF2_BARO_NOISE` from the
//! barometer's noise std (PX4's 3.5 m is a consumer barometer under propwash), and with GNSS
//! `EKF2_GPS_P_NOISE` and `EKF2_GPS_V_NOISE` from the receiver's horizontal and velocity stds
//! (floors: EKF2 takes the larger of the parameter and a fix's declared accuracy; PX4's
//! velocity floor 0.3 m/s would hide the receiver's 0.05 m/s). `EKF2_MAG_NOISE` stays at
//! PX4's 0.05 gauss: the LIS3MDL's 0.0041 gauss made the outdoor runs worse (tilt RMS 0.1
//! rad, two of four seeds lost), PX4's floor standing for the disturbances a real airframe
//! adds. Every other parameter is PX4's default (noise floors such as `EKF2_EVP_NOISE` 0.1 m
//! included). Last, the parameters the scene sets by PX4's names (`[estimator.px4]`,
//! [`crate::px4_params`]) override all of these.
//!
//! **Outputs.** The [`Estimate`]: EKF2's output-predictor state converted back, with its
//! variances: position and velocity per axis (`pos_variance`, `vel_variance`, NED, so the
//! position/velocity covariance is diagonal here), attitude per body axis (`rot_var_body`),
//! bias variances. `valid` = EKF2's attitude and local position validity
//! (`attitude_valid() && local_position_valid()`, tilt aligned and neither horizontal nor
//! vertical position dead-reckoning too long). Until it is first valid the controller's
//! measurement holds the initial state (as a flight stack would not fly an unaligned
//! filter); from then on it is EKF2's. No innovations are reported (EKF2's test ratios are
//! not NIS). Joint angles: the encoder filter ([`crate::joints`]) unchanged.
//!
//! **Pre-roll.** EKF2 starts from nothing (it levels from the accelerometer, takes yaw and
//! position from its aiding), so before the run's `t = 0` it is fed the vehicle at rest on
//! the ground at the initial state ([`Px4Sensors::pre_roll`]) until it is valid and fuses
//! every configured aiding source (its control-status bits: `EV_POS`, or `GNSS_POS` and
//! `GNSS_VEL`, and `BARO_HGT`; GNSS needs PX4's 10 s of passed checks), plus
//! [`PRE_ROLL_MARGIN`]; then it is told the vehicle is airborne. The run's first sample is
//! stamped one period after the pre-roll's last, so EKF2's clock has no gap (a gap of the
//! pre-roll's unused part, 19 s outdoors, timed GNSS fusion out at the start of the run). The
//! pre-roll's samples are exact: the real IMU's biases are drawn inside the run's sensor
//! suite, so EKF2 learns them in flight from the turn-on bias variances it is told. A scene's
//! ground pre-roll (`[estimator] pre_roll`, [`crate::new_estimator`]) replaces this one: EKF2
//! is then fed the real sensors from the pre-roll's start, and told it is on the ground and at
//! rest in every period whose readings carry a stationary sample.
//!
//! **Health.** After every update the covariance's diagonal is checked; once an entry is not
//! finite or not > 0 the estimator has failed for good ([`StateEstimator::failure`]).

use ekf2::types::{BaroSample, ExtVisionSample, GnssSample, ImuSample, MagSample};
use ekf2::{Ekf, EkfConfig, ExternalVisionControl, GnssControl, HeightReference};
use ekf2::{MagDeclinationControl, PositionFrame, VelocityFrame};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use uam_model::interface::Measurement;
use uam_model::math::euler_zyx;
use uam_model::onboard::SensorsConfig;
use uam_model::readings::{
    BarometerSample, EncoderSample, Estimate, GnssFix, GnssQuality, ImuSample as UamImu,
    Innovation, MagnetometerSample, PoseSample, PoseSourceKind, Readings, Sample, StateEstimator,
};

use super::frames::{
    enu_to_ned, flu_to_frd, frd_to_flu, from_f32, ned_to_enu, ned_variance_to_enu,
    quaternion_from_ned, quaternion_to_ned, to_f32,
};
use super::geodetic::{GeodeticOrigin, PX4_SITL_HOME};
use crate::config::EstimatorConfig;
use crate::error::EstimateError;
use crate::joints::JointFilter;
use crate::onboard::InitialState;
use crate::px4_params::Px4Params;

/// Added to every time stamp (us): PX4 takes a zero time stamp for "no sample yet", and the
/// pre-roll runs before the run's `t = 0`.
pub const TIME_OFFSET_US: u64 = 60_000_000;

pub use crate::config::MAX_PRE_ROLL;

/// How long the pre-roll goes on after EKF2 is valid and fuses every aiding source (s).
pub const PRE_ROLL_MARGIN: f64 = 1.0;

/// What EKF2 is told of a fix that carries no quality fields: a 3-D fix of 16 satellites at
/// PDOP 1 (`[sensors.gnss]`'s defaults).
pub const DEFAULT_GNSS_QUALITY: GnssQuality = GnssQuality {
    fix: GnssFix::Fix3d,
    satellites: 16,
    pdop: 1.0,
};

/// The smallest bias std EKF2 is told (rad/s or m/s^2): an ideal IMU's zero would leave the
/// bias states without variance.
pub const MIN_BIAS_STD: f64 = 1e-4;

/// The smallest measurement-noise floor EKF2 is told (m or m/s): a noiseless sensor's zero
/// would make its fusion singular.
pub const MIN_NOISE_STD: f64 = 1e-3;

/// EKF2's prediction period (us, `EKF2_PREDICT_US`'s default).
pub const PREDICT_US: i32 = 10_000;

/// What EKF2 must know of the sensors before its first sample (its buffers are sized when it
/// is made).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Px4Sensors {
    /// The control period (s): the IMU's first integration interval.
    pub period: f64,
    /// The largest latency of the configured aiding sensors (s).
    pub max_latency: f64,
    /// The pose source, if any.
    pub pose: Option<PoseSourceKind>,
    /// Whether the GNSS receiver measures velocity.
    pub gnss_velocity: bool,
    /// The magnetometer's reference field (uT, world: x east, y north, z up), if one is
    /// configured.
    pub magnetometer_field: Option<Vector3<f64>>,
    /// The pose source's stds as configured: position (m) and attitude (rad, mocap) per
    /// axis, velocity (m/s, GNSS with velocity), what the pre-roll's samples declare.
    pub position_std: Vector3<f64>,
    /// See [`Px4Sensors::position_std`].
    pub attitude_std: Vector3<f64>,
    /// See [`Px4Sensors::position_std`].
    pub velocity_std: Vector3<f64>,
    /// The GNSS receiver's quality fields (the pre-roll's exact fixes report them).
    pub gnss_quality: GnssQuality,
    /// Whether a barometer is configured.
    pub barometer: bool,
    /// The barometer's white-noise std (m), if one is configured: `EKF2_BARO_NOISE`.
    pub barometer_std: Option<f64>,
    /// The IMU's turn-on bias stds: gyro (rad/s) and accelerometer (m/s^2), per axis:
    /// `EKF2_GBIAS_INIT` and `EKF2_ABIAS_INIT`, the bias variances EKF2 starts from (and
    /// goes back to after the pre-roll).
    pub gyro_bias_std: f64,
    /// See [`Px4Sensors::gyro_bias_std`].
    pub accel_bias_std: f64,
    /// Whether the vehicle is airborne from the start (EKF2's in-air flag after the
    /// pre-roll).
    pub in_air: bool,
    /// The pre-roll's longest duration (s; 0: none): before the run's start EKF2 is fed the
    /// vehicle at rest on the ground at its initial state (exact IMU, pose, magnetometer and
    /// barometer samples declaring the configured stds) until it is valid and fuses every
    /// configured aiding source, and [`PRE_ROLL_MARGIN`] more, as a vehicle aligns on its pad
    /// before take-off.
    pub pre_roll: f64,
    /// Gravity (m/s^2, along -z): what the pre-roll's accelerometer reads at rest.
    pub gravity: f64,
}

impl Px4Sensors {
    /// The longest pre-roll a run allows (s): GNSS needs PX4's 10 s of passed checks
    /// (`EKF2_REQ_GPS_H`) before it is fused.
    pub const RUN_PRE_ROLL: f64 = 30.0;

    /// What EKF2 is told of a run's onboard sensors (`sensors`, read every `period` s, under
    /// `gravity`): the pose source and its stds, the slowest latency among the pose source,
    /// the magnetometer and the barometer, the magnetometer's reference field, airborne from
    /// the start (uam's runs start in the air), a pre-roll of at most [`Self::RUN_PRE_ROLL`].
    pub fn of_sensors(sensors: &SensorsConfig, period: f64, gravity: f64) -> Self {
        let mut max_latency: f64 = 0.0;
        let mut pose = None;
        let (mut position_std, mut attitude_std, mut velocity_std) =
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        let mut gnss_velocity = false;
        if let Some(m) = &sensors.mocap {
            pose = Some(PoseSourceKind::Mocap);
            max_latency = max_latency.max(m.latency);
            position_std = Vector3::repeat(m.position_std);
            attitude_std = Vector3::repeat(m.attitude_std);
        }
        if let Some(g) = &sensors.gnss {
            pose = Some(PoseSourceKind::Gnss);
            max_latency = max_latency.max(g.latency);
            position_std = Vector3::new(g.horizontal_std, g.horizontal_std, g.vertical_std);
            if let Some(v) = g.velocity_std {
                gnss_velocity = true;
                velocity_std = Vector3::repeat(v);
            }
        }
        let gnss_quality = sensors
            .gnss
            .as_ref()
            .map_or(DEFAULT_GNSS_QUALITY, |g| GnssQuality {
                fix: g.fix,
                satellites: g.satellites as u8,
                pdop: g.pdop,
            });
        if let Some(m) = &sensors.magnetometer {
            max_latency = max_latency.max(m.latency);
        }
        if let Some(b) = &sensors.barometer {
            max_latency = max_latency.max(b.latency);
        }
        Self {
            period,
            max_latency,
            pose,
            gnss_velocity,
            magnetometer_field: sensors
                .magnetometer
                .as_ref()
                .map(|m| Vector3::from(m.field)),
            position_std,
            attitude_std,
            velocity_std,
            gnss_quality,
            barometer: sensors.barometer.is_some(),
            barometer_std: sensors.barometer.as_ref().map(|b| b.noise_std),
            gyro_bias_std: sensors.imu.gyro_turn_on_bias_std,
            accel_bias_std: sensors.imu.accel_turn_on_bias_std,
            in_air: true,
            pre_roll: Self::RUN_PRE_ROLL,
            gravity,
        }
    }

    /// The delay horizon (ms): the slowest sensor's latency plus two prediction periods (one
    /// for EKF2's half-period stamp shift and the down-sampling, one of margin).
    pub fn delay_max_ms(&self) -> f32 {
        (self.max_latency * 1e3 + 2.0 * f64::from(PREDICT_US) * 1e-3) as f32
    }

    fn validate(&self) -> Result<(), EstimateError> {
        let bad = |field: &str, problem: String| EstimateError::InvalidConfig {
            field: format!("px4.{field}"),
            problem,
        };
        if !(self.period.is_finite() && self.period > 0.0) {
            return Err(bad("period", format!("{} s must be > 0", self.period)));
        }
        if !(self.max_latency.is_finite() && (0.0..=10.0).contains(&self.max_latency)) {
            return Err(bad(
                "max_latency",
                format!("{} s must be in [0, 10]", self.max_latency),
            ));
        }
        if !(self.pre_roll.is_finite() && (0.0..=MAX_PRE_ROLL).contains(&self.pre_roll)) {
            return Err(bad(
                "pre_roll",
                format!("{} s must be in [0, {MAX_PRE_ROLL}]", self.pre_roll),
            ));
        }
        if !(self.gravity.is_finite() && self.gravity > 0.0) {
            return Err(bad(
                "gravity",
                format!("{} m/s^2 must be > 0", self.gravity),
            ));
        }
        for (field, v) in [
            ("gyro_bias_std", self.gyro_bias_std),
            ("accel_bias_std", self.accel_bias_std),
            ("barometer_std", self.barometer_std.unwrap_or(0.0)),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, format!("{v} must be finite and >= 0")));
            }
        }
        if let Some(f) = self.magnetometer_field
            && !(f.iter().all(|x| x.is_finite()) && f.xy().norm() > 0.0)
        {
            return Err(bad(
                "magnetometer_field",
                "must be finite with a horizontal part".into(),
            ));
        }
        Ok(())
    }
}

/// The filter handle, movable between threads.
struct Filter(Ekf<'static>);

// SAFETY: `Ekf` is `!Send` only because it holds a raw pointer to its C++ object. That
// object is owned by this handle alone (no other pointer to it exists), lives on the heap
// from Rust's global allocator (thread-safe), and PX4's EKF keeps no thread-local or global
// mutable state (the `ekf2` crate's `parallel` test runs instances on eight threads at
// once). Moving the sole owner to another thread is therefore sound; `Sync` is not claimed.
#[allow(unsafe_code)]
unsafe impl Send for Filter {}

/// PX4's EKF2 as a [`StateEstimator`] (see the module doc).
pub struct Px4Ekf2 {
    ekf: Filter,
    origin: GeodeticOrigin,
    joints: JointFilter,
    initial: InitialState,
    period: f64,
    last_imu: Option<f64>,
    last_stamp: u64,
    /// Added to [`stamp`] (us, <= 0): the pre-roll ends when EKF2 is ready, and the run's
    /// `t = 0` is stamped one period after its last sample, so EKF2's clock runs on without
    /// a gap (a gap would time its aiding out).
    shift_us: i64,
    /// EKF2's in-air flag (on the ground it is also told the vehicle is at rest).
    in_air: bool,
    /// Whether the pose source is GNSS (the position then comes from EKF2's global
    /// position about the origin, wherever EKF2 puts its local origin).
    gnss: bool,
    /// How long the pre-roll took (s).
    pre_rolled: f64,
    ever_valid: bool,
    valid: bool,
    time: f64,
    failure: Option<String>,
    innovations: Vec<Innovation>,
    updates: usize,
}

impl std::fmt::Debug for Px4Ekf2 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Px4Ekf2")
            .field("time", &self.time)
            .field("valid", &self.valid)
            .field("updates", &self.updates)
            .finish_non_exhaustive()
    }
}

/// A time (s) as EKF2's time stamp (us).
pub fn stamp(time: f64) -> u64 {
    (TIME_OFFSET_US as f64 + (time * 1e6).round()).max(0.0) as u64
}

impl Px4Ekf2 {
    /// EKF2 with PX4's default parameters but for those the sensors fix (see the module doc),
    /// its joint filter from `config.joints`, starting from `initial` (held as the
    /// measurement until EKF2 is valid). Every input is checked first.
    pub fn new(
        config: &EstimatorConfig,
        initial: &InitialState,
        sensors: &Px4Sensors,
    ) -> Result<Self, EstimateError> {
        config.validate()?;
        sensors.validate()?;
        initial.validate()?;
        let mut ekf = Ekf::with_config(EkfConfig {
            predict_interval_us: PREDICT_US,
            delay_max_ms: sensors.delay_max_ms(),
        })
        .map_err(|e| EstimateError::InvalidConfig {
            field: "estimator.type".into(),
            problem: format!("PX4's EKF2 could not be made: {e:?}"),
        })?;
        let origin = PX4_SITL_HOME;
        {
            let mut p = ekf.params_mut();
            p.set_delay_max_ms(sensors.delay_max_ms());
            p.set_ev_delay_ms(0.0);
            p.set_gps_delay_ms(0.0);
            p.set_mag_delay_ms(0.0);
            p.set_baro_delay_ms(0.0);
            // The sensors' own figures where PX4's defaults stand for a typical flight
            // controller's parts (see the module doc).
            p.set_gyro_bias_init(sensors.gyro_bias_std.max(MIN_BIAS_STD) as f32);
            p.set_accel_bias_init(sensors.accel_bias_std.max(MIN_BIAS_STD) as f32);
            if let Some(b) = sensors.barometer_std {
                p.set_baro_noise(b.max(MIN_NOISE_STD) as f32);
            }
            match sensors.pose {
                Some(PoseSourceKind::Mocap) => {
                    p.set_ev_ctrl(
                        ExternalVisionControl::HPOS
                            | ExternalVisionControl::VPOS
                            | ExternalVisionControl::YAW,
                    );
                    p.set_hgt_ref(HeightReference::ExternalVision);
                }
                Some(PoseSourceKind::Gnss) => {
                    let mut c = GnssControl::HPOS | GnssControl::VPOS;
                    // EKF2 takes the larger of these floors and a fix's declared accuracy.
                    p.set_gps_pos_noise(sensors.position_std.x.max(MIN_NOISE_STD) as f32);
                    if sensors.gnss_velocity {
                        c |= GnssControl::VEL;
                        p.set_gps_vel_noise(sensors.velocity_std.max().max(MIN_NOISE_STD) as f32);
                    }
                    p.set_gps_control(c);
                    p.set_hgt_ref(if sensors.barometer {
                        HeightReference::Baro
                    } else {
                        HeightReference::Gnss
                    });
                }
                _ => {}
            }
            if let Some(field) = sensors.magnetometer_field {
                // Declination: the horizontal field's angle east of north.
                p.set_mag_declination_deg(field.x.atan2(field.y).to_degrees() as f32);
                // PX4 reads `EKF2_MAG_DECL` only with the "saved declination" bit alone set
                // (the world magnetic model's would win with its bit).
                p.set_mag_decl_type(MagDeclinationControl::SAVE_GEO_DECL);
            }
            // The scene's own parameters last: they win over the defaults and the above.
            apply_params(&mut p, &config.px4);
        }
        ekf.update_parameters();
        let mut this = Self {
            ekf: Filter(ekf),
            origin,
            joints: JointFilter::new(&config.joints, &initial.joint_positions),
            initial: *initial,
            period: sensors.period,
            last_imu: None,
            last_stamp: 0,
            shift_us: 0,
            in_air: false,
            gnss: sensors.pose == Some(PoseSourceKind::Gnss),
            pre_rolled: 0.0,
            ever_valid: false,
            valid: false,
            time: initial.time,
            failure: None,
            innovations: Vec::new(),
            updates: 0,
        };
        this.pre_roll(sensors);
        // The pre-roll's IMU is ideal (no bias): what EKF2 learnt of the biases from it is
        // not knowledge of the real IMU's, so their covariances go back to PX4's initial ones.
        if this.pre_rolled > 0.0 {
            this.ekf.0.reset_gyro_bias_cov();
            this.ekf.0.reset_accel_bias_cov();
        }
        this.in_air = sensors.in_air;
        this.ever_valid = false;
        this.last_imu = None;
        Ok(this)
    }

    /// The pre-roll (see [`Px4Sensors::pre_roll`]): at most `sensors.pre_roll` s of the
    /// vehicle at rest at its initial state, ending [`PRE_ROLL_MARGIN`] after EKF2 is valid
    /// and fuses its aiding; the run's clock then continues one period after its end.
    fn pre_roll(&mut self, sensors: &Px4Sensors) {
        let dt = sensors.period;
        let steps = (sensors.pre_roll / dt).round() as i64;
        if steps == 0 {
            return;
        }
        let i = self.initial;
        let g = Vector3::new(0.0, 0.0, sensors.gravity);
        let gnss = sensors.pose == Some(PoseSourceKind::Gnss);
        let pose_every = ((if gnss { 0.1 } else { 0.02 }) / dt).round().max(1.0) as i64;
        let aiding_every = (0.02 / dt).round().max(1.0) as i64;
        let mut valid_at = None;
        let mut last = -dt;
        for k in -steps..0 {
            let time = k as f64 * dt;
            let imu = UamImu {
                time,
                gyro: Vector3::zeros(),
                accel: i.attitude.inverse() * g,
            };
            let pose = (k % pose_every == 0).then(|| PoseSample {
                source: sensors.pose.unwrap_or(PoseSourceKind::Mocap),
                time,
                arrival: time,
                position: i.position,
                position_std: sensors.position_std,
                attitude: (!gnss).then_some(i.attitude),
                attitude_std: sensors.attitude_std,
                velocity: (gnss && sensors.gnss_velocity).then(Vector3::zeros),
                velocity_std: sensors.velocity_std,
                quality: gnss.then_some(sensors.gnss_quality),
            });
            let magnetometer = sensors
                .magnetometer_field
                .filter(|_| k % aiding_every == 0)
                .map(|m| MagnetometerSample {
                    time,
                    arrival: time,
                    field: i.attitude.inverse() * m,
                    reference: m,
                    noise_std: 0.0,
                });
            let barometer = (sensors.barometer && k % aiding_every == 0).then(|| BarometerSample {
                time,
                arrival: time,
                height: i.position.z,
                noise_std: 0.0,
                bias_walk: 0.0,
            });
            let mut readings = Readings::new(time, imu);
            let samples = [
                pose.filter(|_| sensors.pose.is_some()).map(Sample::Pose),
                magnetometer.map(Sample::Magnetometer),
                barometer.map(Sample::Barometer),
            ];
            for sample in samples.into_iter().flatten() {
                readings.samples.push(sample);
            }
            self.update(&readings);
            last = time;
            self.pre_rolled = time + steps as f64 * dt + dt;
            if self.valid && valid_at.is_none() && self.aiding_fused(sensors) {
                valid_at = Some(time);
            }
            if valid_at.is_some_and(|t| time - t >= PRE_ROLL_MARGIN) {
                break;
            }
        }
        // The run's first sample follows the pre-roll's last by one period.
        self.shift_us = (last * 1e6).round() as i64 + (dt * 1e6).round() as i64;
    }

    /// Whether EKF2 fuses every configured aiding source (its control-status bits): the
    /// pose source's position (GNSS: and velocity where measured), the barometer's height.
    fn aiding_fused(&self, sensors: &Px4Sensors) -> bool {
        use ekf2::ControlStatus as C;
        let mut need = C::empty();
        match sensors.pose {
            Some(PoseSourceKind::Mocap) => need |= C::EV_POS,
            Some(PoseSourceKind::Gnss) => {
                need |= C::GNSS_POS;
                if sensors.gnss_velocity {
                    need |= C::GNSS_VEL;
                }
            }
            _ => {}
        }
        if sensors.barometer {
            need |= C::BARO_HGT;
        }
        self.ekf.0.control_status().contains(need)
    }

    /// EKF2's time stamp (us) of a time (s): [`stamp`] moved by the pre-roll's shift.
    fn stamp(&self, time: f64) -> u64 {
        (stamp(time) as i64 + self.shift_us).max(0) as u64
    }

    /// How long the pre-roll ran (s).
    pub fn pre_roll_time(&self) -> f64 {
        self.pre_rolled
    }

    /// One period's readings to EKF2: the one place that reads [`Readings`]' fields.
    fn feed(&mut self, readings: &Readings) {
        self.push_imu(&readings.imu);
        for sample in readings.samples.iter() {
            match sample {
                Sample::Pose(p) => self.push_pose(p),
                Sample::Magnetometer(m) => self.push_magnetometer(m),
                Sample::Barometer(b) => self.push_barometer(b),
                Sample::Encoders(e) => self.push_encoders(e),
                // The rest is EKF2's at-rest flag, set in `update`.
                Sample::Stationary(_) => {}
            }
        }
    }

    /// The IMU sample, as delta angle and delta velocity over the interval since the last
    /// (FRD). A sample not later than the last is dropped (EKF2's clock must advance).
    pub fn push_imu(&mut self, imu: &UamImu) {
        let t = self.stamp(imu.time);
        if t <= self.last_stamp {
            return;
        }
        let dt = match self.last_imu {
            Some(prev) => imu.time - prev,
            None => self.period,
        };
        self.last_imu = Some(imu.time);
        self.last_stamp = t;
        let dang = flu_to_frd(&(imu.gyro * dt));
        let dvel = flu_to_frd(&(imu.accel * dt));
        let s = ImuSample::new(t, to_f32(&dang), to_f32(&dvel), dt as f32, dt as f32);
        self.ekf.0.set_imu_data(&s);
    }

    /// A pose sample: mocap as external vision, GNSS as a fix about the origin.
    pub fn push_pose(&mut self, pose: &PoseSample) {
        let t = self.stamp(pose.time);
        let ned = enu_to_ned(&pose.position);
        match (pose.source, pose.attitude) {
            (PoseSourceKind::Mocap, attitude) => {
                let quat = attitude.map_or([f32::NAN; 4], |q| {
                    let [w, x, y, z] = quaternion_to_ned(&q);
                    [w as f32, x as f32, y as f32, z as f32]
                });
                let sq = |v: Vector3<f64>| to_f32(&v.component_mul(&v));
                let s = ExtVisionSample::new(
                    t,
                    to_f32(&ned),
                    quat,
                    [f32::NAN; 3],
                    sq(ned_variance_to_enu(&pose.position_std)),
                    sq(pose.attitude_std),
                    [f32::NAN; 3],
                )
                .with_frames(PositionFrame::LocalFrameNed, VelocityFrame::LocalFrameNed)
                .with_quality(100);
                self.ekf.0.set_ev_data(&s);
            }
            (PoseSourceKind::Gnss, _) => {
                let (lat, lon) = self.origin.reproject(ned.x, ned.y);
                let alt = (self.origin.altitude + pose.position.z) as f32;
                let vel = pose.velocity.map_or([0.0; 3], |v| to_f32(&enu_to_ned(&v)));
                let hacc = pose.position_std.x.max(pose.position_std.y) as f32;
                // A fix without its quality fields (none of uam's sensors makes one) reports
                // a good 3-D fix.
                let q = pose.quality.unwrap_or(DEFAULT_GNSS_QUALITY);
                let s = GnssSample::new(
                    t,
                    lat,
                    lon,
                    alt,
                    vel,
                    hacc,
                    pose.position_std.z as f32,
                    pose.velocity_std.max() as f32,
                    q.pdop as f32,
                    q.fix.px4_fix_type(),
                    q.satellites,
                );
                self.ekf.0.set_gps_data(&s);
            }
        }
    }

    /// A magnetometer sample (uT, FLU) as EKF2's (gauss, FRD).
    pub fn push_magnetometer(&mut self, m: &MagnetometerSample) {
        let gauss = flu_to_frd(&(m.field * 0.01));
        self.ekf
            .0
            .set_mag_data(&MagSample::new(self.stamp(m.time), to_f32(&gauss)));
    }

    /// A barometer sample: the origin's altitude plus the measured height (m).
    pub fn push_barometer(&mut self, b: &BarometerSample) {
        let hgt = (self.origin.altitude + b.height) as f32;
        self.ekf
            .0
            .set_baro_data(&BaroSample::new(self.stamp(b.time), hgt));
    }

    /// An encoder sample, to the encoder filter.
    pub fn push_encoders(&mut self, e: &EncoderSample) {
        self.joints.update(e);
    }

    /// Tells EKF2 whether the vehicle is airborne (on the ground it is at rest, which PX4
    /// uses to level the filter faster: its fake position fusion tightens to 1 cm).
    pub fn set_in_air(&mut self, in_air: bool) {
        self.in_air = in_air;
    }

    /// How many of EKF2's `update()` calls ran a prediction.
    pub fn predictions(&self) -> usize {
        self.updates
    }

    /// EKF2's raw validity flags: attitude (tilt aligned), local position.
    pub fn flags(&self) -> (bool, bool) {
        (
            self.ekf.0.attitude_valid(),
            self.ekf.0.local_position_valid(),
        )
    }

    /// EKF2's control status flags (which aiding it fuses, its alignment), for diagnostics.
    pub fn control_status(&self) -> ekf2::ControlStatus {
        self.ekf.0.control_status()
    }

    fn health(&self) -> Option<String> {
        let mut diag = [0.0f32; 64];
        let n = self.ekf.0.covariance_diagonal(&mut diag).min(diag.len());
        // Every variance finite and >= 0 (states a sensor has not started, such as the
        // magnetic field's, sit at 0); the first nine (attitude, velocity, position) > 0.
        diag[..n]
            .iter()
            .enumerate()
            .position(|(i, v)| !(v.is_finite() && (*v > 0.0 || (i >= 9 && *v == 0.0))))
            .map(|i| {
                format!(
                    "its covariance is not finite and positive at t = {} s (the variance P[{i}][{i}] = {:e})",
                    self.time, diag[i]
                )
            })
    }

    fn attitude(&self) -> UnitQuaternion<f64> {
        let q = self.ekf.0.quaternion();
        quaternion_from_ned(q.map(f64::from))
    }
}

/// Sets each parameter `params` sets ([`crate::px4_params`]), by its PX4 name.
fn apply_params(p: &mut ekf2::params::ParamsMut<'_>, params: &Px4Params) {
    for (name, value) in params.values() {
        let Some(v) = value else { continue };
        let v = v as f32;
        match name {
            "EKF2_GYR_NOISE" => p.set_gyro_noise(v),
            "EKF2_ACC_NOISE" => p.set_accel_noise(v),
            "EKF2_GYR_B_NOISE" => p.set_gyro_bias_noise(v),
            "EKF2_ACC_B_NOISE" => p.set_accel_bias_noise(v),
            "EKF2_GBIAS_INIT" => p.set_gyro_bias_init(v),
            "EKF2_ABIAS_INIT" => p.set_accel_bias_init(v),
            "EKF2_BARO_NOISE" => p.set_baro_noise(v),
            "EKF2_BARO_GATE" => p.set_baro_innov_gate(v),
            "EKF2_GPS_P_NOISE" => p.set_gps_pos_noise(v),
            "EKF2_GPS_V_NOISE" => p.set_gps_vel_noise(v),
            "EKF2_GPS_P_GATE" => p.set_gps_pos_gate(v),
            "EKF2_GPS_V_GATE" => p.set_gps_vel_gate(v),
            "EKF2_REQ_PDOP" => p.set_required_pdop(v),
            "EKF2_REQ_EPH" => p.set_required_eph_m(v),
            "EKF2_REQ_EPV" => p.set_required_epv_m(v),
            "EKF2_MAG_NOISE" => p.set_mag_noise(v),
            "EKF2_MAG_GATE" => p.set_mag_innov_gate(v),
            "EKF2_HEAD_NOISE" => p.set_heading_noise_rad(v),
            "EKF2_EVP_NOISE" => p.set_ev_pos_noise(v),
            "EKF2_EVA_NOISE" => p.set_ev_att_noise(v),
            "EKF2_EVP_GATE" => p.set_ev_pos_gate(v),
            other => unreachable!("Px4Params lists {other}, which has no setter here"),
        }
    }
    if let Some(n) = params.req_nsats {
        p.set_required_nsats(n as i32);
    }
}

fn sqrt_all(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|x| x.max(0.0).sqrt())
}

impl StateEstimator for Px4Ekf2 {
    fn name(&self) -> &str {
        "px4-ekf2"
    }

    fn update(&mut self, readings: &Readings) -> Measurement {
        self.time = readings.time;
        self.feed(readings);
        if self.ekf.0.update() {
            self.updates += 1;
        }
        // After every update: EKF2's initialisation (at its first IMU sample) resets them. A
        // stationary sample (the scene's ground pre-roll) says the vehicle rests on its pad.
        let in_air = self.in_air
            && !readings
                .samples
                .iter()
                .any(|s| matches!(s, Sample::Stationary(_)));
        self.ekf.0.set_in_air_status(in_air);
        self.ekf.0.set_vehicle_at_rest(!in_air);

        if self.failure.is_none() && self.updates > 0 {
            self.failure = self.health();
        }
        let (att, pos) = self.flags();
        self.valid = self.failure.is_none() && att && pos;
        self.ever_valid |= self.valid;
        let (joint_positions, joint_velocities) = self.joints.output(readings.time);
        let (position, attitude, velocity, gyro_bias, accel_bias) = if self.ever_valid {
            let e = self.estimate();
            (
                e.position,
                e.attitude,
                e.velocity,
                e.gyro_bias,
                e.accel_bias,
            )
        } else {
            let i = &self.initial;
            (
                i.position,
                i.attitude,
                i.velocity,
                Vector3::zeros(),
                Vector3::zeros(),
            )
        };
        let [psi, theta, phi] = euler_zyx(&attitude.to_rotation_matrix().into_inner());
        Measurement {
            time: readings.time,
            position,
            euler: Vector3::new(psi, theta, phi),
            velocity,
            gyro: readings.imu.gyro - gyro_bias,
            specific_force: readings.imu.accel - accel_bias,
            joint_positions,
            joint_velocities,
            wrist_force: Vector3::zeros(),
            wrist_torque: Vector3::zeros(),
        }
    }

    fn estimate(&self) -> Estimate {
        let e = &self.ekf.0;
        let position = if self.gnss {
            // EKF2's global position about uam's origin (its local origin is its first fix).
            let (lat, lon, alt) = e.lat_lon_alt();
            let (n, east) = self.origin.project(lat, lon);
            Vector3::new(east, n, f64::from(alt) - self.origin.altitude)
        } else {
            ned_to_enu(&from_f32(e.position_ned()))
        };
        let velocity = ned_to_enu(&from_f32(e.velocity_ned()));
        let pos_var = ned_variance_to_enu(&from_f32(e.pos_variance()));
        let vel_var = ned_variance_to_enu(&from_f32(e.vel_variance()));
        let att_var = from_f32(e.rot_var_body());
        // Biases: EKF2's in FRD; uam's in FLU (the variances per body axis are the same).
        let gyro_bias = frd_to_flu(&from_f32(e.gyro_bias()));
        let accel_bias = frd_to_flu(&from_f32(e.accel_bias()));
        let mut pv = [[0.0; 6]; 6];
        for k in 0..3 {
            pv[k][k] = pos_var[k];
            pv[k + 3][k + 3] = vel_var[k];
        }
        let (joint_positions, joint_velocities) = self.joints.output(self.time);
        Estimate {
            time: self.time,
            valid: self.valid,
            position,
            velocity,
            attitude: self.attitude(),
            gyro_bias,
            accel_bias,
            position_std: sqrt_all(pos_var),
            velocity_std: sqrt_all(vel_var),
            attitude_std: sqrt_all(att_var),
            gyro_bias_std: sqrt_all(from_f32(e.gyro_bias_variance())),
            accel_bias_std: sqrt_all(from_f32(e.accel_bias_variance())),
            joint_positions,
            joint_velocities,
            pv_covariance: pv,
            attitude_covariance: Matrix3::from_diagonal(&att_var),
        }
    }

    fn innovations(&self) -> &[Innovation] {
        &self.innovations
    }

    fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_are_integer_microseconds_after_the_offset() {
        assert_eq!(stamp(0.0), TIME_OFFSET_US);
        assert_eq!(stamp(0.001), TIME_OFFSET_US + 1000);
        assert_eq!(stamp(12.345_678_4), TIME_OFFSET_US + 12_345_678);
    }

    /// Every parameter `Px4Params` lists has its setter here (a name without one would
    /// reach `unreachable!`), and the values reach EKF2 (read back by its getters).
    #[test]
    fn every_scene_parameter_reaches_ekf2() {
        let names: Vec<&str> = Px4Params::default()
            .values()
            .iter()
            .map(|(n, _)| *n)
            .collect();
        let table: String = names
            .iter()
            .enumerate()
            .map(|(k, n)| format!("{n} = {}\n", 0.25 + k as f64 * 0.125))
            .collect();
        let all: Px4Params = toml::from_str(&table).expect("every listed name reads");
        let params = Px4Params {
            req_nsats: Some(4),
            ..all
        };
        let mut ekf = Ekf::with_config(EkfConfig {
            predict_interval_us: PREDICT_US,
            delay_max_ms: 30.0,
        })
        .expect("an EKF2");
        apply_params(&mut ekf.params_mut(), &params);
        let p = ekf.params();
        let at = |name: &str| {
            let k = names.iter().position(|n| *n == name).unwrap();
            (0.25 + k as f64 * 0.125) as f32
        };
        assert_eq!(p.mag_noise(), at("EKF2_MAG_NOISE"));
        assert_eq!(p.ev_pos_gate(), at("EKF2_EVP_GATE"));
        assert_eq!(p.required_nsats(), 4);
    }

    #[test]
    fn the_horizon_covers_the_slowest_latency() {
        let s = Px4Sensors {
            period: 0.001,
            max_latency: 0.1,
            pose: Some(PoseSourceKind::Gnss),
            gnss_velocity: true,
            magnetometer_field: None,
            position_std: Vector3::repeat(0.5),
            attitude_std: Vector3::zeros(),
            velocity_std: Vector3::repeat(0.05),
            gnss_quality: DEFAULT_GNSS_QUALITY,
            barometer: false,
            barometer_std: None,
            gyro_bias_std: 0.0087,
            accel_bias_std: 0.2,
            in_air: true,
            pre_roll: 0.0,
            gravity: 9.81,
        };
        assert_eq!(s.delay_max_ms(), 120.0);
    }
}
