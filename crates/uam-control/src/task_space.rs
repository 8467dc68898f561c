//! The task-space outer law of `dob-task`: resolved-acceleration control of the tool pose
//! through the whole robot's differential kinematics at the body's measured attitude
//! (docs/control.md, "Task-space control").
//!
//! The tool reference `(p_r, R_r, V_r, A_r)` is the forward (differential) kinematics of the
//! joint-space reference `(q_r, q_dot_r, q_ddot_r)`, which the inverse kinematics made from the
//! tool's path with the body level: `p_r, R_r = FK(q_r)`, `V_r = J(q_r) q_dot_r`,
//! `A_r = J(q_r) q_ddot_r + J_dot(q_r, q_dot_r) q_dot_r` (exact: the IK is FK's inverse). The
//! law, with the measured `q`, `q_dot` (the body's actual roll and pitch included):
//!
//! ```text
//! e   = [p_r - p;  1/2 sum_i R[:,i] x R_r[:,i]]             (m; rad, world frame)
//! A_d = A_r + K_d (V_r - J q_dot) + K_p e                    (m/s^2; rad/s^2)
//! J_a q_ddot_a = A_d - J_dot q_dot                           (6 x 6)
//! ```
//!
//! `q_a = [x, y, z, psi, theta1, theta2]` are the coordinates the law commands (the body's
//! position through the attitude loops, Eq. 33-34), `q_u = [theta, phi]` the underactuated
//! tilt, a measured disturbance: its angles enter through `J` and the error, its rates through
//! `J_dot q_dot`; its acceleration is not fed forward (`J_u q_ddot_u` is left to the feedback:
//! feeding the attitude loops' command through the arm made the coupled loops oscillate in
//! simulation, docs/control.md). `J_a`
//! is square, so the redundancy is resolved by construction: the arm's two joints and the yaw
//! hold the tool's orientation (whatever the tilt), the body's position what is left of the
//! tool's position. It is solved by damped least squares ([`DAMPING`]), so a reference near the
//! arm's singularity (`sin theta1 = 0`) cannot blow up; the scene check keeps references away
//! from it. The command is scaled as a whole (its direction kept) until every coordinate is
//! within its acceleration limit.
//!
//! With [`TaskConfig::body_cancels_arm`] off (`[controller.task] body_cancels_arm = false`),
//! the position rows of `J_a` lose the arm joints' columns: the body's x, y, z no longer
//! cancel, at the tool, the acceleration the law commands the arm; they correct the tool's
//! position from its error (which sees the arm's actual motion) alone. The body can reach a
//! lateral acceleration only by tilting first, while the arm's joints are driven directly by
//! their motors' torques, so cancelling the arm's fast corrections through the body moves the tool more than
//! it saves (measured in docs/control.md). The orientation rows are unchanged.

use nalgebra::{Matrix6, SMatrix, Vector3};
use uam_model::differential_kinematics::tool_differential;
use uam_model::kinematics::forward_kinematics;
use uam_model::{Reference, RobotModel, SharedRobot, Vector6, Vector8};

use std::sync::Arc;

use crate::config::{FuzzyGains, PdGains};

/// The coordinates the law commands, in the order of `J_a`'s columns.
pub const COMMANDED: [usize; 6] = [0, 1, 2, 3, 6, 7];

/// Damping `lambda` of the least-squares solve `(J_a^T J_a + lambda^2 I) y = J_a^T b`.
pub const DAMPING: f64 = 1e-3;

/// The task-space law's options (`[controller.task]`; read by `dob-task` only).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// Whether the body's translation cancels, at the tool, the acceleration commanded to the
    /// arm's joints (the full 6x6 solve; default `true`, the law as first built). `false`
    /// drops the arm's columns from the position rows (see the module docs).
    #[serde(default = "yes")]
    pub body_cancels_arm: bool,
}

fn yes() -> bool {
    true
}

impl Default for TaskConfig {
    fn default() -> Self {
        Self {
            body_cancels_arm: true,
        }
    }
}

impl TaskConfig {
    /// Whether every field has its default (the table is then left out when written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Gains of the task-space law, per row of the tool twist `[v_x, v_y, v_z, w_x, w_y, w_z]`
/// (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskGains {
    /// Proportional gains (1/s^2).
    pub kp: [f64; 6],
    /// Derivative gains (1/s).
    pub kd: [f64; 6],
}

