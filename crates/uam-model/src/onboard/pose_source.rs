//! Pose sources: motion capture (position and attitude) and GNSS (position only), each with
//! its own rate, latency and noise, sampled on the control grid and delayed
//! ([`super::schedule`]).
//!
//! A mocap sample reads `p + n_p`, `n_p ~ N(0, position_std)` per axis (m, world), and the
//! attitude `R_b Exp(delta)`, `delta ~ N(0, attitude_std)` per body axis (rad); each sample is
//! lost with probability `dropout` (drawn when it is taken). A GNSS sample reads the position
//! with `N(0, horizontal_std)` on x and y and `N(0, vertical_std)` on z (m), and, with a
//! `velocity_std`, the velocity with `N(0, velocity_std)` per axis (m/s, world; drawn after
//! the position's noise, so a receiver without it draws the same position noise as before it
//! had the option). The noise is white: no multipath or correlated GNSS error is modelled.
//! Each fix carries the receiver's usual quality fields, constant over a run as the scene
//! sets them (fix type, satellites, PDOP: [`GnssQuality`]), and its declared accuracies are
//! the configured stds; PX4's EKF2 checks them, the ESKF does not read them.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::bounds::{MAX_ATTITUDE_STD, MAX_POSITION_STD, MAX_VELOCITY_STD};
use super::schedule::{Schedule, invalid, validate_std, validate_timing};
use super::sensor::{Column, OnboardSensor, Registration, Truth, each, nans};
use crate::error::ModelError;
use std::any::Any;

use crate::readings::{GnssFix, GnssQuality, PoseSample, PoseSourceKind, Readings, Sample};
use crate::rng::Rng;

/// A motion-capture system. The defaults are a typical marker-based system's figures, chosen
/// for this simulator (not a product's datasheet): 120 Hz, 10 ms, 1 mm, 1 mrad, no dropout.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MocapConfig {
    /// Sample rate (Hz), at most the control rate.
    pub rate: f64,
    /// Delay from taking a sample to its arrival (s), shorter than the run.
    pub latency: f64,
    /// Position noise std per axis (m, world).
    pub position_std: f64,
    /// Attitude noise std per body axis (rad).
    pub attitude_std: f64,
    /// Probability that a sample is lost (0 <= p < 1).
    pub dropout: f64,
}

impl Default for MocapConfig {
    fn default() -> Self {
        Self {
            rate: 120.0,
            latency: 0.01,
            position_std: 1e-3,
            attitude_std: 1e-3,
            dropout: 0.0,
        }
    }
}

impl MocapConfig {
    /// Checks every field against the run (`duration`, s) and the control period
    /// (`control_dt`, s); the error names it (`sensors.mocap.latency`).
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "sensors.mocap";
        validate_timing(P, self.rate, self.latency, duration, control_dt)?;
        validate_std(P, "position_std", self.position_std, MAX_POSITION_STD, "m")?;
        validate_std(
            P,
            "attitude_std",
            self.attitude_std,
            MAX_ATTITUDE_STD,
            "rad",
        )?;
        if !(self.dropout.is_finite() && (0.0..1.0).contains(&self.dropout)) {
            return Err(invalid(
                P,
                "dropout",
                format!("{} must be a probability in [0, 1)", self.dropout),
            ));
        }
        Ok(())
    }
}

/// A GNSS receiver (position only). The defaults are a standalone receiver's typical figures,
/// chosen for this simulator: 10 Hz, 100 ms, 1 m horizontal and 2 m vertical std.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GnssConfig {
    /// Sample rate (Hz), at most the control rate.
    pub rate: f64,
    /// Delay from taking a sample to its arrival (s), shorter than the run.
    pub latency: f64,
    /// Position noise std on x and y (m, world).
    pub horizontal_std: f64,
    /// Position noise std on z (m, world).
    pub vertical_std: f64,
    /// Velocity noise std per axis (m/s, world); `None` (the default) reads no velocity. A
    /// u-blox NEO-M8N's datasheet gives 0.05 m/s of velocity accuracy.
    pub velocity_std: Option<f64>,
    /// The fix type every sample reports (`"2d"`, `"3d"`, `"dgps"`, `"rtk-float"`,
    /// `"rtk-fixed"`; default `"3d"`).
    pub fix: GnssFix,
    /// Satellites used, reported with every fix (default 16; PX4's EKF2 needs 6,
    /// `EKF2_REQ_NSATS`).
    pub satellites: u32,
    /// Position dilution of precision reported with every fix (default 1.0; PX4's EKF2 needs
    /// at most 2.5, `EKF2_REQ_PDOP`).
    pub pdop: f64,
}

/// The most satellites a receiver reports (four constellations' worth in view).
pub const MAX_SATELLITES: u32 = 64;

/// The largest PDOP a receiver reports (NMEA's 99.99).
pub const MAX_PDOP: f64 = 99.99;

impl Default for GnssConfig {
    fn default() -> Self {
        Self {
            rate: 10.0,
            latency: 0.1,
            horizontal_std: 1.0,
            vertical_std: 2.0,
            velocity_std: None,
            fix: GnssFix::Fix3d,
            satellites: 16,
            pdop: 1.0,
        }
    }
}

