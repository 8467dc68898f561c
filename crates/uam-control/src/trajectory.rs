//! End-effector trajectories: timed 6-DOF waypoints (position + ZYX Euler angles) joined by
//! minimum-jerk segments (rest to rest: zero velocity and acceleration at every waypoint;
//! orientation along the shortest rotation, so no Euler singularity is crossed), mapped
//! through the inverse kinematics (Eq. 7-14, `phi = theta = 0`) to joint-space references
//! `q_des`, `q_dot_des`, `q_ddot_des`.
//!
//! Orientation: `R_e = Rz(psi) Rx(theta1) Rz(theta2 - pi/2)` (Eq. 6), so with `beta = theta2 - pi/2`
//! the end-effector's angular velocity is `omega = E(psi, theta1) [psi_dot, theta1_dot, beta_dot]`,
//! `E = [[0, C_psi, S_1 S_psi], [0, S_psi, -S_1 C_psi], [1, 0, C_1]]` (det = -S_1). Position: `p_b = p_e - Rz(psi) b(theta1,
//! theta2)` with `b` the tool offset of Eq. 6 at zero yaw, differentiated by hand. All derivatives
//! are analytic.

use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use uam_model::inverse_kinematics::inverse_kinematics;
use uam_model::math::{axis_angle, euler_zyx, min_jerk, rot_z, rotation_zyx, wrap_angle};
use uam_model::robot::Eq6Lengths;
use uam_model::{Reference, RobotModel, SharedRobot, Vector8};

use crate::error::ControlError;
use crate::path::TaskPath;

/// One timed end-effector pose.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Time (s).
    pub time: f64,
    /// End-effector position (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub position: [f64; 3],
    /// End-effector ZYX Euler angles `[psi_e, theta_e, phi_e]` (rad).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub euler_zyx: [f64; 3],
}

/// The task-space sample at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskSample {
    /// Position (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (m/s^2).
    pub acceleration: Vector3<f64>,
    /// Orientation.
    pub rotation: Matrix3<f64>,
    /// Angular velocity (rad/s, world).
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration (rad/s^2, world).
    pub angular_acceleration: Vector3<f64>,
    /// ZYX Euler angles of `rotation` (rad), for logs and plots.
    pub euler: Vector3<f64>,
}

/// A task-space path through waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskTrajectory {
    waypoints: Vec<Waypoint>,
    /// Per waypoint: its rotation; per segment (index of its first waypoint): the world axis
    /// and angle of the rotation to the next waypoint.
    rotations: Vec<Matrix3<f64>>,
    segments: Vec<(Vector3<f64>, f64)>,
}

