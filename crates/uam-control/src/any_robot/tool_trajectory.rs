//! The trajectory generator of any robot: timed tool waypoints (and a tool path after them)
//! to a coordinate reference through the numerical inverse kinematics, as
//! [`crate::trajectory::JointTrajectory`] does through the paper's closed form.
//!
//! The tool's reference is the task-space sample of the waypoints ([`TaskTrajectory`]:
//! minimum jerk, rest to rest, the orientation along the shortest rotation), then of the path
//! ([`TaskPath`], from the last waypoint's time and pose). At each sample, with the body level
//! (roll and pitch held at 0, as the paper's closed form holds them; the cascade of an
//! under-actuated robot replaces them, a fully actuated one flies them):
//!
//! ```text
//! q      = the Levenberg-Marquardt solution for the pose, from the last sample's q
//! q_dot  = J_f^+ [v; w]                          (the least-norm rates of the free coordinates)
//! q_ddot = J_f^+ ([a; w_dot] - J_dot q_dot) + (I - J_f^+ J_f) J_dot_f^T (J_f^+)^T q_dot
//! ```
//!
//! (the last term the null-space part of the pseudo-inverse's derivative, `d(J_f^+)/dt V`,
//! for a constant rank and a twist in `J_f`'s range: without it `q_ddot` is not the
//! derivative of the least-norm rates on a redundant robot).
//!
//! `J_f` is the frame Jacobian's free columns (world-aligned, [`frame_jacobian`]) and `J_f^+`
//! its pseudo-inverse (singular values below [`RANK_TOLERANCE`] of the largest dropped). The
//! solver keeps each joint within its URDF limits; a joint at a limit (within
//! [`LIMIT_TOLERANCE`]) that the rates would drive outward is held there (its column dropped
//! from `J_f` for the rates and the accelerations), so the rates stay the derivative of the
//! coordinates along a limit too. The
//! warm start keeps the solution on one branch and, on a redundant robot (more free
//! coordinates than the pose's six), near the last sample's, so the rates are the derivative
//! of the coordinates to first order in the step. A pose the solver cannot reach, or a twist
//! the free coordinates cannot give (a turn about an axis that no joint reaches), is an error
//! naming the time: [`ToolTrajectory::new`] checks every waypoint (several starts; the first
//! waypoint's solution nearest the posture placed under it, each later one's nearest the
//! previous one's) and [`ToolTrajectory::check`] the whole reference at a run's control
//! period before the run (the run's own samples), naming the waypoint's segment or the path's
//! segment where it fails.
//!
//! On the paper's robot this gives the closed form's reference (the test oracle,
//! `tests/any_robot_tool_trajectory.rs`).

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use uam_model::interface::{AerialReferenceSource, ReferenceError};
use uam_model::math::Transform;
use uam_model::multibody::{
    Data, IkOptions, Model, forward_kinematics, frame_jacobian, frame_jacobian_time_variation,
    frame_placement, inverse_kinematics, refine,
};

use crate::error::ControlError;
use crate::path::TaskPath;
use crate::trajectory::{PATH_CHECK_BATCH, TaskSample, TaskTrajectory, path_start, tool_sample};

/// Singular values of `J_f` below this fraction of the largest count as zero.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// A configuration whose free columns have a singular value between [`RANK_TOLERANCE`] and
/// this fraction of the largest is near a singularity: its rates would be huge (the paper
/// robot's closed form refuses the same, `|sin theta1| < 1e-3`).
pub const MIN_CONDITION: f64 = 1e-5;

/// A sample counts as reached when its pose error `|e|` (m and rad together) is below this.
pub const SAMPLE_TOLERANCE: f64 = 1e-9;

/// The largest part of a twist or its rate (`|J_f q_dot - V| / (1 + |V|)`) that the free
/// coordinates may leave unmet before the sample counts as out of reach.
pub const TWIST_TOLERANCE: f64 = 1e-6;

/// A joint within this of a limit (rad or m) counts as at it.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Coordinates the reference holds: the base's pitch and roll (indices 4, 5), level.
pub const HELD: [usize; 2] = [4, 5];

/// The coordinate reference of a tool trajectory on any robot (see the module docs).
#[derive(Debug, Clone)]
pub struct ToolTrajectory {
    model: Arc<Model>,
    data: Data,
    frame: usize,
    task: TaskTrajectory,
    path: Option<(TaskPath, f64)>,
    options: IkOptions,
    free: Vec<usize>,
    /// The solution of the first waypoint: where a run starts and the check begins.
    start: Vec<f64>,
    previous: Option<Vec<f64>>,
    jf: DMatrix<f64>,
    pinv: DMatrix<f64>,
    rhs: DVector<f64>,
}