impl GnssConfig {
    /// Checks every field; see [`MocapConfig::validate`] (`sensors.gnss.rate`).
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "sensors.gnss";
        validate_timing(P, self.rate, self.latency, duration, control_dt)?;
        validate_std(
            P,
            "horizontal_std",
            self.horizontal_std,
            MAX_POSITION_STD,
            "m",
        )?;
        validate_std(P, "vertical_std", self.vertical_std, MAX_POSITION_STD, "m")?;
        if let Some(v) = self.velocity_std {
            validate_std(P, "velocity_std", v, MAX_VELOCITY_STD, "m/s")?;
        }
        if self.satellites > MAX_SATELLITES {
            return Err(invalid(
                P,
                "satellites",
                format!("{} must be in [0, {MAX_SATELLITES}]", self.satellites),
            ));
        }
        if !(self.pdop.is_finite() && self.pdop > 0.0 && self.pdop <= MAX_PDOP) {
            return Err(invalid(
                P,
                "pdop",
                format!("{} must be finite and in (0, {MAX_PDOP}]", self.pdop),
            ));
        }
        Ok(())
    }
}

/// A sample on the delay line: what was read when it was taken.
#[derive(Debug, Clone, Copy)]
struct Taken {
    position: Vector3<f64>,
    velocity: Option<Vector3<f64>>,
    attitude: Option<UnitQuaternion<f64>>,
}

/// A pose source of either kind, sampling on the control grid.
#[derive(Debug, Clone)]
pub struct PoseSource {
    kind: PoseSourceKind,
    position_std: Vector3<f64>,
    attitude_std: f64,
    velocity_std: Option<f64>,
    quality: Option<GnssQuality>,
    dropout: f64,
    schedule: Schedule<Taken>,
    rng: Rng,
    taken: u64,
    dropped: u64,
}

impl PoseSource {
    /// A motion-capture source (`config` valid), its noise drawn from `rng`.
    pub fn mocap(config: &MocapConfig, rng: Rng) -> Self {
        Self {
            kind: PoseSourceKind::Mocap,
            position_std: Vector3::repeat(config.position_std),
            attitude_std: config.attitude_std,
            velocity_std: None,
            quality: None,
            dropout: config.dropout,
            schedule: Schedule::new(config.rate, config.latency),
            rng,
            taken: 0,
            dropped: 0,
        }
    }

    /// A GNSS source (`config` valid), its noise drawn from `rng`.
    pub fn gnss(config: &GnssConfig, rng: Rng) -> Self {
        Self {
            kind: PoseSourceKind::Gnss,
            position_std: Vector3::new(
                config.horizontal_std,
                config.horizontal_std,
                config.vertical_std,
            ),
            attitude_std: 0.0,
            velocity_std: config.velocity_std,
            quality: Some(GnssQuality {
                fix: config.fix,
                satellites: config.satellites as u8,
                pdop: config.pdop,
            }),
            dropout: 0.0,
            schedule: Schedule::new(config.rate, config.latency),
            rng,
            taken: 0,
            dropped: 0,
        }
    }

    /// Which kind it is.
    pub fn kind(&self) -> PoseSourceKind {
        self.kind
    }

    /// Samples taken so far, the dropped ones included.
    pub fn taken(&self) -> u64 {
        self.taken
    }

    /// Samples dropped so far.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// One control period at `time` (s) with the true body position (m, world), velocity
    /// (m/s, world) and `R_b`: takes a sample if one is due, and returns the one that arrives
    /// now, if any.
    pub fn read(
        &mut self,
        time: f64,
        position: &Vector3<f64>,
        velocity: &Vector3<f64>,
        rotation: &Matrix3<f64>,
    ) -> Option<PoseSample> {
        if self.schedule.due(time) {
            self.take(time, position, velocity, rotation);
        }
        let (taken, s) = self.schedule.arrived(time)?;
        let attitude_std = match self.kind {
            PoseSourceKind::Mocap => Vector3::repeat(self.attitude_std),
            PoseSourceKind::Gnss => Vector3::zeros(),
        };
        Some(PoseSample {
            source: self.kind,
            time: taken,
            arrival: time,
            position: s.position,
            position_std: self.position_std,
            attitude: s.attitude,
            attitude_std,
            velocity: s.velocity,
            velocity_std: Vector3::repeat(self.velocity_std.unwrap_or(0.0)),
            quality: self.quality,
        })
    }

