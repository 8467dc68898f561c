//! Equivalence of paired runs: the two one-sided tests (TOST, Schuirmann 1987) on the paired
//! differences `d = x - y` with an equivalence margin `delta` (same unit as `d`).
//!
//! The null hypothesis is that the mean difference lies outside `(-delta, delta)`; it is
//! rejected, and the two are called equivalent within `delta` at level `alpha`, when both
//! one-sided t-tests reject: `H0: mean(d) <= -delta` (statistic `t_lower = (mean + delta) / se`,
//! p-value `P(T > t_lower)`) and `H0: mean(d) >= delta` (`t_upper = (mean - delta) / se`,
//! `P(T < t_upper)`), `T` Student's t with `n - 1` degrees of freedom and `se = s / sqrt(n)`.
//! The TOST p-value is the larger of the two. These are SciPy's
//! `ttest_1samp(d, -delta, alternative="greater")` and `ttest_1samp(d, delta,
//! alternative="less")`; `tests/study_statistics.rs` checks them against SciPy's numbers.
//!
//! Student's t distribution is `statrs`' (its regularized incomplete beta function).

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

use super::{mean, std_dev};

/// The result of a paired TOST.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equivalence {
    /// The margin `delta` (the unit of the differences).
    pub margin: f64,
    /// `(mean + delta) / se`.
    pub t_lower: f64,
    /// `(mean - delta) / se`.
    pub t_upper: f64,
    /// `P(T > t_lower)`: the test of `mean <= -delta`.
    pub p_lower: f64,
    /// `P(T < t_upper)`: the test of `mean >= delta`.
    pub p_upper: f64,
    /// `max(p_lower, p_upper)`.
    pub p_value: f64,
    /// Degrees of freedom, `n - 1`.
    pub df: f64,
}

/// The paired TOST of the differences `d` with margin `delta > 0`; `None` below two
/// differences or for a margin that is not positive and finite. Differences that are all
/// equal (no spread) give p = 0 when they lie inside the margin and 1 otherwise (the limits of
/// the tests as the spread goes to zero).
pub fn paired_tost(d: &[f64], delta: f64) -> Option<Equivalence> {
    let n = d.len();
    if n < 2 || !(delta.is_finite() && delta > 0.0) || d.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let m = mean(d);
    let se = std_dev(d) / (n as f64).sqrt();
    let df = (n - 1) as f64;
    let (t_lower, t_upper, p_lower, p_upper) = if se > 0.0 {
        let t = StudentsT::new(0.0, 1.0, df).ok()?;
        let (tl, tu) = ((m + delta) / se, (m - delta) / se);
        (tl, tu, t.sf(tl), t.cdf(tu))
    } else {
        let step = |inside: bool| if inside { 0.0 } else { 1.0 };
        let (tl, tu) = (
            if m + delta > 0.0 {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            },
            if m - delta < 0.0 {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
        );
        (tl, tu, step(m > -delta), step(m < delta))
    };
    Some(Equivalence {
        margin: delta,
        t_lower,
        t_upper,
        p_lower,
        p_upper,
        p_value: p_lower.max(p_upper),
        df,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_well_inside_the_margin_are_equivalent_and_outside_are_not() {
        let d: Vec<f64> = (0..30).map(|i| 0.01 * ((i as f64) * 1.7).sin()).collect();
        assert!(paired_tost(&d, 0.05).unwrap().p_value < 1e-6);
        let shifted: Vec<f64> = d.iter().map(|v| v + 0.2).collect();
        assert!(paired_tost(&shifted, 0.05).unwrap().p_value > 0.99);
        assert!(paired_tost(&d[..1], 0.05).is_none());
        assert!(paired_tost(&d, 0.0).is_none());
        assert_eq!(paired_tost(&[0.01, 0.01], 0.05).unwrap().p_value, 0.0);
        assert_eq!(paired_tost(&[0.1, 0.1], 0.05).unwrap().p_value, 1.0);
    }
}
