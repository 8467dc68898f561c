//! The analytic engine: the model's RK4 plant behind the [`Plant`] trait, with the payload as a
//! mass step (the paper's own setup): closing the gripper near the payload attaches it rigidly
//! at its current offset from the tool frame; opening releases it where it is.

use std::sync::Arc;

use nalgebra::Vector3;
use uam_model::actuation::base_force_forces;
use uam_model::kinematics::{
    StateFrames, base_transform, end_effector_in_base, end_effector_transform,
};
use uam_model::plant::AnalyticPlant;
use uam_model::sensors::TrueState;
use uam_model::{Payload, RobotModel, SharedRobot, Transform, Vector6, Vector8};

use crate::config::{GripperConfig, PayloadConfig, StandConfig};
use crate::environment::payload_start;
use crate::error::SimError;
use crate::plant::{GripperCommand, PayloadState, Plant, PlantInput, PlantState};

/// How close (m) the tool point must be to the payload's centre to attach it.
pub const ATTACH_DISTANCE: f64 = 0.01;

/// The analytic plant with a mass-step payload.
pub struct AnalyticEngine {
    plant: AnalyticPlant,
    robot: Arc<RobotModel>,
    payload: Option<PayloadConfig>,
    stands: Vec<StandConfig>,
    /// Payload pose when not held.
    resting: Option<Transform>,
    /// Payload in the tool frame while held.
    held: Option<Transform>,
    on_stand: Option<usize>,
    command: GripperCommand,
    open: f64,
    /// Actuator effectiveness.
    scale: f64,
    /// Mean acceleration of the body origin over the last period (m/s^2, world).
    mean_acceleration: Vector3<f64>,
    /// Inputs applied over the last period (clamped, scaled).
    applied: Vector6,
}

impl AnalyticEngine {
    /// A plant at rest at `q0` (the robot shared if given as an `Arc`).
    pub fn new(
        robot: impl SharedRobot,
        q0: Vector8,
        stands: &[StandConfig],
        payload: Option<&PayloadConfig>,
        gripper: &GripperConfig,
        command: GripperCommand,
    ) -> Self {
        let robot = robot.shared();
        Self {
            plant: AnalyticPlant::new(&robot, q0),
            robot,
            payload: payload.cloned(),
            stands: stands.to_vec(),
            resting: payload.map(|p| payload_start(p, stands)),
            held: None,
            on_stand: payload.map(|p| p.stand),
            command,
            open: gripper.open,
            scale: 1.0,
            mean_acceleration: Vector3::zeros(),
            applied: Vector6::zeros(),
        }
    }

    fn tool(&self) -> Transform {
        let q = self.plant.q();
        match self.plant.frames() {
            Some(f) => end_effector_transform(&self.robot, q, &f.rotation, &f.arm),
            None => base_transform(q).compose(&end_effector_in_base(&self.robot, q[6], q[7])),
        }
    }

    fn stand_under(&self, p: &Vector3<f64>, size: f64) -> Option<usize> {
        self.stands.iter().position(|s| {
            (p.z - size / 2.0 - s.top[2]).abs() < 0.005
                && (p.x - s.top[0]).abs() <= s.width[0] / 2.0
                && (p.y - s.top[1]).abs() <= s.width[1] / 2.0
        })
    }
}

impl AnalyticEngine {
    /// The true state; the acceleration is the mean over the last period (as in the Rapier
    /// plant), not the model's instantaneous one.
    fn truth(&self) -> TrueState {
        TrueState {
            acceleration: self.mean_acceleration,
            ..self.plant.truth()
        }
    }

    fn gripper(&self) -> f64 {
        match self.command {
            GripperCommand::Open => self.open,
            GripperCommand::Close => 0.0,
        }
    }

    fn payload(&self) -> Option<PayloadState> {
        self.payload.as_ref()?;
        let (pose, velocity) = match (&self.held, &self.resting) {
            // While held the payload moves with the tool; the body's velocity stands for it
            // (the metrics only use the velocity of a payload at rest after release).
            (Some(rel), _) => {
                let qd = self.plant.qd();
                (self.tool().compose(rel), Vector3::new(qd[0], qd[1], qd[2]))
            }
            (None, Some(r)) => (*r, Vector3::zeros()),
            (None, None) => return None,
        };
        Some(PayloadState {
            pose,
            velocity,
            on_stand: if self.held.is_some() {
                None
            } else {
                self.on_stand
            },
            held: self.held.is_some(),
        })
    }
}

impl Plant for AnalyticEngine {
    fn state(&self) -> PlantState {
        PlantState {
            truth: self.truth(),
            gripper: self.gripper(),
            payload: self.payload(),
            contact_force: None,
            tool_force: None,
            tool_moment: None,
            applied: self.applied,
            rotor_speeds: None,
        }
    }

    fn set_actuator_scale(&mut self, scale: f64) {
        self.scale = scale;
        self.plant.set_actuator_scale(scale);
    }

    fn command_gripper(&mut self, command: GripperCommand) {
        self.command = command;
        let Some(p) = self.payload.clone() else {
            return;
        };
        match command {
            GripperCommand::Close => {
                let (Some(rest), None) = (self.resting, self.held) else {
                    return;
                };
                let tool = self.tool();
                if (tool.p - rest.p).norm() > ATTACH_DISTANCE {
                    return; // closed on nothing
                }
                let rel = tool.inverse().compose(&rest);
                // A solid cube's inertia is isotropic: the same in the tool frame.
                let payload = Payload::cube(p.mass, p.size, rel.p);
                if self.plant.set_payload(&payload).is_ok() {
                    self.plant.set_holding(true);
                    self.held = Some(rel);
                    self.resting = None;
                }
            }
            GripperCommand::Open => {
                if let Some(rel) = self.held.take() {
                    let pose = self.tool().compose(&rel);
                    self.on_stand = self.stand_under(&pose.p, p.size);
                    self.resting = Some(pose);
                    self.plant.set_holding(false);
                }
            }
        }
    }

    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        let f = base_force_forces(&input.wind);
        let v0 = self.plant.qd().fixed_rows::<3>(0).into_owned();
        self.plant
            .step(&input.u, &f, dt)
            .map_err(|e| SimError::Diverged {
                time: self.plant.time() + dt,
                reason: e.to_string(),
            })?;
        self.mean_acceleration = (self.plant.qd().fixed_rows::<3>(0) - v0) / dt;
        self.applied = self.plant.clamp(&input.u) * self.scale;
        Ok(self.state())
    }

    fn frames(&self) -> Option<&StateFrames> {
        self.plant.frames()
    }
}
