//! The ground pre-roll (`[estimator] pre_roll`): before the run's `t = 0` the vehicle rests at
//! its initial pose and the real sensors (noise, biases, latency) with a zero-velocity sample
//! each period align the ESKF. Checked on `scenes/outdoor.toml` (30 s; GNSS at 10 Hz with
//! 0.5 m horizontal and 1 m vertical noise) over 20 seeds against independent facts:
//!
//! - the aligned estimate at `t = 0` is consistent: the sum over the seeds of its position
//!   NEES (3 dof each) lies in the chi-square 95 % band of 60 dof;
//! - with the velocity pinned the filter averages the fixes, so its horizontal position std at
//!   `t = 0` is near that of the mean of the ~300 fixes, `0.5 / sqrt(300)` m, and far below one
//!   fix's 0.5 m, and every seed's error is well inside the noise of one fix;
//! - without the pre-roll the same seeds start at the truth but are not valid until the first
//!   fix, whose error they then take.

mod common;

use uam_run::scene::EngineKind;
use uam_run::simulate::Overrides;
use uam_run::summary::RunSummary;

/// The first logged frame of `scenes/outdoor.toml` with `seed`, on the analytic engine, and
/// the run's summary.
fn first_frame(seed: u64) -> (uam_model::record::Frame, RunSummary) {
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(0.2),
        seed: Some(seed),
        ..Overrides::default()
    };
    let (s, frames) = common::run(&common::root().join("scenes/outdoor.toml"), &o);
    (frames.into_iter().next().expect("a frame"), s)
}

#[test]
fn the_ground_pre_roll_aligns_the_eskf_consistently_on_gnss() {
    let seeds = 20;
    let mut nees_sum = 0.0;
    let mut worst: f64 = 0.0;
    let mut horizontal_std = Vec::new();
    for seed in 0..seeds {
        let (f, s) = first_frame(seed);
        let e = s.estimation.as_ref().expect("estimation");
        assert_eq!(e.pre_roll_s, Some(30.0));
        let from = e.valid_from_s.expect("valid");
        assert!(from < -29.0, "seed {seed}: valid from {from} s");
        let ob = f.onboard.as_ref().expect("onboard frame");
        assert_eq!(ob.estimate.time, 0.0, "the first frame is t = 0");
        assert!(ob.estimate.valid);
        let err = f.q.fixed_rows::<3>(0) - ob.estimate.position;
        let pv = nalgebra::Matrix3::from_fn(|i, j| ob.estimate.pv_covariance[i][j]);
        let nees = err.dot(&pv.cholesky().expect("positive definite").solve(&err));
        nees_sum += nees;
        worst = worst.max(err.abs().max());
        horizontal_std.push(ob.estimate.position_std.x.max(ob.estimate.position_std.y));
        eprintln!(
            "seed {seed}: error {:?} mm, std {:?} mm, NEES {nees:.2}",
            (err * 1e3).map(|x| x.round()),
            (ob.estimate.position_std * 1e3).map(|x| x.round()),
        );
    }
    // chi2(60): 2.5 % and 97.5 % quantiles (scipy.stats.chi2.ppf(q, 60)).
    let (lo, hi) = (40.4817, 83.2977);
    eprintln!("sum of NEES {nees_sum:.1} in [{lo}, {hi}]; worst error {worst:.3} m");
    assert!(
        (lo..=hi).contains(&nees_sum),
        "sum of 20 position NEES {nees_sum} outside the chi-square 95 % band [{lo}, {hi}]"
    );
    // The mean of 300 fixes of 0.5 m: 0.029 m; one fix: 0.5 m.
    let mean_of_fixes = 0.5 / 300f64.sqrt();
    for s in &horizontal_std {
        assert!(
            (0.5 * mean_of_fixes..2.0 * mean_of_fixes).contains(s),
            "horizontal std {s} m against {mean_of_fixes} m"
        );
    }
    assert!(worst < 0.25, "worst error {worst} m at t = 0");
}

#[test]
fn without_the_pre_roll_the_estimate_waits_for_the_first_fix() {
    let mut dropped = false;
    let path = common::scene_copy("outdoor.toml", "outdoor_no_pre_roll", |line, out| {
        if line.starts_with("pre_roll =") {
            dropped = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    });
    assert!(dropped, "the scene sets pre_roll");
    let o = Overrides {
        engine: Some(EngineKind::Analytic),
        duration: Some(0.5),
        ..Overrides::default()
    };
    let (s, _) = common::run(&path, &o);
    let e = s.estimation.as_ref().expect("estimation");
    assert_eq!(e.pre_roll_s, None);
    // The first fix is taken at 0.1 s and arrives 0.1 s later.
    let from = e.valid_from_s.expect("valid");
    assert!((0.15..=0.25).contains(&from), "valid from {from} s");
}
