//! Percentile bootstrap confidence intervals of a mean (Efron and Tibshirani 1993, ch. 13):
//! draw `resamples` samples of the same size with replacement, take each one's mean, and read
//! the interval off the quantiles of those means (`np.percentile`'s linear interpolation, as
//! `scipy.stats.bootstrap(..., method="percentile")` does).
//!
//! Written here rather than taken from a crate: it is a dozen lines, no maintained Rust crate
//! offers it over the project's own seeded generator, and a study must give the same interval
//! on every machine for the same `--bootstrap-seed` ([`uam_model::rng::Rng`] is portable).

use uam_model::rng::Rng;

use super::{mean, quantile_sorted};

/// A confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

/// The `level` (e.g. 0.95) percentile-bootstrap interval of the mean of `x` from `resamples`
/// resamples drawn with the generator seeded by `seed`; `None` for fewer than two values.
pub fn mean_interval(x: &[f64], resamples: usize, level: f64, seed: u64) -> Option<Interval> {
    match mean_interval_until::<std::convert::Infallible>(x, resamples, level, seed, &|| None) {
        Ok(ci) => ci,
        Err(never) => match never {},
    }
}

/// Resamples drawn between two calls of the stop check of [`mean_interval_until`].
pub const CHECK_EVERY: usize = 256;

/// [`mean_interval`], asking `stop` every [`CHECK_EVERY`] resamples: `Some(reason)` ends it
/// with `Err(reason)`. The interval is the same, draw for draw, as [`mean_interval`]'s.
pub fn mean_interval_until<E>(
    x: &[f64],
    resamples: usize,
    level: f64,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
) -> Result<Option<Interval>, E> {
    let n = x.len();
    percentile_interval(n, resamples, level, seed, stop, |rng| {
        let mut s = 0.0;
        for _ in 0..n {
            s += x[draw(rng, n)];
        }
        Some(s / n as f64)
    })
}

/// The `level` percentile-bootstrap interval of the ratio of means `mean(num) / mean(den)`
/// over paired values (each resample draws the same indices from both), asking `stop` as
/// [`mean_interval_until`] does; `None` for fewer than two pairs, or when a resample's `den`
/// sums to zero (the ratio is undefined there).
pub fn ratio_interval_until<E>(
    num: &[f64],
    den: &[f64],
    resamples: usize,
    level: f64,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
) -> Result<Option<Interval>, E> {
    let n = num.len().min(den.len());
    percentile_interval(n, resamples, level, seed, stop, |rng| {
        let (mut a, mut b) = (0.0, 0.0);
        for _ in 0..n {
            let i = draw(rng, n);
            a += num[i];
            b += den[i];
        }
        (b != 0.0).then(|| a / b)
    })
}

/// An index drawn uniformly from `0..n` (`uniform` is in [0, 1), so it is below n).
fn draw(rng: &mut Rng, n: usize) -> usize {
    ((rng.uniform() * n as f64) as usize).min(n - 1)
}

/// The percentile interval of `statistic` over `resamples` resamples of `n` values, each drawn
/// by `statistic` from the generator seeded by `seed` (`None` from it: the interval is
/// undefined); `stop` is asked every [`CHECK_EVERY`] resamples. `None` below two values.
fn percentile_interval<E>(
    n: usize,
    resamples: usize,
    level: f64,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
    mut statistic: impl FnMut(&mut Rng) -> Option<f64>,
) -> Result<Option<Interval>, E> {
    if n < 2 || resamples == 0 {
        return Ok(None);
    }
    let mut rng = Rng::new(seed);
    let mut values: Vec<f64> = Vec::with_capacity(resamples);
    for r in 0..resamples {
        if r % CHECK_EVERY == 0
            && let Some(why) = stop()
        {
            return Err(why);
        }
        match statistic(&mut rng) {
            Some(v) => values.push(v),
            None => return Ok(None),
        }
    }
    values.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    Ok(Some(Interval {
        lo: quantile_sorted(&values, tail),
        hi: quantile_sorted(&values, 1.0 - tail),
    }))
}

/// The mean of `x` and its interval, as [`mean_interval`].
pub fn mean_with_interval(
    x: &[f64],
    resamples: usize,
    level: f64,
    seed: u64,
) -> (f64, Option<Interval>) {
    (mean(x), mean_interval(x, resamples, level, seed))
}
