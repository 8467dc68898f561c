//! Box-constrained least squares by a primal active-set method: minimise `||A u - b||^2` over
//! `lo <= u <= hi` while holding `C u` at its value at the start (the equality constraints of
//! a prioritised allocation: what a higher-priority stage achieved).
//!
//! Each iteration solves the least-squares problem of the free variables (those not held at a
//! bound) in the null space of `C`, by one-sided Jacobi SVDs with the rank tolerance
//! [`RANK_TOLERANCE`]: a rank-deficient `A` or `C` gives the minimum-norm step, never the
//! inverse of a singular matrix. A step that would leave the box stops at the first bound and
//! fixes that variable there; a full step ends with the Lagrange multipliers of the fixed
//! variables, and the bound whose multiplier says the cost falls most when it is released is
//! freed (Lawson and Hanson's NNLS, generalised to two bounds and equality constraints, as in
//! Härkegård's `wls_alloc`). The iterate stays in the box at every step, so the limits hold even
//! when the iteration cap ([`BoxLsq::max_iterations`]) ends a solve. Every buffer is sized at
//! construction: a solve allocates nothing.
//!
//! Two shortcuts factorise a step once for problems that share their matrices and bounds:
//! [`InteriorStep`], the first iteration from an interior start, and [`WorkingSet`], the
//! solution for the working set a converged solve ended with, taken only where it passes the
//! optimality conditions of the problem at hand (a nearby `b` and start usually keep it).
//!
//! Matrices are row-major slices with `n` columns (`A`: `ra x n`, `C`: `rc x n`).

/// Relative rank tolerance of every SVD here: a singular value counts as zero when it is at
/// most `RANK_TOLERANCE` times the Frobenius norm of its matrix.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Sweeps of the one-sided Jacobi SVD at most (it converges quadratically; a few suffice).
const JACOBI_SWEEPS: usize = 60;

/// Two columns count as orthogonal when their cosine is below this (rounding stops the
/// rotations near `f64::EPSILON`; this bound ends the sweeps once they are that close).
const ORTHOGONAL: f64 = 1e-14;

/// One problem: `min ||A u - b||^2`, `lo <= u <= hi`, `C u` held.
#[derive(Debug, Clone, Copy)]
pub struct Problem<'a> {
    /// `A`, row-major, `ra x n`.
    pub a: &'a [f64],
    /// `b`, `ra`.
    pub b: &'a [f64],
    /// `C`, row-major, `rc x n` (empty: nothing held).
    pub c: &'a [f64],
    /// Lower bounds, `n`.
    pub lo: &'a [f64],
    /// Upper bounds, `n` (`lo[i] == hi[i]` pins variable `i`).
    pub hi: &'a [f64],
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Active-set iterations taken.
    pub iterations: usize,
    /// Whether the optimality conditions hold (false: the iteration cap ended it, the
    /// iterate is feasible but maybe not optimal).
    pub converged: bool,
}

/// The solver and its preallocated workspace, for `n` variables and at most `max_rows` rows
/// in `A` and in `C`.
#[derive(Debug, Clone)]
pub struct BoxLsq {
    n: usize,
    max_rows: usize,
    fixed: Vec<bool>,
    /// Variables kept out of the release test until the iterate moves again.
    excluded: Vec<bool>,
    /// `C` with the fixed columns zeroed, then `C V1` (`max_rows x n`).
    cm: Vec<f64>,
    /// Right singular vectors of the masked `C` (`n x n`).
    v1: Vec<f64>,
    /// Column norms of `C V1`, the singular values (`n`).
    s1: Vec<f64>,
    /// Columns of `V1` spanning the null space (`n`).
    z: Vec<usize>,
    /// `A_F Z`, then `A_F Z V2` (`max_rows x n`).
    bm: Vec<f64>,
    /// Right singular vectors of `A_F Z` (`n x n`).
    v2: Vec<f64>,
    /// The fixed variables of the last decomposition, and its null-space columns.
    decomposed: Vec<bool>,
    nz: usize,
    /// `b - A u` (`max_rows`).
    r: Vec<f64>,
    y: Vec<f64>,
    p: Vec<f64>,
    g: Vec<f64>,
    lam: Vec<f64>,
}

impl BoxLsq {
    /// A solver for `n` variables and at most `max_rows` rows in `A` and in `C`.
    pub fn new(n: usize, max_rows: usize) -> Self {
        Self {
            n,
            max_rows,
            fixed: vec![false; n],
            excluded: vec![false; n],
            cm: vec![0.0; max_rows * n],
            v1: vec![0.0; n * n],
            s1: vec![0.0; n],
            z: vec![0; n],
            bm: vec![0.0; max_rows * n],
            v2: vec![0.0; n * n],
            decomposed: vec![false; n],
            nz: 0,
            r: vec![0.0; max_rows],
            y: vec![0.0; n],
            p: vec![0.0; n],
            g: vec![0.0; n],
            lam: vec![0.0; max_rows],
        }
    }

    /// Variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Rows of `A` and of `C` at most.
    pub fn max_rows(&self) -> usize {
        self.max_rows
    }

    /// The iteration cap of one solve: `8 n + 32` (each variable enters and leaves the
    /// working set a few times at most in practice).
    pub fn max_iterations(&self) -> usize {
        8 * self.n + 32
    }

    /// The working set of the last solve: the variables it ended holding at a bound (the pinned
    /// ones included), each at the bound its value is at.
    pub fn fixed(&self) -> &[bool] {
        &self.fixed
    }

