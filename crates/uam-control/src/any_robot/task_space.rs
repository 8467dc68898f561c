//! The task-space outer law of [`super::AnyRobotController`] (`AnyRobotConfig::outer =
//! OuterLaw::Task`): DOb-Task for any robot. Resolved-acceleration control of one frame's pose
//! (the tool's) through the whole robot's frame Jacobian at the measured state (the
//! paper's law, [`crate::task_space`], on the generic multibody model instead of the paper's
//! 6x8 closed form; docs/control.md, "DOb-Task for any robot").
//!
//! The frame's reference is the forward (differential) kinematics of the coordinate
//! reference `(q_r, q_dot_r, q_ddot_r)`: `(p_r, R_r)` its placement at `q_r`, `V_r = J(q_r)
//! q_dot_r`, `A_r = J(q_r) q_ddot_r + J_dot(q_r, q_dot_r) q_dot_r`. At the measured `q`,
//! `q_dot` (the body's actual roll and pitch included):
//!
//! ```text
//! e     = [p_r - p;  Log(R_r R^T)]                          (m; rad, world frame)
//! a*    = A_r + K_d (V_r - J q_dot) + K_p e                 (m/s^2; rad/s^2)
//! J_f y = a* - J_dot q_dot                                  (6 x n_f, damped least squares)
//! q_dd  = y + (I - J_f^+ J_f) z,   z = q_dd_r + K_p,q e_q + K_d,q e_dot_q   (the posture)
//! ```
//!
//! `J_f` is `J`'s columns of the **free** coordinates: every coordinate of a fully actuated
//! robot ([`super::OuterLoop::Wrench`]); all but the base's pitch and roll of an
//! under-actuated one ([`super::OuterLoop::Cascade`]), whose tilt follows from the cascade, a
//! measured disturbance: its angles enter through `J` and `e`, its rates through
//! `J_dot q_dot`, its acceleration is not fed forward (as the paper's DOb-Task). `y` is the
//! damped least-squares solution (Nakamura and Hanafusa 1986, Wampler 1986) of least weighted
//! norm (`sum_i w_i q_dd_i^2`, `w` 1 on the base, [`TaskOptions::joint_weight`] on the
//! joints), `y = W^-1 J_f^T (J_f W^-1 J_f^T + lambda^2 I)^-1 b`, through the
//! eigen-decomposition of the 6x6 `J_f W^-1 J_f^T`, so a rank-deficient task (the plain
//! hexarm cannot turn its tool about the body's x axis: rank 5) or a singular configuration
//! cannot blow up. The posture `z` is the joint-space PD toward the reference's coordinates
//! (the arm's home in [`super::AnyRobotController::hover_reference`]) with the controller's
//! own gains, projected into the null space of the task (Liegeois 1977) by the exact
//! projector `N = I - W^-1 J_n^T (J_n W^-1 J_n^T)^+ J_n` (the eigenvalues below
//! [`RANK_TOLERANCE`] of the largest dropped), so it does not move the frame: `J N z = 0`.
//!
//! **Under-actuated robots.** Two things keep the cascade stable (measured in
//! docs/control.md; without them the plain hexarm diverges at any gain tried):
//!
//! - `J_n` is `J_f` less the base's x and y (their `z` is 0): those move only as fast as the
//!   body tilts, so a null-space motion that swings the arm while the base translates to
//!   compensate cannot be realized; the posture lives in the null space of the other free
//!   coordinates (none is left on the plain hexarm, whose yaw's lever on the tool makes the
//!   five of them rank 5 at a tilted state).
//! - [`TaskOptions::level_position`] (default on): the position rows' error and rate see the
//!   frame as if the body were level (`FK` at `q` with roll and pitch 0; the tilt rates'
//!   velocity taken out). Otherwise the tool hanging a length `L` below the body swings back
//!   when the body tilts to accelerate, `x_tool'' = g theta - L theta''`, a right-half-plane
//!   zero at `sqrt(g / L)` (4.3 rad/s for the hexarm's 0.53 m) inside the position loop;
//!   where the arm cannot counter a tilt (the hexarm's roll) nothing cancels it. The price:
//!   the tilt's swing of the tool is left to the arm's orientation rows.
//!
//! **Joint limits** ([`super::joint_limits`]): each joint's acceleration is bounded so that
//! it stays within its URDF range shrunk by a margin over a horizon; where the solution takes
//! a joint outside its bounds, the one furthest outside is fixed at the bound it crossed, its
//! contribution moved to the right-hand side, and the rest solved again (the saturation in the
//! null space of Flacco, De Luca and Khatib 2012, without its task scaling), at most once per
//! joint. The arm's motion that counters the body's tilt is part of the same solution, so it is
//! checked against the same bounds.
//!
//! The commanded accelerations of the free coordinates are the reference accelerations of the
//! DOb-PD inner loop (observer, `M_n`, allocation) in place of its joint-space PD.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Matrix6, SymmetricEigen, Vector6};
use uam_model::math::{rotation_log, wrap_angle};
use uam_model::multibody::{
    Data, Model, forward_kinematics, frame_jacobian_time_variation, frame_placement,
};

