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
//! naming the time: [`ToolTrajectory::new`] checks every waypoint (several starts, the
//! solution nearest the posture placed under it) and [`ToolTrajectory::check`] the whole
//! reference every [`PATH_CHECK_STEP`] s before a run, naming the waypoint's segment or the
//! path's segment where it fails.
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
use crate::trajectory::{
    PATH_CHECK_BATCH, PATH_CHECK_STEP, TaskSample, TaskTrajectory, path_start,
};

/// Singular values of `J_f` below this fraction of the largest count as zero.
pub const RANK_TOLERANCE: f64 = 1e-9;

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
        match &self.path {
            Some((path, start)) if t > *start => path.sample(t - start),
            _ => self.task.sample(t),
        }
    }

    /// Samples the reference from the start every [`PATH_CHECK_STEP`] s up to `horizon` s (or
    /// the reference's end, whichever is first), as a run would, then forgets them; calls
    /// `watch` with the fraction done every [`PATH_CHECK_BATCH`] samples (its `Err(why)`
    /// stops the check with [`ControlError::CheckStopped`]). A sample out of reach, or the
    /// frame or the base at or below the ground, is [`ControlError::UnreachableWaypoint`]
    /// (between two waypoints: the first's index) or [`ControlError::UnreachablePath`]
    /// (the path's segment and its own time).
    pub fn check(
        &mut self,
        horizon: f64,
        watch: &mut dyn FnMut(f64) -> Result<(), String>,
    ) -> Result<(), ControlError> {
        let nv = self.model.nv();
        let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
        let end = self.end().min(horizon.max(0.0));
        let n = (end / PATH_CHECK_STEP).ceil() as usize;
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
                let t = (i as f64 * PATH_CHECK_STEP).min(end);
                let detail = match self.sample(t, &mut q, &mut qd, &mut qdd) {
                    Err(e) => Some(e),
                    Ok(s) if s.position.z <= 0.0 || q[2] <= 0.0 => Some(format!(
                        "the frame (z = {:.4} m) or the base (z = {:.4} m) goes below the ground",
                        s.position.z, q[2]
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
            detail: format!("on the way from it, at t = {t} s: {detail}"),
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
        // The rates: least norm over the free coordinates; a joint at a limit that they would
        // drive outward is held there, and the rest solved again.
        let j = frame_jacobian(&self.model, &mut self.data, q, self.frame).clone();
        let twist = [s.velocity, s.angular_velocity];
        for k in 0..6 {
            self.rhs[k] = twist[k / 3][k % 3];
        }
        let mut locked: Vec<usize> = Vec::new();
        let rates = loop {
            let x = self.solve_free(&j, &locked, "twist")?;
            let outward = self.free.iter().enumerate().find(|&(c, &i)| {
                !locked.contains(&i)
                    && self.model.limits()[i].is_some_and(|l| {
                        (q[i] <= l.lower + LIMIT_TOLERANCE && x[c] < 0.0)
                            || (q[i] >= l.upper - LIMIT_TOLERANCE && x[c] > 0.0)
                    })
            });
            match outward {
                Some((_, &i)) => locked.push(i),
                None => break x,
            }
        };
        qd.fill(0.0);
        for (c, &i) in self.free.iter().enumerate() {
            qd[i] = rates[c];
        }
        let (_, jd) = frame_jacobian_time_variation(&self.model, &mut self.data, q, qd, self.frame);
        let bias = jd * DVector::from_column_slice(qd);
        let acc = [s.acceleration, s.angular_acceleration];
        for k in 0..6 {
            self.rhs[k] = acc[k / 3][k % 3] - bias[k];
        }
        // The least-norm rates' derivative: J_f^+ (a - J_dot q_dot) and, on a redundant robot,
        // the null-space part of d(J_f^+)/dt V = N J_dot_f^T (J_f^+)^T q_dot_f.
        let jd_free = DMatrix::from_fn(6, self.free.len(), |r, c| {
            let i = self.free[c];
            if locked.contains(&i) { 0.0 } else { jd[(r, i)] }
        });
        let mut accelerations = self.apply("acceleration")?;
        let drift = jd_free.transpose() * (self.pinv.transpose() * &rates);
        let range = &self.pinv * (&self.jf * &drift);
        accelerations += drift - range;
        qdd.fill(0.0);
        for (c, &i) in self.free.iter().enumerate() {
            qdd[i] = accelerations[c];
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
        let eps = RANK_TOLERANCE * svd.singular_values.max();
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