    /// Solves `problem` from `u`, which is first clamped into the box; `C u` is held at its
    /// value after that clamp. `u` ends at the solution, inside the box whatever the outcome.
    ///
    /// # Panics
    /// If a slice's length does not fit `n` and `max_rows` (a programming error).
    pub fn solve(&mut self, problem: &Problem<'_>, u: &mut [f64]) -> Outcome {
        let n = self.n;
        let Problem { a, b, c, lo, hi } = *problem;
        assert!(
            u.len() == n && lo.len() == n && hi.len() == n,
            "box_lsq: n mismatch"
        );
        assert!(a.len() % n.max(1) == 0 && c.len() % n.max(1) == 0);
        let ra = a.len() / n.max(1);
        let rc = c.len() / n.max(1);
        assert!(ra <= self.max_rows && rc <= self.max_rows && b.len() == ra);
        let a_norm = frobenius(a);
        let c_norm = frobenius(c);
        let mut u_scale: f64 = 0.0;
        for i in 0..n {
            u[i] = u[i].clamp(lo[i], lo[i].max(hi[i]));
            self.fixed[i] = lo[i] >= hi[i] || u[i] <= lo[i] || u[i] >= hi[i];
            u_scale = u_scale.max(lo[i].abs()).max(hi[i].abs());
        }
        // Multipliers below this are rounding (they scale as A^T (A u - b)).
        let mu_tol = 1e-11 * a_norm * (a_norm * u_scale + frobenius(b)) + f64::MIN_POSITIVE;
        // A step below this moves nothing (rounding).
        let tiny = 1e-13 * (1.0 + u_scale);
        self.excluded.fill(false);
        let mut last_released = None;
        let mut tried_all = false;
        let max_iter = self.max_iterations();
        for it in 0..max_iter {
            self.step(a, b, c, ra, rc, a_norm, c_norm, u);
            let p_max = (0..n)
                .filter(|&i| !self.fixed[i])
                .map(|i| self.p[i].abs())
                .fold(0.0, f64::max);
            if p_max <= tiny {
                self.p.fill(0.0);
            }
            let mut alpha = 1.0;
            let mut block = None;
            for i in 0..n {
                if self.fixed[i] {
                    continue;
                }
                let (pi, ui) = (self.p[i], u[i]);
                if pi > 0.0 && ui + pi > hi[i] {
                    let t = (hi[i] - ui) / pi;
                    if t < alpha {
                        alpha = t;
                        block = Some((i, hi[i]));
                    }
                } else if pi < 0.0 && ui + pi < lo[i] {
                    let t = (lo[i] - ui) / pi;
                    if t < alpha {
                        alpha = t;
                        block = Some((i, lo[i]));
                    }
                }
            }
            let alpha: f64 = alpha.max(0.0);
            for i in 0..n {
                if !self.fixed[i] {
                    u[i] = (u[i] + alpha * self.p[i]).clamp(lo[i], hi[i]);
                }
            }
            if alpha * p_max > tiny {
                self.excluded.fill(false);
                tried_all = false;
            } else if let Some(r) = last_released {
                if !tried_all {
                    // Released, yet nothing moved: at a degenerate vertex (more bounds active
                    // than the held rows leave directions) one release may not be enough.
                    // Free every variable and let the ratio test fix the blocking ones again,
                    // one per iteration, until a step moves.
                    tried_all = true;
                    for i in 0..n {
                        self.fixed[i] = lo[i] >= hi[i];
                    }
                    last_released = None;
                    continue;
                }
                // Still nothing moves: the held rows lock it (its multiplier is ambiguous
                // where C restricted to the free variables loses rank). Fix it again and skip
                // it until something moves, so the working set cannot cycle.
                self.fixed[r] = true;
                self.excluded[r] = true;
            }
            last_released = None;
            if let Some((i, bound)) = block {
                u[i] = bound;
                self.fixed[i] = true;
                continue;
            }
            match self.release(a, b, c, ra, rc, lo, hi, mu_tol, u) {
                Some(i) => {
                    self.fixed[i] = false;
                    last_released = Some(i);
                }
                None => {
                    return Outcome {
                        iterations: it + 1,
                        converged: true,
                    };
                }
            }
        }
        Outcome {
            iterations: max_iter,
            converged: false,
        }
    }

