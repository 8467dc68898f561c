//! The mass matrix `M(q)` by the composite rigid body algorithm (Featherstone's CRBA, in world
//! frame as Pinocchio's), in the model's coordinates (so the base block is `S^T M_twist S` with
//! the Euler-rate Jacobian `S`). Each body's composite inertia (its subtree's, world axes at
//! the root's origin, where composites add) acts on its joint's column `multiplier * X_0i S_i`
//! in that frame; the entry for each ancestor's column is their product,
//! `M[ci, cj] += S_j^T I_i S_i`, so a mimic joint adds its column into its coordinate's.

use nalgebra::{DMatrix, DVector, Vector3};

use super::data::Data;
use super::forward_kinematics::{forward_kinematics, placements};
use super::model::{BASE_BODY, Model};
use super::spatial::{Inertia, Motion};
use crate::math::{EulerTrig, Transform};

/// `M(q)` (nv x nv, symmetric positive definite where every moving subtree has mass; kg,
/// kg m, kg m^2).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    forward_kinematics(model, data, q);
    assemble(model, data);
    &data.mass_matrix
}

/// `M(q)` ([`crba`]) and `C(q, q_dot) q_dot + G(q)` ([`super::nonlinear_effects`], dim nv)
/// with one kinematic pass (what forward dynamics needs): each body's joint transform computed
/// once, and the RNEA run in the CRBA's frame `B` (world axes at the root's origin) on its
/// joint columns and body inertias, so that no twist, acceleration or force is transformed
/// from body to body. The same numbers as the two calls to rounding.
pub fn crba_and_nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> (&'a DMatrix<f64>, &'a DVector<f64>) {
    model.check_len(qd, "q_dot");
    let trig = placements(model, data, q);
    assemble(model, data);
    nonlinear_in_b(model, data, &trig, qd);
    (&data.mass_matrix, &data.nonlinear)
}

/// The RNEA at `q_ddot = 0` in `B` after [`assemble`] (which left the columns and the bodies'
/// inertias in `B`), into `data.nonlinear`. The root's twist in `B` is `(R W Phi_dot, p_dot)`,
/// its spatial acceleration `(R W_dot Phi_dot, g z - omega x p_dot)` (gravity as the world's
/// upward acceleration); a body's twist is its parent's plus its column times its rate, its
/// acceleration its parent's plus `v x (column * rate)`; forces add without transforms. The
/// root's force projects as the CRBA's base rows: the force on the position, the moment about
/// the root's origin on the Euler axes.
fn nonlinear_in_b(model: &Model, data: &mut Data, trig: &EulerTrig, qd: &[f64]) {
    let r = data.placements[BASE_BODY].r;
    let three = |at: usize| Vector3::new(qd[at], qd[at + 1], qd[at + 2]);
    let omega = r * (trig.rates_to_body() * three(3));
    let p_dot = three(0);
    let v0 = Motion {
        angular: omega,
        linear: p_dot,
    };
    let a0 = Motion {
        angular: r * (trig.rates_to_body_dot(qd[4], qd[5]) * three(3)),
        linear: Vector3::new(0.0, 0.0, model.gravity) - omega.cross(&p_dot),
    };
    let force = |inertia: &Inertia, v: &Motion, a: &Motion| {
        inertia
            .momentum(a)
            .plus(&v.cross_force(&inertia.momentum(v)))
    };
    data.in_b[BASE_BODY] = (v0, a0, force(&data.inertias[BASE_BODY], &v0, &a0));
    for (i, b) in model.bodies.iter().enumerate().skip(BASE_BODY + 1) {
        let p = b.parent.expect("a real body has a parent");
        let (vp, ap, _) = data.in_b[p];
        let joint = data.columns[i].scaled(qd[b.coordinate]);
        let v = vp.plus(&joint);
        let a = ap.plus(&v.cross(&joint));
        data.in_b[i] = (v, a, force(&data.inertias[i], &v, &a));
    }
    let tau = data.nonlinear.as_mut_slice();
    tau.fill(0.0);
    for i in (BASE_BODY + 1..model.bodies.len()).rev() {
        let b = &model.bodies[i];
        let f = data.in_b[i].2;
        tau[b.coordinate] += data.columns[i].dot(&f);
        let p = b.parent.expect("a real body has a parent");
        data.in_b[p].2 = data.in_b[p].2.plus(&f);
    }
    let f = data.in_b[BASE_BODY].2;
    for k in 0..3 {
        tau[k] = f.force[k];
        tau[3 + k] = data.columns[3 + k].angular.dot(&f.moment);
    }
}

