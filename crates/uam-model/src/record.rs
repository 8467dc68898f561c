//! Plain per-step records of a run: what plots, logs, the renderer and the Rerun recorder read.
//!
//! Nothing here refers to a physics engine: a saved run can be replayed and rendered without
//! re-simulating. Link poses are not stored; they follow from `q` and the gripper opening
//! through [`crate::kinematics::link_poses`] on the URDF chain.

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::estimation_error::{BoundedErrors, BoundedTruth, bounded_errors};
use crate::interface::Measurement;
use crate::math::{Transform, Vector8, rotation_zyx};
use crate::onboard::SensorSet;
use crate::readings::{
    BarometerSample, EncoderSample, Estimate, ImuSample, MAX_SAMPLES, MagnetometerSample,
    PoseSample, Sample,
};

/// Names of the generalized coordinates, in the order of `q` (m, m, m, rad x 5).
pub const COORDINATES: [&str; 8] = ["x", "y", "z", "psi", "theta", "phi", "theta1", "theta2"];

/// Units of the generalized coordinates, in the order of `q`.
pub const COORDINATE_UNITS: [&str; 8] = ["m", "m", "m", "rad", "rad", "rad", "rad", "rad"];

/// Names of the task-space coordinates of the end effector: position (m, world) and ZYX Euler
/// angles (rad), in that order.
pub const TASK: [&str; 6] = ["x_e", "y_e", "z_e", "psi_e", "theta_e", "phi_e"];

/// Names of the actuator inputs, in the order of `u`: rotor thrusts (N), joint torques (N m).
pub const INPUTS: [&str; 6] = ["F1", "F2", "F3", "F4", "tau1", "tau2"];

/// Names of the rotor speeds of a run with actuator dynamics (rad/s): the commanded speeds of
/// rotors 1..4, then the actual ones ([`RotorSpeeds`]).
pub const ROTOR_SPEEDS: [&str; 8] = [
    "omega1_cmd",
    "omega2_cmd",
    "omega3_cmd",
    "omega4_cmd",
    "omega1",
    "omega2",
    "omega3",
    "omega4",
];

/// One logged sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Simulation time (s).
    pub time: f64,
    /// True generalized coordinates `q` (m, rad).
    pub q: Vector8,
    /// Reference `q_des`; entries 4 and 5 (theta, phi) are the controller's Eq. 33-34 values.
    pub q_des: Vector8,
    /// Opening of the driving finger joint (m; 0 = closed on the 40 mm cube, positive = open).
    pub gripper: f64,
    /// End-effector position (m, world).
    pub ee_position: Vector3<f64>,
    /// End-effector ZYX Euler angles (rad).
    pub ee_euler: Vector3<f64>,
    /// End-effector position reference (m, world).
    pub ee_position_des: Vector3<f64>,
    /// End-effector ZYX Euler angle reference (rad).
    pub ee_euler_des: Vector3<f64>,
    /// The controller's actuator command of this period, within the actuator limits: rotor
    /// thrusts F1..F4 (N) and joint torques (N m). With `actuators = "dynamic"` the engine
    /// receives it after the command delay and the motors and servos lag it (what the rotors
    /// reached is `rotor_speeds`); otherwise it is what the engine applies.
    pub u: Vector6<f64>,
    /// The controller's estimated disturbance `tau_dis_hat` (N, N m).
    pub disturbance: Vector8,
    /// The true lumped disturbance that estimate aims at, over the period before this frame:
    /// `B(q) u - M_n q_dd` (N, N m; `uam_sim::disturbance`), where the run measures it
    /// (`[outputs] disturbance = true`); `None` otherwise and before the first period.
    pub disturbance_true: Option<Vector8>,
    /// Wind force on the platform (N, world).
    pub wind_force: Vector3<f64>,
    /// World pose of the payload, if the scene has one.
    pub payload: Option<Transform>,
    /// Total normal force between the fingers and the payload (N); `None` where the engine
    /// has no contacts (the analytic plant).
    pub contact_force: Option<f64>,
    /// Whether an actuator limit was active this step.
    pub saturated: bool,
    /// What the controller measured at this time (noisy sensors), next to the truth above.
    /// With `sensing = "onboard"` it is the estimator's output.
    pub measured: Measurement,
    /// The onboard sensing stage at this time; `None` with `sensing = "paper"`.
    pub onboard: Option<OnboardFrame>,
    /// The rotors' speeds where the run models actuator dynamics (`actuators = "dynamic"`),
    /// else `None` (the thrusts follow their commands at once); `None` also before the first
    /// control period.
    pub rotor_speeds: Option<RotorSpeeds>,
    /// The contact task's forces where the scene has one (`[force]`), else `None`.
    pub force: Option<ForceFrame>,
}

