//! The analytic plant: paper Eq. 30 integrated by fourth-order Runge-Kutta, for closed-loop
//! tests without the physics engine and for scenes with `engine = "analytic"`.
//!
//! `M(q) q_dd + C(q, q_d) q_d + G(q) = B(q) (s N) u + tau_gyro + f_ext`, with the thrusts and
//! joint torques clamped to the actuator limits, `s` the actuator effectiveness (the paper's
//! 0.9 loss), the rotors' gyroscopic torque from their speeds, and `f_ext = -d_ex` the external
//! generalized force (wind). The inputs are held constant over a step (zero-order hold). A
//! payload is a mass change of link 2 (the paper's own setup).

use nalgebra::Vector3;

use crate::actuation::{body_torque_forces, generalized_forces};
use crate::dynamics::{Dynamics, Payload};
use crate::error::ModelError;
use crate::math::{Vector6, Vector8, euler_rates_to_body};
use crate::robot::RobotModel;
use crate::sensors::TrueState;

/// State and parameters of the analytic plant.
#[derive(Debug, Clone)]
pub struct AnalyticPlant {
    empty: Dynamics,
    loaded: Option<Dynamics>,
    holding: bool,
    time: f64,
    q: Vector8,
    qd: Vector8,
    acceleration: Vector8,
    actuator_scale: f64,
}

impl AnalyticPlant {
    /// A plant at rest at `q0` (no payload, full actuator effectiveness). Until the first step
    /// its acceleration is zero, as for a robot held still (the IMU's first reading).
    pub fn new(robot: &RobotModel, q0: Vector8) -> Self {
        Self {
            empty: Dynamics::new(robot),
            loaded: None,
            holding: false,
            time: 0.0,
            q: q0,
            qd: Vector8::zeros(),
            acceleration: Vector8::zeros(),
            actuator_scale: 1.0,
        }
    }

    /// Sets the velocity (for tests and initial conditions).
    pub fn set_velocity(&mut self, qd: Vector8) {
        self.qd = qd;
    }

    /// Defines the payload the plant can hold (picked up by [`Self::set_holding`]).
    pub fn set_payload(&mut self, payload: &Payload) -> Result<(), ModelError> {
        self.loaded = Some(Dynamics::with_payload(self.empty.robot(), payload)?);
        Ok(())
    }

    /// Attaches (`true`) or releases the payload: a step in link 2's mass.
    pub fn set_holding(&mut self, holding: bool) {
        self.holding = holding && self.loaded.is_some();
    }

    /// Whether the payload is held.
    pub fn holding(&self) -> bool {
        self.holding
    }

    /// Scales every element of N from now on (actuator loss; 1 = nominal).
    pub fn set_actuator_scale(&mut self, scale: f64) {
        self.actuator_scale = scale;
    }

    /// The dynamics currently integrated (with or without payload).
    pub fn dynamics(&self) -> &Dynamics {
        match (&self.loaded, self.holding) {
            (Some(d), true) => d,
            _ => &self.empty,
        }
    }

    /// Time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Generalized coordinates.
    pub fn q(&self) -> &Vector8 {
        &self.q
    }

    /// Generalized velocities.
    pub fn qd(&self) -> &Vector8 {
        &self.qd
    }

    /// Generalized accelerations at the current state under the last input.
    pub fn qdd(&self) -> &Vector8 {
        &self.acceleration
    }

    /// What the sensors see.
    pub fn truth(&self) -> TrueState {
        TrueState {
            time: self.time,
            q: self.q,
            qd: self.qd,
            acceleration: Vector3::new(
                self.acceleration[0],
                self.acceleration[1],
                self.acceleration[2],
            ),
        }
    }

    /// Clamps `u` to the actuator limits.
    pub fn clamp(&self, u: &Vector6) -> Vector6 {
        self.empty.robot().clamp_inputs(u)
    }

    fn derivative(
        &self,
        q: &Vector8,
        qd: &Vector8,
        u: &Vector6,
        f_ext: &Vector8,
    ) -> Result<Vector8, ModelError> {
        let rotors = &self.empty.robot().rotors;
        let mut tau = generalized_forces(rotors, q, u, self.actuator_scale) + f_ext;
        let omega_b = euler_rates_to_body(q[4], q[5]) * Vector3::new(qd[3], qd[4], qd[5]);
        let thrusts = nalgebra::Vector4::new(u[0], u[1], u[2], u[3]);
        tau += body_torque_forces(q, &rotors.gyroscopic_torque(&omega_b, &thrusts));
        self.dynamics().accelerations(q, qd, &tau)
    }

    /// Advances by `dt` (s) under input `u` (clamped to the limits) and external generalized
    /// force `f_ext` (held over the step). A non-finite result is an error and leaves the
    /// state as it was.
    pub fn step(&mut self, u: &Vector6, f_ext: &Vector8, dt: f64) -> Result<(), ModelError> {
        let u = self.clamp(u);
        let (q, qd) = (self.q, self.qd);
        let k1v = self.derivative(&q, &qd, &u, f_ext)?;
        let k1q = qd;
        let q2 = q + k1q * (dt / 2.0);
        let qd2 = qd + k1v * (dt / 2.0);
        let k2v = self.derivative(&q2, &qd2, &u, f_ext)?;
        let q3 = q + qd2 * (dt / 2.0);
        let qd3 = qd + k2v * (dt / 2.0);
        let k3v = self.derivative(&q3, &qd3, &u, f_ext)?;
        let q4 = q + qd3 * dt;
        let qd4 = qd + k3v * dt;
        let k4v = self.derivative(&q4, &qd4, &u, f_ext)?;
        let q_new = q + (k1q + qd2 * 2.0 + qd3 * 2.0 + qd4) * (dt / 6.0);
        let qd_new = qd + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        if q_new.iter().chain(qd_new.iter()).any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite {
                what: format!("analytic plant state at t = {:.3} s", self.time + dt),
            });
        }
        self.q = q_new;
        self.qd = qd_new;
        self.time += dt;
        self.acceleration = self.derivative(&self.q, &self.qd, &u, f_ext)?;
        Ok(())
    }
}
