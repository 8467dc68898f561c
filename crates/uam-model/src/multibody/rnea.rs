//! Inverse dynamics by the recursive Newton-Euler algorithm (RNEA):
//! `tau = M(q) q_ddot + C(q, q_dot) q_dot + G(q)` (N, N m, conjugate to the coordinates), and
//! its parts `C q_dot + G` (the nonlinear effects) and `G`. Gravity enters as an upward
//! acceleration `g` of the world; `G = +dV/dq` stands on the left-hand side as in Eq. 30.

use nalgebra::{DVector, Vector3};

use super::data::Data;
use super::model::Model;
use super::spatial::{Force, Motion, momentum};

/// `tau` at `(q, q_dot, q_ddot)` (each dim nv).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'a DVector<f64> {
    model.check_len(qd, "q_dot");
    model.check_len(qdd, "q_ddot");
    pass(model, data, q, Some(qd), Some(qdd));
    &data.tau
}

/// `C(q, q_dot) q_dot + G(q)` (dim nv): the RNEA at `q_ddot = 0`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'a DVector<f64> {
    model.check_len(qd, "q_dot");
    pass(model, data, q, Some(qd), None);
    data.nonlinear.copy_from(&data.tau);
    &data.nonlinear
}

/// `G(q) = dV/dq` (dim nv): the RNEA at rest.
pub fn gravity_forces<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    pass(model, data, q, None, None);
    data.gravity.copy_from(&data.tau);
    &data.gravity
}

/// One RNEA pass into `data.tau`; a missing `qd` or `qdd` is zero. Writes each body's frame in
/// its parent's, twist, acceleration and force; not the world placements.
fn pass(model: &Model, data: &mut Data, q: &[f64], qd: Option<&[f64]>, qdd: Option<&[f64]>) {
    model.check_len(q, "q");
    let lift = Motion {
        angular: Vector3::zeros(),
        linear: Vector3::new(0.0, 0.0, model.gravity),
    };
    for (i, b) in model.bodies.iter().enumerate() {
        let x = b.placement_in_parent(q);
        data.in_parent[i] = x;
        let s = b.motion.subspace();
        let rate = qd.map_or(0.0, |v| b.multiplier * v[b.coordinate]);
        let acc = qdd.map_or(0.0, |v| b.multiplier * v[b.coordinate]);
        let (vp, ap) = match b.parent {
            Some(p) => (
                data.velocities[p].to_child(&x),
                data.accelerations[p].to_child(&x),
            ),
            None => (Motion::zero(), lift.to_child(&x)),
        };
        let joint = s.scaled(rate);
        let v = vp.plus(&joint);
        let a = ap.plus(&s.scaled(acc)).plus(&v.cross(&joint));
        data.forces[i] = if b.inertia.mass > 0.0 {
            momentum(&b.inertia, &a)
        } else {
            Force::zero()
        };
        if qd.is_some() && b.inertia.mass > 0.0 {
            let h = momentum(&b.inertia, &v);
            data.forces[i] = data.forces[i].plus(&v.cross_force(&h));
        }
        data.velocities[i] = v;
        data.accelerations[i] = a;
    }
    data.tau.fill(0.0);
    for i in (0..model.bodies.len()).rev() {
        let b = &model.bodies[i];
        data.tau[b.coordinate] += b.multiplier * b.motion.subspace().dot(&data.forces[i]);
        if let Some(p) = b.parent {
            let f = data.forces[i].to_parent(&data.in_parent[i]);
            data.forces[p] = data.forces[p].plus(&f);
        }
    }
}