impl TaskTrajectory {
    /// Checks the waypoints (at least one, finite, strictly increasing times).
    pub fn new(waypoints: Vec<Waypoint>) -> Result<Self, ControlError> {
        if waypoints.is_empty() {
            return Err(ControlError::InvalidTrajectory {
                detail: "needs at least one waypoint".into(),
            });
        }
        for (i, w) in waypoints.iter().enumerate() {
            if !w.time.is_finite()
                || w.position
                    .iter()
                    .chain(&w.euler_zyx)
                    .any(|x| !x.is_finite())
            {
                return Err(ControlError::UnreachableWaypoint {
                    index: i,
                    time: w.time,
                    detail: "contains a non-finite number".into(),
                });
            }
            if i > 0 && w.time <= waypoints[i - 1].time {
                return Err(ControlError::InvalidTrajectory {
                    detail: format!(
                        "waypoint {i} (t = {} s) is not after waypoint {}",
                        w.time,
                        i - 1
                    ),
                });
            }
        }
        let rotations: Vec<Matrix3<f64>> = waypoints
            .iter()
            .map(|p| rotation_zyx(p.euler_zyx[0], p.euler_zyx[1], p.euler_zyx[2]))
            .collect();
        let segments = rotations
            .windows(2)
            .map(|r| {
                // World axis-angle of the rotation from a to b: r_b = exp(angle [k]x) r_a.
                let rel = UnitQuaternion::from_matrix(&(r[1] * r[0].transpose()));
                rel.axis_angle()
                    .map_or((Vector3::z(), 0.0), |(k, th)| (k.into_inner(), th))
            })
            .collect();
        Ok(Self {
            waypoints,
            rotations,
            segments,
        })
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[Waypoint] {
        &self.waypoints
    }

    /// The pose, rates and accelerations at time `t` (held before the first and after the last).
    /// Positions blend linearly, orientations along the shortest rotation (constant world
    /// axis), both with the same minimum-jerk timing: no Euler-angle singularity on the way.
    pub fn sample(&self, t: f64) -> TaskSample {
        let w = &self.waypoints;
        let hold = |i: usize| TaskSample {
            position: Vector3::from(w[i].position),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            rotation: self.rotations[i],
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            euler: Vector3::from(euler_zyx(&self.rotations[i])),
        };
        if t <= w[0].time {
            return hold(0);
        }
        let Some(k) = w.windows(2).position(|s| t < s[1].time) else {
            return hold(w.len() - 1);
        };
        let (a, b) = (&w[k], &w[k + 1]);
        let dur = b.time - a.time;
        let (s, sd, sdd) = min_jerk((t - a.time) / dur);
        let (sd, sdd) = (sd / dur, sdd / (dur * dur));
        let dp = Vector3::from(b.position) - Vector3::from(a.position);
        let (axis, angle) = self.segments[k];
        let rotation = axis_angle(&axis, angle * s) * self.rotations[k];
        TaskSample {
            position: Vector3::from(a.position) + dp * s,
            velocity: dp * sd,
            acceleration: dp * sdd,
            rotation,
            angular_velocity: axis * (angle * sd),
            angular_acceleration: axis * (angle * sdd),
            euler: Vector3::from(euler_zyx(&rotation)),
        }
    }
}

/// The joint-space reference of a task-space trajectory: the waypoints, then (if given) a tool
/// path ([`TaskPath`]) that starts at the last waypoint's time and pose.
#[derive(Debug, Clone)]
pub struct JointTrajectory {
    task: TaskTrajectory,
    path: Option<(TaskPath, f64)>,
    robot: Arc<RobotModel>,
    lengths: Eq6Lengths,
    previous: Option<Vector8>,
}

/// Joint-space reference with the task-space pose it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// `q_des`, `q_dot_des`, `q_ddot_des` (phi and theta zero: the controller replaces them).
    pub reference: Reference,
    /// The end-effector pose reference.
    pub task: TaskSample,
}

/// Below this `|sin(theta1)|` the ZXZ rates are singular (cases 2 and 3 of the IK).
const MIN_SIN_THETA1: f64 = 1e-3;

/// The step (s) at which [`JointTrajectory::with_path`] checks a path's reachability.
pub const PATH_CHECK_STEP: f64 = 0.01;

/// Samples of a path's check between two calls of its watcher
/// ([`JointTrajectory::with_path_within`]): about a millisecond of work.
pub const PATH_CHECK_BATCH: usize = 1000;

/// How far (m; Frobenius norm of the rotation difference; m/s + rad/s) a path's start may be
/// from the last waypoint's pose and from rest.
pub const PATH_START_TOLERANCE: f64 = 1e-6;