    /// The minimum-norm step `p` of the free variables that minimises `||A (u + p) - b||` with
    /// `C p = 0` (`p` zero on the fixed variables); leaves the SVD of the masked `C` in
    /// `cm`, `v1`, `s1` for [`Self::release`].
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        a: &[f64],
        b: &[f64],
        c: &[f64],
        ra: usize,
        rc: usize,
        a_norm: f64,
        c_norm: f64,
        u: &[f64],
    ) {
        let n = self.n;
        let nz = self.decompose(a, c, ra, rc, c_norm);
        for r in 0..ra {
            let mut s = b[r];
            for i in 0..n {
                s -= a[r * n + i] * u[i];
            }
            self.r[r] = s;
        }
        let thr = RANK_TOLERANCE * a_norm;
        self.y[..nz].fill(0.0);
        for k in 0..nz {
            let t = column_norm(&self.bm, ra, n, k);
            if t <= thr {
                continue;
            }
            let mut dot = 0.0;
            for r in 0..ra {
                dot += self.bm[r * n + k] * self.r[r];
            }
            let coef = dot / (t * t);
            for l in 0..nz {
                self.y[l] += self.v2[l * n + k] * coef;
            }
        }
        for i in 0..n {
            self.p[i] = 0.0;
            if self.fixed[i] {
                continue;
            }
            let mut s = 0.0;
            for l in 0..nz {
                s += self.v1[i * n + self.z[l]] * self.y[l];
            }
            self.p[i] = s;
        }
    }

    /// The SVDs of a step with the current fixed variables: the masked `C` (`cm = C_F V1`,
    /// singular values `s1`), the null-space columns `z` of `V1` (their count returned) and
    /// `A_F Z` (`bm = A_F Z V2`, its column norms the singular values).
    fn decompose(&mut self, a: &[f64], c: &[f64], ra: usize, rc: usize, c_norm: f64) -> usize {
        let n = self.n;
        identity(&mut self.v1, n);
        let mut nz = 0;
        if rc > 0 {
            for r in 0..rc {
                for i in 0..n {
                    self.cm[r * n + i] = if self.fixed[i] { 0.0 } else { c[r * n + i] };
                }
            }
            jacobi(&mut self.cm, rc, n, n, &mut self.v1, n);
            let thr = RANK_TOLERANCE * c_norm;
            for j in 0..n {
                self.s1[j] = column_norm(&self.cm, rc, n, j);
                if self.s1[j] <= thr {
                    self.z[nz] = j;
                    nz += 1;
                }
            }
        } else {
            for j in 0..n {
                self.s1[j] = 0.0;
                self.z[j] = j;
            }
            nz = n;
        }
        for r in 0..ra {
            for k in 0..nz {
                let col = self.z[k];
                let mut s = 0.0;
                for i in 0..n {
                    if !self.fixed[i] {
                        s += a[r * n + i] * self.v1[i * n + col];
                    }
                }
                self.bm[r * n + k] = s;
            }
        }
        identity(&mut self.v2, n);
        jacobi(&mut self.bm, ra, nz, n, &mut self.v2, n);
        self.decomposed.copy_from_slice(&self.fixed);
        self.nz = nz;
        nz
    }

    /// After a full step: the fixed variable (not excluded) whose multiplier most says the cost
    /// falls when it leaves its bound; none when no multiplier does (`u` is optimal).
    #[allow(clippy::too_many_arguments)]
    fn release(
        &mut self,
        a: &[f64],
        b: &[f64],
        c: &[f64],
        ra: usize,
        rc: usize,
        lo: &[f64],
        hi: &[f64],
        mu_tol: f64,
        u: &[f64],
    ) -> Option<usize> {
        let n = self.n;
        // g = A^T (A u - b), r = b - A u.
        for r in 0..ra {
            let mut s = b[r];
            for i in 0..n {
                s -= a[r * n + i] * u[i];
            }
            self.r[r] = s;
        }
        for i in 0..n {
            let mut s = 0.0;
            for r in 0..ra {
                s -= a[r * n + i] * self.r[r];
            }
            self.g[i] = s;
        }
        // lambda: C_F^T lambda = -g_F in least squares, from the SVD of the masked C.
        self.lam[..rc].fill(0.0);
        let thr = RANK_TOLERANCE * frobenius(c);
        for j in 0..n {
            let s = self.s1[j];
            if rc == 0 || s <= thr {
                continue;
            }
            let mut dot = 0.0;
            for i in 0..n {
                if !self.fixed[i] {
                    dot -= self.v1[i * n + j] * self.g[i];
                }
            }
            let coef = dot / (s * s);
            for r in 0..rc {
                self.lam[r] += self.cm[r * n + j] * coef;
            }
        }
        let mut best = None;
        let mut worst = mu_tol;
        for i in 0..n {
            if !self.fixed[i] || lo[i] >= hi[i] || self.excluded[i] {
                continue;
            }
            let mut mu = self.g[i];
            for r in 0..rc {
                mu += c[r * n + i] * self.lam[r];
            }
            // At the lower bound the cost falls upwards when mu < 0; at the upper, when mu > 0.
            let violation = if u[i] <= lo[i] { -mu } else { mu };
            if violation > worst {
                worst = violation;
                best = Some(i);
            }
        }
        best
    }
}

/// The full step of [`BoxLsq::solve`]'s first iteration, factorised once for a [`Problem`]'s
/// matrices and bounds: from `u` with only the pinned variables fixed (`lo >= hi`), the step
/// is the minimum-norm `p` that minimises `||A (u + p) - b||` with `C p = 0`, the box aside.
/// It is linear in the residual, `p = P (b - A u)`, `P = Z (A Z)^+` (`Z` the null space of `C`
/// on the running variables, `^+` the minimum-norm pseudo-inverse with [`RANK_TOLERANCE`]), so
/// `P` is computed once by the solver's own SVDs ([`Self::factor`]) and applied in `2 n rows`
/// products ([`Self::apply`]).
///
/// Where `u + p` is strictly inside the box it is the whole solve (nothing is fixed, so
/// nothing is released: one converged iteration). Chained over the stages of a prioritised
/// problem (each stage holding the rows of those before it) the steps give the prioritised
/// solution without the box; where that ends strictly inside the box it is the boxed one too,
/// whatever the stages' iterates did on the way (it fits every stage as well as any point can,
/// so each boxed stage achieves the same rows, and a last stage of `min ||u||` is strictly
/// convex, its minimum unique). Every buffer is sized at construction: neither allocates.
#[derive(Debug, Clone)]
pub struct InteriorStep {
    n: usize,
    rows: usize,
    /// `P`, row-major `n x rows`.
    gain: Vec<f64>,
    /// Variables whose bounds pin them (`lo >= hi`).
    pinned: Vec<bool>,
    /// The solver's step below which nothing moves (`1e-13 (1 + max |bound|)`).
    tiny: f64,
    /// `b - A u` (`max_rows`), a unit residual while factorising.
    r: Vec<f64>,
    /// The step (`n`), zeros while factorising.
    p: Vec<f64>,
}

