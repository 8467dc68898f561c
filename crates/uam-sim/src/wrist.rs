//! The wrist sensor in the run loop: the true contact wrench on the tool (the engine's force and
//! its moment, taken about the tool point at the true pose), turned into the sensor's frame,
//! read through [`ForceSensor`], and turned back into the world's frame for the controller by
//! the **measured** pose (a controller knows its tool's orientation only through its sensors),
//! as `Measurement::wrist_force` and `Measurement::wrist_torque`.

use uam_model::RobotModel;
use uam_model::kinematics::{StateFrames, forward_kinematics, forward_kinematics_in};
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
    /// point at the true pose (zero where the engine has no contacts).
    pub(crate) fn true_world(
        robot: &RobotModel,
        state: &PlantState,
        frames: &StateFrames,
    ) -> Wrench {
        let force = state.tool_force.unwrap_or_default();
        let moment = state.tool_moment.unwrap_or_default();
        if state.tool_moment.is_none() {
            return Wrench {
                force,
                torque: moment,
            };
        }
        let q = &state.truth.q;
        let tool = forward_kinematics_in(robot, q, &frames.rotation, &frames.arm);
        Wrench {
            force,
            torque: moment - tool.position.cross(&force),
        }
    }

    /// The same wrench in the sensor's frame.
    pub(crate) fn true_in_sensor(
        &self,
        robot: &RobotModel,
        state: &PlantState,
        frames: &StateFrames,
    ) -> Wrench {
        let w = Self::true_world(robot, state, frames);
        match self.frame() {
            SensorFrame::World => w,
            SensorFrame::Tool => {
                let r = forward_kinematics_in(robot, &state.truth.q, &frames.rotation, &frames.arm)
                    .rotation
                    .transpose();
                Wrench {
                    force: r * w.force,
                    torque: r * w.torque,
                }
            }
        }
    }

    /// One control period at `time` (s): reads the sensor on the true wrench and turns the
    /// latest reading into the world's frame by the measured coordinates `measured_q`.
    pub(crate) fn sense(
        &mut self,
        time: f64,
        robot: &RobotModel,
        state: &PlantState,
        frames: &StateFrames,
        measured_q: &Vector8,
    ) {
        let truth = self.true_in_sensor(robot, state, frames);
        self.reading = self.sensor.read(time, &truth);
        self.world = match self.frame() {
            SensorFrame::World => self.reading,
            SensorFrame::Tool => {
                let r = forward_kinematics(robot, measured_q).rotation;
                Wrench {
                    force: r * self.reading.force,
                    torque: r * self.reading.torque,
                }
            }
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