/// Where a tool path flown after `task`'s waypoints starts (s): at the last waypoint's time.
/// The path must start at that waypoint's pose and at rest (within [`PATH_START_TOLERANCE`]),
/// else [`ControlError::UnreachablePath`] says how far off it is. The one check of a path's
/// start, for the paper robot's [`JointTrajectory`] and any robot's
/// [`crate::any_robot::ToolTrajectory`].
pub fn path_start(task: &TaskTrajectory, path: &TaskPath) -> Result<f64, ControlError> {
    let last = task.waypoints().len() - 1;
    let start = task.waypoints()[last].time;
    let hold = task.sample(start);
    let first = path.sample(0.0);
    let unreachable = |time: f64, segment: usize, detail: String| -> ControlError {
        ControlError::UnreachablePath {
            time,
            segment,
            detail,
        }
    };
    let gap = (first.position - hold.position).norm();
    let turn = (first.rotation - hold.rotation).norm();
    if gap > PATH_START_TOLERANCE || turn > PATH_START_TOLERANCE {
        return Err(unreachable(
            0.0,
            0,
            format!(
                "the path must start at the last waypoint's pose (waypoint {last}): it starts \
                     {gap:.3e} m and |R_a - R_b| = {turn:.3e} away"
            ),
        ));
    }
    let moving = path
        .sample_segment(0, 0.0)
        .map_or(0.0, |s| s.velocity.norm() + s.angular_velocity.norm());
    if moving > PATH_START_TOLERANCE {
        return Err(unreachable(
            0.0,
            0,
            format!(
                "the path must start at rest after the waypoints (speed {moving:.3e}; give \
                     a circle or figure-eight a `ramp`)"
            ),
        ));
    }
    Ok(start)
}

/// The tool's reference at `t` (s): `task`'s waypoints, then, after the last one, the tool
/// path flown from `path`'s start time (s), for the paper robot's [`JointTrajectory`] and any
/// robot's [`crate::any_robot::ToolTrajectory`].
pub fn tool_sample(task: &TaskTrajectory, path: Option<&(TaskPath, f64)>, t: f64) -> TaskSample {
    match path {
        Some((path, start)) if t > *start => path.sample(t - start),
        _ => task.sample(t),
    }
}

impl JointTrajectory {
    /// Maps `task` through the robot's IK; every waypoint must have a solution within the
    /// joint limits, else the error names it. The robot is shared if given as an `Arc`.
    pub fn new(robot: impl SharedRobot, task: TaskTrajectory) -> Result<Self, ControlError> {
        let robot = robot.shared();
        for (i, w) in task.waypoints().iter().enumerate() {
            let r = rotation_zyx(w.euler_zyx[0], w.euler_zyx[1], w.euler_zyx[2]);
            let sol = inverse_kinematics(&robot, &Vector3::from(w.position), &r).map_err(|e| {
                ControlError::UnreachableWaypoint {
                    index: i,
                    time: w.time,
                    detail: e.to_string(),
                }
            })?;
            if !sol.as_slice().iter().any(|s| s.within_limits) {
                let [l1, l2] = robot.arm_limits();
                let tried: Vec<String> = sol
                    .as_slice()
                    .iter()
                    .map(|s| format!("theta1 = {:.3}, theta2 = {:.3}", s.q[6], s.q[7]))
                    .collect();
                return Err(ControlError::UnreachableWaypoint {
                    index: i,
                    time: w.time,
                    detail: format!(
                        "no IK solution within the joint limits (joint_1 [{}, {}], joint_2 [{}, {}] rad); solutions: {}",
                        l1.lower,
                        l1.upper,
                        l2.lower,
                        l2.upper,
                        tried.join("; ")
                    ),
                });
            }
        }
        Ok(Self {
            task,
            path: None,
            lengths: robot.lengths,
            robot,
            previous: None,
        })
    }

    /// Appends `path` after the last waypoint: it starts at that waypoint's time, must start at
    /// its pose and at rest, and must stay reachable: every [`PATH_CHECK_STEP`] s of it (and its
    /// end) has an IK solution within the joint limits, away from the arm's singularity (the
    /// branch nearest the one before), with the tool and the body above the ground (z > 0);
    /// else [`ControlError::UnreachablePath`] names the time (s from the path's start) and the
    /// segment.
    pub fn with_path(self, path: TaskPath) -> Result<Self, ControlError> {
        self.with_path_within(path, f64::INFINITY, &mut |_| Ok(()))
    }