    fn take(
        &mut self,
        time: f64,
        position: &Vector3<f64>,
        velocity: &Vector3<f64>,
        rotation: &Matrix3<f64>,
    ) {
        self.taken += 1;
        // The dropout draw comes first, and only where dropout is configured, so that a
        // source without dropout draws the same noise as before it had the option.
        if self.dropout > 0.0 && self.rng.uniform() < self.dropout {
            self.dropped += 1;
            return;
        }
        let std = self.position_std;
        let noise = Vector3::from_fn(|i, _| std[i] * self.rng.standard_normal());
        let attitude = match self.kind {
            PoseSourceKind::Mocap => {
                let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                    *rotation,
                ));
                if self.attitude_std == 0.0 {
                    Some(r)
                } else {
                    let s = self.attitude_std;
                    let delta = Vector3::from_fn(|_, _| s * self.rng.standard_normal());
                    Some(r * UnitQuaternion::from_scaled_axis(delta))
                }
            }
            PoseSourceKind::Gnss => None,
        };
        let velocity = self.velocity_std.map(|s| {
            let n = Vector3::from_fn(|_, _| s * self.rng.standard_normal());
            velocity + n
        });
        self.schedule.push(
            time,
            Taken {
                position: position + noise,
                velocity,
                attitude,
            },
        );
    }
}

impl OnboardSensor for PoseSource {
    fn sample(&mut self, truth: &Truth, readings: &mut Readings) {
        if let Some(p) = self.read(
            truth.time,
            &truth.position,
            &truth.velocity,
            &truth.rotation,
        ) {
            let _ = readings.samples.push(Sample::Pose(p));
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

const fn column(name: &'static str, unit: &'static str) -> Column {
    Column { name, unit }
}

/// Motion capture's registration: `[sensors.mocap]`; its columns are the latest sample's
/// stamps, position and attitude (`meas_pose_time, meas_pose_arrival, meas_pose_x..z,
/// meas_pose_qw..qz`).
pub const MOCAP: Registration = Registration {
    key: "mocap",
    stream: 0x4D_4F43_4150, // "MOCAP"
    configured: |c| c.mocap.is_some(),
    validate: |c, duration, dt| c.mocap.map_or(Ok(()), |m| m.validate(duration, dt)),
    build: |c, _, rng| {
        c.mocap
            .map(|m| Box::new(PoseSource::mocap(&m, rng)) as Box<dyn OnboardSensor>)
    },
    columns: &[
        column("meas_pose_time", "s"),
        column("meas_pose_arrival", "s"),
        column("meas_pose_x", "m"),
        column("meas_pose_y", "m"),
        column("meas_pose_z", "m"),
        column("meas_pose_qw", "1"),
        column("meas_pose_qx", "1"),
        column("meas_pose_qy", "1"),
        column("meas_pose_qz", "1"),
    ],
    values: |_, latest, f| match latest {
        Some(Sample::Pose(p)) => {
            each([p.time, p.arrival], f);
            each(p.position.iter().copied(), f);
            match &p.attitude {
                Some(q) => each([q.w, q.i, q.j, q.k], f),
                None => nans(4, f),
            }
        }
        _ => nans(9, f),
    },
};

/// GNSS's registration: `[sensors.gnss]`; its columns are the latest sample's stamps,
/// position and velocity (`meas_gnss_time, meas_gnss_arrival, meas_gnss_x..z,
/// meas_gnss_vx..vz`; the velocity empty without a `velocity_std`), then its quality fields
/// (`meas_gnss_fix` as PX4's number, `meas_gnss_satellites`, `meas_gnss_pdop`) and declared
/// accuracies (`meas_gnss_hacc`, `meas_gnss_vacc`, `meas_gnss_sacc`; the speed's empty without
/// a velocity).
pub const GNSS: Registration = Registration {
    key: "gnss",
    stream: 0x474E_5353, // "GNSS"
    configured: |c| c.gnss.is_some(),
    validate: |c, duration, dt| c.gnss.map_or(Ok(()), |g| g.validate(duration, dt)),
    build: |c, _, rng| {
        c.gnss
            .map(|g| Box::new(PoseSource::gnss(&g, rng)) as Box<dyn OnboardSensor>)
    },
    columns: &[
        column("meas_gnss_time", "s"),
        column("meas_gnss_arrival", "s"),
        column("meas_gnss_x", "m"),
        column("meas_gnss_y", "m"),
        column("meas_gnss_z", "m"),
        column("meas_gnss_vx", "m/s"),
        column("meas_gnss_vy", "m/s"),
        column("meas_gnss_vz", "m/s"),
        column("meas_gnss_fix", "PX4 fix type"),
        column("meas_gnss_satellites", "count"),
        column("meas_gnss_pdop", "1"),
        column("meas_gnss_hacc", "m"),
        column("meas_gnss_vacc", "m"),
        column("meas_gnss_sacc", "m/s"),
    ],
    values: |_, latest, f| match latest {
        Some(Sample::Pose(p)) => {
            each([p.time, p.arrival], f);
            each(p.position.iter().copied(), f);
            match &p.velocity {
                Some(v) => each(v.iter().copied(), f),
                None => nans(3, f),
            }
            match &p.quality {
                Some(q) => each(
                    [
                        f64::from(q.fix.px4_fix_type()),
                        f64::from(q.satellites),
                        q.pdop,
                    ],
                    f,
                ),
                None => nans(3, f),
            }
            each(
                [p.position_std.x.max(p.position_std.y), p.position_std.z],
                f,
            );
            match &p.velocity {
                Some(_) => each([p.velocity_std.max()], f),
                None => nans(1, f),
            }
        }
        _ => nans(14, f),
    },
};
