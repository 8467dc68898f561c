//! Allocation with limits for any rotor layout (issue 29, item 4): box-constrained weighted
//! least squares on the effectiveness matrix of a [`RotorSet`], solved in priority stages by
//! an active-set method ([`uam_model::box_lsq`]).
//!
//! The wrench `v = [f_x, f_y, f_z, tau_x, tau_y, tau_z]` (N, N m; base frame, about the base
//! origin) is served stage by stage, lowest [`WlsConfig::priority`] first; by default roll and
//! pitch torque, then force (thrust), then yaw torque, as PX4's desaturation. Stage `k`
//! minimises `sum_i (w_i (E_i f - v_i))^2` over its axes `i`, the thrusts `f` within their
//! limits, while holding every axis of the stages before it at what they achieved; a last stage
//! picks the smallest thrusts `|f|` that keep every axis. The thrusts never leave their
//! limits (the active set keeps every iterate inside them), an axis left short is reported
//! ([`WlsReport::unmet`]), and an axis that the running rotors cannot move without disturbing
//! a higher-priority one is reported lost ([`WlsReport::lost`]) and simply not served: the
//! least-squares steps are minimum-norm solutions through an SVD with a rank tolerance, never
//! the inverse of a singular matrix, so a stopped rotor (limits `[0, 0]`,
//! [`WlsAllocator::stop_rotor`]) degrades the allocation instead of blowing it up (PX4 #23606,
//! #28589). With four rotors within limits the result is the exact inverse of the paper's
//! allocation ([`crate::allocation`]).
//!
//! Most periods need no active set: where no limit binds, each stage's answer is its first
//! least-squares step, linear in the request, so the steps are factorised once
//! ([`uam_model::box_lsq::InteriorStep`], at construction and on every change of limits) and
//! applied as a few products per stage. Chained, they give the prioritised solution without
//! limits, which is the solution with them wherever it leaves every running rotor strictly
//! inside its limits (then [`WlsReport::interior`]); only otherwise does the active set solve
//! the stages from mid-range ([`WlsAllocator::allocate_by_active_set`]).
//!
//! Periods at a limit mostly come in stretches, and along one each stage's working set (the
//! rotors it holds at a limit, and which) rarely changes: each stage's last working set is
//! kept, factorised ([`uam_model::box_lsq::WorkingSet`]), and tried first, its solution taken
//! only where it passes the stage's optimality conditions (within limits, the higher stages'
//! axes held, the multipliers' signs: [`WlsReport::warm`] where every stage passes); the active
//! set solves the stages from the first that fails, from where the stages before it ended.
//! Every stage's minimiser achieves the same axes, and the last stage's (smallest thrusts) is
//! unique, so the paths give the same thrusts to rounding (`tests/allocation_interior.rs`:
//! 1e-12 N over 180,000 random wrenches and 180,000 steps of random walks at the limits).
//!
//! Every buffer is sized at construction; [`WlsAllocator::allocate`] allocates nothing.

use nalgebra::Vector6;
use uam_model::box_lsq::{BoxLsq, InteriorStep, Problem, RANK_TOLERANCE, WorkingSet};
use uam_model::rotor_set::{RotorSet, WRENCH_AXES};

use crate::error::ControlError;

/// The default priorities, in the wrench's order (force x, y, z, torque x, y, z): roll and
/// pitch torque first (0), then force (1), then yaw torque (2).
pub const DEFAULT_PRIORITY: [u8; 6] = [1, 1, 1, 0, 0, 2];

/// Settings of a [`WlsAllocator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WlsConfig {
    /// Priority of each wrench axis (lower first; axes of equal priority are one stage).
    pub priority: [u8; 6],
    /// Weight of each axis within its stage (> 0; per N for forces, per N m for torques).
    pub weights: [f64; 6],
}

impl Default for WlsConfig {
    fn default() -> Self {
        Self {
            priority: DEFAULT_PRIORITY,
            weights: [1.0; 6],
        }
    }
}

impl WlsConfig {
    /// Every weight finite and positive.
    pub fn check(&self) -> Result<(), ControlError> {
        for (k, w) in self.weights.iter().enumerate() {
            if !(w.is_finite() && *w > 0.0) {
                return Err(ControlError::InvalidConfig {
                    field: format!("allocation.weights[{k}]"),
                    detail: format!("{w} must be a positive finite weight ({})", WRENCH_AXES[k]),
                });
            }
        }
        Ok(())
    }
}

