//! Forward kinematics: every body's and frame's pose in the world at `q`, and their twists at
//! `(q, q_dot)`.

use nalgebra::{Matrix3, Vector3};

use super::data::Data;
use super::model::{BASE_BODY, Model};
use crate::math::{EulerTrig, Transform};

/// Every body's frame in its parent's and in the world at coordinates `q` (dim nv).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    placements(model, data, q);
}

/// [`forward_kinematics`], returning the base's Euler trigonometry for the caller to reuse.
pub(super) fn placements(model: &Model, data: &mut Data, q: &[f64]) -> EulerTrig {
    model.check_len(q, "q");
    let trig = base_placements(data, q);
    for (i, b) in model.bodies.iter().enumerate().skip(BASE_BODY + 1) {
        let x = b.placement_in_parent(q);
        data.in_parent[i] = x;
        let p = b
            .parent
            .expect("only the first virtual body hangs from the world");
        data.placements[i] = data.placements[p].compose(&x);
    }
    trig
}

/// The six virtual base bodies' frames written out (the same as their joints composed): the
/// translations along world x, y, z, then `Rz(psi)`, `Rz Ry(theta)`, `R = Rz Ry Rx(phi)`.
/// The sines and cosines are [`EulerTrig`]'s (the same as `rot_z(psi)`'s, ...), computed once.
fn base_placements(data: &mut Data, q: &[f64]) -> EulerTrig {
    let trig = EulerTrig::new(q[3], q[4], q[5]);
    let ((sz, cz), (sy, cy), (sx, cx)) = (trig.psi, trig.theta, trig.phi);
    let rz = Matrix3::new(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx);
    let (x, y, z) = (
        Vector3::x() * q[0],
        Vector3::y() * q[1],
        Vector3::z() * q[2],
    );
    let p = x + y + z;
    let eye = Matrix3::identity();
    let zero = Vector3::zeros();
    data.in_parent[..6].copy_from_slice(&[
        Transform::new(eye, x),
        Transform::new(eye, y),
        Transform::new(eye, z),
        Transform::new(rz, zero),
        Transform::new(ry, zero),
        Transform::new(rx, zero),
    ]);
    data.placements[..6].copy_from_slice(&[
        Transform::new(eye, x),
        Transform::new(eye, x + y),
        Transform::new(eye, p),
        Transform::new(rz, p),
        Transform::new(rz * ry, p),
        Transform::new(trig.rotation(), p),
    ]);
    trig
}

/// [`forward_kinematics`], then every body's twist at `q_dot` (dim nv): body frame, and world
/// frame at the world origin.
pub fn forward_velocities(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    forward_kinematics(model, data, q);
    model.check_len(qd, "q_dot");
    for (i, b) in model.bodies.iter().enumerate() {
        let joint = b.motion.subspace().scaled(b.multiplier * qd[b.coordinate]);
        let v = match b.parent {
            Some(p) => data.velocities[p].to_child(&data.in_parent[i]).plus(&joint),
            None => joint,
        };
        data.velocities[i] = v;
        data.world_velocities[i] = v.to_parent(&data.placements[i]);
    }
}

/// Frame `frame`'s pose in the world, from the last kinematic pass.
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Transform {
    let f = &model.frames[frame];
    data.placements[f.body].compose(&f.placement)
}

/// Frame `frame`'s origin velocity (m/s) and angular velocity (rad/s), both world frame, from
/// the last velocity pass ([`forward_velocities`]).
pub fn frame_velocity(model: &Model, data: &Data, frame: usize) -> (Vector3<f64>, Vector3<f64>) {
    let p = frame_placement(model, data, frame).p;
    let v = &data.world_velocities[model.frames[frame].body];
    (v.point_velocity(&p), v.angular)
}
