//! The [`Plant`] trait: what the run loop needs of an engine, implemented by the Rapier world
//! ([`crate::RapierPlant`]) and by the model's RK4 plant ([`crate::AnalyticEngine`]).

use nalgebra::Vector3;
use uam_model::kinematics::StateFrames;
use uam_model::record::RotorSpeeds;
use uam_model::sensors::TrueState;
use uam_model::{Transform, Vector6};

use crate::error::SimError;

/// The inputs held over one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantInput {
    /// `u = [F1..F4, tau_m1, tau_m2]` (N, N m) as commanded; the plant clamps to its limits and
    /// applies its actuator effectiveness.
    pub u: Vector6,
    /// Wind force on the platform (N, world), applied at the body origin.
    pub wind: Vector3<f64>,
}

/// What the gripper is told to do (`"open"` or `"close"` in a scene file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GripperCommand {
    /// Open to the configured opening.
    Open,
    /// Close with the configured grip force.
    Close,
}

/// The payload's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadState {
    /// World pose.
    pub pose: Transform,
    /// Linear velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Index of the stand it touches, if any.
    pub on_stand: Option<usize>,
    /// Whether it is held by the gripper (touching a finger, or attached in the analytic plant).
    pub held: bool,
}

/// Everything the run loop reads of an engine at one instant, taken once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// The true state for the sensors; its acceleration is the **mean** world acceleration of
    /// the body origin over the period just simulated (zero before the first), in every engine.
    pub truth: TrueState,
    /// Opening of the driving finger (m).
    pub gripper: f64,
    /// The payload, if the scene has one.
    pub payload: Option<PayloadState>,
    /// Total normal force of the fingers on the payload (N); `None` where the engine has no
    /// contacts (the analytic plant attaches the payload instead).
    pub contact_force: Option<f64>,
    /// The contact force of the stands and the ground on the tool (the fingers and link 2's
    /// palm; N, world): the normal and the friction forces, what a wrist force sensor
    /// measures; `None` where the engine has no contacts (the analytic plant).
    pub tool_force: Option<Vector3<f64>>,
    /// The moment of those contact forces about the world's origin (N m, world): the sum of
    /// `p x f` over the contact points (the torque about a point `o` is this less
    /// `o x tool_force`); `None` where the engine has no contacts.
    pub tool_moment: Option<Vector3<f64>>,
    /// The inputs the engine applied over the last period, after its clamp to the actuator
    /// limits and its actuator effectiveness (N, N m; zero before the first period).
    pub applied: Vector6,
    /// The rotors' commanded and actual speeds over the last period where the plant models
    /// actuator dynamics ([`crate::ActuatedPlant`]); `None` in the engines themselves (their
    /// thrusts follow the commands at once) and before the first period.
    pub rotor_speeds: Option<RotorSpeeds>,
}

/// An engine the run loop can drive. `Send`, so that a run (an `Episode`) can be stepped on a
/// worker thread (the Python package's `VecEnv`).
pub trait Plant: Send {
    /// The state now (before the first step: the initial state).
    fn state(&self) -> PlantState;
    /// Scales every actuator from now on (1 nominal; paper: 0.9).
    fn set_actuator_scale(&mut self, scale: f64);
    /// Opens or closes the gripper.
    fn command_gripper(&mut self, command: GripperCommand);
    /// Advances one control period `dt` (s) with `input` held; the state it reached.
    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError>;
    /// `R_b`, `omega_b` and the arm's frames at the state now, where the engine has already
    /// evaluated them (the analytic plant's dynamics); `None` (the default) lets the run loop
    /// evaluate them ([`StateFrames::new`], the same numbers).
    fn frames(&self) -> Option<&StateFrames> {
        None
    }
}

/// A borrowed plant is a plant (so a run can borrow one it does not own).
impl<P: Plant + ?Sized> Plant for &mut P {
    fn state(&self) -> PlantState {
        (**self).state()
    }
    fn set_actuator_scale(&mut self, scale: f64) {
        (**self).set_actuator_scale(scale)
    }
    fn command_gripper(&mut self, command: GripperCommand) {
        (**self).command_gripper(command)
    }
    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        (**self).step(input, dt)
    }
    fn frames(&self) -> Option<&StateFrames> {
        (**self).frames()
    }
}

/// A boxed plant is a plant (so a wrapper can hold the engine a scene chose).
impl<P: Plant + ?Sized> Plant for Box<P> {
    fn state(&self) -> PlantState {
        (**self).state()
    }
    fn set_actuator_scale(&mut self, scale: f64) {
        (**self).set_actuator_scale(scale)
    }
    fn command_gripper(&mut self, command: GripperCommand) {
        (**self).command_gripper(command)
    }
    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        (**self).step(input, dt)
    }
    fn frames(&self) -> Option<&StateFrames> {
        (**self).frames()
    }
}