/// What one allocation did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WlsReport {
    /// The wrench the thrusts give (N, N m; base frame, about the base origin).
    pub achieved: Vector6<f64>,
    /// Axes whose request was not met (within `1e-9 (1 + |v_i|)`): saturated or lost; a
    /// request that is not a finite number counts as 0 and as unmet.
    pub unmet: [bool; 6],
    /// Axes the running rotors cannot move without disturbing a higher-priority axis
    /// ([`WlsAllocator::lost`]).
    pub lost: [bool; 6],
    /// Running rotors (limits not pinned) at a limit, to rounding (within `1e-12 (1 + hi)` N:
    /// the paths to a thrust on a limit may leave it a few ulps off it).
    pub rotors_at_limit: usize,
    /// Whether every stage's active set converged (false: the iteration cap stopped one; the
    /// thrusts are within limits all the same).
    pub converged: bool,
    /// Active-set iterations of every stage together (0 when [`Self::interior`] or
    /// [`Self::warm`]: none ran; where a warm stage failed its checks, those of the stages
    /// solved by the active set after it).
    pub iterations: usize,
    /// Whether the precomputed interior solution served ([`WlsAllocator::allocate`]): the
    /// prioritised solution without limits left every running rotor strictly inside them, so
    /// no active set ran.
    pub interior: bool,
    /// Whether the working sets of an earlier allocation served every stage (each stage's
    /// solution with the rotors it held at a limit then, factorised then, passed the
    /// optimality conditions of its problem now: [`WorkingSet`]), so no active set ran.
    pub warm: bool,
}

impl WlsReport {
    /// Whether any axis was left short.
    pub fn saturated(&self) -> bool {
        self.unmet.iter().any(|&u| u)
    }
}

/// The allocator: the effectiveness matrix, the rotors' current limits, the priority stages
/// and a preallocated workspace.
#[derive(Debug, Clone)]
pub struct WlsAllocator {
    n: usize,
    /// Effectiveness, row-major 6 x n.
    e: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    weights: [f64; 6],
    /// Axes by priority, and the stages as `[start, end)` ranges into it.
    order: [usize; 6],
    stages: [(usize, usize); 6],
    stage_count: usize,
    solver: BoxLsq,
    /// Every stage's interior solve, the last (smallest thrusts) after them, factorised at
    /// construction and on every change of limits.
    interior: Vec<InteriorStep>,
    /// Every stage's working set (the last stage's after them) from the last active-set solve
    /// that converged, factorised; cleared on every change of limits.
    warm: Vec<WorkingSet>,
    /// The weighted rows `w_k E_k` in priority order (6 x n): stage `s`'s `A` is its rows.
    a: Vec<f64>,
    b: Vec<f64>,
    /// The rows `E_k` in priority order (6 x n): stage `s` holds the rows of the stages
    /// before it.
    c: Vec<f64>,
    eye: Vec<f64>,
    zeros: Vec<f64>,
    basis: Vec<f64>,
    scratch: Vec<f64>,
    f: Vec<f64>,
    lost: [bool; 6],
}

impl WlsAllocator {
    /// An allocator for `rotors` with their own thrust limits.
    pub fn new(rotors: &RotorSet, config: &WlsConfig) -> Result<Self, ControlError> {
        config.check()?;
        let n = rotors.len();
        let em = rotors.effectiveness();
        let mut e = vec![0.0; 6 * n];
        for k in 0..6 {
            for j in 0..n {
                e[k * n + j] = em[(k, j)];
            }
        }
        let mut order = [0, 1, 2, 3, 4, 5];
        order.sort_by_key(|&k| (config.priority[k], k));
        let mut stages = [(0, 0); 6];
        let mut stage_count = 0;
        let mut start = 0;
        for i in 1..=6 {
            if i == 6 || config.priority[order[i]] != config.priority[order[start]] {
                stages[stage_count] = (start, i);
                stage_count += 1;
                start = i;
            }
        }
        let mut eye = vec![0.0; n * n];
        for j in 0..n {
            eye[j * n + j] = 1.0;
        }
        let lo: Vec<f64> = rotors.thrust_min().collect();
        let mut aw = vec![0.0; 6 * n];
        let mut c = vec![0.0; 6 * n];
        for (row, &k) in order.iter().enumerate() {
            for j in 0..n {
                aw[row * n + j] = config.weights[k] * e[k * n + j];
                c[row * n + j] = e[k * n + j];
            }
        }
        let mut a = Self {
            n,
            e,
            hi: rotors.thrust_max().collect(),
            f: lo.clone(),
            lo,
            weights: config.weights,
            order,
            stages,
            stage_count,
            solver: BoxLsq::new(n, 6.max(n)),
            interior: (0..=stage_count)
                .map(|_| InteriorStep::new(n, 6.max(n)))
                .collect(),
            warm: (0..=stage_count)
                .map(|_| WorkingSet::new(n, 6.max(n)))
                .collect(),
            a: aw,
            b: vec![0.0; 6],
            c,
            eye,
            zeros: vec![0.0; n],
            basis: vec![0.0; 6 * n],
            scratch: vec![0.0; n],
            lost: [false; 6],
        };
        a.update_lost();
        a.factor_interior();
        Ok(a)
    }

