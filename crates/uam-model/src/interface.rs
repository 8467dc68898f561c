//! The signals between plant and controller, and the [`Controller`] trait.
//!
//! It lives in the model crate so that the engine can run any controller without depending on
//! the control crate. A controller sees only [`Measurement`]s (noisy sensor readings), never the
//! plant's true state.

use nalgebra::{Vector2, Vector3};

use nalgebra::Matrix3;

use crate::math::{EulerTrig, Vector6, Vector8};

/// Sensor readings at one control step (1 kHz in the paper). Never ground truth.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Time stamp (s).
    pub time: f64,
    /// Body position `[x, y, z]` (m, world; mocap-like).
    pub position: Vector3<f64>,
    /// Body attitude `[psi, theta, phi]` (rad, ZYX).
    pub euler: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Gyro: body angular velocity (rad/s, body frame).
    pub gyro: Vector3<f64>,
    /// Accelerometer: specific force `R^T (a - g_vec)` (m/s^2, body frame).
    pub specific_force: Vector3<f64>,
    /// Joint encoders `[theta1, theta2]` (rad).
    pub joint_positions: Vector2<f64>,
    /// Joint encoder rates (rad/s).
    pub joint_velocities: Vector2<f64>,
    /// The wrist force sensor's reading: the contact force on the tool (N, world frame;
    /// [`crate::onboard::force_sensor`]; a sensor reading in the tool's frame is turned into
    /// the world's by the measured pose); zero where the run has no force sensor. Not one of
    /// [`MEASURED`].
    pub wrist_force: Vector3<f64>,
    /// The wrist sensor's torque about the tool point (N m, world frame, as `wrist_force`).
    pub wrist_torque: Vector3<f64>,
}

/// Names of the measured signals in the order of [`Measurement::signals`] (units: m, rad,
/// m/s, rad/s, m/s^2, rad, rad/s as in [`Measurement`]'s fields).
pub const MEASURED: [&str; 19] = [
    "x",
    "y",
    "z",
    "psi",
    "theta",
    "phi",
    "vx",
    "vy",
    "vz",
    "gyro_x",
    "gyro_y",
    "gyro_z",
    "accel_x",
    "accel_y",
    "accel_z",
    "theta1",
    "theta2",
    "theta1_rate",
    "theta2_rate",
];

impl Measurement {
    /// Every reading as one list, in the order of [`MEASURED`].
    pub fn signals(&self) -> [f64; 19] {
        let mut out = [0.0; 19];
        let parts: [&[f64]; 7] = [
            self.position.as_slice(),
            self.euler.as_slice(),
            self.velocity.as_slice(),
            self.gyro.as_slice(),
            self.specific_force.as_slice(),
            self.joint_positions.as_slice(),
            self.joint_velocities.as_slice(),
        ];
        let mut k = 0;
        for p in parts {
            out[k..k + p.len()].copy_from_slice(p);
            k += p.len();
        }
        out
    }

    /// The inverse of [`Measurement::signals`] (the wrist force, not a signal, is zero).
    pub fn from_signals(time: f64, s: &[f64; 19]) -> Self {
        let v3 = |i: usize| Vector3::new(s[i], s[i + 1], s[i + 2]);
        Self {
            time,
            position: v3(0),
            euler: v3(3),
            velocity: v3(6),
            gyro: v3(9),
            specific_force: v3(12),
            joint_positions: Vector2::new(s[15], s[16]),
            joint_velocities: Vector2::new(s[17], s[18]),
            wrist_force: Vector3::zeros(),
            wrist_torque: Vector3::zeros(),
        }
    }

    /// Measured generalized coordinates `q` (dim 8).
    pub fn q(&self) -> Vector8 {
        let (p, e, j) = (&self.position, &self.euler, &self.joint_positions);
        Vector8::from_column_slice(&[p.x, p.y, p.z, e.x, e.y, e.z, j.x, j.y])
    }

    /// The sines and cosines of the measured attitude, for the `_in` forms below (one
    /// evaluation for everything a controller computes from the attitude).
    pub fn attitude(&self) -> EulerTrig {
        EulerTrig::new(self.euler.x, self.euler.y, self.euler.z)
    }

    /// Measured Euler rates from the gyro (an algebraic map, no differentiation) (rad/s).
    pub fn euler_rates(&self) -> Vector3<f64> {
        self.euler_rates_in(&self.attitude())
    }

    /// [`Self::euler_rates`] with the attitude's trigonometry ([`Self::attitude`]).
    pub fn euler_rates_in(&self, attitude: &EulerTrig) -> Vector3<f64> {
        attitude.body_to_rates(&self.gyro)
    }

    /// Measured generalized velocities `q_dot` (dim 8).
    pub fn qd(&self) -> Vector8 {
        self.qd_in(&self.attitude())
    }

    /// [`Self::qd`] with the attitude's trigonometry ([`Self::attitude`]).
    pub fn qd_in(&self, attitude: &EulerTrig) -> Vector8 {
        let (v, r, j) = (
            &self.velocity,
            self.euler_rates_in(attitude),
            &self.joint_velocities,
        );
        Vector8::from_column_slice(&[v.x, v.y, v.z, r.x, r.y, r.z, j.x, j.y])
    }

    /// World-frame acceleration of the body origin from the IMU: `R_b f + g_vec` (m/s^2).
    pub fn world_acceleration(&self, gravity: f64) -> Vector3<f64> {
        self.world_acceleration_in(&self.attitude().rotation(), gravity)
    }

