//! The analytic plant's force model: the generalized forces of the held inputs (rotor
//! thrusts and drag torques through N of Eq. 31-32, scaled by the actuator effectiveness; the
//! joint torques; the rotors' gyroscopic torque from the thrusts' rotor speeds) plus an
//! external generalized force (wind), at an evaluated state.
//!
//! What depends on the inputs alone (the rotor wrench, the rotors' angular momentum) is
//! computed once, in [`InputForces::new`]; each state then costs two small products. The
//! RK4 plant (`plant.rs`) integrates these forces and the engine check (`uam-sim`'s
//! validation) compares the engine against them.

use nalgebra::Vector4;

use crate::actuation::{torque_forces, wrench_forces};
use crate::dynamics::Evaluation;
use crate::math::{Vector6, Vector8};
use crate::rotor::RotorSet;

/// Inputs held over a step and what depends on them alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputForces {
    /// Rotor wrench `[T, tau_x, tau_y, tau_z]` (N, N m, body frame), effectiveness included.
    wrench: Vector4<f64>,
    /// Joint torques (N m), effectiveness included.
    joints: [f64; 2],
    /// The rotors' angular momentum along z_b (kg m^2/s), from the thrusts produced.
    momentum: f64,
    /// External generalized force.
    f_ext: Vector8,
}

impl InputForces {
    /// The forces of inputs `u = [F1..F4, tau_m1, tau_m2]` (N, N m; already clamped) with
    /// every element of N scaled by `scale` (1 nominal), plus the external generalized force
    /// `f_ext`.
    pub fn new(rotors: &RotorSet, u: &Vector6, f_ext: &Vector8, scale: f64) -> Self {
        let thrusts = Vector4::new(u[0], u[1], u[2], u[3]);
        Self {
            wrench: rotors.wrench(&thrusts) * scale,
            joints: [u[4] * scale, u[5] * scale],
            // The gyroscopic torque follows the commanded (clamped) thrusts.
            momentum: rotors.angular_momentum(&thrusts),
            f_ext: *f_ext,
        }
    }

    /// The generalized forces `tau` at an evaluated state: `B(q) (s N) u + f_ext + tau_gyro`.
    pub fn at(&self, e: &Evaluation) -> Vector8 {
        let w = e.rates_to_body();
        let mut tau = wrench_forces(e.rotation(), w, &self.wrench, self.joints) + self.f_ext;
        let gyro = RotorSet::gyroscopic_torque_of(e.body_angular_velocity(), self.momentum);
        tau += torque_forces(w, &gyro);
        tau
    }

    /// `q_dd` at an evaluated state under these forces.
    pub fn accelerations(&self, e: &Evaluation) -> Vector8 {
        e.accelerations(&self.at(e))
    }
}
