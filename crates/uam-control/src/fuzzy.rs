//! The Mamdani fuzzy logic controller of paper Sec. 5.2 (Fig. 5, Table 1), exactly as
//! docs/modelling-choices.md states it:
//!
//! - normalized universe `[-1, 1]` for the error `e`, its rate `de` and the output `u`; inputs
//!   are clamped to it;
//! - five symmetric triangles NB, NS, ZR, PS, PB with peaks at -1, -0.5, 0, 0.5, 1 and feet at
//!   the neighbouring peaks (the outer ones' outer feet at -1.5 and 1.5);
//! - Table 1's 25 rules; AND = min, implication = min (clipping), aggregation = max;
//! - centre of gravity over `[-1, 1]`, computed exactly: the aggregated set is piecewise linear
//!   and every kink is known in closed form, so each piece is integrated exactly.
//!
//! With these sets the output's extremes are `+-5/6 = +-0.8333`.

/// Linguistic labels, in universe order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Label {
    /// Negative Big (peak -1).
    NB = 0,
    /// Negative Small (peak -0.5).
    NS = 1,
    /// Zero (peak 0).
    ZR = 2,
    /// Positive Small (peak 0.5).
    PS = 3,
    /// Positive Big (peak 1).
    PB = 4,
}

use Label::{NB, NS, PB, PS, ZR};

/// Table 1: `RULES[e][de]` is the output label (rows e, columns de, both NB..PB).
pub const RULES: [[Label; 5]; 5] = [
    [NB, NB, NB, NS, ZR],
    [NB, NB, NS, ZR, PS],
    [NB, NS, ZR, PS, PB],
    [NS, ZR, PS, PB, PB],
    [ZR, PS, PB, PB, PB],
];

/// Peaks of the five sets.
pub const PEAKS: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// Half-width of every triangle (distance from peak to foot).
const HALF_WIDTH: f64 = 0.5;

/// Membership degrees of `x` (clamped to `[-1, 1]`) in NB..PB. At most two are non-zero and
/// they sum to 1.
pub fn fuzzify(x: f64) -> [f64; 5] {
    let x = x.clamp(-1.0, 1.0);
    let mut mu = [0.0; 5];
    // x lies in [PEAKS[k], PEAKS[k+1]]: set k falls, set k+1 rises.
    let pos = (x + 1.0) / HALF_WIDTH; // 0..4
    let k = (pos.floor() as usize).min(3);
    let s = pos - k as f64;
    mu[k] = 1.0 - s;
    mu[k + 1] = s;
    mu
}

/// Rule firing: the clipping level of each output set (max over the rules that conclude it).
#[inline]
pub fn infer(e: f64, de: f64) -> [f64; 5] {
    let (ie, we) = locate(e);
    let (id, wd) = locate(de);
    let mut alpha = [0.0_f64; 5];
    // The (at most) four rules with non-zero antecedents: sets (i, i+1) x (j, j+1).
    for (a, i) in [(1.0 - we, ie), (we, ie + 1)] {
        for (b, j) in [(1.0 - wd, id), (wd, id + 1)] {
            let o = RULES[i][j] as usize;
            alpha[o] = alpha[o].max(a.min(b));
        }
    }
    alpha
}

/// `x` (clamped) lies between the peaks of sets `k` and `k + 1` with weight `w` on `k + 1`.
fn locate(x: f64) -> (usize, f64) {
    let pos = (x.clamp(-1.0, 1.0) + 1.0) * (1.0 / HALF_WIDTH); // 0..4
    let k = (pos as usize).min(3);
    (k, pos - k as f64)
}

/// Value of the aggregated output set at `u` (for plots and tests).
pub fn aggregated_membership(alpha: &[f64; 5], u: f64) -> f64 {
    (0..5)
        .map(|k| {
            let tri = (1.0 - (u - PEAKS[k]).abs() / HALF_WIDTH).max(0.0);
            alpha[k].min(tri)
        })
        .fold(0.0, f64::max)
}

