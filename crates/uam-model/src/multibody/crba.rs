//! The mass matrix `M(q)` by the composite rigid body algorithm (Featherstone's CRBA, in world
//! frame as Pinocchio's), in the model's coordinates (so the base block is `S^T M_twist S` with
//! the Euler-rate Jacobian `S`). Each body's composite inertia (its subtree's, world frame)
//! acts on its joint's world column `multiplier * X_0i S_i`; the entry for each ancestor's
//! column is their product, `M[ci, cj] += S_j^T I_i S_i`, so a mimic joint adds its column into
//! its coordinate's.

use nalgebra::{DMatrix, DVector};

use super::data::Data;
use super::forward_kinematics::forward_kinematics;
use super::model::Model;
use super::rnea::pass_placed;
use super::spatial::momentum;
use crate::robot::RigidBody;

/// `M(q)` (nv x nv, symmetric positive definite where every moving subtree has mass; kg,
/// kg m, kg m^2).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    forward_kinematics(model, data, q);
    assemble(model, data);
    &data.mass_matrix
}

/// `M(q)` ([`crba`]) and `C(q, q_dot) q_dot + G(q)` ([`super::nonlinear_effects`], dim nv)
/// with one kinematic pass: the same numbers as the two calls, bit for bit, each body's joint
/// transform computed once (what forward dynamics needs).
pub fn crba_and_nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> (&'a DMatrix<f64>, &'a DVector<f64>) {
    model.check_len(qd, "q_dot");
    forward_kinematics(model, data, q);
    assemble(model, data);
    pass_placed(model, data, q, Some(qd), None);
    data.nonlinear.copy_from(&data.tau);
    (&data.mass_matrix, &data.nonlinear)
}

/// The CRBA proper on the placements [`forward_kinematics`] left in `data`.
fn assemble(model: &Model, data: &mut Data) {
    for (i, b) in model.bodies.iter().enumerate() {
        data.composite[i] = if b.inertia.mass > 0.0 {
            b.inertia.transformed(&data.placements[i])
        } else {
            RigidBody::zero()
        };
        data.columns[i] = b
            .motion
            .subspace()
            .scaled(b.multiplier)
            .to_parent(&data.placements[i]);
    }
    for i in (0..model.bodies.len()).rev() {
        // The floating base's virtual bodies are massless: their composites are copies.
        if let Some(p) = model.bodies[i].parent
            && data.composite[i].mass > 0.0
        {
            data.composite[p] = if data.composite[p].mass > 0.0 {
                data.composite[p].combined(&data.composite[i])
            } else {
                data.composite[i]
            };
        }
    }
    let m = &mut data.mass_matrix;
    m.fill(0.0);
    for (i, bi) in model.bodies.iter().enumerate() {
        let f = momentum(&data.composite[i], &data.columns[i]);
        let ci = bi.coordinate;
        m[(ci, ci)] += data.columns[i].dot(&f);
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            j = p;
            let cj = model.bodies[j].coordinate;
            let value = data.columns[j].dot(&f);
            m[(ci, cj)] += value;
            m[(cj, ci)] += value;
        }
    }
}
