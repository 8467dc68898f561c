//! Engine and environment settings of a scene (TOML sections `[physics]`, `[payload]`,
//! `[[stands]]`, `[gripper]`), with defaults and validation.

use serde::{Deserialize, Serialize};
use uam_model::RobotModel;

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
    /// Contact stiffness as a natural frequency (Hz): 30 Hz (Rapier's default) lets the fingers
    /// sink 2.5 mm into the payload at 3 N; 240 Hz 0.05 mm.
    #[serde(default = "default_contact_frequency")]
    pub contact_frequency: f64,
    /// Coulomb friction coefficient of every contact.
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
fn default_friction() -> f64 {
    0.8
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            dt: default_dt(),
            substeps: default_substeps(),
            contact_frequency: default_contact_frequency(),
            friction: default_friction(),
        }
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
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(invalid(
                "physics.friction",
                format!("{} must be finite and >= 0", self.friction),
            ));
        }
        Ok(())
    }
}

/// A stand: a pillar from the ground up to its top face.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StandConfig {
    /// Name (for logs and the recording).
    pub name: String,
    /// Centre of the top face (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub top: [f64; 3],
    /// Side lengths of the top face along x and y (m).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub width: [f64; 2],
}

impl StandConfig {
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
        positive(&f("width[1]"), self.width[1])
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