impl ToolTrajectory {
    /// The reference of frame `frame` of `model` along `task`. Each waypoint must be
    /// reachable with the body level: its solution is the one nearest `posture` (every
    /// coordinate; the arm's home, say) moved under the waypoint, then nearest the previous
    /// waypoint's, else [`ControlError::UnreachableWaypoint`] names it with the remaining error.
    pub fn new(
        model: Arc<Model>,
        frame: usize,
        task: TaskTrajectory,
        posture: &[f64],
    ) -> Result<Self, ControlError> {
        let nv = model.nv();
        if posture.len() != nv || posture.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::InvalidConfig {
                field: "posture".into(),
                detail: format!("must be {nv} finite coordinates (robot `{}`)", model.name()),
            });
        }
        if frame >= model.frames().len() {
            return Err(ControlError::InvalidConfig {
                field: "frame".into(),
                detail: format!("robot `{}` has no frame {frame}", model.name()),
            });
        }
        let options = IkOptions {
            held: HELD.to_vec(),
            tolerance: SAMPLE_TOLERANCE,
            ..IkOptions::default()
        };
        let free: Vec<usize> = (0..nv).filter(|i| !HELD.contains(i)).collect();
        let mut data = model.data();
        let mut seed = posture.to_vec();
        seed[4] = 0.0;
        seed[5] = 0.0;
        let mut start = Vec::new();
        for (i, w) in task.waypoints().iter().enumerate() {
            let target = pose(&w.position, &w.euler_zyx);
            // The seed moved so that its frame sits at the waypoint.
            forward_kinematics(&model, &mut data, &seed);
            let at = frame_placement(&model, &data, frame).p;
            for k in 0..3 {
                seed[k] += target.p[k] - at[k];
            }
            let found = inverse_kinematics(&model, &mut data, frame, &target, &seed, &options);
            let best = &found[0];
            if !best.converged {
                return Err(ControlError::UnreachableWaypoint {
                    index: i,
                    time: w.time,
                    detail: format!(
                        "frame `{}` of robot `{}` cannot reach this pose with the body level \
                         (roll and pitch 0) within the joint limits: the nearest of {} starts \
                         leaves a pose error of {:.3e} (m and rad)",
                        model.frames()[frame].name,
                        model.name(),
                        options.extra_starts + 1,
                        best.error
                    ),
                });
            }
            seed.clone_from(&best.q);
            if i == 0 {
                start.clone_from(&best.q);
            }
        }
        Ok(Self {
            data,
            frame,
            task,
            path: None,
            options,
            free,
            start,
            previous: None,
            jf: DMatrix::zeros(6, nv - HELD.len()),
            pinv: DMatrix::zeros(nv - HELD.len(), 6),
            rhs: DVector::zeros(6),
            model,
        })
    }

    /// Appends `path` after the last waypoint (its start checked by [`path_start`]).
    pub fn with_path(mut self, path: TaskPath) -> Result<Self, ControlError> {
        let start = path_start(&self.task, &path)?;
        self.path = Some((path, start));
        Ok(self)
    }

    /// The coordinates at the first waypoint (the run's start, at rest).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The controlled frame's index.
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// When the reference stops moving (s): the path's end, or the last waypoint's time.
    pub fn end(&self) -> f64 {
        let last = self.task.waypoints().last().map_or(0.0, |w| w.time);
        self.path.as_ref().map_or(last, |(p, s)| s + p.duration())
    }

    /// Forgets the last sample (the next starts from the first waypoint's solution).
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The tool's reference at `t`: the waypoints', then the path's.
    pub fn task_at(&self, t: f64) -> TaskSample {
        tool_sample(&self.task, self.path.as_ref(), t)
    }

    /// Samples the reference from the start every `step` s (a run's control period: the same
    /// samples from the same warm starts as the run, so a reference that passes is one the
    /// run has) up to `horizon` s or the reference's end, whichever is first, then forgets
    /// them; calls `watch` with the fraction done every [`PATH_CHECK_BATCH`] samples (its
    /// `Err(why)` stops the check with [`ControlError::CheckStopped`]). A sample out of reach
    /// or near a singular configuration, the frame at or below the ground or the base below
    /// `min_altitude` (m) is [`ControlError::UnreachableWaypoint`] (between two waypoints: the
    /// first's index) or [`ControlError::UnreachablePath`] (the path's segment and its own
    /// time).
    pub fn check(
        &mut self,
        horizon: f64,
        step: f64,
        min_altitude: f64,
        watch: &mut dyn FnMut(f64) -> Result<(), String>,
    ) -> Result<(), ControlError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(ControlError::InvalidConfig {
                field: "step".into(),
                detail: format!("{step} s must be a positive finite period"),
            });
        }
        let nv = self.model.nv();
        let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        let end = self.end().min(horizon.max(0.0));
        let n = (end / step).ceil() as usize;
        self.previous = None;
        let result = (|| {
            for i in 0..=n {
                if i % PATH_CHECK_BATCH == 0
                    && i > 0
                    && let Err(why) = watch(i as f64 / n as f64)
                {
                    return Err(ControlError::CheckStopped {
                        what: "the tool trajectory's reachability check".into(),
                        why,
                    });
                }
                let t = (i as f64 * step).min(end);
                let detail = match self.sample(t, &mut q, &mut qd, &mut qdd) {
                    Err(e) => Some(e),
                    Ok(s) if s.position.z <= 0.0 => Some(format!(
                        "the frame (z = {:.4} m) goes below the ground",
                        s.position.z
                    )),
                    Ok(_) if q[2] < min_altitude => Some(format!(
                        "the base (z = {:.4} m) goes below limits.min_altitude {min_altitude} m",
                        q[2]
                    )),
                    Ok(_) => None,
                };
                if let Some(detail) = detail {
                    return Err(self.locate(t, detail));
                }
            }
            Ok(())
        })();
        self.previous = None;
        result
    }

    /// The error of a failed sample at `t`, named by the waypoint segment or path segment.
    fn locate(&self, t: f64, detail: String) -> ControlError {
        if let Some((path, start)) = &self.path
            && t > *start
        {
            let tau = t - start;
            let mut segment = 0;
            while path.segment_start(segment + 1).is_some_and(|s| s <= tau) {
                segment += 1;
            }
            return ControlError::UnreachablePath {
                time: tau,
                segment,
                detail,
            };
        }
        let w = self.task.waypoints();
        let index = w.iter().rposition(|w| w.time <= t).unwrap_or(0);
        ControlError::UnreachableWaypoint {
            index,
            time: w[index].time,
            detail: format!("on the way from it, at t = {t:.3} s: {detail}"),
        }
    }

    /// The reference at `t` into `q`, `qd`, `qdd` (dim nv), and the tool's sample it came
    /// from; the error says why there is none.
    pub fn sample(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<TaskSample, String> {
        let s = self.task_at(t);
        let target = Transform {
            r: s.rotation,
            p: s.position,
        };
        let from = self.previous.as_deref().unwrap_or(&self.start);
        let (solution, error) = refine(
            &self.model,
            &mut self.data,
            self.frame,
            &target,
            from,
            &self.options,
        );
        if error >= SAMPLE_TOLERANCE {
            return Err(format!(
                "the pose is out of reach with the body level (pose error {error:.3e} m and rad \
                 left)"
            ));
        }
        q.copy_from_slice(&solution);
        // The rates: least norm over the free coordinates; a joint at a limit that the rates
        // would drive outward, or that is at rest there and the accelerations would, is held
        // there, and the rest solved again.
        let j = frame_jacobian(&self.model, &mut self.data, q, self.frame).clone();
        let twist = [s.velocity, s.angular_velocity];
        let acc = [s.acceleration, s.angular_acceleration];
        let at_limit = |model: &Model, i: usize, v: f64| {
            model.limits()[i].is_some_and(|l| {
                (q[i] <= l.lower + LIMIT_TOLERANCE && v < 0.0)
                    || (q[i] >= l.upper - LIMIT_TOLERANCE && v > 0.0)
            })
        };
        let mut locked: Vec<usize> = Vec::new();
        loop {
            for k in 0..6 {
                self.rhs[k] = twist[k / 3][k % 3];
            }
            let rates = self.solve_free(&j, &locked, "twist")?;
            let outward = self
                .free
                .iter()
                .enumerate()
                .find(|&(c, &i)| !locked.contains(&i) && at_limit(&self.model, i, rates[c]));
            if let Some((_, &i)) = outward {
                locked.push(i);
                continue;
            }
            qd.fill(0.0);
            for (c, &i) in self.free.iter().enumerate() {
                qd[i] = rates[c];
            }
            let (_, jd) =
                frame_jacobian_time_variation(&self.model, &mut self.data, q, qd, self.frame);
            let bias = jd * DVector::from_column_slice(qd);
            // The least-norm rates' derivative: J_f^+ (a - J_dot q_dot) and, on a redundant
            // robot, the null-space part of d(J_f^+)/dt V = N J_dot_f^T (J_f^+)^T q_dot_f.
            let jd_free = DMatrix::from_fn(6, self.free.len(), |r, c| {
                let i = self.free[c];
                if locked.contains(&i) { 0.0 } else { jd[(r, i)] }
            });
            for k in 0..6 {
                self.rhs[k] = acc[k / 3][k % 3] - bias[k];
            }
            let mut accelerations = self.apply("acceleration")?;
            let drift = jd_free.transpose() * (self.pinv.transpose() * &rates);
            let range = &self.pinv * (&self.jf * &drift);
            accelerations += drift - range;
            let resting = self.free.iter().enumerate().find(|&(c, &i)| {
                !locked.contains(&i)
                    && rates[c].abs() <= LIMIT_TOLERANCE
                    && at_limit(&self.model, i, accelerations[c])
            });
            if let Some((_, &i)) = resting {
                locked.push(i);
                continue;
            }
            qdd.fill(0.0);
            for (c, &i) in self.free.iter().enumerate() {
                qdd[i] = accelerations[c];
            }
            break;
        }
        match &mut self.previous {
            Some(p) => p.copy_from_slice(q),
            None => self.previous = Some(q.to_vec()),
        }
        Ok(s)
    }
}

