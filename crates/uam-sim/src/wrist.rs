//! The wrist sensor in the run loop: the true contact wrench on the tool (the engine's force and
//! its moment, taken about the tool point at the true pose), turned into the sensor's frame,
//! read through [`ForceSensor`], and turned back into the world's frame for the controller by
//! the **measured** pose (a controller knows its tool's orientation only through its sensors),
//! as `Measurement::wrist_force` and `Measurement::wrist_torque`.
//!
//! The true tool pose is the caller's (the sense and record stages evaluate it once for
//! everything they do with it).

use nalgebra::Matrix3;
use uam_model::RobotModel;
use uam_model::kinematics::{EndEffectorPose, forward_kinematics};
use uam_model::math::Vector8;
use uam_model::onboard::{ForceSensor, SensorFrame, Wrench};

use crate::plant::PlantState;

/// The wrist sensor and its latest reading.
#[derive(Debug, Clone)]
pub(crate) struct Wrist {
    sensor: ForceSensor,
    /// The latest reading, in the sensor's frame.
    reading: Wrench,
    /// The latest reading in the world's frame (by the measured pose, for a tool-frame sensor).
    world: Wrench,
}

impl Wrist {
    pub(crate) fn new(sensor: ForceSensor) -> Self {
        Self {
            sensor,
            reading: Wrench::default(),
            world: Wrench::default(),
        }
    }

    /// The frame the sensor reads in.
    pub(crate) fn frame(&self) -> SensorFrame {
        self.sensor.frame()
    }

    /// The true contact wrench on the tool in the world's frame, its torque about the tool
    /// point `tool` (the true pose; zero where the engine has no contacts).
    pub(crate) fn true_world(state: &PlantState, tool: &EndEffectorPose) -> Wrench {
        let force = state.tool_force.unwrap_or_default();
        let torque = state
            .tool_moment
            .map_or_else(Default::default, |m| m - tool.position.cross(&force));
        Wrench { force, torque }
    }

    /// A world-frame wrench `w` in the sensor's frame, the tool's true rotation being
    /// `rotation`.
    pub(crate) fn in_sensor_frame(&self, w: Wrench, rotation: &Matrix3<f64>) -> Wrench {
        match self.frame() {
            SensorFrame::World => w,
            SensorFrame::Tool => rotate(&rotation.transpose(), &w),
        }
    }

    /// One control period at `time` (s): reads the sensor on the true wrench (the tool's true
    /// pose `tool`) and turns the latest reading into the world's frame by the measured
    /// coordinates `measured_q`.
    pub(crate) fn sense(
        &mut self,
        time: f64,
        robot: &RobotModel,
        state: &PlantState,
        tool: &EndEffectorPose,
        measured_q: &Vector8,
    ) {
        let truth = self.in_sensor_frame(Self::true_world(state, tool), &tool.rotation);
        self.reading = self.sensor.read(time, &truth);
        self.world = match self.frame() {
            SensorFrame::World => self.reading,
            SensorFrame::Tool => rotate(
                &forward_kinematics(robot, measured_q).rotation,
                &self.reading,
            ),
        };
    }

    /// The latest reading, in the sensor's frame.
    pub(crate) fn reading(&self) -> Wrench {
        self.reading
    }

    /// The latest reading in the world's frame.
    pub(crate) fn world(&self) -> Wrench {
        self.world
    }
}

/// `w` with both its parts turned by `r`.
fn rotate(r: &Matrix3<f64>, w: &Wrench) -> Wrench {
    Wrench {
        force: r * w.force,
        torque: r * w.torque,
    }
}
