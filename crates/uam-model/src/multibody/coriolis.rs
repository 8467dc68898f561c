//! The Coriolis matrix `C(q, q_dot)`: `C q_dot` equals the RNEA's velocity terms and
//! `M_dot - 2 C` is skew-symmetric.
//!
//! With each body's world Jacobian `J_k` (6 x nv, world frame at the world origin), its world
//! inertia `I_k` and twist `v_k`: `M = sum J_k^T I_k J_k` and
//! `C = sum J_k^T (I_k J_dot_k + (v_k x*) I_k J_k)`. Then `C q_dot` is the world-frame
//! Newton-Euler term `I a + v x* I v` at `q_ddot = 0`, and
//! `M_dot - 2 C = sum (J_dot^T I J - J^T I J_dot) + J^T ((v x)^T I - I (v x)) J`, skew since
//! `I_dot = v x* I - I v x`.

use nalgebra::DMatrix;

use super::data::Data;
use super::forward_kinematics::forward_velocities;
use super::model::Model;
use super::spatial::momentum;

/// `C(q, q_dot)` (nv x nv; kg/s, kg m/s, kg m^2/s) of the module docs.
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DMatrix<f64> {
    forward_velocities(model, data, q, qd);
    for (i, b) in model.bodies.iter().enumerate() {
        data.columns[i] = b
            .motion
            .subspace()
            .scaled(b.multiplier)
            .to_parent(&data.placements[i]);
    }
    let c = &mut data.coriolis_matrix;
    c.fill(0.0);
    for (k, body) in model.bodies.iter().enumerate() {
        if body.inertia.mass <= 0.0 {
            continue;
        }
        let inertia = body.inertia.transformed(&data.placements[k]);
        let vk = data.world_velocities[k];
        let mut col = Some(k);
        while let Some(j) = col {
            let jc = data.columns[j];
            let jc_dot = data.world_velocities[j].cross(&jc);
            let f = momentum(&inertia, &jc_dot).plus(&vk.cross_force(&momentum(&inertia, &jc)));
            let cj = model.bodies[j].coordinate;
            let mut row = Some(k);
            while let Some(r) = row {
                c[(model.bodies[r].coordinate, cj)] += data.columns[r].dot(&f);
                row = model.bodies[r].parent;
            }
            col = model.bodies[j].parent;
        }
    }
    &data.coriolis_matrix
}
