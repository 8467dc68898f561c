//! The generalized forces of a wrench applied at a frame: `tau = J^T [f; n]` (the closed
//! form's actuation, Eq. 31, for any rotor or actuator layout).

use nalgebra::{DVector, Vector3};

use super::data::Data;
use super::jacobian::frame_jacobian;
use super::model::Model;

/// Adds to `tau` (dim nv; N, N m) the generalized forces at `q` of the force `force` (N, world
/// frame) applied at frame `frame`'s origin and the torque `torque` (N m, world frame).
pub fn add_frame_wrench(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    tau: &mut DVector<f64>,
) {
    let j = frame_jacobian(model, data, q, frame);
    for c in 0..tau.len() {
        tau[c] += (0..3)
            .map(|r| j[(r, c)] * force[r] + j[(r + 3, c)] * torque[r])
            .sum::<f64>();
    }
}
