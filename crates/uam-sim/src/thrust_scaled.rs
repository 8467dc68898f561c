//! [`ThrustScaled`]: an engine whose rotors give another thrust than the controller's model
//! expects (each rotor's thrust coefficient scaled): what domain randomization's
//! `rotors.thrust_scale` changes.

use uam_model::kinematics::StateFrames;

use crate::SimError;
use crate::plant::{GripperCommand, Plant, PlantInput, PlantState};

/// `inner` with each rotor's thrust scaled by its factor (the draw of its thrust coefficient
/// over the nominal one: the command was a speed for the nominal rotor, so the thrust it gives
/// is the commanded thrust times the factor); the engine then clamps to the thrust limits as it
/// does any command. The joint torques are not scaled.
pub struct ThrustScaled<P: Plant> {
    inner: P,
    scale: [f64; 4],
}

impl<P: Plant> ThrustScaled<P> {
    /// `inner` with rotor `i`'s thrust times `scale[i]` (> 0).
    pub fn new(inner: P, scale: [f64; 4]) -> Self {
        Self { inner, scale }
    }
}

impl<P: Plant> Plant for ThrustScaled<P> {
    fn state(&self) -> PlantState {
        self.inner.state()
    }
    fn set_actuator_scale(&mut self, scale: f64) {
        self.inner.set_actuator_scale(scale);
    }
    fn command_gripper(&mut self, command: GripperCommand) {
        self.inner.command_gripper(command);
    }
    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        let mut scaled = *input;
        for (u, s) in scaled.u.iter_mut().zip(self.scale) {
            *u *= s;
        }
        self.inner.step(&scaled, dt)
    }
    fn frames(&self) -> Option<&StateFrames> {
        self.inner.frames()
    }
}
