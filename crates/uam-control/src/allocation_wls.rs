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
//! Every buffer is sized at construction; [`WlsAllocator::allocate`] allocates nothing.

use nalgebra::Vector6;
use uam_model::box_lsq::{BoxLsq, Outcome, Problem, RANK_TOLERANCE};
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
    /// Running rotors (limits not pinned) at a limit.
    pub rotors_at_limit: usize,
    /// Whether every stage's active set converged (false: the iteration cap stopped one; the
    /// thrusts are within limits all the same).
    pub converged: bool,
    /// Active-set iterations of every stage together.
    pub iterations: usize,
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
    a: Vec<f64>,
    b: Vec<f64>,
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
            a: vec![0.0; 6 * n],
            b: vec![0.0; 6],
            c: vec![0.0; 6 * n],
            eye,
            zeros: vec![0.0; n],
            basis: vec![0.0; 6 * n],
            scratch: vec![0.0; n],
            lost: [false; 6],
        };
        a.update_lost();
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
    /// then [`Self::thrusts`].
    pub fn allocate(&mut self, v: &Vector6<f64>) -> WlsReport {
        let n = self.n;
        let mut want = [0.0; 6];
        let mut unmet = [false; 6];
        for k in 0..6 {
            if v[k].is_finite() {
                want[k] = v[k];
            } else {
                unmet[k] = true;
            }
        }
        // Start mid-range: an interior point keeps the first stages off degenerate vertices.
        for j in 0..n {
            self.f[j] = 0.5 * (self.lo[j] + self.hi[j]);
        }
        let mut converged = true;
        let mut iterations = 0;
        let mut held = 0;
        for s in 0..self.stage_count {
            let (start, end) = self.stages[s];
            for (row, &k) in self.order[start..end].iter().enumerate() {
                let w = self.weights[k];
                for j in 0..n {
                    self.a[row * n + j] = w * self.e[k * n + j];
                }
                self.b[row] = w * want[k];
            }
            let rows = end - start;
            let out = self.solver.solve(
                &Problem {
                    a: &self.a[..rows * n],
                    b: &self.b[..rows],
                    c: &self.c[..held * n],
                    lo: &self.lo,
                    hi: &self.hi,
                },
                &mut self.f,
            );
            converged &= out.converged;
            iterations += out.iterations;
            for &k in &self.order[start..end] {
                self.c[held * n..(held + 1) * n].copy_from_slice(&self.e[k * n..(k + 1) * n]);
                held += 1;
            }
        }
        let out: Outcome = self.solver.solve(
            &Problem {
                a: &self.eye,
                b: &self.zeros,
                c: &self.c[..held * n],
                lo: &self.lo,
                hi: &self.hi,
            },
            &mut self.f,
        );
        converged &= out.converged;
        iterations += out.iterations;
        let mut achieved = Vector6::zeros();
        for k in 0..6 {
            achieved[k] = (0..n).map(|j| self.e[k * n + j] * self.f[j]).sum::<f64>();
            unmet[k] |= (achieved[k] - want[k]).abs() > 1e-9 * (1.0 + want[k].abs());
        }
        let rotors_at_limit = (0..n)
            .filter(|&j| {
                self.hi[j] > self.lo[j] && (self.f[j] <= self.lo[j] || self.f[j] >= self.hi[j])
            })
            .count();
        WlsReport {
            achieved,
            unmet,
            lost: self.lost,
            rotors_at_limit,
            converged,
            iterations,
        }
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
