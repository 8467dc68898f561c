//! Forward kinematics: every body's and frame's pose in the world at `q`, and their twists at
//! `(q, q_dot)`.

use nalgebra::Vector3;

use super::data::Data;
use super::model::Model;
use crate::math::Transform;

/// Every body's frame in its parent's and in the world at coordinates `q` (dim nv).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    model.check_len(q, "q");
    for (i, b) in model.bodies.iter().enumerate() {
        let x = b.placement_in_parent(q);
        data.in_parent[i] = x;
        data.placements[i] = match b.parent {
            Some(p) => data.placements[p].compose(&x),
            None => x,
        };
    }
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
