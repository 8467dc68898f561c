//! The study's statistics give SciPy's numbers: Wilcoxon signed-rank p-values and statistics
//! equal `scipy.stats.wilcoxon(x, y)` (SciPy 1.17.1, its defaults) in each of its regimes
//! (exact, permutation with ties, normal with the tie correction), and the percentile
//! bootstrap interval of a mean agrees with `scipy.stats.bootstrap(..., method="percentile")`
//! to within its Monte Carlo error. The reference values were computed with SciPy 1.17.1 and
//! NumPy (`python3 -m venv .venv && .venv/bin/pip install scipy numpy`) from
//! the same formula-made samples as below.

use uam_run::stats::bootstrap::mean_interval;
use uam_run::stats::wilcoxon::{Method, signed_rank};

/// `x = sin(0.9 i + 0.3) + 0.3`, `y = cos(1.3 i)`: continuous, no ties.
fn continuous(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let i = i as f64;
            ((0.9 * i + 0.3).sin() + 0.3) - (1.3 * i).cos()
        })
        .collect()
}

/// `((7 i) mod 11) - 4`: whole numbers with ties and zeros.
fn whole(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 7) % 11) as f64 - 4.0).collect()
}

/// (name, differences, SciPy's statistic, SciPy's p-value, the regime).
fn cases() -> Vec<(&'static str, Vec<f64>, f64, f64, Method)> {
    vec![
        ("cont10", continuous(10), 15.0, 0.232421875, Method::Exact),
        (
            "cont20",
            continuous(20),
            77.0,
            0.3117942810058594,
            Method::Exact,
        ),
        (
            "cont50",
            continuous(50),
            447.0,
            0.06633200503891068,
            Method::Exact,
        ),
        (
            "cont60",
            continuous(60),
            614.0,
            0.026702290402880455,
            Method::Normal,
        ),
        (
            "cont100",
            continuous(100),
            1693.0,
            0.004227251435042435,
            Method::Normal,
        ),
        ("ints8", whole(8), 11.0, 0.3671875, Method::Permutation),
        ("ints12", whole(12), 26.5, 0.5966796875, Method::Permutation),
        (
            "ints30",
            whole(30),
            129.0,
            0.09072862705511989,
            Method::Normal,
        ),
        (
            "ints100",
            whole(100),
            1382.5,
            0.004743282007228375,
            Method::Normal,
        ),
    ]
}

#[test]
fn wilcoxon_matches_scipy_in_every_regime() {
    for (name, d, statistic, p, method) in cases() {
        let r = signed_rank(&d).unwrap();
        assert_eq!(r.method, method, "{name}");
        assert_eq!(r.statistic, statistic, "{name}");
        assert!(
            (r.p_value - p).abs() <= 1e-12 * p.max(1e-3),
            "{name}: p = {} vs SciPy's {p}",
            r.p_value
        );
    }
}

#[test]
fn wilcoxon_is_symmetric_and_undefined_without_differences() {
    let d = continuous(30);
    let neg: Vec<f64> = d.iter().map(|x| -x).collect();
    let (a, b) = (signed_rank(&d).unwrap(), signed_rank(&neg).unwrap());
    assert_eq!(a.p_value, b.p_value);
    assert_eq!(a.r_plus, b.r_minus);
    assert!(signed_rank(&[0.0; 5]).is_none());
}

#[test]
fn bootstrap_interval_matches_scipy_and_is_reproducible() {
    // x = sin(0.7 i)^2 + 0.05 i; SciPy (400,000 resamples): mean 1.2224012283895216,
    // interval [1.0134824815556944, 1.4308834333495721].
    let x: Vec<f64> = (0..30)
        .map(|i| {
            let i = i as f64;
            (0.7 * i).sin().powi(2) + 0.05 * i
        })
        .collect();
    let ci = mean_interval(&x, 400_000, 0.95, 7).unwrap();
    let width = 1.4308834333495721 - 1.0134824815556944;
    assert!((ci.lo - 1.0134824815556944).abs() < 0.01 * width, "{ci:?}");
    assert!((ci.hi - 1.4308834333495721).abs() < 0.01 * width, "{ci:?}");
    // Seeded: the same seed gives the same interval, another seed a nearby one.
    assert_eq!(
        mean_interval(&x, 2000, 0.95, 7),
        mean_interval(&x, 2000, 0.95, 7)
    );
    assert_ne!(
        mean_interval(&x, 2000, 0.95, 7),
        mean_interval(&x, 2000, 0.95, 8)
    );
    assert!(mean_interval(&x[..1], 100, 0.95, 1).is_none());
}