    /// [`JointTrajectory::with_path`], checking only the path's first `horizon` s (the part a
    /// run of the scene's duration flies: a path longer than the run costs no more than the
    /// run), and calling `watch` with the fraction checked every [`PATH_CHECK_BATCH`] samples;
    /// an `Err(why)` from it stops the check with [`ControlError::CheckStopped`] (a signal, say).
    pub fn with_path_within(
        mut self,
        path: TaskPath,
        horizon: f64,
        watch: &mut dyn FnMut(f64) -> Result<(), String>,
    ) -> Result<Self, ControlError> {
        let start = path_start(&self.task, &path)?;
        self.path = Some((path, start));
        self.check_path(horizon, watch)?;
        Ok(self)
    }

    /// Samples the path's first `horizon` s (see [`JointTrajectory::with_path_within`]).
    fn check_path(
        &mut self,
        horizon: f64,
        watch: &mut dyn FnMut(f64) -> Result<(), String>,
    ) -> Result<(), ControlError> {
        let Some((path, start)) = self.path.clone() else {
            return Ok(());
        };
        let end = path.duration().min(horizon.max(0.0));
        let n = (end / PATH_CHECK_STEP).ceil() as usize;
        self.previous = None;
        let mut k = 0;
        for i in 0..=n {
            if i % PATH_CHECK_BATCH == 0
                && i > 0
                && let Err(why) = watch(i as f64 / n as f64)
            {
                self.previous = None;
                return Err(ControlError::CheckStopped {
                    what: "the tool path's reachability check".into(),
                    why,
                });
            }
            let t = (i as f64 * PATH_CHECK_STEP).min(end);
            while path.segment_start(k + 1).is_some_and(|s| s <= t) {
                k += 1;
            }
            let detail = match self.sample(start + t) {
                Err(e) => Some(e.to_string()),
                Ok(s) if s.task.position.z <= 0.0 || s.reference.q[2] <= 0.0 => Some(format!(
                    "the tool (z = {:.4} m) or the body (z = {:.4} m) goes below the ground",
                    s.task.position.z, s.reference.q[2]
                )),
                Ok(_) => None,
            };
            if let Some(detail) = detail {
                self.previous = None;
                return Err(ControlError::UnreachablePath {
                    time: t,
                    segment: k,
                    detail,
                });
            }
        }
        self.previous = None;
        Ok(())
    }

    /// The task-space trajectory.
    pub fn task(&self) -> &TaskTrajectory {
        &self.task
    }

    /// Forgets the branch history (the next sample picks the first within-limits solution).
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The tool's reference at `t`: the waypoints', then the path's.
    fn task_at(&self, t: f64) -> TaskSample {
        tool_sample(&self.task, self.path.as_ref(), t)
    }

