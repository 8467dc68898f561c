//! Statistics of paired runs, one algorithm per file: [`bootstrap`] (percentile confidence
//! intervals of a mean, seeded), [`wilcoxon`] (the signed-rank test, exact or normal as
//! SciPy does it) and [`tost`] (the two one-sided tests of equivalence within a margin); plus
//! the plain descriptive numbers here.

pub mod bootstrap;
pub mod tost;
pub mod wilcoxon;

/// The arithmetic mean (NaN for no values).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The sample standard deviation (denominator n - 1; 0 for one value, NaN for none).
pub fn std_dev(x: &[f64]) -> f64 {
    match x.len() {
        0 => f64::NAN,
        1 => 0.0,
        n => {
            let m = mean(x);
            (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64).sqrt()
        }
    }
}

/// The `p`-quantile of sorted values with linear interpolation between order statistics
/// (NumPy's default, `np.percentile(x, 100 p)`).
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descriptive_numbers_match_numpy() {
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_eq!(mean(&x), 5.0);
        // np.std(x, ddof=1)
        assert!((std_dev(&x) - 2.138_089_935_299_395).abs() < 1e-15);
        // np.percentile(x, [0, 25, 50, 90, 100])
        for (p, want) in [(0.0, 2.0), (0.25, 4.0), (0.5, 4.5), (0.9, 7.6), (1.0, 9.0)] {
            assert!((quantile_sorted(&x, p) - want).abs() < 1e-12, "{p}");
        }
    }
}