use super::controller::OuterLoop;
use super::joint_limits::LimitBox;
use crate::error::ControlError;
use uam_model::interface::AerialReference;

/// Eigenvalues of `J W^-1 J^T` below this fraction of the largest count as zero (in the
/// null-space projector and the reported rank; a singular value ratio of 1e-5).
pub const RANK_TOLERANCE: f64 = 1e-10;

/// The task-space law's options ([`super::OuterLaw::Task`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskOptions {
    /// The controlled frame's index in the model (`Model::frame_index`, e.g. `tool_frame`).
    pub frame: usize,
    /// Closed-loop bandwidth of the frame's position rows (rad/s; `K_p = w^2`, `K_d = 2 zeta w`
    /// with the controller's damping ratio).
    pub position_bandwidth: f64,
    /// Closed-loop bandwidth of the frame's orientation rows (rad/s).
    pub orientation_bandwidth: f64,
    /// Whether the null-space posture task runs (for a redundant robot; without it the
    /// redundancy is resolved by the least-norm accelerations alone).
    pub posture: bool,
    /// Damping `lambda` of the least-squares solve (in the rows' units, m/s^2 and rad/s^2).
    pub damping: f64,
    /// Under-actuated robots only: whether the position rows' error and rate leave out the
    /// body's tilt (the frame's position as if the body were level; see the module docs).
    pub level_position: bool,
    /// The weight of a joint's acceleration against a base coordinate's (1) in the weighted
    /// least norm `sum_i w_i q_dd_i^2` that resolves the redundancy: above 1 the base takes
    /// the frame's motion where it can, the joints what it cannot.
    pub joint_weight: f64,
    /// The joint-limit margin, a fraction of each joint's range kept free at each end, in
    /// [0, 0.5).
    pub limit_margin: f64,
    /// The horizon over which a joint's acceleration bound keeps it within range (s).
    pub limit_horizon: f64,
}

impl TaskOptions {
    /// The defaults for frame `frame`: position 3 rad/s (the joint law's), orientation
    /// 4 rad/s (the paper law's, whose tool orientation rows take psi's omega = 4; at 8 the
    /// hexarm's slow-circle RMS rose from 0.5 to 9-54 mm and the paper robot without
    /// `level_position` diverged; docs/control.md), the posture on, `lambda = 1e-3` (the
    /// paper law's `DAMPING`), joint weight 1, `level_position` on, a margin of 5 % of each
    /// joint's range and a horizon of 0.2 s.
    pub fn new(frame: usize) -> Self {
        Self {
            frame,
            position_bandwidth: 3.0,
            orientation_bandwidth: 4.0,
            posture: true,
            damping: 1e-3,
            level_position: true,
            joint_weight: 1.0,
            limit_margin: 0.05,
            limit_horizon: 0.2,
        }
    }

    /// Every number in range, the first bad one named (the frame is checked against the
    /// model by the controller).
    pub fn check(&self) -> Result<(), ControlError> {
        let bad = |field: &str, v: f64, detail: &str| ControlError::InvalidConfig {
            field: format!("outer.{field}"),
            detail: format!("{v} {detail}"),
        };
        for (field, v) in [
            ("position_bandwidth", self.position_bandwidth),
            ("orientation_bandwidth", self.orientation_bandwidth),
            ("limit_horizon", self.limit_horizon),
            ("joint_weight", self.joint_weight),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, v, "must be a positive finite number"));
            }
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(bad("damping", self.damping, "must be a finite number >= 0"));
        }
        if !(self.limit_margin >= 0.0 && self.limit_margin < 0.5) {
            return Err(bad(
                "limit_margin",
                self.limit_margin,
                "must lie in [0, 0.5) (a fraction of each joint's range)",
            ));
        }
        Ok(())
    }
}