impl ToolTrajectory {
    /// `J_f^+ b` (`b` in `self.rhs`) over the free columns of `j` less the `locked`
    /// coordinates' (their entries 0), by the SVD; refused where they leave part of `b` unmet.
    fn solve_free(
        &mut self,
        j: &DMatrix<f64>,
        locked: &[usize],
        what: &str,
    ) -> Result<DVector<f64>, String> {
        for (c, &i) in self.free.iter().enumerate() {
            if locked.contains(&i) {
                self.jf.column_mut(c).fill(0.0);
            } else {
                self.jf.set_column(c, &j.column(i));
            }
        }
        let svd = self.jf.clone().svd(true, true);
        let largest = svd.singular_values.max();
        let eps = RANK_TOLERANCE * largest;
        if let Some(s) = svd
            .singular_values
            .iter()
            .find(|&&s| s > eps && s < MIN_CONDITION * largest)
        {
            return Err(format!(
                "near a singular configuration: a singular value of the frame Jacobian's free \
                 columns is {:.2e} of the largest (below {MIN_CONDITION:e}), the {what} would \
                 need rates without bound",
                s / largest
            ));
        }
        self.pinv = svd
            .pseudo_inverse(eps)
            .map_err(|e| format!("the {what}'s solve failed: {e}"))?;
        self.apply(what)
    }

