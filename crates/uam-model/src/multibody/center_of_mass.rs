//! The centre of mass of the whole robot.

use nalgebra::Vector3;

use super::data::Data;
use super::forward_kinematics::forward_kinematics;
use super::model::Model;

/// The robot's centre of mass in the world at `q` (m).
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[f64]) -> Vector3<f64> {
    forward_kinematics(model, data, q);
    let mut moment = Vector3::zeros();
    for (b, x) in model.bodies.iter().zip(&data.placements) {
        moment += x.apply(&b.inertia.com) * b.inertia.mass;
    }
    moment / model.total_mass()
}