    /// The reference at time `t`, picking the IK branch (within limits) nearest the previous
    /// sample's.
    pub fn sample(&mut self, t: f64) -> Result<ReferenceSample, ControlError> {
        let task = self.task_at(t);
        let sol = inverse_kinematics(&self.robot, &task.position, &task.rotation)?;
        let distance = |a: &Vector8, b: &Vector8| {
            [3, 6, 7]
                .iter()
                .map(|&i| wrap_angle(a[i] - b[i]).abs())
                .sum::<f64>()
        };
        let mut candidates = sol.as_slice().iter().filter(|s| s.within_limits);
        let best = match &self.previous {
            Some(prev) => {
                candidates.min_by(|a, b| distance(&a.q, prev).total_cmp(&distance(&b.q, prev)))
            }
            None => candidates.next(),
        };
        let Some(best) = best else {
            return Err(ControlError::SingularTrajectory {
                time: t,
                detail: "the path between waypoints leaves the joint limits".into(),
            });
        };
        let mut q = best.q;
        if let Some(prev) = &self.previous {
            // Keep angles continuous with the previous sample (no 2 pi jumps in psi).
            q[3] = prev[3] + wrap_angle(q[3] - prev[3]);
        }
        let (psi, t1, t2) = (q[3], q[6], q[7]);
        let (s1, c1) = t1.sin_cos();
        if s1.abs() < MIN_SIN_THETA1 {
            return Err(ControlError::SingularTrajectory {
                time: t,
                detail: format!(
                    "theta1 = {t1:.4} rad: the arm is horizontal (IK case 2/3), rates are undefined"
                ),
            });
        }
        let (sp, cp) = psi.sin_cos();
        let omega = task.angular_velocity;
        let omega_dot = task.angular_acceleration;
        let emat = Matrix3::new(0.0, cp, s1 * sp, 0.0, sp, -s1 * cp, 1.0, 0.0, c1);
        let einv = emat
            .try_inverse()
            .ok_or_else(|| ControlError::SingularTrajectory {
                time: t,
                detail: "singular orientation map".into(),
            })?;
        let rates = einv * omega; // [psi_dot, theta1_dot, beta_dot]
        let (psd, t1d) = (rates.x, rates.y);
        // d/dt E = dE/dpsi psi_dot + dE/dtheta1 theta1_dot
        let edot = Matrix3::new(
            0.0,
            -sp * psd,
            c1 * t1d * sp + s1 * cp * psd,
            0.0,
            cp * psd,
            -c1 * t1d * cp + s1 * sp * psd,
            0.0,
            0.0,
            -s1 * t1d,
        );
        let accs = einv * (omega_dot - edot * rates);

        // Position of the base: p_b = p_e - Rz(psi) b(theta1, theta2).
        let Eq6Lengths { l0, l1, l2 } = self.lengths;
        let (s2, c2) = t2.sin_cos();
        let reach = l1 + l2 * c2;
        let b = Vector3::new(l2 * s2, -c1 * reach, -l0 - s1 * reach);
        let b1 = Vector3::new(0.0, s1 * reach, -c1 * reach);
        let b2 = Vector3::new(l2 * c2, c1 * l2 * s2, s1 * l2 * s2);
        let b11 = Vector3::new(0.0, c1 * reach, s1 * reach);
        let b12 = Vector3::new(0.0, -s1 * l2 * s2, c1 * l2 * s2);
        let b22 = Vector3::new(-l2 * s2, c1 * l2 * c2, s1 * l2 * c2);
        let rz = rot_z(psi);
        let rz1 = Matrix3::new(-sp, -cp, 0.0, cp, -sp, 0.0, 0.0, 0.0, 0.0);
        let rz2 = Matrix3::new(-cp, sp, 0.0, -sp, -cp, 0.0, 0.0, 0.0, 0.0);
        let (t2d, psdd, t1dd, t2dd) = (rates.z, accs.x, accs.y, accs.z);
        let bd = b1 * t1d + b2 * t2d;
        let bdd =
            b11 * (t1d * t1d) + b12 * (2.0 * t1d * t2d) + b22 * (t2d * t2d) + b1 * t1dd + b2 * t2dd;
        let c_dot = rz1 * b * psd + rz * bd;
        let c_ddot = rz2 * b * (psd * psd) + rz1 * bd * (2.0 * psd) + rz1 * b * psdd + rz * bdd;
        let pd = task.velocity - c_dot;
        let pdd = task.acceleration - c_ddot;

        let qd = Vector8::from_column_slice(&[pd.x, pd.y, pd.z, psd, 0.0, 0.0, t1d, t2d]);
        let qdd = Vector8::from_column_slice(&[pdd.x, pdd.y, pdd.z, psdd, 0.0, 0.0, t1dd, t2dd]);
        self.previous = Some(q);
        Ok(ReferenceSample {
            reference: Reference { q, qd, qdd },
            task,
        })
    }
}

impl uam_model::interface::ReferenceSource for JointTrajectory {
    fn sample(
        &mut self,
        t: f64,
    ) -> Result<uam_model::interface::ReferencePoint, uam_model::interface::ReferenceError> {
        let s =
            JointTrajectory::sample(self, t).map_err(|e| uam_model::interface::ReferenceError {
                time: t,
                source: Box::new(e),
            })?;
        Ok(uam_model::interface::ReferencePoint {
            reference: s.reference,
            ee_position: s.task.position,
            ee_euler: s.task.euler,
            ee_rotation: s.task.rotation,
        })
    }
}
