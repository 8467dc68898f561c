//! Frame Jacobians and their time derivative.
//!
//! `J(q)` (6 x nv) maps `q_dot` to a frame's origin velocity (rows 0-2, m/s) and angular
//! velocity (rows 3-5, rad/s), both in world axes (Pinocchio's `LOCAL_WORLD_ALIGNED`; the
//! closed form's [`crate::tool_jacobian`] layout). Each body's joint contributes the column
//! `multiplier * X_0i S_i` (world frame at the world origin), shifted to the frame's origin;
//! its derivative is `v_i x (X_0i S_i)` with `v_i` the body's world twist, so `J_dot` needs no
//! finite difference.

use nalgebra::{DMatrix, SVector, Vector3};

use super::data::Data;
use super::forward_kinematics::{forward_kinematics, forward_velocities, frame_velocity};
use super::model::Model;

/// `J(q)` of frame `frame` (see the module docs).
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: usize,
) -> &'a DMatrix<f64> {
    forward_kinematics(model, data, q);
    fill(model, data, frame, None);
    &data.jacobian
}

/// `J(q)` and `J_dot(q, q_dot)` of frame `frame` (see the module docs).
pub fn frame_jacobian_time_variation<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    frame: usize,
) -> (&'a DMatrix<f64>, &'a DMatrix<f64>) {
    forward_velocities(model, data, q, qd);
    let (p_dot, _) = frame_velocity(model, data, frame);
    fill(model, data, frame, Some(p_dot));
    (&data.jacobian, &data.jacobian_dot)
}

/// The frame's bias acceleration `J_dot q_dot`: `[a (m/s^2), alpha (rad/s^2)]`, world frame,
/// its origin's acceleration when `q_ddot = 0` (the closed form's
/// [`crate::ToolDifferential::bias`]).
pub fn frame_bias_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    frame: usize,
) -> SVector<f64, 6> {
    let (_, jd) = frame_jacobian_time_variation(model, data, q, qd, frame);
    SVector::<f64, 6>::from_fn(|r, _| (0..qd.len()).map(|c| jd[(r, c)] * qd[c]).sum())
}

/// Writes `J` (and `J_dot` when the frame origin's world velocity `p_dot` is given) from the
/// last kinematic pass.
fn fill(model: &Model, data: &mut Data, frame: usize, p_dot: Option<Vector3<f64>>) {
    let f = &model.frames[frame];
    let p = data.placements[f.body].compose(&f.placement).p;
    data.jacobian.fill(0.0);
    data.jacobian_dot.fill(0.0);
    let mut at = Some(f.body);
    while let Some(i) = at {
        let b = &model.bodies[i];
        let col = b
            .motion
            .subspace()
            .scaled(b.multiplier)
            .to_parent(&data.placements[i]);
        let c = b.coordinate;
        let lin = col.point_velocity(&p);
        for r in 0..3 {
            data.jacobian[(r, c)] += lin[r];
            data.jacobian[(r + 3, c)] += col.angular[r];
        }
        if let Some(p_dot) = p_dot {
            let d = data.world_velocities[i].cross(&col);
            let lin_dot = d.point_velocity(&p) + col.angular.cross(&p_dot);
            for r in 0..3 {
                data.jacobian_dot[(r, c)] += lin_dot[r];
                data.jacobian_dot[(r + 3, c)] += d.angular[r];
            }
        }
        at = b.parent;
    }
}
