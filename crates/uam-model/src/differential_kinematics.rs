//! Differential kinematics of the whole robot: the tool's geometric Jacobian `J(q)` with
//! respect to `q_dot` and its bias acceleration `J_dot(q, q_dot) q_dot`, at any body attitude.
//!
//! The tool (end-effector) frame is the one of [`crate::kinematics::forward_kinematics`]. Its
//! twist in the world frame is
//!
//! ```text
//! [v_e; omega_e] = J(q) q_dot                      (m/s; rad/s, both world frame)
//! [a_e; alpha_e] = J(q) q_ddot + J_dot(q, q_dot) q_dot
//! ```
//!
//! with `q = [x, y, z, psi, theta, phi, theta1, theta2]` and `q_dot` its plain time derivative
//! (Euler rates, not body rates). Rows 0-2 of `J` are the tool's linear velocity (world frame),
//! rows 3-5 its angular velocity (world frame); column `i` belongs to `q_dot[i]`:
//!
//! - `x, y, z`: the identity on the linear rows;
//! - `psi, theta, phi`: angular rows `T = R_b W(theta, phi)` (the body's world angular velocity
//!   per Euler rate, [`crate::math::euler_rates_to_body`] for `W`), linear rows
//!   `-skew(p_e - p_b) T`;
//! - `theta1, theta2` (revolute): angular rows the joint axis `a_i` in the world, linear rows
//!   `a_i x (p_e - o_i)` with `o_i` the joint's origin in the world.
//!
//! The bias `J_dot q_dot` is the tool's acceleration at `q_ddot = 0`, evaluated from the frames'
//! velocities (each joint axis turns with its parent body), not by differentiating `J`.
//! Both are evaluated without a division, so they are defined at every `q`; `J` loses rank
//! where `W` does (`cos(theta) = 0`, the ZYX chart's gimbal lock).

use nalgebra::{SMatrix, Vector3};

use crate::kinematics::ArmFrames;
use crate::math::{EulerTrig, Vector6, Vector8, skew};
use crate::robot::{Body, RobotModel};

/// 6x8 tool Jacobian: rows `[v_e (m/s), omega_e (rad/s)]` in the world frame, columns the
/// generalized velocities `q_dot` (m/s for x, y, z; rad/s for the rest).
pub type Matrix6x8 = SMatrix<f64, 6, 8>;

/// The tool's differential kinematics at one state `(q, q_dot)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolDifferential {
    /// `J(q)`, see [`Matrix6x8`].
    pub jacobian: Matrix6x8,
    /// The tool's twist `J q_dot`: `[v_e (m/s), omega_e (rad/s)]`, world frame.
    pub twist: Vector6,
    /// The bias acceleration `J_dot q_dot`: `[a (m/s^2), alpha (rad/s^2)]`, world frame; the
    /// tool's acceleration when `q_ddot = 0`.
    pub bias: Vector6,
}

/// The world-frame quantities `J` is built from at `q`.
struct Geometry {
    /// `R_b W`: Euler rates to the body's world angular velocity.
    t: nalgebra::Matrix3<f64>,
    /// Joint axes in the world (unit).
    axes: [Vector3<f64>; 2],
    /// Joint origins relative to the body origin, world frame (m).
    joints: [Vector3<f64>; 2],
    /// Tool origin relative to the body origin, world frame (m).
    tool: Vector3<f64>,
}

impl Geometry {
    fn new(model: &RobotModel, q: &Vector8, trig: &EulerTrig) -> Self {
        let rb = trig.rotation();
        let arm = ArmFrames::new(model, q[6], q[7]);
        let tool_in_base = arm.body(Body::Link2).compose(&model.tool).p;
        Self {
            t: rb * trig.rates_to_body(),
            axes: [rb * arm.a1, rb * arm.a2],
            joints: [rb * arm.j1, rb * arm.o2],
            tool: rb * tool_in_base,
        }
    }

    fn jacobian(&self) -> Matrix6x8 {
        let mut j = Matrix6x8::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&nalgebra::Matrix3::identity());
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-skew(&self.tool) * self.t));
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.t);
        for i in 0..2 {
            let a = self.axes[i];
            j.fixed_view_mut::<3, 1>(0, 6 + i)
                .copy_from(&a.cross(&(self.tool - self.joints[i])));
            j.fixed_view_mut::<3, 1>(3, 6 + i).copy_from(&a);
        }
        j
    }
}

/// `J(q)` of the tool (see the module docs), for any `q` (inside the joint limits or not).
pub fn tool_jacobian(model: &RobotModel, q: &Vector8) -> Matrix6x8 {
    Geometry::new(model, q, &EulerTrig::new(q[3], q[4], q[5])).jacobian()
}

/// `J(q)`, the twist `J q_dot` and the bias acceleration `J_dot(q, q_dot) q_dot` of the tool
/// at `(q, q_dot)` (see the module docs).
pub fn tool_differential(model: &RobotModel, q: &Vector8, qd: &Vector8) -> ToolDifferential {
    let trig = EulerTrig::new(q[3], q[4], q[5]);
    let g = Geometry::new(model, q, &trig);
    let jacobian = g.jacobian();
    let twist = jacobian * qd;
    let v_e = twist.fixed_rows::<3>(0).into_owned();
    let p_dot = Vector3::new(qd[0], qd[1], qd[2]);
    let euler_dot = Vector3::new(qd[3], qd[4], qd[5]);
    let (t1d, t2d) = (qd[6], qd[7]);
    // Angular velocities of the base and of link 1 (world frame, rad/s).
    let w0 = g.t * euler_dot;
    let w1 = w0 + g.axes[0] * t1d;
    // `T_dot Phi_dot = R_b (skew(omega_b) W + W_dot) Phi_dot = R_b W_dot Phi_dot`.
    let w0_dot = trig.rotation() * (trig.rates_to_body_dot(qd[4], qd[5]) * euler_dot);
    // Each joint axis turns with its parent body.
    let a1_dot = w0.cross(&g.axes[0]);
    let a2_dot = w1.cross(&g.axes[1]);
    let alpha = w0_dot + a1_dot * t1d + a2_dot * t2d;
    // Velocities of the joint origins and of the tool (world frame, m/s).
    let v_o1 = p_dot + w0.cross(&g.joints[0]);
    let v_o2 = v_o1 + w1.cross(&(g.joints[1] - g.joints[0]));
    let r_dot = v_e - p_dot;
    let r1_dot = v_e - v_o1;
    let r2_dot = v_e - v_o2;
    let r1 = g.tool - g.joints[0];
    let r2 = g.tool - g.joints[1];
    let a = w0_dot.cross(&g.tool)
        + w0.cross(&r_dot)
        + (a1_dot.cross(&r1) + g.axes[0].cross(&r1_dot)) * t1d
        + (a2_dot.cross(&r2) + g.axes[1].cross(&r2_dot)) * t2d;
    let mut bias = Vector6::zeros();
    bias.fixed_rows_mut::<3>(0).copy_from(&a);
    bias.fixed_rows_mut::<3>(3).copy_from(&alpha);
    ToolDifferential {
        jacobian,
        twist,
        bias,
    }
}