/// What the last evaluation found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaskReport {
    /// The frame's pose error `e` (m, rad; world frame).
    pub error: Vector6<f64>,
    /// The rank of the free coordinates' Jacobian `J_f` (at most 6).
    pub rank: usize,
    /// How many joints were fixed at an acceleration bound.
    pub clamped: usize,
}

/// The law with its preallocated workspace (a step allocates nothing).
#[derive(Debug, Clone)]
pub struct TaskSpaceLaw {
    model: Arc<Model>,
    data: Data,
    options: TaskOptions,
    kp: Vector6<f64>,
    kd: Vector6<f64>,
    /// The posture's gains per coordinate (1/s^2, 1/s; dim nv).
    posture_kp: DVector<f64>,
    posture_kd: DVector<f64>,
    /// Whether each coordinate is a task coordinate.
    free: Vec<bool>,
    /// Whether each coordinate is left out of the null space (the cascade's base x and y,
    /// which move only as fast as the body tilts).
    slow: Vec<bool>,
    /// `w_i^-1/2` per coordinate (the weighted least norm's column scale).
    scale: DVector<f64>,
    /// Each coordinate's position limits, where it has any (joints only).
    limits: Vec<Option<LimitBox>>,
    /// `J` at the measured state (6 x nv), and its columns in the current solve.
    jacobian: DMatrix<f64>,
    active: DMatrix<f64>,
    primary: DMatrix<f64>,
    /// Whether the position rows see the frame with the body level (the cascade with
    /// `level_position`).
    level_position: bool,
    level: Vec<f64>,
    fixed: Vec<bool>,
    qdd: DVector<f64>,
    z: DVector<f64>,
    report: TaskReport,
}

impl TaskSpaceLaw {
    /// The law on `model` for the outer loop `outer`, the posture's gains `kp`, `kd` (1/s^2,
    /// 1/s per coordinate, dim nv) and the damping ratio `zeta` of the task rows; the frame
    /// index is checked against the model.
    pub fn new(
        model: &Model,
        options: &TaskOptions,
        outer: OuterLoop,
        kp: &DVector<f64>,
        kd: &DVector<f64>,
        zeta: f64,
    ) -> Result<Self, ControlError> {
        options.check()?;
        let frames = model.frames().len();
        if options.frame >= frames {
            return Err(ControlError::InvalidConfig {
                field: "outer.frame".into(),
                detail: format!(
                    "frame {} does not exist (robot `{}` has {frames} frames)",
                    options.frame,
                    model.name()
                ),
            });
        }
        let nv = model.nv();
        let free = (0..nv)
            .map(|i| !(outer == OuterLoop::Cascade && (i == 4 || i == 5)))
            .collect();
        let limits = model
            .limits()
            .iter()
            .enumerate()
            .map(|(i, l)| match l {
                Some(l) if i >= 6 => Some(LimitBox::new(l.lower, l.upper, options.limit_margin)),
                _ => None,
            })
            .collect();
        let (wp, wo) = (options.position_bandwidth, options.orientation_bandwidth);
        let joint_scale = 1.0 / options.joint_weight.sqrt();
        let scale = DVector::from_fn(nv, |i, _| if i < 6 { 1.0 } else { joint_scale });
        Ok(Self {
            model: Arc::new(model.clone()),
            data: model.data(),
            options: *options,
            kp: Vector6::new(wp * wp, wp * wp, wp * wp, wo * wo, wo * wo, wo * wo),
            kd: Vector6::new(wp, wp, wp, wo, wo, wo) * (2.0 * zeta),
            posture_kp: kp.clone(),
            posture_kd: kd.clone(),
            free,
            slow: (0..nv)
                .map(|i| outer == OuterLoop::Cascade && i < 2)
                .collect(),
            scale,
            limits,
            jacobian: DMatrix::zeros(6, nv),
            active: DMatrix::zeros(6, nv),
            primary: DMatrix::zeros(6, nv),
            level_position: outer == OuterLoop::Cascade && options.level_position,
            level: vec![0.0; nv],
            fixed: vec![false; nv],
            qdd: DVector::zeros(nv),
            z: DVector::zeros(nv),
            report: TaskReport::default(),
        })
    }

    /// Whether coordinate `i` is a task coordinate (not the cascade's roll or pitch).
    pub fn is_free(&self, i: usize) -> bool {
        self.free[i]
    }

    /// The options.
    pub fn options(&self) -> &TaskOptions {
        &self.options
    }

