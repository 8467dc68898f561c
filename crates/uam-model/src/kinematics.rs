//! Forward kinematics (paper Eq. 1-3): end-effector pose and every link's pose from the
//! generalized coordinates `q = [x, y z, psi, theta, phi, theta1, theta2]`, computed from the
//! URDF's joint frames; and paper Eq. 6 written out by hand, which the URDF chain must reproduce.

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::math::{EulerTrig, Transform, Vector8, axis_angle, euler_zyx, rotation_zyx};
use crate::robot::{Body, Eq6Lengths, JointKind, RobotModel, Shape};

/// Frames of the arm in the quadrotor's body frame at joint angles `(theta1, theta2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmFrames {
    /// Link-1 body frame rotation in the base frame.
    pub r1: Matrix3<f64>,
    /// Link-2 body frame rotation in the base frame.
    pub r2: Matrix3<f64>,
    /// Joint-1 position in the base frame (m).
    pub j1: Vector3<f64>,
    /// Joint-2 position in the base frame (m).
    pub o2: Vector3<f64>,
    /// Joint-1 axis in the base frame (unit).
    pub a1: Vector3<f64>,
    /// Joint-2 axis in the base frame (unit).
    pub a2: Vector3<f64>,
}

impl ArmFrames {
    /// Evaluates the arm frames of `model` at joint angles (rad).
    pub fn new(model: &RobotModel, theta1: f64, theta2: f64) -> Self {
        let [o1, o2] = [&model.arm[0], &model.arm[1]];
        let r1 = o1.origin.r * axis_angle(&o1.axis, theta1);
        let a1 = r1 * o1.axis;
        let j1 = o1.origin.p;
        let r12 = r1 * o2.origin.r;
        let r2 = r12 * axis_angle(&o2.axis, theta2);
        let a2 = r12 * o2.axis;
        let o2p = j1 + r1 * o2.origin.p;
        Self {
            r1,
            r2,
            j1,
            o2: o2p,
            a1,
            a2,
        }
    }

    /// Frame of a body in the base frame.
    pub fn body(&self, body: Body) -> Transform {
        match body {
            Body::Base => Transform::identity(),
            Body::Link1 => Transform::new(self.r1, self.j1),
            Body::Link2 => Transform::new(self.r2, self.o2),
        }
    }
}

/// The frames of one state `(q, q_d)`, evaluated once and read by everything that needs them
/// at that state (the sensors, forward kinematics, a held payload's pose). The analytic plant
/// keeps the ones its dynamics evaluated at its current state; [`StateFrames::new`] computes
/// them with the same arithmetic, so either way the numbers are the same.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateFrames {
    /// The sines and cosines of the attitude `(psi, theta, phi)`.
    pub attitude: EulerTrig,
    /// `R_b` of Eq. 1 (body to world).
    pub rotation: Matrix3<f64>,
    /// Body angular velocity `omega_b = W Phi_dot` (rad/s, body frame).
    pub omega_b: Vector3<f64>,
    /// The arm's frames in the base frame at `(theta1, theta2)`.
    pub arm: ArmFrames,
}

impl StateFrames {
    /// The frames of `model` at `(q, q_d)`.
    pub fn new(model: &RobotModel, q: &Vector8, qd: &Vector8) -> Self {
        let attitude = EulerTrig::new(q[3], q[4], q[5]);
        Self {
            attitude,
            rotation: attitude.rotation(),
            omega_b: attitude.rates_to_body() * Vector3::new(qd[3], qd[4], qd[5]),
            arm: ArmFrames::new(model, q[6], q[7]),
        }
    }
}

/// End-effector pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndEffectorPose {
    /// Position p_e (m), Eq. 2.
    pub position: Vector3<f64>,
    /// Rotation R_e, Eq. 3.
    pub rotation: Matrix3<f64>,
    /// ZYX Euler angles `[psi_e, theta_e, phi_e]` of R_e (rad).
    pub euler_zyx: [f64; 3],
}

/// The quadrotor body frame in the world: `R_b` of Eq. 1 and `p_b`.
pub fn base_transform(q: &Vector8) -> Transform {
    Transform::new(
        rotation_zyx(q[3], q[4], q[5]),
        Vector3::new(q[0], q[1], q[2]),
    )
}

/// The tool frame in the quadrotor's body frame: `R_e^b`, `p_eb^b` of Eq. 2-3.
pub fn end_effector_in_base(model: &RobotModel, theta1: f64, theta2: f64) -> Transform {
    ArmFrames::new(model, theta1, theta2)
        .body(Body::Link2)
        .compose(&model.tool)
}

/// The tool frame in the world at `q`, from `R_b` and the arm's frames already evaluated there.
pub fn end_effector_transform(
    model: &RobotModel,
    q: &Vector8,
    rotation: &Matrix3<f64>,
    arm: &ArmFrames,
) -> Transform {
    Transform::new(*rotation, Vector3::new(q[0], q[1], q[2]))
        .compose(&arm.body(Body::Link2).compose(&model.tool))
}

/// Forward kinematics, Eq. 1-3: the end-effector pose for any `q` (inside the limits or not).
pub fn forward_kinematics(model: &RobotModel, q: &Vector8) -> EndEffectorPose {
    forward_kinematics_in(
        model,
        q,
        &rotation_zyx(q[3], q[4], q[5]),
        &ArmFrames::new(model, q[6], q[7]),
    )
}

/// [`forward_kinematics`] from `R_b` and the arm's frames already evaluated at `q` (the same
/// numbers, without evaluating them again).
pub fn forward_kinematics_in(
    model: &RobotModel,
    q: &Vector8,
    rotation: &Matrix3<f64>,
    arm: &ArmFrames,
) -> EndEffectorPose {
    let t = end_effector_transform(model, q, rotation, arm);
    EndEffectorPose {
        position: t.p,
        rotation: t.r,
        euler_zyx: euler_zyx(&t.r),
    }
}

