//! Engine and environment settings of a scene (TOML sections `[physics]`, `[payload]`,
//! `[[stands]]`, `[gripper]`), with defaults and validation.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use uam_model::RobotModel;
use uam_model::math::unit_direction;

use crate::error::SimError;

fn invalid(field: &str, detail: String) -> SimError {
    SimError::InvalidConfig {
        field: field.to_string(),
        detail,
    }
}

fn positive(field: &str, x: f64) -> Result<(), SimError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{x} must be finite and > 0")))
    }
}

/// The largest Coulomb friction coefficient a scene may set (`physics.friction`,
/// `stands[i].friction`): rubber on dry concrete is about 1; above 2 no pair of real
/// materials slides.
pub const MAX_FRICTION: f64 = 2.0;

/// Rapier's own contact damping ratio (`SpringCoefficients::contact_defaults`, also that of
/// its static contacts): the default of `physics.contact_damping_ratio`, so a scene without
/// the key runs as before.
pub const RAPIER_CONTACT_DAMPING_RATIO: f64 = 10.0;

/// The largest `physics.contact_damping_ratio`: at 100 (and the default 240 Hz, 1 ms) a
/// contact with a stand corrects 1.5 % of its penetration per step (Rapier's
/// `erp = dt w / (dt w + 2 zeta)`), a surface that hardly pushes back.
pub const MAX_CONTACT_DAMPING_RATIO: f64 = 100.0;

/// Rapier settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhysicsConfig {
    /// Physics step (s); the control period must be a whole number of steps.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Rapier solver substeps per physics step.
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// Contact stiffness as a natural frequency (Hz; Rapier's `contact_softness`; contacts
    /// with a fixed body, the stands and the ground, get twice it): 30 Hz (Rapier's default)
    /// lets the fingers sink 2.5 mm into the payload at 3 N; 240 Hz 0.05 mm. At most
    /// `1 / (4 dt)`, so the static contacts' `2 f` stays below the step's Nyquist frequency.
    #[serde(default = "default_contact_frequency")]
    pub contact_frequency: f64,
    /// The contacts' damping ratio (Rapier's `contact_softness.damping_ratio`, static contacts
    /// alike; default Rapier's [`RAPIER_CONTACT_DAMPING_RATIO`]): larger is softer, the
    /// penetration corrected more slowly. In (0, [`MAX_CONTACT_DAMPING_RATIO`]].
    #[serde(default = "default_contact_damping_ratio")]
    pub contact_damping_ratio: f64,
    /// Coulomb friction coefficient of every contact (of a stand's contacts where the stand
    /// sets its own, [`StandConfig::friction`]); in [0, [`MAX_FRICTION`]].
    #[serde(default = "default_friction")]
    pub friction: f64,
}

fn default_dt() -> f64 {
    1e-3
}
fn default_substeps() -> usize {
    1
}
fn default_contact_frequency() -> f64 {
    240.0
}
fn default_contact_damping_ratio() -> f64 {
    RAPIER_CONTACT_DAMPING_RATIO
}
fn default_friction() -> f64 {
    0.8
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            dt: default_dt(),
            substeps: default_substeps(),
            contact_frequency: default_contact_frequency(),
            contact_damping_ratio: default_contact_damping_ratio(),
            friction: default_friction(),
        }
    }
}

/// A friction coefficient's rule, the one check of `physics.friction` and
/// `stands[i].friction` (`field` names the key): finite, in [0, [`MAX_FRICTION`]].
pub fn check_friction(field: &str, mu: f64) -> Result<(), SimError> {
    if mu.is_finite() && (0.0..=MAX_FRICTION).contains(&mu) {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!(
                "{mu} must be finite and in [0, {MAX_FRICTION}] (a Coulomb friction coefficient)"
            ),
        ))
    }
}

