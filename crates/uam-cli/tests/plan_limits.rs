//! A plan's size is checked from its counts before any work starts: a sweep, study or tuning
//! whose runs, grid points, swarm, budget, bootstrap or physics steps exceed the documented
//! limits (`uam_run::limits`) is refused with exit 2 in well under a second, naming the option,
//! whatever the size above the limit (sizes that overflow 64 bits included); `--jobs` far
//! above the cores or the runs is capped with a warning, not obeyed.

mod common;

use std::time::{Duration, Instant};

use common::{error_line, fresh, uam};
use uam_run::limits::{
    MAX_BUDGET, MAX_PARTICLES, MAX_RESAMPLES, MAX_RUNS, MAX_VARIANTS, MAX_VARY_VALUES,
};

/// Refusals must come from the counts, not from building the plan.
const QUICK: Duration = Duration::from_secs(1);

/// Runs `args` (with `--out` a fresh folder appended); asserts exit 2 within [`QUICK`], an
/// error naming `says`, and that no output folder was made. Returns the error line.
fn refused(name: &str, args: &[String], says: &str) -> String {
    let out = fresh(name);
    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
    all.extend(["--out", out.to_str().unwrap()]);
    let start = Instant::now();
    let o = uam(&all);
    let took = start.elapsed();
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{all:?}: {line}");
    assert!(line.contains(says), "{all:?}: `{line}` lacks `{says}`");
    assert!(took < QUICK, "{all:?} took {took:?} to refuse");
    assert!(!out.exists(), "{all:?} created {}", out.display());
    line
}

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

/// Sizes just above a limit, far above it, and beyond what 64 bits hold.
fn above(limit: u64) -> Vec<String> {
    vec![
        (limit + 1).to_string(),
        (limit * 7 + 3).to_string(),
        u64::MAX.to_string(),
        "340282366920938463463374607431768211455".into(),
    ]
}

#[test]
fn a_sweep_with_more_runs_than_the_limit_is_refused_at_once() {
    // Seeds x controllers x variants above MAX_RUNS, however it is made up.
    let half = MAX_RUNS / 2 + 1;
    for (i, seeds) in [
        format!("0..{}", MAX_RUNS + 1),
        format!("5..{}", 5 + half),
        format!("0..{}", u64::MAX),
        format!("{}..{}", u64::MAX / 2, u64::MAX),
    ]
    .iter()
    .enumerate()
    {
        let mut a = words("sweep scenes/hover.toml --duration 0.05 --seeds");
        a.push(seeds.clone());
        let line = refused(&format!("runs{i}"), &a, "the plan's runs");
        assert!(line.contains(&MAX_RUNS.to_string()), "{line}");
    }
    // The variants multiply the seeds.
    let mut a = words("sweep scenes/hover.toml --duration 0.05 --controller dob-flc --seeds");
    a.push(format!("0..{}", MAX_RUNS / 100 + 1));
    a.extend(words(
        "--vary noise.std=0:0.01:10 --vary wind.mean_speed=0:4:10",
    ));
    refused("runs-variants", &a, "the plan's runs");
}

#[test]
fn a_grid_with_more_values_or_variants_than_the_limit_is_refused_at_once() {
    for (i, n) in above(MAX_VARY_VALUES).iter().enumerate() {
        let mut a = words("sweep scenes/hover.toml --duration 0.05 --seeds 0..1 --vary");
        a.push(format!("noise.std=0:0.01:{n}"));
        refused(&format!("grid{i}"), &a, "--vary noise.std");
    }
    // A list as long as a grid is refused alike.
    let list: Vec<String> = (0..=MAX_VARY_VALUES)
        .map(|i| format!("{}", i as f64 * 1e-6))
        .collect();
    let mut a = words("sweep scenes/hover.toml --duration 0.05 --seeds 0..1 --vary");
    a.push(format!("noise.std={}", list.join(",")));
    refused("list", &a, "the key's values");
    // Two grids within their own limits, whose product is not.
    let side = (MAX_VARIANTS as f64).sqrt() as u64 + 1;
    let mut a = words("sweep scenes/hover.toml --duration 0.05 --seeds 0..1");
    a.extend(["--vary".into(), format!("noise.std=0:0.01:{side}")]);
    a.extend(["--vary".into(), format!("wind.mean_speed=0:4:{side}")]);
    refused("variants", &a, "scene variants");
}

#[test]
fn a_plan_with_more_physics_steps_than_the_limit_is_refused_at_once() {
    // Each run is within its own limit (1e9 steps); the plan is not.
    let mut a = words("sweep scenes/hover.toml --engine rapier --duration 9e5 --seeds");
    a.push(format!("0..{}", MAX_RUNS / 2));
    refused("steps", &a, "physics steps");
}

#[test]
fn a_swarm_or_budget_above_the_limit_is_refused_without_overflow() {
    for (i, n) in above(MAX_PARTICLES).iter().enumerate() {
        let mut a = words("tune scenes/hover.toml --controller dob-pd --duration 0.05 --particles");
        a.push(n.clone());
        // Numbers beyond 64 bits are clap's to refuse; it names the option too.
        refused(&format!("particles{i}"), &a, "--particles");
    }
    for (i, n) in above(MAX_BUDGET).iter().enumerate() {
        let mut a = words("tune scenes/hover.toml --controller dob-pd --duration 0.05 --budget");
        a.push(n.clone());
        refused(&format!("budget{i}"), &a, "--budget");
    }
}

#[test]
fn a_bootstrap_above_the_limit_is_refused_before_the_runs() {
    for (i, n) in above(MAX_RESAMPLES).iter().enumerate() {
        let mut a = words("study scenes/hover.toml --duration 0.05 --seeds 0..2 --resamples");
        a.push(n.clone());
        refused(&format!("resamples{i}"), &a, "--resamples");
    }
}

#[test]
fn jobs_far_above_the_runs_are_capped_with_a_warning() {
    let out = fresh("jobs-capped");
    let o = uam(&[
        "sweep",
        "scenes/hover.toml",
        "--engine",
        "analytic",
        "--duration",
        "0.05",
        "--seeds",
        "0..2",
        "--controller",
        "dob-pd",
        "--jobs",
        "100000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: --jobs 100000 capped to 2: there are 2 runs to do"),
        "{err}"
    );
    assert!(err.contains("2 runs on 2 threads"), "{err}");
}
