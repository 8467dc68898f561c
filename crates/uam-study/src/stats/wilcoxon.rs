//! The Wilcoxon signed-rank test of paired differences `d = x - y` (two-sided), with SciPy's
//! conventions (`scipy.stats.wilcoxon(x, y)` with its defaults, SciPy 1.17: `zero_method =
//! "wilcox"`, no continuity correction, `method = "auto"`), so that a study's p-values are the
//! ones a reader gets from SciPy on the same `runs.csv`:
//!
//! - zero differences are dropped; the others are ranked by `|d|` (ties get their average
//!   rank); `R+` and `R-` are the rank sums of the positive and negative differences and the
//!   statistic is `min(R+, R-)`;
//! - more than 50 pairs (zeros included), or ties or zeros among more than 13: the normal
//!   approximation with the tie correction, `z = (R+ - n(n+1)/4) / sigma`,
//!   `sigma^2 = (n(n+1)(2n+1) - sum(t^3 - t)/2) / 24`, `p = 2 Phi(-|z|)`;
//! - at most 50 pairs without ties or zeros: the exact null distribution of `R+` (the number
//!   of subsets of `1..n` with each sum), `p = 2 min(P(R+ >= r), P(R+ <= r))`, at most 1;
//! - ties or zeros among at most 13 pairs: every one of the `2^n` sign flips of the nonzero
//!   differences (SciPy's exact permutation test).
//!
//! Written here rather than taken from a crate: no maintained Rust crate implements the test
//! with these conventions (the exact distribution, SciPy's switch between methods, the tie
//! correction), and `tests/study_statistics.rs` checks it against SciPy's own values.

use serde::{Deserialize, Serialize};

/// How the p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The exact null distribution (no ties, no zeros, n <= 50).
    Exact,
    /// Every sign flip (ties or zeros, n <= 13).
    Permutation,
    /// The normal approximation with the tie correction.
    Normal,
}

/// The test's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SignedRank {
    /// `min(R+, R-)` (SciPy's `statistic`).
    pub statistic: f64,
    /// Rank sum of the positive differences.
    pub r_plus: f64,
    /// Rank sum of the negative differences.
    pub r_minus: f64,
    /// Nonzero differences.
    pub n: usize,
    /// Two-sided p-value.
    pub p_value: f64,
    /// How `p_value` was computed.
    pub method: Method,
}

/// Average ranks (from 1) of `v` and the sizes of its groups of ties.
fn ranks(v: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut ties = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && v[order[j]] == v[order[i]] {
            j += 1;
        }
        // Positions i..j (0-based) share the ranks i+1..=j.
        let avg = (i + 1 + j) as f64 / 2.0;
        for &k in &order[i..j] {
            r[k] = avg;
        }
        ties.push(j - i);
        i = j;
    }
    (r, ties)
}

/// `P(R+ = s)` for `s = 0..=n(n+1)/2` under the null (no ties): subsets of `1..n` by sum.
fn exact_pmf(n: usize) -> Vec<f64> {
    let max = n * (n + 1) / 2;
    let mut counts = vec![0.0f64; max + 1];
    counts[0] = 1.0;
    for k in 1..=n {
        for s in (k..=max).rev() {
            counts[s] += counts[s - k];
        }
    }
    let total = 2f64.powi(n as i32);
    counts.iter().map(|c| c / total).collect()
}

/// The two-sided signed-rank test of `d` (paired differences); `None` when every difference
/// is zero (SciPy returns NaN there).
pub fn signed_rank(d: &[f64]) -> Option<SignedRank> {
    let total = d.len();
    let nonzero: Vec<f64> = d.iter().copied().filter(|x| *x != 0.0).collect();
    let n = nonzero.len();
    if n == 0 {
        return None;
    }
    let abs: Vec<f64> = nonzero.iter().map(|x| x.abs()).collect();
    let (r, ties) = ranks(&abs);
    let r_plus: f64 = nonzero
        .iter()
        .zip(&r)
        .filter(|(x, _)| **x > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = nonzero
        .iter()
        .zip(&r)
        .filter(|(x, _)| **x < 0.0)
        .map(|(_, r)| r)
        .sum();
    let has_ties = ties.iter().any(|t| *t > 1);
    let has_zeros = n < total;
    let method = if total > 50 {
        Method::Normal
    } else if !(has_ties || has_zeros) {
        Method::Exact
    } else if total <= 13 {
        Method::Permutation
    } else {
        Method::Normal
    };
    let p_value = match method {
        Method::Normal => {
            let nf = n as f64;
            let tie: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum();
            let se = ((nf * (nf + 1.0) * (2.0 * nf + 1.0) - tie / 2.0) / 24.0).sqrt();
            let z = (r_plus - nf * (nf + 1.0) / 4.0) / se;
            // 2 Phi(-|z|) = erfc(|z| / sqrt 2)
            libm::erfc(z.abs() / std::f64::consts::SQRT_2).min(1.0)
        }
        Method::Exact => {
            let pmf = exact_pmf(n);
            let k = r_plus.round() as usize;
            let cdf: f64 = pmf[..=k].iter().sum();
            let sf: f64 = pmf[k..].iter().sum();
            (2.0 * cdf.min(sf)).min(1.0)
        }
        Method::Permutation => {
            let gamma = (r_plus * f64::EPSILON * 100.0).abs();
            let (mut less, mut greater) = (0usize, 0usize);
            let flips = 1usize << n;
            for mask in 0..flips {
                let s: f64 = (0..n).filter(|i| mask & (1 << i) != 0).map(|i| r[i]).sum();
                if s <= r_plus + gamma {
                    less += 1;
                }
                if s >= r_plus - gamma {
                    greater += 1;
                }
            }
            (2.0 * less.min(greater) as f64 / flips as f64).min(1.0)
        }
    };
    Some(SignedRank {
        statistic: r_plus.min(r_minus),
        r_plus,
        r_minus,
        n,
        p_value,
        method,
    })
}
