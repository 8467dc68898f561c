//! What the step API and Python controllers see: `Measurement` (noisy, as a controller sees
//! it), `Reference`, `Observation` (both, the gripper and the time) and `Truth` (the engine's
//! ground truth, named so). Values are kept in Rust; each getter makes a numpy array.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_model::interface::{MEASURED, ReferencePoint};
use uam_sim::PlantState;

use crate::convert::array;

/// The measured signals of one control period (mocap, IMU, encoders; with noise).
#[pyclass(frozen, module = "uam._uam")]
#[derive(Clone, Copy)]
pub(crate) struct Measurement {
    pub(crate) m: uam_model::Measurement,
}

#[pymethods]
impl Measurement {
    /// Time of the measurement (s).
    #[getter]
    fn time(&self) -> f64 {
        self.m.time
    }
    /// Body position x, y, z (m, world).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.position.as_slice())
    }
    /// ZYX Euler angles psi, theta, phi (rad).
    #[getter]
    fn euler<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.euler.as_slice())
    }
    /// Body velocity (m/s, world).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.velocity.as_slice())
    }
    /// Gyroscope: body angular rate (rad/s, body frame).
    #[getter]
    fn gyro<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.gyro.as_slice())
    }
    /// Accelerometer: specific force (m/s^2, body frame).
    #[getter]
    fn specific_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.specific_force.as_slice())
    }
    /// Arm joint encoders theta1, theta2 (rad).
    #[getter]
    fn joint_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.joint_positions.as_slice())
    }
    /// Arm joint rates (rad/s).
    #[getter]
    fn joint_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.joint_velocities.as_slice())
    }
    /// The wrist force/torque sensor's force (N, world frame; zeros without a contact task).
    #[getter]
    fn wrist_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.wrist_force.as_slice())
    }
    /// The wrist sensor's torque about the tool point (N m, world frame; zeros without one).
    #[getter]
    fn wrist_torque<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.wrist_torque.as_slice())
    }
    /// The measured coordinates `q` (8, in the order of `uam.COORDINATES`).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.q().as_slice())
    }
    /// The measured coordinate rates `qd` (8; Euler-angle rates from the gyro).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.m.qd().as_slice())
    }
    /// Every reading (19, in the order of `uam.MEASURED`).
    #[getter]
    fn signals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.m.signals())
    }
    /// `{name: value}` in the order of `uam.MEASURED`.
    #[allow(clippy::wrong_self_convention)] // a pymethod takes &self
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, v) in MEASURED.iter().zip(self.m.signals()) {
            d.set_item(*n, v)?;
        }
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!("Measurement(time={})", self.m.time)
    }
}

/// The reference of one control period: joint-space q, qd, qdd and the end-effector pose.
#[pyclass(frozen, module = "uam._uam")]
#[derive(Clone, Copy)]
pub(crate) struct Reference {
    pub(crate) r: ReferencePoint,
}

#[pymethods]
impl Reference {
    /// Reference coordinates (8).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.r.reference.q.as_slice())
    }
    /// Reference rates (8).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.r.reference.qd.as_slice())
    }
    /// Reference accelerations (8).
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.r.reference.qdd.as_slice())
    }
    /// End-effector position reference (m, world).
    #[getter]
    fn ee_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.r.ee_position.as_slice())
    }
    /// End-effector ZYX Euler reference (rad).
    #[getter]
    fn ee_euler<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.r.ee_euler.as_slice())
    }
    fn __repr__(&self) -> String {
        format!("Reference(q={:?})", self.r.reference.q.as_slice())
    }
}

/// What a controller gets at the start of a control period.
#[pyclass(frozen, module = "uam._uam")]
#[derive(Clone, Copy)]
pub(crate) struct Observation {
    pub(crate) o: uam_sim::episode::Observation,
    pub(crate) gripper: f64,
    pub(crate) gripper_closed: bool,
}

#[pymethods]
impl Observation {
    /// Control period index.
    #[getter]
    fn step(&self) -> usize {
        self.o.step
    }
    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.o.time
    }
    /// The measurement (noisy).
    #[getter]
    fn measurement(&self) -> Measurement {
        Measurement {
            m: self.o.measurement,
        }
    }
    /// The reference.
    #[getter]
    fn reference(&self) -> Reference {
        Reference {
            r: self.o.reference,
        }
    }
    /// Opening of the driving finger (m), as the gripper's drive reports it.
    #[getter]
    fn gripper(&self) -> f64 {
        self.gripper
    }
    /// Whether the gripper's last command was to close.
    #[getter]
    fn gripper_closed(&self) -> bool {
        self.gripper_closed
    }
    fn __repr__(&self) -> String {
        format!("Observation(step={}, time={})", self.o.step, self.o.time)
    }
}

/// The engine's ground truth now. Never what a controller measures: use it to score, not to
/// control.
#[pyclass(frozen, module = "uam._uam")]
#[derive(Clone, Copy)]
pub(crate) struct Truth {
    pub(crate) s: PlantState,
}