impl PhysicsConfig {
    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), SimError> {
        positive("physics.dt", self.dt)?;
        if self.dt > 0.01 {
            return Err(invalid(
                "physics.dt",
                format!("{} s is too coarse (at most 0.01 s)", self.dt),
            ));
        }
        if self.substeps == 0 || self.substeps > 64 {
            return Err(invalid(
                "physics.substeps",
                format!("{} must be in 1..=64", self.substeps),
            ));
        }
        positive("physics.contact_frequency", self.contact_frequency)?;
        let max_frequency = 1.0 / (4.0 * self.dt);
        if self.contact_frequency > max_frequency {
            return Err(invalid(
                "physics.contact_frequency",
                format!(
                    "{} Hz is above 1 / (4 physics.dt) = {max_frequency} Hz: the static contacts' twice that would pass the step's Nyquist frequency 1 / (2 dt)",
                    self.contact_frequency
                ),
            ));
        }
        let zeta = self.contact_damping_ratio;
        if !(zeta.is_finite() && zeta > 0.0 && zeta <= MAX_CONTACT_DAMPING_RATIO) {
            return Err(invalid(
                "physics.contact_damping_ratio",
                format!("{zeta} must be finite and in (0, {MAX_CONTACT_DAMPING_RATIO}]"),
            ));
        }
        check_friction("physics.friction", self.friction)
    }
}

/// A stand: a pillar from the ground up to its top face (the default), or a panel, a box
/// whose contact face has the outward normal `normal` (a wall, a tilted plate).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StandConfig {
    /// Name (for logs and the recording).
    pub name: String,
    /// Centre of the top face, the contact face (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub top: [f64; 3],
    /// Side lengths of the contact face (m): along x and y for a pillar; for a panel along
    /// its in-plane axes ([`StandConfig::rotation`]).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub width: [f64; 2],
    /// The Coulomb friction coefficient of every contact with this stand, whatever the other
    /// collider's (default `physics.friction`; see `crate::environment`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// The outward normal of the contact face (world, any finite non-zero length; default
    /// +z: a pillar). Any other direction makes the stand a panel of thickness `depth`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "uam_model::fixed_len::exact_opt"
    )]
    pub normal: Option<[f64; 3]>,
    /// A panel's thickness behind its contact face (m; required with a `normal` other than
    /// +z, refused without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
}

impl StandConfig {
    /// The contact face's outward unit normal (world): `normal` normalised with a scaled norm
    /// ([`uam_model::math::unit_direction`]), +z where absent (or where [`StandConfig::validate`]
    /// would refuse it).
    pub fn unit_normal(&self) -> Vector3<f64> {
        self.normal
            .and_then(|n| unit_direction(&Vector3::from(n)))
            .unwrap_or_else(Vector3::z)
    }

    /// Whether the stand is a level pillar (its normal +z), the only kind a payload may rest
    /// on; any other normal makes it a panel.
    pub fn is_level(&self) -> bool {
        self.unit_normal() == Vector3::z()
    }

    /// The panel's orientation (world from box): columns `e1`, `e2`, `n`, with `n` the unit
    /// normal, `e1 = normalize(z x n)` (horizontal, in the face) and `e2 = n x e1` (up the face
    /// for a wall); where `n` is within 1e-9 of vertical, `e1 = normalize(y x n)` (x for
    /// `n = +z`: the pillar's axes). `width[0]` lies along `e1`, `width[1]` along `e2`.
    pub fn rotation(&self) -> Matrix3<f64> {
        let n = self.unit_normal();
        let e1 = Vector3::z().cross(&n);
        let e1 = if e1.norm() > 1e-9 {
            e1.normalize()
        } else {
            Vector3::y().cross(&n).normalize()
        };
        let e2 = n.cross(&e1);
        Matrix3::from_columns(&[e1, e2, n])
    }