/// The forces of a contact task at one logged time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceFrame {
    /// The engine's true contact force on the tool (N, world).
    pub true_force: Vector3<f64>,
    /// The wrist force sensor's reading (N, world).
    pub measured: Vector3<f64>,
    /// The normal force to hold now (N): the set point while the force loop is on, else 0.
    pub set_point: f64,
    /// The true normal force (N): the true force against the push direction.
    pub true_normal: f64,
    /// The measured normal force (N).
    pub measured_normal: f64,
    /// The true contact torque on the tool about the tool point (N m, world).
    pub true_torque: Vector3<f64>,
    /// The wrist sensor's torque reading (N m, world).
    pub measured_torque: Vector3<f64>,
    /// A tool-frame sensor's wrench in its own frame (`None` for a world-frame sensor).
    pub sensor: Option<SensorWrench>,
}

/// A wrist sensor's wrench in its own frame (`[force_sensor] frame = "tool"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorWrench {
    /// The true contact wrench on the tool, in the sensor's frame, about the tool point.
    pub truth: crate::onboard::Wrench,
    /// The sensor's latest reading (noise, bias and latency applied).
    pub reading: crate::onboard::Wrench,
}

/// The four rotors' speeds (rad/s, rotors 1..4) under actuator dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSpeeds {
    /// The speed each motor was told to reach over the last control period: that of its
    /// thrust command (after the command delay and the thrust limits), within the speed range.
    pub commanded: [f64; 4],
    /// The speed each rotor reached at the end of that period; its thrust is `K_F Omega^2`.
    pub actual: [f64; 4],
}

/// What onboard sensing (`sensing = "onboard"`) produced at one logged period: the
/// estimator's state with its uncertainty, the raw readings (the IMU's now, the latest sample
/// of every configured sensor received so far) and the IMU's true biases, to compare the
/// estimate with, and the body's true velocity (which the frame's `q` does not hold).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OnboardFrame {
    /// The estimate after this period's update.
    pub estimate: Estimate,
    /// This period's IMU sample.
    pub imu: ImuSample,
    /// The configured sensors (which of [`crate::onboard::REGISTRY`] log columns).
    pub sensors: SensorSet,
    /// The latest sample each registered sensor delivered up to this period, by its index in
    /// [`crate::onboard::REGISTRY`] (`None` before its first).
    pub latest: [Option<Sample>; MAX_SAMPLES],
    /// The gyro's true bias now (rad/s, body).
    pub gyro_bias: Vector3<f64>,
    /// The accelerometer's true bias now (m/s^2, body).
    pub accel_bias: Vector3<f64>,
    /// The body's true velocity now (m/s, world).
    pub true_velocity: Vector3<f64>,
}

impl OnboardFrame {
    /// The latest pose sample received up to this period (`None` before the first; mocap's
    /// where both mocap and GNSS are configured).
    pub fn pose(&self) -> Option<&PoseSample> {
        self.latest.iter().flatten().find_map(|s| match s {
            Sample::Pose(p) => Some(p),
            _ => None,
        })
    }

    /// The latest encoder sample received up to this period (`None` before the first).
    pub fn encoders(&self) -> Option<&EncoderSample> {
        self.latest.iter().flatten().find_map(|s| match s {
            Sample::Encoders(e) => Some(e),
            _ => None,
        })
    }

    /// The latest magnetometer sample received up to this period (`None` before the first).
    pub fn magnetometer(&self) -> Option<&MagnetometerSample> {
        self.latest.iter().flatten().find_map(|s| match s {
            Sample::Magnetometer(m) => Some(m),
            _ => None,
        })
    }