#[pymethods]
impl Truth {
    /// Time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.s.truth.time
    }
    /// True coordinates (8).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.s.truth.q.as_slice())
    }
    /// True rates (8).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.s.truth.qd.as_slice())
    }
    /// Mean world acceleration of the body origin over the last period (m/s^2).
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.s.truth.acceleration.as_slice())
    }
    /// Opening of the driving finger (m).
    #[getter]
    fn gripper(&self) -> f64 {
        self.s.gripper
    }
    /// The inputs the engine applied over the last period (clamped, scaled; N, N m).
    #[getter]
    fn applied<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.s.applied.as_slice())
    }
    /// Total normal force of the fingers on the payload (N); `None` where the engine has no
    /// contacts (the analytic engine).
    #[getter]
    fn contact_force(&self) -> Option<f64> {
        self.s.contact_force
    }
    /// Payload position (m, world); `None` without a payload.
    #[getter]
    fn payload_position<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.s.payload.map(|p| array(py, p.pose.p.as_slice()))
    }
    /// Payload linear velocity (m/s, world); `None` without a payload.
    #[getter]
    fn payload_velocity<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.s.payload.map(|p| array(py, p.velocity.as_slice()))
    }
    /// Whether the gripper holds the payload (`None` without one).
    #[getter]
    fn payload_held(&self) -> Option<bool> {
        self.s.payload.map(|p| p.held)
    }
    /// Index of the stand the payload rests on, if any.
    #[getter]
    fn payload_on_stand(&self) -> Option<usize> {
        self.s.payload.and_then(|p| p.on_stand)
    }
    fn __repr__(&self) -> String {
        format!(
            "Truth(time={}, q={:?})",
            self.s.truth.time,
            self.s.truth.q.as_slice()
        )
    }
}

/// Onboard sensing's state after the current observation's sense stage (`sensing =
/// "onboard"`): the estimator's estimate with its standard deviations, the raw readings (the
/// IMU's sample now, the latest pose and encoder samples received) and the IMU's true biases.
/// The observation's measurement is the estimator's output; this is what it came from.
#[pyclass(frozen, module = "uam._uam")]
#[derive(Clone, Copy)]
pub(crate) struct Onboard {
    pub(crate) f: uam_model::record::OnboardFrame,
}

#[pymethods]
impl Onboard {
    /// The estimate's time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.f.estimate.time
    }
    /// Whether the estimator considers its estimate usable.
    #[getter]
    fn valid(&self) -> bool {
        self.f.estimate.valid
    }
    /// Estimated body position (m, world).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.estimate.position.as_slice())
    }
    /// Estimated body velocity (m/s, world).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.estimate.velocity.as_slice())
    }
    /// Estimated attitude `R_b` as a quaternion `[w, x, y, z]`.
    #[getter]
    fn attitude<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let q = self.f.estimate.attitude;
        array(py, &[q.w, q.i, q.j, q.k])
    }
    /// Estimated gyro bias (rad/s, body).
    #[getter]
    fn gyro_bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.estimate.gyro_bias.as_slice())
    }
    /// Estimated accelerometer bias (m/s^2, body).
    #[getter]
    fn accel_bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.estimate.accel_bias.as_slice())
    }
    /// Standard deviations of the position (m), velocity (m/s), attitude (rad, body axes),
    /// gyro bias and accelerometer bias errors, 15 values in that order.
    #[getter]
    fn std<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let e = &self.f.estimate;
        let v: Vec<f64> = [
            e.position_std,
            e.velocity_std,
            e.attitude_std,
            e.gyro_bias_std,
            e.accel_bias_std,
        ]
        .iter()
        .flat_map(|s| s.iter().copied())
        .collect();
        array(py, &v)
    }
    /// The IMU's gyro sample now (rad/s, body).
    #[getter]
    fn imu_gyro<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.imu.gyro.as_slice())
    }
    /// The IMU's accelerometer sample now (m/s^2, body).
    #[getter]
    fn imu_accel<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.imu.accel.as_slice())
    }
    /// When the latest pose sample was taken and when it arrived (s); `None` before one.
    #[getter]
    fn pose_times(&self) -> Option<(f64, f64)> {
        self.f.pose().map(|p| (p.time, p.arrival))
    }
    /// The latest pose sample's position (m, world); `None` before one (mocap's where both
    /// mocap and GNSS are configured).
    #[getter]
    fn pose_position<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.f.pose().map(|p| array(py, p.position.as_slice()))
    }
    /// The latest pose sample's attitude `[w, x, y, z]`; `None` before one or from GNSS.
    #[getter]
    fn pose_attitude<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.f
            .pose()
            .and_then(|p| p.attitude)
            .map(|q| array(py, &[q.w, q.i, q.j, q.k]))
    }
    /// The latest encoder sample's quantised joint angles (rad); `None` before one.
    #[getter]
    fn encoder_angles<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.f.encoders().map(|e| array(py, e.angles.as_slice()))
    }
    /// The latest magnetometer sample's field (uT, body frame); `None` before one or without
    /// a magnetometer.
    #[getter]
    fn magnetometer_field<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.f.magnetometer().map(|m| array(py, m.field.as_slice()))
    }
    /// The latest barometer sample's pressure altitude (m); `None` before one or without a
    /// barometer.
    #[getter]
    fn barometer_height(&self) -> Option<f64> {
        self.f.barometer().map(|b| b.height)
    }
    /// The IMU's true gyro bias now (rad/s, body): to score the estimate, not to control.
    #[getter]
    fn true_gyro_bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.gyro_bias.as_slice())
    }
    /// The IMU's true accelerometer bias now (m/s^2, body).
    #[getter]
    fn true_accel_bias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.f.accel_bias.as_slice())
    }
    fn __repr__(&self) -> String {
        format!(
            "Onboard(time={}, valid={})",
            self.f.estimate.time, self.f.estimate.valid
        )
    }
}