    /// `J_f^+ b` (`b` in `self.rhs`) by the last pseudo-inverse, refused where it leaves part
    /// of `b` unmet.
    fn apply(&self, what: &str) -> Result<DVector<f64>, String> {
        let b = &self.rhs;
        let x = &self.pinv * b;
        let miss = (&self.jf * &x - b).norm() / (1.0 + b.norm());
        if miss > TWIST_TOLERANCE {
            return Err(format!(
                "the free coordinates cannot give the frame's {what} (|J_f x - b| / (1 + |b|) \
                 = {miss:.3e}): it turns about an axis no joint reaches with the body level, or a \
                 joint at its limit would have to leave it"
            ));
        }
        Ok(x)
    }
}

/// The world pose of a position and ZYX Euler angles `[psi, theta, phi]`.
fn pose(position: &[f64; 3], euler: &[f64; 3]) -> Transform {
    Transform {
        r: uam_model::math::rotation_zyx(euler[0], euler[1], euler[2]),
        p: (*position).into(),
    }
}

impl AerialReferenceSource for ToolTrajectory {
    fn sample_into(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), ReferenceError> {
        self.sample(t, q, qd, qdd)
            .map(|_| ())
            .map_err(|detail| ReferenceError {
                time: t,
                source: Box::new(ControlError::SingularTrajectory { time: t, detail }),
            })
    }
}