    /// The latest barometer sample received up to this period (`None` before the first).
    pub fn barometer(&self) -> Option<&BarometerSample> {
        self.latest.iter().flatten().find_map(|s| match s {
            Sample::Barometer(b) => Some(b),
            _ => None,
        })
    }

    /// The estimate's errors and 3-sigma bounds against the truth of the frame whose true
    /// coordinates are `q` ([`crate::estimation_error::bounded_errors`]).
    pub fn errors(&self, q: &Vector8) -> BoundedErrors {
        let truth = BoundedTruth {
            position: Vector3::new(q[0], q[1], q[2]),
            velocity: self.true_velocity,
            rotation: rotation_zyx(q[3], q[4], q[5]),
            gyro_bias: self.gyro_bias,
            accel_bias: self.accel_bias,
        };
        bounded_errors(&self.estimate, &truth)
    }
}

/// A box in the scene (stand, payload, obstacle).
#[derive(Debug, Clone, PartialEq)]
pub struct BoxItem {
    /// Name (entity path leaf, legend).
    pub name: String,
    /// Pose of the box centre (world): its position and its rotation (a panel's is not the
    /// identity; the renderer and the recorder draw the box turned by it).
    pub pose: Transform,
    /// Full side lengths (m).
    pub size: [f64; 3],
    /// RGBA colour.
    pub color: [f32; 4],
}

impl BoxItem {
    /// The box's eight corners (m, world): [`box_corners`] of its pose and size.
    pub fn corners(&self) -> [Vector3<f64>; 8] {
        box_corners(&self.pose, self.size)
    }
}

/// The eight corners (m, in the frame of `pose`) of a box of full side lengths `size` (m)
/// centred at `pose` and turned by its rotation: corner `k` takes `+size/2` along the box's
/// axis `b` where bit `b` of `k` is set, `-size/2` where not.
pub fn box_corners(pose: &Transform, size: [f64; 3]) -> [Vector3<f64>; 8] {
    let h = Vector3::from(size) * 0.5;
    std::array::from_fn(|k| {
        let s = |b: usize| if k & (1 << b) != 0 { 1.0 } else { -1.0 };
        pose.apply(&Vector3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z))
    })
}

/// The static layout of a scene and the payload's shape.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneLayout {
    /// Height of the ground plane (m).
    pub ground_z: f64,
    /// Fixed boxes (stands).
    pub stands: Vec<BoxItem>,
    /// The payload's shape and colour (its pose is per frame); `None` without payload.
    pub payload: Option<BoxItem>,
}

/// What happened during a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The gripper was commanded closed.
    Grasp,
    /// The payload left its stand.
    LiftOff,
    /// The gripper was commanded open.
    Release,
    /// The payload came to rest on a stand after release.
    Placed,
    /// The actuator effectiveness changed (paper: N x 0.9).
    ActuatorLoss,
    /// An actuator limit became active (after a step without saturation).
    #[serde(rename = "saturation")]
    SaturationStart,
    /// The run stopped because the state diverged.
    Diverged,
}

impl EventKind {
    /// Short snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Grasp => "grasp",
            EventKind::LiftOff => "lift_off",
            EventKind::Release => "release",
            EventKind::Placed => "placed",
            EventKind::ActuatorLoss => "actuator_loss",
            EventKind::SaturationStart => "saturation",
            EventKind::Diverged => "diverged",
        }
    }
}

/// One event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time (s).
    pub time: f64,
    /// Kind.
    pub kind: EventKind,
    /// Human-readable detail.
    pub detail: String,
}

/// One recorded period of a run of any robot (`uam_sim::aerial_run`, borrowed from the loop's
/// buffers): sized by the robot's model, read by the CSV and the recording of any robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AerialFrame<'a> {
    /// Time (s).
    pub time: f64,
    /// True coordinates (dim nv).
    pub q: &'a [f64],
    /// Their reference (dim nv).
    pub q_ref: &'a [f64],
    /// True rates (dim nv).
    pub qd: &'a [f64],
    /// Thrusts commanded for the next period (N, one per rotor).
    pub thrusts: &'a [f64],
    /// Joint efforts commanded (N m or N, one per joint coordinate).
    pub efforts: &'a [f64],
    /// The wind force held over the period (N, world frame, at the base origin; 0 without
    /// wind).
    pub wind: Vector3<f64>,
}