impl InteriorStep {
    /// Room for `n` variables and at most `max_rows` rows in `A`; nothing factorised yet (the
    /// step of an empty `A`, zero, until [`Self::factor`]).
    pub fn new(n: usize, max_rows: usize) -> Self {
        Self {
            n,
            rows: 0,
            gain: vec![0.0; n * max_rows],
            pinned: vec![false; n],
            tiny: 0.0,
            r: vec![0.0; max_rows],
            p: vec![0.0; n],
        }
    }

    /// Factorises `problem`'s `A`, `C` and bounds (its `b` is not read) with `solver`'s SVDs,
    /// exactly as [`BoxLsq::solve`]'s first iteration sees them from an interior start.
    ///
    /// # Panics
    /// If a slice's length does not fit `n` and the rows of [`Self::new`] and of `solver`.
    pub fn factor(&mut self, solver: &mut BoxLsq, problem: &Problem<'_>) {
        let n = self.n;
        let Problem { a, c, lo, hi, .. } = *problem;
        assert!(solver.n == n && lo.len() == n && hi.len() == n);
        let ra = a.len() / n.max(1);
        let rc = c.len() / n.max(1);
        assert!(ra <= self.r.len() && ra <= solver.max_rows && rc <= solver.max_rows);
        self.rows = ra;
        let mut u_scale: f64 = 0.0;
        for i in 0..n {
            self.pinned[i] = lo[i] >= hi[i];
            solver.fixed[i] = self.pinned[i];
            u_scale = u_scale.max(lo[i].abs()).max(hi[i].abs());
        }
        self.tiny = 1e-13 * (1.0 + u_scale);
        let (a_norm, c_norm) = (frobenius(a), frobenius(c));
        self.p.fill(0.0);
        for col in 0..ra {
            self.r[..ra].fill(0.0);
            self.r[col] = 1.0;
            solver.step(a, &self.r[..ra], c, ra, rc, a_norm, c_norm, &self.p);
            for i in 0..n {
                self.gain[i * ra + col] = solver.p[i];
            }
        }
    }

    /// The step of the factorised problem with right-hand side `b` from `u`, added to `u`
    /// (none where every running variable's is below the solver's rounding threshold, as
    /// [`BoxLsq::solve`] does); the box is not looked at.
    ///
    /// # Panics
    /// If a slice's length does not fit the factorised problem.
    pub fn apply(&mut self, a: &[f64], b: &[f64], u: &mut [f64]) {
        let (n, ra) = (self.n, self.rows);
        assert!(a.len() == ra * n && b.len() == ra && u.len() == n);
        if ra == 0 {
            return;
        }
        for (r, row) in a.chunks_exact(n).enumerate() {
            let mut s = b[r];
            for (x, y) in row.iter().zip(&*u) {
                s -= x * y;
            }
            self.r[r] = s;
        }
        let mut p_max: f64 = 0.0;
        for (i, g) in self.gain.chunks_exact(ra).take(n).enumerate() {
            let s: f64 = g.iter().zip(&self.r[..ra]).map(|(x, y)| x * y).sum();
            self.p[i] = s;
            if !self.pinned[i] {
                p_max = p_max.max(s.abs());
            }
        }
        if p_max > self.tiny {
            for (x, p) in u.iter_mut().zip(&self.p) {
                *x += p;
            }
        }
    }
}

/// The solution of a [`Problem`] for a given working set (each variable free, or held at its
/// lower or upper bound), factorised once and checked against the optimality conditions at
/// every use: a [`BoxLsq::solve`] that has converged leaves a working set
/// ([`BoxLsq::fixed`]), and where the next problem has the same matrices and bounds and a
/// nearby `b` and start, the same working set is usually optimal again, so its solution is a
/// few products instead of an active-set iteration each.
///
/// From a start `u0` (whose `C u0` the solution holds, as the solve does), with `W` the held
/// variables moved to their bounds (the point `w`) and `F` the free ones, the solution is
/// `w + p`, `p` zero on `W` and on `F` the minimum-norm step that keeps `C (w + p) = C u0` and
/// minimises `||A (w + p) - b||`: `p_F = C_F^+ e + Z (A_F Z)^+ (b - A w - A_F C_F^+ e)`, `e =
/// C u0 - C w`, through the solver's own SVDs with [`RANK_TOLERANCE`] (`Z` the null space of
/// `C_F`), so linear in the residuals and factorised once ([`Self::factor`]).
/// [`Self::solve`] takes it only where it is the optimum of the boxed problem to the solver's
/// own tolerances: every free variable within its bounds (to the solver's rounding threshold
/// `1e-13 (1 + max |bound|)`, and put on the bound where it is that close to it, as the
/// solve's ratio test would), `C u0` kept (to `1e-12 (1 + |C| max |bound|)`: a working set
/// may leave `e` out of the range of `C_F`), and the multipliers (`A^T (A u - b) + C^T
/// lambda`, `lambda` the least-squares one) zero on the free variables and of the sign that
/// [`BoxLsq::solve`] stops on at the held ones, within its tolerance. These are the
/// Karush-Kuhn-Tucker conditions of the convex problem, so a point that passes is a minimiser:
/// it achieves the same `A u` as the solve, and a problem whose minimiser is unique (a last
/// stage of `min ||u||`) gets the same `u`. Where a check fails `u` is left untouched (the
/// caller solves by the active set). Every buffer is sized at construction: neither
/// allocates.
#[derive(Debug, Clone)]
pub struct WorkingSet {
    n: usize,
    ra: usize,
    rc: usize,
    /// Whether a working set is factorised.
    ready: bool,
    /// Each variable's place: 0 free, -1 at its lower bound (pinned ones too), 1 at its upper.
    side: Vec<i8>,
    /// `Z (A_F Z)^+`, row-major `n x ra` (rows of held variables zero).
    gb: Vec<f64>,
    /// `C_F^+`, row-major `n x rc` (rows of held variables zero).
    cp: Vec<f64>,
    /// `(I - Z (A_F Z)^+ A_F) C_F^+`, row-major `n x rc`.
    ge: Vec<f64>,
    /// The candidate (`n`).
    w: Vec<f64>,
    /// `d = C u0`, `e`, `b - A_W u_W`, `A w - b` (`max_rows` each).
    d: Vec<f64>,
    e: Vec<f64>,
    rb: Vec<f64>,
    res: Vec<f64>,
    /// The gradient `A^T (A w - b)` (`n`) and the multipliers of the held rows (`max_rows`).
    g: Vec<f64>,
    lam: Vec<f64>,
}