/// The CRBA proper on the placements [`forward_kinematics`] left in `data`, in the frame `B`
/// with the world's axes at the root's origin `p` (where the robot is, so that no moment about
/// a far world origin cancels).
///
/// The floating base's six virtual bodies are shortcut: bodies 0 to 4 are massless, so their
/// composites are the root's ([`BASE_BODY`]'s, the whole robot's); the translations' columns
/// are the world axes `(0, e_k)` and the rotations' `(a_k, 0)` in `B`, so their entries
/// against a force `f` (in `B`) are its force and `a_k` dotted with its moment about `p`.
fn assemble(model: &Model, data: &mut Data) {
    let nb = model.bodies.len();
    let origin = data.placements[BASE_BODY].p;
    let in_b = |x: &Transform| Transform::new(x.r, x.p - origin);
    for i in 3..nb {
        let b = &model.bodies[i];
        data.columns[i] = b
            .motion
            .subspace()
            .scaled(b.multiplier)
            .to_parent(&in_b(&data.placements[i]));
    }
    for i in BASE_BODY..nb {
        let b = &model.bodies[i];
        data.inertias[i] = if b.inertia.mass > 0.0 {
            Inertia::of(&b.inertia, &in_b(&data.placements[i]))
        } else {
            Inertia::zero()
        };
        data.composite[i] = data.inertias[i];
    }
    for i in (BASE_BODY + 1..nb).rev() {
        let p = model.bodies[i].parent.expect("a real body has a parent");
        let child = data.composite[i];
        data.composite[p].add(&child);
    }
    let axes = [
        data.columns[3].angular,
        data.columns[4].angular,
        data.columns[5].angular,
    ];
    let m = &mut data.mass_matrix;
    m.as_mut_slice().fill(0.0);
    // The base block: the whole robot's composite on the base columns.
    let total = &data.composite[BASE_BODY];
    for k in 0..3 {
        m[(k, k)] = total.mass();
    }
    for i in 3..=BASE_BODY {
        let f = total.momentum(&data.columns[i]);
        for k in 0..3 {
            m[(k, i)] = f.force[k];
            m[(i, k)] = f.force[k];
        }
        for j in 3..=i {
            let value = axes[j - 3].dot(&f.moment);
            m[(i, j)] = value;
            m[(j, i)] = value;
        }
    }
    for (i, bi) in model.bodies.iter().enumerate().skip(BASE_BODY + 1) {
        let f = data.composite[i].momentum(&data.columns[i]);
        let ci = bi.coordinate;
        m[(ci, ci)] += data.columns[i].dot(&f);
        let mut j = bi.parent.expect("a real body has a parent");
        while j > BASE_BODY {
            let cj = model.bodies[j].coordinate;
            let value = data.columns[j].dot(&f);
            m[(ci, cj)] += value;
            m[(cj, ci)] += value;
            j = model.bodies[j].parent.expect("a real body has a parent");
        }
        for k in 0..3 {
            m[(ci, k)] += f.force[k];
            m[(k, ci)] += f.force[k];
            let value = axes[k].dot(&f.moment);
            m[(ci, 3 + k)] += value;
            m[(3 + k, ci)] += value;
        }
    }
}
