//! The typed robot data file that sits beside the URDF (`<stem>.toml`): rotors, gripper drive
//! and wind areas, which URDF cannot hold (urdf-rs drops unknown tags).

use serde::{Deserialize, Serialize};

/// Root of `robot/aerial_manipulator.toml`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotData {
    /// Gravitational acceleration (m/s^2), acting along -z of the world frame.
    pub gravity: f64,
    /// The four rotors.
    pub rotors: RotorsData,
    /// The gripper drive.
    pub gripper: GripperData,
    /// Wind effective areas of paper Eq. 37.
    pub wind: WindAreas,
}

/// Rotor section.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorsData {
    /// Rotor (propeller + motor bell) inertia about its spin axis I_r (kg m^2).
    pub inertia: f64,
    /// Lowest thrust a rotor can give (N).
    pub thrust_min: f64,
    /// Highest thrust a rotor can give (N).
    pub thrust_max: f64,
    /// Rotors 1..4 in the paper's numbering.
    pub rotor: Vec<RotorData>,
}

/// One rotor.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorData {
    /// Name, for messages and visual matching.
    pub name: String,
    /// Rotor hub in the body frame (m).
    pub position: [f64; 3],
    /// Thrust coefficient K_F (N s^2 rad^-2): F = K_F Omega^2.
    pub k_f: f64,
    /// Drag-torque coefficient K_M (N m s^2 rad^-2): M = K_M Omega^2.
    pub k_m: f64,
    /// +1: spins counter-clockwise seen from above (angular velocity along +z_b); -1 clockwise.
    pub spin: i32,
}

/// Gripper drive.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperData {
    /// The finger joints (URDF names), driven together; positive values open.
    pub joints: Vec<String>,
    /// Servo stall torque (N m).
    pub servo_torque_max: f64,
    /// Pinion radius (m): each finger's force is `tau / (2 r)`.
    pub pinion_radius: f64,
}

/// Effective areas of paper Eq. 37.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindAreas {
    /// A_e1 (m^2): multiplies sin of the attitude angle.
    pub area_1: f64,
    /// A_e2 (m^2): multiplies cos of the attitude angle.
    pub area_2: f64,
}