impl WorkingSet {
    /// Room for `n` variables and at most `max_rows` rows in `A` and in `C`; nothing
    /// factorised yet ([`Self::is_ready`] false).
    pub fn new(n: usize, max_rows: usize) -> Self {
        Self {
            n,
            ra: 0,
            rc: 0,
            ready: false,
            side: vec![0; n],
            gb: vec![0.0; n * max_rows],
            cp: vec![0.0; n * max_rows],
            ge: vec![0.0; n * max_rows],
            w: vec![0.0; n],
            d: vec![0.0; max_rows],
            e: vec![0.0; max_rows],
            rb: vec![0.0; max_rows],
            res: vec![0.0; max_rows],
            g: vec![0.0; n],
            lam: vec![0.0; max_rows],
        }
    }

    /// Whether a working set is factorised.
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Forgets the working set (after a change of the problem's matrices or bounds).
    pub fn clear(&mut self) {
        self.ready = false;
    }

    /// Whether the working set `fixed` at the point `u` (each held variable at the bound its
    /// value is at) is the one factorised, for `problem`'s bounds.
    pub fn holds(&self, problem: &Problem<'_>, u: &[f64], fixed: &[bool]) -> bool {
        self.ready && (0..self.n).all(|i| self.side[i] == side(problem, u, fixed, i))
    }

    /// Factorises `problem`'s `A`, `C` and bounds (its `b` is not read) for the working set
    /// `fixed` at the point `u` (each held variable at the bound its value is at; pinned
    /// variables are held whatever `fixed` says), with `solver`'s SVDs.
    ///
    /// # Panics
    /// If a slice's length does not fit `n` and the rows of [`Self::new`] and of `solver`.
    pub fn factor(
        &mut self,
        solver: &mut BoxLsq,
        problem: &Problem<'_>,
        u: &[f64],
        fixed: &[bool],
    ) {
        self.set_sides(solver, problem, u, fixed);
        for i in 0..self.n {
            solver.fixed[i] = self.side[i] != 0;
        }
        let c_norm = frobenius(problem.c);
        solver.decompose(problem.a, problem.c, self.ra, self.rc, c_norm);
        self.assemble(solver, problem);
    }

    /// Factorises, as [`Self::factor`] does, the working set that `solver`'s last solve, of
    /// this very `problem` and ending at `u`, ended with ([`BoxLsq::fixed`]): the SVDs of that
    /// solve's last step serve where they were of this working set (a converged solve's last
    /// step usually is), so this costs a few products instead of two SVDs.
    ///
    /// # Panics
    /// If a slice's length does not fit `n` and the rows of [`Self::new`] and of `solver`.
    pub fn factor_after_solve(&mut self, solver: &mut BoxLsq, problem: &Problem<'_>, u: &[f64]) {
        // The solver's own mask, lent out while the sides are read from it.
        let fixed = std::mem::take(&mut solver.fixed);
        self.set_sides(solver, problem, u, &fixed);
        solver.fixed = fixed;
        let mut same = true;
        for i in 0..self.n {
            solver.fixed[i] = self.side[i] != 0;
            same &= solver.fixed[i] == solver.decomposed[i];
        }
        if !same {
            let c_norm = frobenius(problem.c);
            solver.decompose(problem.a, problem.c, self.ra, self.rc, c_norm);
        }
        self.assemble(solver, problem);
    }

    /// Records the working set's sides and sizes.
    fn set_sides(&mut self, solver: &BoxLsq, problem: &Problem<'_>, u: &[f64], fixed: &[bool]) {
        let n = self.n;
        let Problem { a, c, lo, hi, .. } = *problem;
        assert!(solver.n == n && lo.len() == n && hi.len() == n && u.len() == n);
        assert!(fixed.len() == n);
        let ra = a.len() / n.max(1);
        let rc = c.len() / n.max(1);
        assert!(ra <= self.d.len() && rc <= self.d.len());
        assert!(ra <= solver.max_rows && rc <= solver.max_rows);
        (self.ra, self.rc) = (ra, rc);
        for i in 0..n {
            self.side[i] = side(problem, u, fixed, i);
        }
    }

    /// The gains from `solver`'s decomposition of the working set.
    fn assemble(&mut self, solver: &BoxLsq, problem: &Problem<'_>) {
        let (n, ra, rc) = (self.n, self.ra, self.rc);
        let Problem { a, c, .. } = *problem;
        let (a_norm, c_norm) = (frobenius(a), frobenius(c));
        let nz = solver.nz;
        // C_F^+ = sum_j v1_j cm_j^T / s1_j^2 over the singular values above the tolerance.
        self.cp[..n * rc].fill(0.0);
        let thr = RANK_TOLERANCE * c_norm;
        for j in 0..n {
            let s = solver.s1[j];
            if rc == 0 || s <= thr {
                continue;
            }
            for i in 0..n {
                let v = solver.v1[i * n + j];
                if self.side[i] != 0 || v == 0.0 {
                    continue;
                }
                for r in 0..rc {
                    self.cp[i * rc + r] += v * solver.cm[r * n + j] / (s * s);
                }
            }
        }
        // Z (A_F Z)^+ = sum_k (V1_Z v2_k) bm_k^T / t_k^2, as BoxLsq::step applies it.
        self.gb[..n * ra].fill(0.0);
        let thr = RANK_TOLERANCE * a_norm;
        for k in 0..nz {
            let t = column_norm(&solver.bm, ra, n, k);
            if t <= thr {
                continue;
            }
            for i in 0..n {
                if self.side[i] != 0 {
                    continue;
                }
                let mut wk = 0.0;
                for l in 0..nz {
                    wk += solver.v1[i * n + solver.z[l]] * solver.v2[l * n + k];
                }
                for r in 0..ra {
                    self.gb[i * ra + r] += wk * solver.bm[r * n + k] / (t * t);
                }
            }
        }
        // (I - gb A_F) C_F^+ (C_F^+ is zero on the held rows, so A_F C_F^+ = A C_F^+).
        for r2 in 0..rc {
            for r in 0..ra {
                let mut s = 0.0;
                for m in 0..n {
                    s += a[r * n + m] * self.cp[m * rc + r2];
                }
                self.res[r] = s;
            }
            for i in 0..n {
                let mut s = self.cp[i * rc + r2];
                for r in 0..ra {
                    s -= self.gb[i * ra + r] * self.res[r];
                }
                self.ge[i * rc + r2] = s;
            }
        }
        self.ready = true;
    }

    /// The factorised working set's solution of `problem` from `u` (whose `C u` it holds),
    /// written into `u` where it passes every check of the type's doc (true); otherwise `u`
    /// is left as it was (false). `problem`'s `A`, `C` and bounds must be those factorised.
    ///
    /// # Panics
    /// If nothing is factorised, or a slice's length does not fit the factorised problem.
    pub fn solve(&mut self, problem: &Problem<'_>, u: &mut [f64]) -> bool {
        let (n, ra, rc) = (self.n, self.ra, self.rc);
        let Problem { a, b, c, lo, hi } = *problem;
        assert!(self.ready, "box_lsq: no working set factorised");
        assert!(a.len() == ra * n && b.len() == ra && c.len() == rc * n && u.len() == n);
        assert!(lo.len() == n && hi.len() == n);
        let mut u_scale: f64 = 0.0;
        for i in 0..n {
            u_scale = u_scale.max(lo[i].abs()).max(hi[i].abs());
            self.w[i] = match self.side[i] {
                0 => u[i],
                -1 => lo[i],
                _ => hi[i],
            };
        }
        for (r, row) in c.chunks_exact(n).enumerate() {
            let (mut d, mut cw) = (0.0, 0.0);
            for i in 0..n {
                d += row[i] * u[i];
                cw += row[i] * self.w[i];
            }
            self.d[r] = d;
            self.e[r] = d - cw;
        }
        for (r, row) in a.chunks_exact(n).enumerate() {
            let mut s = b[r];
            for (x, y) in row.iter().zip(&self.w) {
                s -= x * y;
            }
            self.rb[r] = s;
        }
        let tiny = 1e-13 * (1.0 + u_scale);
        for i in 0..n {
            if self.side[i] != 0 {
                continue;
            }
            let mut s = self.w[i];
            for r in 0..ra {
                s += self.gb[i * ra + r] * self.rb[r];
            }
            for r in 0..rc {
                s += self.ge[i * rc + r] * self.e[r];
            }
            if !(s >= lo[i] - tiny && s <= hi[i] + tiny) {
                return false;
            }
            // At a bound to rounding: on it, as the solve's ratio test would fix it.
            self.w[i] = if s <= lo[i] + tiny {
                lo[i]
            } else if s >= hi[i] - tiny {
                hi[i]
            } else {
                s
            };
        }
        let c_norm = frobenius(c);
        let held_tol = 1e-12 * (1.0 + c_norm * u_scale);
        for (r, row) in c.chunks_exact(n).enumerate() {
            let cw: f64 = row.iter().zip(&self.w).map(|(x, y)| x * y).sum();
            if (cw - self.d[r]).abs() > held_tol {
                return false;
            }
        }
        // g = A^T (A w - b); lambda = -(C_F^+)^T g_F; mu = g + C^T lambda.
        for (r, row) in a.chunks_exact(n).enumerate() {
            let aw: f64 = row.iter().zip(&self.w).map(|(x, y)| x * y).sum();
            self.res[r] = aw - b[r];
        }
        for i in 0..n {
            let mut s = 0.0;
            for r in 0..ra {
                s += a[r * n + i] * self.res[r];
            }
            self.g[i] = s;
        }
        for r in 0..rc {
            let mut s = 0.0;
            for i in 0..n {
                s -= self.cp[i * rc + r] * self.g[i];
            }
            self.lam[r] = s;
        }
        let a_norm = frobenius(a);
        let mu_tol = 1e-11 * a_norm * (a_norm * u_scale + frobenius(b)) + f64::MIN_POSITIVE;
        for i in 0..n {
            if lo[i] >= hi[i] {
                continue;
            }
            let mut mu = self.g[i];
            for r in 0..rc {
                mu += c[r * n + i] * self.lam[r];
            }
            let violation = match self.side[i] {
                0 => mu.abs(),
                -1 => -mu,
                _ => mu,
            };
            if violation.is_nan() || violation > mu_tol {
                return false;
            }
        }
        u.copy_from_slice(&self.w);
        true
    }
}

/// Variable `i`'s place in the working set `fixed` at `u`: 0 free, -1 at its lower bound
/// (pinned too), 1 at its upper.
fn side(problem: &Problem<'_>, u: &[f64], fixed: &[bool], i: usize) -> i8 {
    let (lo, hi) = (problem.lo[i], problem.hi[i]);
    if lo >= hi || (fixed[i] && u[i] <= lo) {
        -1
    } else if fixed[i] {
        1
    } else {
        0
    }
}

fn frobenius(m: &[f64]) -> f64 {
    m.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn identity(v: &mut [f64], n: usize) {
    v.fill(0.0);
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
}

fn column_norm(m: &[f64], rows: usize, ld: usize, j: usize) -> f64 {
    (0..rows)
        .map(|r| m[r * ld + j] * m[r * ld + j])
        .sum::<f64>()
        .sqrt()
}

/// One-sided Jacobi SVD in place (Hestenes): rotates the first `cols` columns of `m`
/// (`rows x cols`, row stride `ld`) until they are orthogonal, applying the same rotations to
/// `v` (`cols x cols` used, row stride `vld`, identity on entry). Afterwards `m_in v = m` with
/// orthogonal columns: their norms are the singular values, `v`'s columns the right singular
/// vectors.
pub fn jacobi(m: &mut [f64], rows: usize, cols: usize, ld: usize, v: &mut [f64], vld: usize) {
    // Columns below this squared norm are rounding: rotating them would never converge.
    let mut total = 0.0;
    for r in 0..rows {
        for j in 0..cols {
            total += m[r * ld + j] * m[r * ld + j];
        }
    }
    let negligible = (f64::EPSILON * f64::EPSILON) * total;
    for _ in 0..JACOBI_SWEEPS {
        let mut rotated = false;
        for i in 0..cols {
            for j in i + 1..cols {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for r in 0..rows {
                    let (x, y) = (m[r * ld + i], m[r * ld + j]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= ORTHOGONAL * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                for r in 0..rows {
                    let (x, y) = (m[r * ld + i], m[r * ld + j]);
                    m[r * ld + i] = cs * x - sn * y;
                    m[r * ld + j] = sn * x + cs * y;
                }
                for r in 0..cols {
                    let (x, y) = (v[r * vld + i], v[r * vld + j]);
                    v[r * vld + i] = cs * x - sn * y;
                    v[r * vld + j] = sn * x + cs * y;
                }
            }
        }
        if !rotated {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An unconstrained, full-rank, interior problem is solved exactly.
    #[test]
    fn interior_solution_is_the_least_squares_one() {
        // A = [[2, 1], [1, 3], [0, 1]], b chosen so that u* = (0.3, -0.2) fits exactly.
        let a = [2.0, 1.0, 1.0, 3.0, 0.0, 1.0];
        let u_star = [0.3, -0.2];
        let b = [
            2.0 * 0.3 - 0.2,
            0.3 - 3.0 * 0.2,
            -0.2, // row 3
        ];
        let mut s = BoxLsq::new(2, 3);
        let mut u = [0.0, 0.0];
        let out = s.solve(
            &Problem {
                a: &a,
                b: &b,
                c: &[],
                lo: &[-1.0, -1.0],
                hi: &[1.0, 1.0],
            },
            &mut u,
        );
        assert!(out.converged);
        assert!((u[0] - u_star[0]).abs() < 1e-14 && (u[1] - u_star[1]).abs() < 1e-14);
    }

    /// A one-variable problem whose optimum lies beyond its bound ends at the bound, and the
    /// other variable takes the best value given it (found by hand: min (u0 + u1 - 3)^2 +
    /// (u1 - 1)^2 with u0 <= 1 gives u1 = 1.5).
    #[test]
    fn a_bound_binds_and_the_rest_adapts() {
        let a = [1.0, 1.0, 0.0, 1.0];
        let b = [3.0, 1.0];
        let mut s = BoxLsq::new(2, 2);
        let mut u = [0.0, 0.0];
        let out = s.solve(
            &Problem {
                a: &a,
                b: &b,
                c: &[],
                lo: &[-1.0, -5.0],
                hi: &[1.0, 5.0],
            },
            &mut u,
        );
        assert!(out.converged);
        assert!(
            (u[0] - 1.0).abs() < 1e-14 && (u[1] - 1.5).abs() < 1e-14,
            "{u:?}"
        );
    }

    /// At a degenerate vertex (every variable at a bound, each one tied to another by a held
    /// row) no single release can move; the solver frees them together: hold u0 = u1 = u2 from
    /// (0, 0, 0) and fit u0 + u1 + u2 = 3, whose answer is (1, 1, 1).
    #[test]
    fn a_degenerate_vertex_is_left() {
        let a = [1.0, 1.0, 1.0];
        let b = [3.0];
        let c = [1.0, -1.0, 0.0, 0.0, 1.0, -1.0];
        let mut s = BoxLsq::new(3, 2);
        let mut u = [0.0; 3];
        let out = s.solve(
            &Problem {
                a: &a,
                b: &b,
                c: &c,
                lo: &[0.0; 3],
                hi: &[2.0; 3],
            },
            &mut u,
        );
        assert!(out.converged);
        for x in u {
            assert!((x - 1.0).abs() < 1e-14, "{u:?}");
        }
    }

    /// The factorised interior step is the solve's one converged iteration from an interior
    /// start, a held row and a pinned variable included: the same point, which fits `A` and
    /// keeps the held row (the allocator's chained stages: uam-control's
    /// `tests/allocation_interior.rs`).
    #[test]
    fn the_interior_step_is_the_first_iteration() {
        // Hold u0 + u1 + u2 + u3 at its start; fit u0 - u1 = b0, u2 - 2 u3 = b1; u4 pinned.
        let a = [1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -2.0, 0.0];
        let c = [1.0, 1.0, 1.0, 1.0, 0.0];
        let (lo, hi) = ([0.0, 0.0, 0.0, 0.0, 0.5], [2.0, 2.0, 2.0, 2.0, 0.5]);
        let mut s = BoxLsq::new(5, 2);
        let mut step = InteriorStep::new(5, 2);
        let problem = |b: &'static [f64]| Problem {
            a: &a,
            b,
            c: &c,
            lo: &lo,
            hi: &hi,
        };
        step.factor(&mut s, &problem(&[0.0, 0.0]));
        for b in [&[0.2, -0.3][..], &[-0.5, 0.1][..], &[0.0, 0.0][..]] {
            let mut u = [1.0, 1.0, 1.0, 1.0, 0.5];
            let mut v = u;
            let out = s.solve(&problem(b), &mut u);
            step.apply(&a, b, &mut v);
            assert_eq!(out.iterations, 1);
            for i in 0..5 {
                assert!((u[i] - v[i]).abs() < 1e-14, "{u:?} vs {v:?}");
            }
            assert_eq!(v[4], 0.5);
            assert!((v[0] - v[1] - b[0]).abs() < 1e-14 && (v[2] - 2.0 * v[3] - b[1]).abs() < 1e-14);
            assert!((v[..4].iter().sum::<f64>() - 4.0).abs() < 1e-14);
        }
    }

    /// A converged solve's working set, factorised, gives the solve's answer for nearby
    /// right-hand sides and starts (a bound binding; a held row with a variable at its bound),
    /// and refuses a right-hand side whose optimum has another working set (none held), leaving
    /// the start as it was.
    #[test]
    fn a_working_set_gives_the_solve_where_it_holds() {
        type Case<'a> = (
            &'a [f64],
            &'a [f64],
            &'a [f64],
            &'a [f64],
            &'a [f64],
            &'a [f64],
        );
        let cases: [Case<'_>; 2] = [
            (
                &[1.0, 1.0, 0.0, 1.0],
                &[],
                &[-1.0, -5.0],
                &[1.0, 5.0],
                &[3.0, 1.0],
                &[0.0, 0.0],
            ),
            (
                &[1.0, -1.0, 0.0],
                &[1.0, 1.0, 1.0],
                &[0.0; 3],
                &[2.0; 3],
                &[0.4],
                &[1.0, 0.0, 0.0],
            ),
        ];
        for (a, c, lo, hi, b, start) in cases {
            let n = lo.len();
            let mut s = BoxLsq::new(n, 2);
            let mut ws = WorkingSet::new(n, 2);
            let problem = Problem { a, b, c, lo, hi };
            let mut u = start.to_vec();
            assert!(s.solve(&problem, &mut u).converged);
            ws.factor_after_solve(&mut s, &problem, &u);
            assert!(ws.holds(&problem, &u, s.fixed()));
            for shift in [0.0, 0.05, -0.1, 0.2] {
                let b2: Vec<f64> = b.iter().map(|x| x + shift).collect();
                let near = Problem { b: &b2, ..problem };
                let (mut u1, mut u2) = (start.to_vec(), start.to_vec());
                s.solve(&near, &mut u1);
                assert!(ws.solve(&near, &mut u2), "{b2:?}");
                for i in 0..n {
                    assert!((u1[i] - u2[i]).abs() < 1e-14, "{u1:?} vs {u2:?}");
                }
            }
        }
        // The first case's b = 0: the optimum (0, 0) holds nothing.
        let (a, _, lo, hi, _, _) = cases[0];
        let mut s = BoxLsq::new(2, 2);
        let mut ws = WorkingSet::new(2, 2);
        let problem = Problem {
            a,
            b: &[3.0, 1.0],
            c: &[],
            lo,
            hi,
        };
        let mut u = [0.0, 0.0];
        s.solve(&problem, &mut u);
        ws.factor_after_solve(&mut s, &problem, &u);
        let mut v = [0.5, 0.5];
        assert!(!ws.solve(
            &Problem {
                b: &[0.0, 0.0],
                ..problem
            },
            &mut v
        ));
        assert_eq!(v, [0.5, 0.5]);
    }

    /// A held row stays at its value, and a rank-deficient A gives the minimum-norm step.
    #[test]
    fn held_rows_are_kept_and_rank_loss_takes_the_smallest_step() {
        // Hold u0 + u1 + u2 = 1 (start (1, 0, 0)); fit u0 - u1 = 0.4 only (rank 1 A).
        let a = [1.0, -1.0, 0.0];
        let b = [0.4];
        let c = [1.0, 1.0, 1.0];
        let mut s = BoxLsq::new(3, 1);
        let mut u = [1.0, 0.0, 0.0];
        let out = s.solve(
            &Problem {
                a: &a,
                b: &b,
                c: &c,
                lo: &[0.0; 3],
                hi: &[2.0; 3],
            },
            &mut u,
        );
        assert!(out.converged);
        assert!((u[0] + u[1] + u[2] - 1.0).abs() < 1e-14);
        assert!((u[0] - u[1] - 0.4).abs() < 1e-14);
        // The smallest step from (1, 0, 0) in the plane of both rows: u = (0.7, 0.3, 0).
        assert!((u[0] - 0.7).abs() < 1e-14 && (u[1] - 0.3).abs() < 1e-14 && u[2].abs() < 1e-14);
    }
}