/// Exact centre of gravity over `[-1, 1]` of the aggregated set with clipping levels `alpha`.
///
/// Between the peaks of sets k and k+1 (local coordinate `s` in `[0, 1]`) only those two sets
/// are non-zero: `f(s) = max(g_L, g_R)`, `g_L = min(a_L, 1 - s)` non-increasing,
/// `g_R = min(a_R, s)` non-decreasing. So `f = g_L` up to their crossing `x` and `g_R` after it,
/// with `x = 1/2`, `a_L` or `1 - a_R` as the crossing value is 1/2, `a_L` or `a_R`. Each part is a
/// clipped ramp with its kink at `1 - a_L` or `a_R`, whose area `A` and first moment `M`
/// (`int f`, `int s f` over the part) are polynomials in `a_L`, `a_R`, `x`; with
/// `u = u_k + s / 2`, the interval adds `A / 2` to the area and `(u_k A + M / 2) / 2` to the moment.
#[inline]
pub fn centroid(alpha: &[f64; 5]) -> f64 {
    let (mut area, mut moment) = (0.0, 0.0);
    for k in 0..4 {
        let (al, ar) = (alpha[k], alpha[k + 1]);
        if al == 0.0 && ar == 0.0 {
            continue;
        }
        let x = if al >= 0.5 && ar >= 0.5 {
            0.5
        } else if al <= ar {
            al
        } else {
            1.0 - ar
        };
        let (x2, x3) = (x * x, x * x * x);
        // Left part: min(a_L, 1 - s) on [0, x], flat up to its kink c = 1 - a_L.
        let c = 1.0 - al;
        let (a_l, m_l) = if x <= c {
            (al * x, 0.5 * al * x2)
        } else {
            let (c2, c3) = (c * c, c * c * c);
            let w = 1.0 - x;
            (
                al * c + 0.5 * (al * al - w * w),
                0.5 * al * c2 + (0.5 * x2 - x3 / 3.0) - (0.5 * c2 - c3 / 3.0),
            )
        };
        // Right part: min(a_R, s) on [x, 1], rising up to its kink a_R.
        let (a_r, m_r) = if x >= ar {
            (ar * (1.0 - x), 0.5 * ar * (1.0 - x2))
        } else {
            let (b2, b3) = (ar * ar, ar * ar * ar);
            (
                0.5 * (b2 - x2) + ar * (1.0 - ar),
                (b3 - x3) / 3.0 + 0.5 * ar * (1.0 - b2),
            )
        };
        let (a, m) = (a_l + a_r, m_l + m_r);
        area += HALF_WIDTH * a;
        moment += HALF_WIDTH * (PEAKS[k] * a + HALF_WIDTH * m);
    }
    if area > 0.0 { moment / area } else { 0.0 }
}

/// The crisp normalized output `u in [-5/6, 5/6]` for normalized inputs `e`, `de` (clamped).
pub fn evaluate(e: f64, de: f64) -> f64 {
    centroid(&infer(e, de))
}

/// Small-signal slopes `(du/de, du/dde)` of [`evaluate`] at the origin (central differences
/// with a step well inside the linear region).
pub fn origin_slopes() -> (f64, f64) {
    let h = 1e-4;
    (
        (evaluate(h, 0.0) - evaluate(-h, 0.0)) / (2.0 * h),
        (evaluate(0.0, h) - evaluate(0.0, -h)) / (2.0 * h),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_is_the_clamped_sum_of_indices() {
        for i in 0..5 {
            for j in 0..5 {
                let expected = (i as i32 + j as i32 - 2).clamp(0, 4);
                assert_eq!(RULES[i][j] as i32, expected, "rule ({i}, {j})");
            }
        }
    }

    #[test]
    fn memberships_partition_unity() {
        for k in 0..=400 {
            let x = -1.0 + k as f64 * 0.005;
            let mu = fuzzify(x);
            assert!((mu.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(mu.iter().filter(|m| **m > 0.0).count() <= 2);
        }
    }
}