    /// Checks the numbers.
    pub fn validate(&self, index: usize) -> Result<(), SimError> {
        let f = |k: &str| format!("stands[{index}].{k}");
        if self.top.iter().any(|x| !x.is_finite()) || self.top[2] <= 0.0 {
            return Err(invalid(
                &f("top"),
                "must be finite with z > 0 (above the ground)".into(),
            ));
        }
        positive(&f("width[0]"), self.width[0])?;
        positive(&f("width[1]"), self.width[1])?;
        if let Some(mu) = self.friction {
            check_friction(&f("friction"), mu)?;
        }
        if let Some(n) = self.normal
            && unit_direction(&Vector3::from(n)).is_none()
        {
            return Err(invalid(
                &f("normal"),
                format!("{n:?} must be a finite, non-zero direction"),
            ));
        }
        match (self.is_level(), self.depth) {
            (true, Some(_)) => Err(invalid(
                &f("depth"),
                "is a panel's thickness, read only with a normal other than +z (this stand is a pillar down to the ground)".into(),
            )),
            (false, None) => Err(invalid(
                &f("depth"),
                format!(
                    "is required: a stand with normal {:?} is a panel, and its thickness behind the face must be given",
                    self.normal.unwrap_or([0.0, 0.0, 1.0])
                ),
            )),
            (false, Some(d)) => positive(&f("depth"), d),
            (true, None) => Ok(()),
        }
    }
}

/// The payload: a cube resting on a stand.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PayloadConfig {
    /// Mass (kg); the paper's 150 g.
    pub mass: f64,
    /// Side length (m).
    #[serde(default = "default_cube")]
    pub size: f64,
    /// Index of the stand it starts on.
    pub stand: usize,
    /// Index of the stand it should be placed on.
    pub target_stand: usize,
    /// Yaw of the cube on its stand (rad).
    #[serde(default)]
    pub yaw: f64,
}

fn default_cube() -> f64 {
    0.04
}

impl PayloadConfig {
    /// Checks the numbers against the stand list.
    pub fn validate(&self, stands: usize) -> Result<(), SimError> {
        positive("payload.mass", self.mass)?;
        positive("payload.size", self.size)?;
        if !self.yaw.is_finite() {
            return Err(invalid(
                "payload.yaw",
                format!("{} rad must be finite", self.yaw),
            ));
        }
        for (k, v) in [
            ("payload.stand", self.stand),
            ("payload.target_stand", self.target_stand),
        ] {
            if v >= stands {
                return Err(invalid(
                    k,
                    format!("stand {v} does not exist ({stands} stands)"),
                ));
            }
        }
        Ok(())
    }
}

/// The gripper servo: a saturated PD on the driving finger's position.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperConfig {
    /// Largest force per finger (N); also the grip force once closed on the payload. At most
    /// the servo's stall torque over twice the pinion radius (10 N for the bundled robot).
    #[serde(default = "default_grip")]
    pub grip_force: f64,
    /// Servo position gain (N/m).
    #[serde(default = "default_kp")]
    pub stiffness: f64,
    /// Servo velocity gain (N s/m).
    #[serde(default = "default_kd")]
    pub damping: f64,
    /// Opening target of the driving finger when open (m).
    #[serde(default = "default_open")]
    pub open: f64,
}

fn default_grip() -> f64 {
    4.0
}
fn default_kp() -> f64 {
    2000.0
}
fn default_kd() -> f64 {
    20.0
}
fn default_open() -> f64 {
    0.015
}

impl Default for GripperConfig {
    fn default() -> Self {
        Self {
            grip_force: default_grip(),
            stiffness: default_kp(),
            damping: default_kd(),
            open: default_open(),
        }
    }
}

impl GripperConfig {
    /// Checks the numbers against the robot: the grip force against the servo's limit (N per
    /// finger), the opening against the finger joints' URDF limits ([`RobotModel::gripper_range`]).
    pub fn validate(&self, robot: &RobotModel) -> Result<(), SimError> {
        let max_finger_force = robot.gripper.max_finger_force();
        positive("gripper.grip_force", self.grip_force)?;
        if self.grip_force > max_finger_force + 1e-12 {
            return Err(invalid(
                "gripper.grip_force",
                format!(
                    "{} N exceeds the servo's {max_finger_force} N per finger",
                    self.grip_force
                ),
            ));
        }
        positive("gripper.stiffness", self.stiffness)?;
        positive("gripper.damping", self.damping)?;
        let (lower, upper) = robot.gripper_range();
        let lower = lower.max(0.0);
        if !(self.open.is_finite() && self.open >= lower && self.open <= upper) {
            return Err(invalid(
                "gripper.open",
                format!(
                    "{} m must be within [{lower}, {upper}] m (0 up to the finger joints' URDF limit)",
                    self.open
                ),
            ));
        }
        Ok(())
    }
}