/// The law's gains from the PD gains `g` (of `q`'s eight coordinates): the tool's position
/// rows take x's, y's and z's (the body carries the tool's position), its three orientation
/// rows psi's (default omega = 4 rad/s: the joint loops' 12 rad/s on the tool's orientation,
/// which the measured tilt enters, oscillated in simulation). theta1's and theta2's are not
/// read.
pub fn gains(g: &PdGains) -> TaskGains {
    TaskGains {
        kp: [g.kp[0], g.kp[1], g.kp[2], g.kp[3], g.kp[3], g.kp[3]],
        kd: [g.kd[0], g.kd[1], g.kd[2], g.kd[3], g.kd[3], g.kd[3]],
    }
}

/// The acceleration limits of `f`'s FLC, per coordinate: `K_u` times the FLC's largest output
/// (m/s^2, rad/s^2): the accelerations DOb-FLC can command at most.
pub fn acceleration_limits(f: &FuzzyGains) -> Vector8 {
    let u_max = crate::fuzzy::evaluate(1.0, 1.0);
    Vector8::from_fn(|i, _| f.k_u[i] * u_max)
}

/// One evaluation of the law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskCommand {
    /// Commanded accelerations of [`COMMANDED`] in their slots of `q` (m/s^2, rad/s^2); the
    /// tilt's slots (4, 5) are zero.
    pub acceleration: Vector8,
    /// The tool pose error `e` (m, rad; world frame).
    pub error: Vector6,
    /// The factor (in (0, 1]) the command was scaled by to stay within the limits.
    pub scale: f64,
}

/// The law's settings (it holds no state).
#[derive(Debug, Clone)]
pub struct TaskSpaceLaw {
    robot: Arc<RobotModel>,
    gains: TaskGains,
    max_acceleration: Vector8,
    body_cancels_arm: bool,
}

impl TaskSpaceLaw {
    /// The law for `robot` with `gains` and per-coordinate acceleration limits (m/s^2, rad/s^2;
    /// only [`COMMANDED`]'s are read, each > 0).
    pub fn new(robot: impl SharedRobot, gains: TaskGains, max_acceleration: Vector8) -> Self {
        Self {
            robot: robot.shared(),
            gains,
            max_acceleration,
            body_cancels_arm: true,
        }
    }

    /// The law with the options `c`.
    pub fn with_options(mut self, c: &TaskConfig) -> Self {
        self.body_cancels_arm = c.body_cancels_arm;
        self
    }

