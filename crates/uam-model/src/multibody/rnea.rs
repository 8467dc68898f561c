//! Inverse dynamics by the recursive Newton-Euler algorithm (RNEA):
//! `tau = M(q) q_ddot + C(q, q_dot) q_dot + G(q)` (N, N m, conjugate to the coordinates), and
//! its parts `C q_dot + G` (the nonlinear effects) and `G`. Gravity enters as an upward
//! acceleration `g` of the world; `G = +dV/dq` stands on the left-hand side as in Eq. 30.

use nalgebra::{DVector, Vector3};

use super::data::Data;
use super::model::{BASE_BODY, Model};
use super::spatial::{Force, Motion, momentum};
use crate::math::EulerTrig;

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
    data.nonlinear
        .as_mut_slice()
        .copy_from_slice(data.tau.as_slice());
    &data.nonlinear
}

/// `G(q) = dV/dq` (dim nv): the RNEA at rest.
pub fn gravity_forces<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DVector<f64> {
    pass(model, data, q, None, None);
    data.gravity
        .as_mut_slice()
        .copy_from_slice(data.tau.as_slice());
    &data.gravity
}

/// One RNEA pass into `data.tau`; a missing `qd` or `qdd` is zero. Writes each body's frame in
/// its parent's, twist, acceleration and force (the real bodies'; not the world placements).
///
/// The six virtual base bodies are massless, so the pass starts at the root link's body with
/// its twist `[W Phi_dot, R^T p_dot]` (body frame) and its spatial acceleration, their time
/// derivative plus gravity's lift `R^T g z`, and ends by projecting its force on the base
/// coordinates: `R f` on the position, `W^T n` on the Euler angles.
fn pass(model: &Model, data: &mut Data, q: &[f64], qd: Option<&[f64]>, qdd: Option<&[f64]>) {
    model.check_len(q, "q");
    for (i, b) in model.bodies.iter().enumerate().skip(BASE_BODY + 1) {
        data.in_parent[i] = b.placement_in_parent(q);
    }
    let trig = EulerTrig::new(q[3], q[4], q[5]);
    pass_placed(model, data, &trig, qd, qdd);
}

/// [`pass`] with the real bodies' frames in their parents' (`data.in_parent`) already written
/// for this `q` (by [`super::forward_kinematics`]) and `trig` its Euler angles': the CRBA's
/// kinematics reused.
pub(super) fn pass_placed(
    model: &Model,
    data: &mut Data,
    trig: &EulerTrig,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
) {
    let (r, w) = (trig.rotation(), trig.rates_to_body());
    let lift = r.transpose() * Vector3::new(0.0, 0.0, model.gravity);
    let three = |v: &[f64], at: usize| Vector3::new(v[at], v[at + 1], v[at + 2]);
    let (v0, a0) = match qd {
        Some(qd) => {
            let omega = w * three(qd, 3);
            let vb = r.transpose() * three(qd, 0);
            let mut a = Motion {
                angular: trig.rates_to_body_dot(qd[4], qd[5]) * three(qd, 3),
                linear: lift - omega.cross(&vb),
            };
            if let Some(qdd) = qdd {
                a.angular += w * three(qdd, 3);
                a.linear += r.transpose() * three(qdd, 0);
            }
            (
                Motion {
                    angular: omega,
                    linear: vb,
                },
                a,
            )
        }
        None => (
            Motion::zero(),
            Motion {
                angular: Vector3::zeros(),
                linear: lift,
            },
        ),
    };
    data.velocities[BASE_BODY] = v0;
    data.accelerations[BASE_BODY] = a0;
    for (i, b) in model.bodies.iter().enumerate().skip(BASE_BODY) {
        if i > BASE_BODY {
            let x = data.in_parent[i];
            let s = b.motion.subspace();
            let rate = qd.map_or(0.0, |v| b.multiplier * v[b.coordinate]);
            let acc = qdd.map_or(0.0, |v| b.multiplier * v[b.coordinate]);
            let p = b.parent.expect("a real body has a parent");
            let joint = s.scaled(rate);
            let v = data.velocities[p].to_child(&x).plus(&joint);
            data.accelerations[i] = data.accelerations[p]
                .to_child(&x)
                .plus(&s.scaled(acc))
                .plus(&v.cross(&joint));
            data.velocities[i] = v;
        }
        let (v, a) = (&data.velocities[i], &data.accelerations[i]);
        data.forces[i] = if b.inertia.mass > 0.0 {
            momentum(&b.inertia, a)
        } else {
            Force::zero()
        };
        if qd.is_some() && b.inertia.mass > 0.0 {
            let h = momentum(&b.inertia, v);
            data.forces[i] = data.forces[i].plus(&v.cross_force(&h));
        }
    }
    data.tau.as_mut_slice().fill(0.0);
    for i in (BASE_BODY + 1..model.bodies.len()).rev() {
        let b = &model.bodies[i];
        data.tau[b.coordinate] += b.multiplier * b.motion.subspace().dot(&data.forces[i]);
        let p = b.parent.expect("a real body has a parent");
        let f = data.forces[i].to_parent(&data.in_parent[i]);
        data.forces[p] = data.forces[p].plus(&f);
    }
    let f = &data.forces[BASE_BODY];
    let (force, moment) = (r * f.force, w.transpose() * f.moment);
    for k in 0..3 {
        data.tau[k] = force[k];
        data.tau[3 + k] = moment[k];
    }
}