    /// Rotors.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no rotors (never: a [`RotorSet`] has at least one).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Sets rotor `rotor`'s thrust limits (N, `0 <= lo <= hi`, finite; `lo == hi` pins it,
    /// `[0, 0]` is a stopped rotor) and updates the lost axes; allocates nothing unless it
    /// refuses them.
    pub fn set_limits(&mut self, rotor: usize, lo: f64, hi: f64) -> Result<(), ControlError> {
        if rotor >= self.n {
            return Err(ControlError::InvalidConfig {
                field: "allocation.rotor".into(),
                detail: format!(
                    "rotor index {rotor} is out of range (the set has {})",
                    self.n
                ),
            });
        }
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi >= lo) {
            return Err(ControlError::InvalidConfig {
                field: format!("allocation.limits[{rotor}]"),
                detail: format!("[{lo}, {hi}] must satisfy 0 <= lo <= hi, both finite (N)"),
            });
        }
        self.lo[rotor] = lo;
        self.hi[rotor] = hi;
        self.update_lost();
        self.factor_interior();
        for w in &mut self.warm {
            w.clear();
        }
        Ok(())
    }

    /// Stops rotor `rotor`: its limits become `[0, 0]` ([`Self::set_limits`]).
    pub fn stop_rotor(&mut self, rotor: usize) -> Result<(), ControlError> {
        self.set_limits(rotor, 0.0, 0.0)
    }

    /// Rotor `j`'s current limits (N).
    ///
    /// # Panics
    /// If `j` is not a rotor index.
    pub fn limits(&self, j: usize) -> (f64, f64) {
        (self.lo[j], self.hi[j])
    }

    /// Axes the running rotors (limits not pinned) cannot move without moving an axis of a
    /// higher-priority stage (the row, on the running rotors, lies within the span of the
    /// higher stages' rows, to [`RANK_TOLERANCE`] of the matrix's norm), or cannot move at all.
    pub fn lost(&self) -> [bool; 6] {
        self.lost
    }

    /// The thrusts of the last allocation (N, one per rotor).
    pub fn thrusts(&self) -> &[f64] {
        &self.f
    }

    /// Allocates the wrench `v` (N, N m; base frame, about the base origin); the thrusts are
    /// then [`Self::thrusts`]. Where the prioritised solution without limits leaves every
    /// running rotor strictly inside its limits it is the answer: each stage's precomputed
    /// interior step ([`InteriorStep`], a few products a stage; [`WlsReport::interior`]).
    /// Otherwise each stage first tries the working set (the rotors held at a limit) that the
    /// last active-set solve ended it with, factorised then ([`WorkingSet`], a few products a
    /// stage and a check of the optimality conditions; [`WlsReport::warm`] where every stage
    /// passes), and the active set solves the stages from the first that fails, recording
    /// their working sets for the next call. The thrusts are those of
    /// [`Self::allocate_by_active_set`] to rounding whatever the path and whatever came before.
    pub fn allocate(&mut self, v: &Vector6<f64>) -> WlsReport {
        let (want, unmet) = requested(v);
        self.start_mid_range();
        if self.solve_interior(&want) {
            return self.report(&want, unmet, true, 0, true, false);
        }
        self.start_mid_range();
        let mut from = 0;
        while from <= self.stage_count && self.warm[from].is_ready() && self.solve_warm(from, &want)
        {
            from += 1;
        }
        if from > self.stage_count {
            return self.report(&want, unmet, true, 0, false, true);
        }
        let (converged, iterations) = self.solve_active_set(from, &want, true);
        self.report(&want, unmet, converged, iterations, false, false)
    }

    /// Allocates `v` as [`Self::allocate`] does, by the active set in every stage from
    /// mid-range whatever the thrusts (neither the interior steps nor the working sets of
    /// earlier calls, which it leaves as they are): the reference that both are checked
    /// against.
    pub fn allocate_by_active_set(&mut self, v: &Vector6<f64>) -> WlsReport {
        let (want, unmet) = requested(v);
        self.start_mid_range();
        let (converged, iterations) = self.solve_active_set(0, &want, false);
        self.report(&want, unmet, converged, iterations, false, false)
    }

    /// Start mid-range: an interior point keeps the first stages off degenerate vertices.
    fn start_mid_range(&mut self) {
        for j in 0..self.n {
            self.f[j] = 0.5 * (self.lo[j] + self.hi[j]);
        }
    }

    /// Stage `s`'s right-hand side `w_k v_k` in `b`; its rows `[start, end)` of the priority
    /// order.
    fn stage_rhs(&mut self, s: usize, want: &[f64; 6]) -> (usize, usize) {
        let (start, end) = self.stages[s];
        for (row, &k) in self.order[start..end].iter().enumerate() {
            self.b[row] = self.weights[k] * want[k];
        }
        (start, end)
    }

    /// Every stage and the last by their interior steps from mid-range
    /// ([`InteriorStep`]): the prioritised solution without limits, which is the solution
    /// with them where it leaves every running rotor strictly inside its limits; false where
    /// it does not (the thrusts then to be solved again).
    fn solve_interior(&mut self, want: &[f64; 6]) -> bool {
        let n = self.n;
        for s in 0..self.stage_count {
            let (start, end) = self.stage_rhs(s, want);
            self.interior[s].apply(
                &self.a[start * n..end * n],
                &self.b[..end - start],
                &mut self.f,
            );
        }
        self.interior[self.stage_count].apply(&self.eye, &self.zeros, &mut self.f);
        (0..n).all(|j| {
            let (lo, hi, f) = (self.lo[j], self.hi[j], self.f[j]);
            if lo >= hi { f == lo } else { lo < f && f < hi }
        })
    }

    /// Stage `s`'s problem (the last, `s == stage_count`: the smallest thrusts holding every
    /// axis) with the right-hand side now in `b`.
    fn problem(&self, s: usize) -> Problem<'_> {
        let n = self.n;
        if s == self.stage_count {
            return Problem {
                a: &self.eye,
                b: &self.zeros,
                c: &self.c,
                lo: &self.lo,
                hi: &self.hi,
            };
        }
        let (start, end) = self.stages[s];
        Problem {
            a: &self.a[start * n..end * n],
            b: &self.b[..end - start],
            c: &self.c[..start * n],
            lo: &self.lo,
            hi: &self.hi,
        }
    }

    /// Stage `s` (or the last) by its recorded working set from the current thrusts: whether
    /// it passed its checks (the thrusts then its solution; otherwise untouched).
    fn solve_warm(&mut self, s: usize, want: &[f64; 6]) -> bool {
        if s < self.stage_count {
            self.stage_rhs(s, want);
        }
        let mut warm = std::mem::replace(&mut self.warm[s], WorkingSet::new(0, 0));
        let mut f = std::mem::take(&mut self.f);
        let ok = warm.solve(&self.problem(s), &mut f);
        self.f = f;
        self.warm[s] = warm;
        ok
    }

    /// Every stage from `from` and the last by the active set from the current thrusts:
    /// (converged, iterations). With `record`, each stage's working set is kept for the next
    /// call ([`Self::solve_warm`]), factorised where it changed, forgotten where the stage did
    /// not converge.
    fn solve_active_set(&mut self, from: usize, want: &[f64; 6], record: bool) -> (bool, usize) {
        let mut converged = true;
        let mut iterations = 0;
        let mut f = std::mem::take(&mut self.f);
        let mut solver = std::mem::replace(&mut self.solver, BoxLsq::new(0, 0));
        let mut warm = std::mem::take(&mut self.warm);
        for s in from..=self.stage_count {
            if s < self.stage_count {
                self.stage_rhs(s, want);
            }
            let problem = self.problem(s);
            let out = solver.solve(&problem, &mut f);
            converged &= out.converged;
            iterations += out.iterations;
            if record {
                if !out.converged {
                    warm[s].clear();
                } else if !warm[s].holds(&problem, &f, solver.fixed()) {
                    warm[s].factor_after_solve(&mut solver, &problem, &f);
                }
            }
        }
        self.f = f;
        self.solver = solver;
        self.warm = warm;
        (converged, iterations)
    }

    /// The report of the thrusts now in `f`.
    fn report(
        &self,
        want: &[f64; 6],
        mut unmet: [bool; 6],
        converged: bool,
        iterations: usize,
        interior: bool,
        warm: bool,
    ) -> WlsReport {
        let n = self.n;
        let mut achieved = Vector6::zeros();
        for k in 0..6 {
            achieved[k] = (0..n).map(|j| self.e[k * n + j] * self.f[j]).sum::<f64>();
            unmet[k] |= (achieved[k] - want[k]).abs() > 1e-9 * (1.0 + want[k].abs());
        }
        let rotors_at_limit = (0..n)
            .filter(|&j| {
                let (lo, hi, f) = (self.lo[j], self.hi[j], self.f[j]);
                let tol = 1e-12 * (1.0 + hi);
                hi > lo && (f <= lo + tol || f >= hi - tol)
            })
            .count();
        WlsReport {
            achieved,
            unmet,
            lost: self.lost,
            rotors_at_limit,
            converged,
            iterations,
            interior,
            warm,
        }
    }

    /// Factorises every stage's interior solve for the current limits (allocates nothing).
    fn factor_interior(&mut self) {
        let n = self.n;
        for s in 0..self.stage_count {
            let (start, end) = self.stages[s];
            self.interior[s].factor(
                &mut self.solver,
                &Problem {
                    a: &self.a[start * n..end * n],
                    b: &self.b[..end - start],
                    c: &self.c[..start * n],
                    lo: &self.lo,
                    hi: &self.hi,
                },
            );
        }
        self.interior[self.stage_count].factor(
            &mut self.solver,
            &Problem {
                a: &self.eye,
                b: &self.zeros,
                c: &self.c,
                lo: &self.lo,
                hi: &self.hi,
            },
        );
    }

    /// Recomputes [`Self::lost`] by Gram-Schmidt (each projection twice, for accuracy) on the
    /// running rotors' columns, stage by stage.
    fn update_lost(&mut self) {
        let n = self.n;
        let tol = RANK_TOLERANCE * self.e.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut m = 0;
        for s in 0..self.stage_count {
            let (start, end) = self.stages[s];
            let m_prev = m;
            for pass in 0..2 {
                // Pass 0: each axis against the earlier stages; pass 1: the stage's rows join
                // the basis.
                for idx in start..end {
                    let k = self.order[idx];
                    for j in 0..n {
                        self.scratch[j] = if self.hi[j] > self.lo[j] {
                            self.e[k * n + j]
                        } else {
                            0.0
                        };
                    }
                    let against = if pass == 0 { m_prev } else { m };
                    for _ in 0..2 {
                        for q in 0..against {
                            let row = &self.basis[q * n..(q + 1) * n];
                            let dot: f64 = row.iter().zip(&self.scratch).map(|(x, y)| x * y).sum();
                            for (y, x) in self.scratch.iter_mut().zip(row) {
                                *y -= dot * x;
                            }
                        }
                    }
                    let norm = self.scratch.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if pass == 0 {
                        self.lost[k] = norm <= tol;
                    } else if norm > tol {
                        for j in 0..n {
                            self.basis[m * n + j] = self.scratch[j] / norm;
                        }
                        m += 1;
                    }
                }
            }
        }
    }
}

/// The request's finite values (a non-finite one counts as 0) and which were not finite.
fn requested(v: &Vector6<f64>) -> ([f64; 6], [bool; 6]) {
    let mut want = [0.0; 6];
    let mut unmet = [false; 6];
    for k in 0..6 {
        if v[k].is_finite() {
            want[k] = v[k];
        } else {
            unmet[k] = true;
        }
    }
    (want, unmet)
}
