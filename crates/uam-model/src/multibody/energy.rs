//! The robot's kinetic and potential energies.

use super::data::Data;
use super::forward_kinematics::{forward_kinematics, forward_velocities};
use super::model::Model;
use super::spatial::momentum;

/// Kinetic energy at `(q, q_dot)` (J): each body's `1/2 v . (I v)` from its twist, which
/// equals `1/2 q_dot^T M q_dot`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    forward_velocities(model, data, q, qd);
    model
        .bodies
        .iter()
        .zip(&data.velocities)
        .map(|(b, v)| 0.5 * v.dot(&momentum(&b.inertia, v)))
        .sum()
}

/// Gravitational potential energy at `q` (J): `sum m_i g z_ci`, zero at `z = 0` of each body's
/// centre of mass.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    forward_kinematics(model, data, q);
    model
        .bodies
        .iter()
        .zip(&data.placements)
        .map(|(b, x)| b.inertia.mass * model.gravity * x.apply(&b.inertia.com).z)
        .sum()
}
