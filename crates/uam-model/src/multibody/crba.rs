//! The mass matrix `M(q)` by the composite rigid body algorithm (Featherstone's CRBA), in the
//! model's coordinates (so the base block is `S^T M_twist S` with the Euler-rate Jacobian
//! `S`). A mimic joint adds its column into its coordinate's (`M += m_i m_j S_i^T I S_j`).

use nalgebra::DMatrix;

use super::data::Data;
use super::forward_kinematics::forward_kinematics;
use super::model::Model;
use super::spatial::momentum;

/// `M(q)` (nv x nv, symmetric positive definite where every moving subtree has mass; kg,
/// kg m, kg m^2).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    forward_kinematics(model, data, q);
    for (c, b) in data.composite.iter_mut().zip(&model.bodies) {
        *c = b.inertia;
    }
    for i in (0..model.bodies.len()).rev() {
        if let Some(p) = model.bodies[i].parent {
            let child = data.composite[i].transformed(&data.in_parent[i]);
            data.composite[p] = data.composite[p].combined(&child);
        }
    }
    let m = &mut data.mass_matrix;
    m.fill(0.0);
    for (i, bi) in model.bodies.iter().enumerate() {
        let s = bi.motion.subspace().scaled(bi.multiplier);
        let mut f = momentum(&data.composite[i], &s);
        let ci = bi.coordinate;
        m[(ci, ci)] += s.dot(&f);
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = f.to_parent(&data.in_parent[j]);
            j = p;
            let bj = &model.bodies[j];
            let value = bj.motion.subspace().scaled(bj.multiplier).dot(&f);
            m[(ci, bj.coordinate)] += value;
            m[(bj.coordinate, ci)] += value;
        }
    }
    &data.mass_matrix
}
