//! The study's statistics give SciPy's numbers: Wilcoxon signed-rank p-values and statistics
//! equal `scipy.stats.wilcoxon(x, y)` (SciPy 1.17.1, its defaults) in each of its regimes
//! (exact, permutation with ties, normal with the tie correction), and the percentile
//! bootstrap interval of a mean agrees with `scipy.stats.bootstrap(..., method="percentile")`
//! to within its Monte Carlo error. The reference values were computed with SciPy 1.17.1 and
//! NumPy (`python3 -m venv .venv && .venv/bin/pip install scipy numpy`) from
//! the same formula-made samples as below.

use uam_study::stats::bootstrap::mean_interval;
use uam_study::stats::wilcoxon::{Method, signed_rank};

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

/// (name, differences, margin, SciPy's `t` and p of `ttest_1samp(d, -margin,
/// alternative="greater")`, then of `ttest_1samp(d, margin, alternative="less")`), SciPy 1.17.1.
#[allow(clippy::type_complexity)]
fn tost_cases() -> Vec<(&'static str, Vec<f64>, f64, [f64; 4])> {
    vec![
        (
            "cont10",
            continuous(10),
            0.5,
            [
                2.4971048977319463,
                0.017011531274938884,
                -0.05648942951523323,
                0.47809307434955556,
            ],
        ),
        (
            "cont20",
            continuous(20),
            1.0,
            [
                5.3815755063113455,
                1.7073655818022458e-05,
                -2.95000271083754,
                0.004110917723671247,
            ],
        ),
        (
            "cont50",
            continuous(50),
            0.6,
            [
                6.215897076121281,
                5.4341356099853284e-08,
                -2.2471879192722106,
                0.01458247445182656,
            ],
        ),
        (
            "cont100",
            continuous(100),
            0.2,
            [
                5.032178152371507,
                1.085764714683701e-06,
                1.1176415320027464,
                0.8667874908554642,
            ],
        ),
        (
            "ints12",
            whole(12),
            3.0,
            [
                3.570955633710819,
                0.002193850362377255,
                -2.4083189157584592,
                0.017358810747343415,
            ],
        ),
        (
            "ints30",
            whole(30),
            2.0,
            [
                5.189011916416683,
                7.4998592158087275e-06,
                -1.5792644963007298,
                0.06256123704490889,
            ],
        ),
    ]
}

#[test]
fn tost_gives_scipys_one_sided_t_tests() {
    use uam_study::stats::tost::paired_tost;
    for (name, d, margin, [tl, pl, tu, pu]) in tost_cases() {
        let e = paired_tost(&d, margin).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-300) + 1e-14;
        assert!(
            close(e.t_lower, tl) && close(e.t_upper, tu),
            "{name}: t {e:?}"
        );
        assert!(
            close(e.p_lower, pl) && close(e.p_upper, pu),
            "{name}: p {e:?}"
        );
        assert!(close(e.p_value, pl.max(pu)), "{name}");
        assert_eq!(e.df, d.len() as f64 - 1.0);
    }
}