    /// [`Self::world_acceleration`] with the measured `R_b` (from [`Self::attitude`]).
    pub fn world_acceleration_in(&self, rotation: &Matrix3<f64>, gravity: f64) -> Vector3<f64> {
        rotation * self.specific_force - Vector3::new(0.0, 0.0, gravity)
    }
}

/// Desired joint-space trajectory point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// `q_des` (dim 8).
    pub q: Vector8,
    /// `q_dot_des` (dim 8).
    pub qd: Vector8,
    /// `q_ddot_des` (dim 8).
    pub qdd: Vector8,
}

/// What a controller reports besides its command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// Estimated disturbance `tau_dis_hat` (N, N m), dim 8.
    pub disturbance: Vector8,
    /// Generalized force actually commanded after saturation (N, N m), dim 8.
    pub applied: Vector8,
    /// Commanded accelerations of the outer loops (m/s^2, rad/s^2), dim 8.
    pub acceleration: Vector8,
    /// Desired roll from Eq. 33 (rad).
    pub phi_des: f64,
    /// Desired pitch from Eq. 34 (rad).
    pub theta_des: f64,
    /// Whether any actuator limit was active this step.
    pub saturated: bool,
}

/// A controller's output at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// `u = [F1, F2, F3, F4, tau_m1, tau_m2]` (N, N m), within the actuator limits.
    pub u: Vector6,
    /// Diagnostics.
    pub diagnostics: Diagnostics,
}

/// A feedback controller running at a fixed rate.
pub trait Controller: Send {
    /// Short name (`dob-flc`, `dob-pd`).
    fn name(&self) -> &str;
    /// Clears all internal state (observer filters, references).
    fn reset(&mut self);
    /// One control step from the measurements and the reference.
    fn step(&mut self, measurement: &Measurement, reference: &Reference) -> ControlOutput;
}

/// A reference sample with the end-effector pose it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint {
    /// Joint-space reference.
    pub reference: Reference,
    /// End-effector position reference (m, world).
    pub ee_position: Vector3<f64>,
    /// End-effector ZYX Euler reference (rad).
    pub ee_euler: Vector3<f64>,
    /// End-effector orientation reference.
    pub ee_rotation: nalgebra::Matrix3<f64>,
}

/// Why a [`ReferenceSource`] has no reference at a time.
#[derive(Debug, thiserror::Error)]
#[error("no reference at t = {time:.3} s: {source}")]
pub struct ReferenceError {
    /// The time asked for (s).
    pub time: f64,
    /// The source's own error (a trajectory's singularity, say).
    #[source]
    pub source: Box<dyn std::error::Error + Send + Sync>,
}

/// Something that gives the reference at any time (a trajectory). `Send`, so that a run
/// (an `Episode`) can be stepped on a worker thread (the Python package's `VecEnv`).
pub trait ReferenceSource: Send {
    /// The reference at time `t` (s); the error says why there is none.
    fn sample(&mut self, t: f64) -> Result<ReferencePoint, ReferenceError>;
}

/// A borrowed reference source is one (so a run can borrow one it does not own).
impl<R: ReferenceSource + ?Sized> ReferenceSource for &mut R {
    fn sample(&mut self, t: f64) -> Result<ReferencePoint, ReferenceError> {
        (**self).sample(t)
    }
}

/// A reference in any robot's coordinates (dim nv each, the model's order: `[x, y, z, psi,
/// theta, phi, joints...]`; m and rad, then each joint's rad or m), borrowed for one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AerialReference<'a> {
    /// Coordinates.
    pub q: &'a [f64],
    /// Their rates.
    pub qd: &'a [f64],
    /// Their accelerations.
    pub qdd: &'a [f64],
}

/// What an [`AerialController`] commands for the next period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AerialCommand<'a> {
    /// Rotor thrusts (N, one per rotor in the rotor set's order, within their limits).
    pub thrusts: &'a [f64],
    /// Joint efforts (N m, or N on a prismatic joint; one per joint coordinate, nv - 6, in
    /// the coordinates' order).
    pub efforts: &'a [f64],
    /// Whether an actuator limit left part of the request unmet this period.
    pub saturated: bool,
}

/// A feedback controller of any aerial robot ([`crate::aerial_robot::AerialRobot`]): one
/// control period from a measured state in the model's coordinates to n thrusts and m joint
/// efforts. The engine's loop of any robot (`uam_sim::aerial_run`) runs it as a trait object,
/// so the engine needs no control crate. `Send`, as [`Controller`].
pub trait AerialController: Send {
    /// Short name (`dob-pd`, `dob-flc`, `dob-task`).
    fn name(&self) -> &str;
    /// The arm's home (one value per joint coordinate, rad or m): where the loop's reference
    /// holds the joints.
    fn home(&self) -> &[f64];
    /// One control period at the measured `q`, `q_dot` (dim nv each) toward `reference`.
    fn step(&mut self, q: &[f64], qd: &[f64], reference: &AerialReference<'_>)
    -> AerialCommand<'_>;
}

/// Where the coordinate reference of a run of any robot comes from (body waypoints with the
/// arm at its home, or a tool trajectory through the numerical inverse kinematics), sampled
/// once per control period in time order. `Send`, as [`ReferenceSource`].
pub trait AerialReferenceSource: Send {
    /// Writes the reference at time `t` (s) into `q`, `qd`, `qdd` (dim nv each, the model's
    /// order); the error says why there is none (a pose out of reach, say).
    fn sample_into(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), ReferenceError>;
}