    /// What the last [`Self::command`] found.
    pub fn report(&self) -> &TaskReport {
        &self.report
    }

    /// The frame's task gains `(K_p, K_d)` per row `[v; omega]` (1/s^2, 1/s).
    pub fn gains(&self) -> (Vector6<f64>, Vector6<f64>) {
        (self.kp, self.kd)
    }

    /// The commanded accelerations at the measured `q`, `qd` (dim nv) toward `r`, written
    /// into `a`'s free coordinates (m/s^2, rad/s^2; the cascade's roll and pitch slots are
    /// left as they are).
    pub fn command(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &AerialReference<'_>,
        a: &mut DVector<f64>,
    ) {
        let nv = q.len();
        let frame = self.options.frame;
        let model = Arc::clone(&self.model);

        // The frame's reference: placement, twist and acceleration at the coordinate reference.
        let (v_ref, a_ref): (Vector6<f64>, Vector6<f64>) = {
            let (j, jd) = frame_jacobian_time_variation(&model, &mut self.data, r.q, r.qd, frame);
            let v = Vector6::from_fn(|row, _| (0..nv).map(|c| j[(row, c)] * r.qd[c]).sum::<f64>());
            let acc = Vector6::from_fn(|row, _| {
                (0..nv)
                    .map(|c| j[(row, c)] * r.qdd[c] + jd[(row, c)] * r.qd[c])
                    .sum::<f64>()
            });
            (v, acc)
        };
        let goal = frame_placement(&model, &self.data, frame);

        // The frame at the measured state.
        let (v, bias): (Vector6<f64>, Vector6<f64>) = {
            let (j, jd) = frame_jacobian_time_variation(&model, &mut self.data, q, qd, frame);
            self.jacobian.copy_from(j);
            let v = Vector6::from_fn(|row, _| (0..nv).map(|c| j[(row, c)] * qd[c]).sum::<f64>());
            let bias =
                Vector6::from_fn(|row, _| (0..nv).map(|c| jd[(row, c)] * qd[c]).sum::<f64>());
            (v, bias)
        };
        let now = frame_placement(&model, &self.data, frame);
        let mut v = v;
        let mut position = now.p;
        if self.level_position {
            // The position rows see the frame as if the body were level: its tilt's swing
            // of the frame is left out of their error and rate.
            self.level.copy_from_slice(q);
            self.level[4] = 0.0;
            self.level[5] = 0.0;
            forward_kinematics(&model, &mut self.data, &self.level);
            position = frame_placement(&model, &self.data, frame).p;
            for row in 0..3 {
                v[row] -= self.jacobian[(row, 4)] * qd[4] + self.jacobian[(row, 5)] * qd[5];
            }
        }

        let mut error = Vector6::<f64>::zeros();
        error.fixed_rows_mut::<3>(0).copy_from(&(goal.p - position));
        // Log of the rotation error (atan2, not nalgebra's acos of the trace: at an exact
        // start the product's trace is a hair above 3 and acos gives NaN).
        let log = rotation_log(&(goal.r * now.r.transpose()));
        error.fixed_rows_mut::<3>(3).copy_from(&log);
        let mut b = a_ref - bias;
        for k in 0..6 {
            b[k] += self.kd[k] * (v_ref[k] - v[k]) + self.kp[k] * error[k];
        }

        // The posture: the joint-space PD toward the reference's coordinates.
        for i in 0..nv {
            self.z[i] = if self.options.posture && self.free[i] && !self.slow[i] {
                let mut e = r.q[i] - q[i];
                if (3..6).contains(&i) {
                    e = wrap_angle(e);
                }
                r.qdd[i] + self.posture_kp[i] * e + self.posture_kd[i] * (r.qd[i] - qd[i])
            } else {
                0.0
            };
        }

        // Solve, fixing the joint furthest outside its bounds until none is.
        self.fixed.fill(false);
        let mut clamped = 0;
        let rank = loop {
            // The right-hand side less what the fixed joints give.
            let mut rhs = b;
            for c in 0..nv {
                if self.fixed[c] {
                    for row in 0..6 {
                        rhs[row] -= self.jacobian[(row, c)] * self.qdd[c];
                    }
                }
            }
            let rank = self.solve(&rhs);
            let mut worst: Option<(usize, f64, f64)> = None;
            for c in 0..nv {
                let Some(limit) = self.limits[c] else {
                    continue;
                };
                if !self.free[c] || self.fixed[c] {
                    continue;
                }
                let (lo, hi) = limit.acceleration_bounds(q[c], qd[c], self.options.limit_horizon);
                let x = self.qdd[c];
                let (out, bound) = if x > hi {
                    (x - hi, hi)
                } else if x < lo {
                    (lo - x, lo)
                } else {
                    continue;
                };
                if worst.is_none_or(|(_, o, _)| out > o) {
                    worst = Some((c, out, bound));
                }
            }
            match worst {
                Some((c, _, bound)) => {
                    self.fixed[c] = true;
                    // Every other solved value is recomputed; this one is held.
                    for i in 0..nv {
                        if !self.fixed[i] {
                            self.qdd[i] = 0.0;
                        }
                    }
                    self.qdd[c] = bound;
                    clamped += 1;
                }
                None => break rank,
            }
        };
        for i in 0..nv {
            if self.free[i] {
                a[i] = self.qdd[i];
            }
        }
        self.report = TaskReport {
            error,
            rank,
            clamped,
        };
    }