    /// The commanded accelerations at the measured `q`, `qd` for the reference `r`.
    pub fn command(&self, q: &Vector8, qd: &Vector8, r: &Reference) -> TaskCommand {
        let robot: &RobotModel = &self.robot;
        let now = forward_kinematics(robot, q);
        let diff = tool_differential(robot, q, qd);
        let goal = forward_kinematics(robot, &r.q);
        let goal_diff = tool_differential(robot, &r.q, &r.qd);
        let goal_acc = goal_diff.jacobian * r.qdd + goal_diff.bias;

        let mut e_o = Vector3::zeros();
        for i in 0..3 {
            e_o += now.rotation.column(i).cross(&goal.rotation.column(i));
        }
        let mut error = Vector6::zeros();
        error
            .fixed_rows_mut::<3>(0)
            .copy_from(&(goal.position - now.position));
        error.fixed_rows_mut::<3>(3).copy_from(&(0.5 * e_o));
        let dv = goal_diff.twist - diff.twist;
        let mut b = goal_acc - diff.bias;
        for k in 0..6 {
            b[k] += self.gains.kd[k] * dv[k] + self.gains.kp[k] * error[k];
        }
        let mut ja = SMatrix::<f64, 6, 6>::zeros();
        for (k, &c) in COMMANDED.iter().enumerate() {
            ja.set_column(k, &diff.jacobian.column(c));
        }
        if !self.body_cancels_arm {
            // The arm's joints are J_a's columns 4 and 5; the position rows 0-2.
            for k in 4..6 {
                for row in 0..3 {
                    ja[(row, k)] = 0.0;
                }
            }
        }
        let jt = ja.transpose();
        let normal: Matrix6<f64> = jt * ja + Matrix6::identity() * (DAMPING * DAMPING);
        let rhs = jt * b;
        let y = normal
            .cholesky()
            .map_or_else(Vector6::zeros, |c| c.solve(&rhs));
        let mut scale: f64 = 1.0;
        for (k, &c) in COMMANDED.iter().enumerate() {
            let a = y[k].abs();
            if a > self.max_acceleration[c] {
                scale = scale.min(self.max_acceleration[c] / a);
            }
        }
        let mut acceleration = Vector8::zeros();
        for (k, &c) in COMMANDED.iter().enumerate() {
            acceleration[c] = scale * y[k];
        }
        TaskCommand {
            acceleration,
            error,
            scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uam_model::bundled_robot_path;

    fn robot() -> Arc<RobotModel> {
        Arc::new(RobotModel::load(bundled_robot_path()).unwrap())
    }

    fn law(robot: &Arc<RobotModel>, limit: f64) -> TaskSpaceLaw {
        let gains = TaskGains {
            kp: [4.0, 4.0, 9.0, 144.0, 144.0, 144.0],
            kd: [3.6, 3.6, 5.4, 21.6, 21.6, 21.6],
        };
        TaskSpaceLaw::new(robot, gains, Vector8::repeat(limit))
    }

    fn state() -> (Vector8, Vector8) {
        let q = Vector8::from_column_slice(&[0.1, -0.2, 1.0, 0.3, 0.08, -0.06, 1.3, 0.2]);
        let qd = Vector8::from_column_slice(&[0.1, 0.05, -0.02, 0.1, 0.2, -0.15, 0.3, -0.2]);
        (q, qd)
    }

    /// The commanded accelerations give the tool exactly the acceleration the law asks for:
    /// `J q_ddot + J_dot q_dot = A_r + K_d (V_r - V) + K_p e` (the tilt's acceleration zero),
    /// checked against the tool's acceleration computed independently from the FK by
    /// finite differences along the state's motion.
    #[test]
    fn the_commanded_accelerations_give_the_tool_the_acceleration_the_law_asks_for() {
        let robot = robot();
        let l = law(&robot, 1e9);
        let (q, qd) = state();
        // A reference off the state, moving.
        let r = Reference {
            q: Vector8::from_column_slice(&[0.12, -0.18, 1.01, 0.32, 0.0, 0.0, 1.32, 0.18]),
            qd: Vector8::from_column_slice(&[0.05, 0.0, 0.01, 0.02, 0.0, 0.0, 0.1, 0.1]),
            qdd: Vector8::from_column_slice(&[0.1, -0.1, 0.0, 0.05, 0.0, 0.0, -0.2, 0.3]),
        };
        let c = l.command(&q, &qd, &r);
        assert_eq!(c.scale, 1.0);
        let qdd = c.acceleration;
        // The tool's linear acceleration from the FK by central differences of q(t) =
        // q + qd t + qdd t^2 / 2 (independent of the Jacobian code).
        let h = 1e-4;
        let at = |t: f64| forward_kinematics(&robot, &(q + qd * t + qdd * (0.5 * t * t))).position;
        let acc = (at(h) - at(0.0) * 2.0 + at(-h)) / (h * h);
        // What the law asks for, from the reference's own FK by differences too.
        let rat =
            |t: f64| forward_kinematics(&robot, &(r.q + r.qd * t + r.qdd * (0.5 * t * t))).position;
        let ref_acc = (rat(h) - rat(0.0) * 2.0 + rat(-h)) / (h * h);
        let ref_vel = (rat(h) - rat(-h)) / (2.0 * h);
        let vel = (at(h) - at(-h)) / (2.0 * h);
        let e = forward_kinematics(&robot, &r.q).position - forward_kinematics(&robot, &q).position;
        for i in 0..3 {
            let want = ref_acc[i] + l.gains.kd[i] * (ref_vel[i] - vel[i]) + l.gains.kp[i] * e[i];
            assert!(
                (acc[i] - want).abs() < 1e-3 * (1.0 + want.abs()),
                "row {i}: {} vs {want}",
                acc[i]
            );
        }
    }

    /// With the body tilted and the reference level, the arm turns against the tilt: the
    /// orientation error the law commands against shrinks after a short step of the commanded
    /// motion, and the body's tilt is never commanded.
    #[test]
    fn a_tilted_body_makes_the_arm_turn_the_tool_back() {
        let robot = robot();
        let l = law(&robot, 1e9);
        let r = Reference {
            q: Vector8::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.3, 0.1]),
            ..Reference::default()
        };
        let mut q = r.q;
        q[4] = 0.1; // pitched by 0.1 rad, at rest
        let qd = Vector8::zeros();
        let c = l.command(&q, &qd, &r);
        assert_eq!((c.acceleration[4], c.acceleration[5]), (0.0, 0.0));
        assert!(c.error.fixed_rows::<3>(3).norm() > 0.09, "{:?}", c.error);
        let dt = 0.02;
        let mut q2 = q + c.acceleration * (0.5 * dt * dt);
        q2[4] = q[4];
        let after = l.command(&q2, &(c.acceleration * dt), &r);
        assert!(
            after.error.fixed_rows::<3>(3).norm() < 0.99 * c.error.fixed_rows::<3>(3).norm(),
            "{:?} -> {:?}",
            c.error,
            after.error
        );
    }