/// World pose of every URDF link (indexed like [`RobotModel::links`]) at `q`, with the gripper's
/// driving finger joint at `gripper` (m or rad), every joint at [`RobotModel::joint_value`].
pub fn link_poses(model: &RobotModel, q: &Vector8, gripper: f64) -> Vec<Transform> {
    let mut poses = vec![Transform::identity(); model.links.len()];
    poses[model.base_link] = base_transform(q);
    for (k, j) in model.joints.iter().enumerate() {
        let value = model.joint_value(k, q, gripper);
        poses[j.child] = poses[j.parent].compose(&j.transform(value));
    }
    poses
}

/// The clear width (m) between the two fingers' inner collision faces with the driving finger
/// joint at `gripper` (m or rad): the largest cube side that fits between them. Measured along
/// the line through the two finger links' origins. `None` unless the gripper has exactly two
/// finger joints whose finger links (with what is fixed to them) collide through primitives.
pub fn finger_gap(model: &RobotModel, gripper: f64) -> Option<f64> {
    let [a, b] = model.gripper.joints[..] else {
        return None;
    };
    let poses = link_poses(model, &Vector8::zeros(), gripper);
    // What moves with each finger joint: the body it starts (its child and what is fixed to it).
    let merged = model.merged_bodies(|k| model.joints[k].kind != JointKind::Fixed);
    let (ca, cb) = (
        poses[model.joints[a].child].p,
        poses[model.joints[b].child].p,
    );
    let d = (ca - cb).try_normalize(1e-12)?;
    // Lowest and highest extent of one finger's collision shapes along d.
    let extent = |k: usize| -> Option<(f64, f64)> {
        let mut range: Option<(f64, f64)> = None;
        let body = merged.bodies.iter().find(|b| b.joint == Some(k))?;
        for (l, _, g) in body.collisions(&model.links) {
            let t = poses[l].compose(&g.origin);
            let axis_z = t.r.column(2).dot(&d).abs();
            let half = match g.shape {
                Shape::Box { size } => (0..3)
                    .map(|i| t.r.column(i).dot(&d).abs() * size[i] / 2.0)
                    .sum(),
                Shape::Sphere { radius } => radius,
                Shape::Cylinder { radius, length } => {
                    axis_z * length / 2.0 + radius * (1.0 - axis_z * axis_z).max(0.0).sqrt()
                }
                Shape::Capsule { radius, length } => axis_z * length / 2.0 + radius,
                Shape::Mesh { .. } => return None,
            };
            let c = t.p.dot(&d);
            let (lo, hi) = range.map_or((c - half, c + half), |(lo, hi)| {
                (lo.min(c - half), hi.max(c + half))
            });
            range = Some((lo, hi));
        }
        range
    };
    // Finger a lies on the +d side of finger b.
    Some(extent(a)?.0 - extent(b)?.1)
}

/// Paper Eq. 6 written out: the tool frame in the world at `phi = theta = 0`.
#[allow(clippy::too_many_arguments)]
pub fn eq6_transform(
    l: &Eq6Lengths,
    x: f64,
    y: f64,
    z: f64,
    psi: f64,
    theta1: f64,
    theta2: f64,
) -> Transform {
    let (sp, cp) = psi.sin_cos();
    let (s1, c1) = theta1.sin_cos();
    let (s2, c2) = theta2.sin_cos();
    let r = Matrix3::new(
        cp * s2 + c1 * c2 * sp,
        cp * c2 - c1 * sp * s2,
        sp * s1,
        sp * s2 - cp * c1 * c2,
        c2 * sp + cp * c1 * s2,
        -cp * s1,
        -c2 * s1,
        s2 * s1,
        c1,
    );
    let p = Vector3::new(
        x + l.l1 * c1 * sp + l.l2 * cp * s2 + l.l2 * c1 * c2 * sp,
        y - l.l1 * cp * c1 + l.l2 * sp * s2 - l.l2 * cp * c1 * c2,
        z - l.l0 - l.l1 * s1 - l.l2 * c2 * s1,
    );
    Transform::new(r, p)
}

/// Checks that the URDF chain reproduces Eq. 6 on a grid of joint angles and yaws.
pub(crate) fn check_eq6(model: &RobotModel) -> Result<(), ModelError> {
    let mut worst = (0.0_f64, 0.0, 0.0, 0.0);
    let samples = [
        -2.9,
        -1.3,
        -0.4,
        0.0,
        0.7,
        std::f64::consts::FRAC_PI_2,
        2.2,
        3.1,
    ];
    for &psi in &[0.0, 0.9, -2.4] {
        for &t1 in &samples {
            for &t2 in &samples {
                let q = Vector8::from_column_slice(&[0.3, -0.2, 1.1, psi, 0.0, 0.0, t1, t2]);
                let a = base_transform(&q).compose(&end_effector_in_base(model, t1, t2));
                let b = eq6_transform(&model.lengths, 0.3, -0.2, 1.1, psi, t1, t2);
                let err = (a.r - b.r).norm() + (a.p - b.p).norm();
                if err > worst.0 {
                    worst = (err, psi, t1, t2);
                }
            }
        }
    }
    if worst.0 > 1e-9 {
        return Err(ModelError::NotEq6Chain {
            detail: format!(
                "deviation {:.3e} at psi = {}, theta1 = {}, theta2 = {} with L0 = {}, L1 = {}, L2 = {}",
                worst.0,
                worst.1,
                worst.2,
                worst.3,
                model.lengths.l0,
                model.lengths.l1,
                model.lengths.l2
            ),
        });
    }
    Ok(())
}