    /// The damped least-squares solution of `J_a y = rhs` (the free, unfixed columns) plus the
    /// posture in the null space of `J_a` less the slow columns, written into the unfixed free
    /// entries of `self.qdd`; returns the rank of `J_a`.
    fn solve(&mut self, rhs: &Vector6<f64>) -> usize {
        let nv = self.qdd.len();
        // J~ = J W^-1/2 on the free, unfixed columns (zero elsewhere), kept whole for the
        // primary solve.
        self.active.copy_from(&self.jacobian);
        for c in 0..nv {
            if !self.free[c] || self.fixed[c] {
                self.active.column_mut(c).fill(0.0);
            } else {
                self.active.column_mut(c).scale_mut(self.scale[c]);
            }
        }
        self.primary.copy_from(&self.active);
        // The null space's columns: the slow ones out.
        for c in 0..nv {
            if self.slow[c] {
                self.active.column_mut(c).fill(0.0);
            }
        }
        let lambda2 = self.options.damping * self.options.damping;
        // w = (J_p J_p^T + lambda^2 I)^-1 rhs.
        let eig = SymmetricEigen::new(gram(&self.primary));
        let top = eig.eigenvalues.max().max(0.0);
        let rank = eig
            .eigenvalues
            .iter()
            .filter(|&&l| l > RANK_TOLERANCE * top && l > 0.0)
            .count();
        let u = &eig.eigenvectors;
        let ut_rhs = u.transpose() * rhs;
        let w_coef = Vector6::from_fn(|k, _| {
            let l = eig.eigenvalues[k].max(0.0) + lambda2;
            if l > 0.0 { ut_rhs[k] / l } else { 0.0 }
        });
        let w = u * w_coef;
        // p = (J~ J~^T)^+ J z (J z = J~ W^1/2 z), the exact projector's.
        let j = &self.active;
        let eig = SymmetricEigen::new(gram(j));
        let largest = eig.eigenvalues.max().max(0.0);
        let u = &eig.eigenvectors;
        let mut jz = Vector6::zeros();
        for r in 0..6 {
            jz[r] = (0..nv).map(|c| j[(r, c)] * self.z[c] / self.scale[c]).sum();
        }
        let ut_jz = u.transpose() * jz;
        let mut p_coef = Vector6::zeros();
        for k in 0..6 {
            let l = eig.eigenvalues[k];
            if l > RANK_TOLERANCE * largest && l > 0.0 {
                p_coef[k] = ut_jz[k] / l;
            }
        }
        let p = u * p_coef;
        for c in 0..nv {
            if !self.free[c] || self.fixed[c] {
                continue;
            }
            // y = W^-1/2 J_p^T w; N z = z - W^-1/2 J~^T (J~ J~^T)^+ J z (J~ without the
            // slow columns, whose z is 0).
            let mut y = 0.0;
            let mut n = 0.0;
            for r in 0..6 {
                y += self.primary[(r, c)] * w[r];
                n += j[(r, c)] * p[r];
            }
            self.qdd[c] = self.scale[c] * (y - n) + self.z[c];
        }
        rank
    }
}

/// `J J^T` (6 x 6) of a 6 x n matrix, without allocating.
fn gram(j: &DMatrix<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    for r in 0..6 {
        for s in r..6 {
            let x: f64 = (0..j.ncols()).map(|c| j[(r, c)] * j[(s, c)]).sum();
            m[(r, s)] = x;
            m[(s, r)] = x;
        }
    }
    m
}