    /// With `body_cancels_arm = false` the yaw and the arm get the same command as with the
    /// full solve (the orientation rows do not involve the body's position), and the body's
    /// x, y, z differ from the full solve's by exactly the tool acceleration the arm's command
    /// gives (`J_pos,arm q_ddot_arm`), computed here from the FK by finite differences.
    #[test]
    fn without_arm_cancelling_the_body_leaves_the_arms_effect_on_the_tool() {
        let robot = robot();
        let full = law(&robot, 1e9);
        let body_only = law(&robot, 1e9).with_options(&TaskConfig {
            body_cancels_arm: false,
        });
        let (q, qd) = state();
        let r = Reference {
            q: Vector8::from_column_slice(&[0.12, -0.18, 1.01, 0.32, 0.0, 0.0, 1.32, 0.18]),
            qd: Vector8::from_column_slice(&[0.05, 0.0, 0.01, 0.02, 0.0, 0.0, 0.1, 0.1]),
            qdd: Vector8::from_column_slice(&[0.1, -0.1, 0.0, 0.05, 0.0, 0.0, -0.2, 0.3]),
        };
        let a = full.command(&q, &qd, &r).acceleration;
        let b = body_only.command(&q, &qd, &r).acceleration;
        for i in [3, 6, 7] {
            // Equal up to the damping (lambda^2 = 1e-6 couples the rows slightly).
            assert!(
                (a[i] - b[i]).abs() < 1e-6 * (1.0 + a[i].abs()),
                "{i}: {a} {b}"
            );
        }
        let mut arm = Vector8::zeros();
        arm[6] = a[6];
        arm[7] = a[7];
        assert!(arm.norm() > 1.0, "the arm is commanded: {arm}");
        let h = 1e-4;
        let at = |t: f64| forward_kinematics(&robot, &(q + arm * (0.5 * t * t))).position;
        let from_arm = (at(h) - at(0.0) * 2.0 + at(-h)) / (h * h);
        for i in 0..3 {
            let d = b[i] - a[i];
            assert!(
                (d - from_arm[i]).abs() < 1e-4 * (1.0 + from_arm[i].abs()),
                "row {i}: {d} vs {}",
                from_arm[i]
            );
        }
        assert!(from_arm.norm() > 0.1, "{from_arm}");
    }

    /// A command beyond a limit is scaled as a whole: its direction kept, its largest entry at
    /// its limit.
    #[test]
    fn a_command_beyond_the_limits_keeps_its_direction() {
        let robot = robot();
        let free = law(&robot, 1e9);
        let limited = law(&robot, 0.5);
        let (q, qd) = state();
        let mut r = Reference {
            q,
            ..Reference::default()
        };
        r.q[0] += 0.3;
        r.q[6] += 0.2;
        let a = free.command(&q, &qd, &r);
        let b = limited.command(&q, &qd, &r);
        assert!(b.scale < 1.0);
        let largest = COMMANDED
            .iter()
            .map(|&c| b.acceleration[c].abs())
            .fold(0.0, f64::max);
        assert!((largest - 0.5).abs() < 1e-12, "{largest}");
        let ratio = a.acceleration * b.scale - b.acceleration;
        assert!(ratio.norm() < 1e-12 * a.acceleration.norm());
    }
}
