//! The analytic plant: paper Eq. 30 integrated by fourth-order Runge-Kutta, for closed-loop
//! tests without the physics engine and for scenes with `engine = "analytic"`.
//!
//! `M(q) q_dd + C(q, q_d) q_d + G(q) = B(q) (s N) u + tau_gyro + f_ext`, with the thrusts and
//! joint torques clamped to the actuator limits, `s` the actuator effectiveness (the paper's
//! 0.9 loss), the rotors' gyroscopic torque from their speeds, and `f_ext = -d_ex` the external
//! generalized force (wind). The inputs are held constant over a step (zero-order hold). A
//! payload is a mass change of link 2 (the paper's own setup).
//!
//! The forces are the model's one force model ([`InputForces`], `forces.rs`). Cost: each of the
//! four RK4 stages is one [`Dynamics::evaluate`] (M factorised, `C q_d`, `G`, the frame maps)
//! and one solve; what depends on the held inputs alone (the rotor wrench, the rotors' angular
//! momentum) is computed once per step. The evaluation at the end state,
//! which gives the accelerometer its reading, is kept and serves as the first stage of the
//! next step (same state; only the inputs change), so a step costs four evaluations, not five.

use nalgebra::Vector3;

use crate::dynamics::{Dynamics, Evaluation, Payload};
use crate::error::ModelError;
use crate::forces::InputForces;
use crate::kinematics::StateFrames;
use crate::math::{Vector6, Vector8};
use crate::robot::SharedRobot;
use crate::sensors::TrueState;

/// The dynamics evaluated at the current state, for the next step's first stage (and the
/// frames the run loop reads there); `valid` is false when nothing is evaluated there yet.
#[derive(Debug, Clone, Copy, PartialEq)]
struct EndState {
    valid: bool,
    q: Vector8,
    qd: Vector8,
    holding: bool,
    evaluation: Evaluation,
}

impl EndState {
    fn is_at(&self, q: &Vector8, qd: &Vector8, holding: bool) -> bool {
        self.valid && self.holding == holding && self.q == *q && self.qd == *qd
    }
}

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
    end: EndState,
    /// Storage of the RK4 stages' evaluations.
    stage: Evaluation,
}

impl AnalyticPlant {
    /// A plant at rest at `q0` (no payload, full actuator effectiveness). Until the first step
    /// its acceleration is zero, as for a robot held still (the IMU's first reading).
    pub fn new(robot: impl SharedRobot, q0: Vector8) -> Self {
        Self {
            empty: Dynamics::new(robot),
            loaded: None,
            holding: false,
            time: 0.0,
            q: q0,
            qd: Vector8::zeros(),
            acceleration: Vector8::zeros(),
            actuator_scale: 1.0,
            end: EndState {
                valid: false,
                q: q0,
                qd: Vector8::zeros(),
                holding: false,
                evaluation: Evaluation::unset(),
            },
            stage: Evaluation::unset(),
        }
    }

    /// Sets the velocity (for tests and initial conditions).
    pub fn set_velocity(&mut self, qd: Vector8) {
        self.qd = qd;
        self.end.valid = false;
    }

    /// Defines the payload the plant can hold (picked up by [`Self::set_holding`]).
    pub fn set_payload(&mut self, payload: &Payload) -> Result<(), ModelError> {
        self.loaded = Some(Dynamics::with_payload(self.empty.shared_robot(), payload)?);
        self.end.valid = false;
        Ok(())
    }

    /// Attaches (`true`) or releases the payload: a step in link 2's mass.
    pub fn set_holding(&mut self, holding: bool) {
        self.holding = holding && self.loaded.is_some();
        self.end.valid = false;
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

    /// `R_b`, `omega_b` and the arm's frames at the current state, as the last step's dynamics
    /// evaluated them (`None` before the first step and after a change of payload).
    pub fn frames(&self) -> Option<&StateFrames> {
        self.end
            .is_at(&self.q, &self.qd, self.holding)
            .then_some(self.end.evaluation.frames())
    }

    /// Advances by `dt` (s) under input `u` (clamped to the limits) and external generalized
    /// force `f_ext` (held over the step). A non-finite result is an error and leaves the
    /// state as it was.
    pub fn step(&mut self, u: &Vector6, f_ext: &Vector8, dt: f64) -> Result<(), ModelError> {
        let u = self.clamp(u);
        let held = InputForces::new(&self.empty.robot().rotors, &u, f_ext, self.actuator_scale);
        let d = match (&self.loaded, self.holding) {
            (Some(d), true) => d,
            _ => &self.empty,
        };
        let (end, stage) = (&mut self.end, &mut self.stage);
        let (q, qd) = (self.q, self.qd);
        // The first stage reuses the end state of the last step when it is this state.
        if !end.is_at(&q, &qd, self.holding) {
            end.valid = false;
            d.evaluate_into(&q, &qd, &mut end.evaluation)?;
            (end.valid, end.q, end.qd, end.holding) = (true, q, qd, self.holding);
        }
        let k1v = held.accelerations(&end.evaluation);
        let k1q = qd;
        let q2 = q + k1q * (dt / 2.0);
        let qd2 = qd + k1v * (dt / 2.0);
        d.evaluate_into(&q2, &qd2, stage)?;
        let k2v = held.accelerations(stage);
        let q3 = q + qd2 * (dt / 2.0);
        let qd3 = qd + k2v * (dt / 2.0);
        d.evaluate_into(&q3, &qd3, stage)?;
        let k3v = held.accelerations(stage);
        let q4 = q + qd3 * dt;
        let qd4 = qd + k3v * dt;
        d.evaluate_into(&q4, &qd4, stage)?;
        let k4v = held.accelerations(stage);
        let q_new = q + (k1q + qd2 * 2.0 + qd3 * 2.0 + qd4) * (dt / 6.0);
        let qd_new = qd + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        if q_new.iter().chain(qd_new.iter()).any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite {
                what: format!("analytic plant state at t = {:.3} s", self.time + dt),
            });
        }
        // The evaluation at the new state (which gives the accelerometer its reading) is kept
        // for the next step's first stage; the old one is not needed any more.
        end.valid = false;
        d.evaluate_into(&q_new, &qd_new, &mut end.evaluation)?;
        (end.valid, end.q, end.qd, end.holding) = (true, q_new, qd_new, self.holding);
        self.q = q_new;
        self.qd = qd_new;
        self.time += dt;
        self.acceleration = held.accelerations(&end.evaluation);
        Ok(())
    }
}
