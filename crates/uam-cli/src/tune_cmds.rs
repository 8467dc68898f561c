//! `uam tune`: its options, parsed and checked, handed to the library's driver
//! (`uam_study::tune_driver::run_tune`, documented in `docs/studies.md`), and its brief
//! printed.

use std::path::PathBuf;

use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_run::scene::EngineKind;
use uam_study::sweep::SeedRange;
use uam_study::tune_driver::{TuneRequest, run_tune};
use uam_study::tune_report::TuneReport;
use uam_study::tune_search::{INITIAL_FACTOR, MAX_FACTOR};
use uam_study::vary::Vary;

use crate::Failure;
use crate::args::{ControllerArg, positive_seconds};
use crate::batch_progress::StderrProgress;
use crate::signals;
use crate::study_cmds::{engine, interrupted_by, seeds, vary};
use clap::builder::TypedValueParser as _;

fn percent(s: &str) -> Result<f64, String> {
    let t = s.trim().trim_end_matches('%');
    match t.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) if v.is_finite() => Err(format!("{v} %: must be positive")),
        _ => Err(format!("`{s}` is not a percentage (such as 2 or 2%)")),
    }
}

fn tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (0.0..1.0).contains(&v) => Ok(v),
        Ok(v) if v.is_finite() => Err(format!(
            "{v}: a relative improvement in [0, 1) (1e-3 is 0.1 %)"
        )),
        _ => Err(format!("`{s}` is not a finite number")),
    }
}

fn max_factor(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (INITIAL_FACTOR..=1e6).contains(&v) => Ok(v),
        Ok(v) if v.is_finite() => Err(format!(
            "{v}: must be at least the initial bound {INITIAL_FACTOR} and at most 1e6"
        )),
        _ => Err(format!("`{s}` is not a finite number")),
    }
}

/// `uam tune`.
#[derive(Debug, clap::Args)]
pub(crate) struct TuneArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Whose gains: dob-flc, dob-pd or dob-task.
    #[arg(long, value_parser = clap::builder::EnumValueParser::<ControllerArg>::new().map(|c| c.0))]
    controller: ControllerKind,
    /// Output folder (created; the same command on the same folder resumes; on a scene of any
    /// robot a folder holding a tuning is refused: it does not resume yet).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Evaluations per restart at most (each runs every training run): the cap of the
    /// stopping rule.
    #[arg(long, default_value_t = 160)]
    budget: usize,
    /// Particles of the swarm (evaluations per generation).
    #[arg(long, default_value_t = 16)]
    particles: usize,
    /// Stop a restart when its best cost has improved by at most this fraction over
    /// --patience generations.
    #[arg(long, default_value_t = 1e-3, value_parser = tolerance)]
    tol: f64,
    /// Generations of the stopping rule.
    #[arg(long, value_name = "K", default_value_t = 5)]
    patience: usize,
    /// Restarts from swarm seeds --seed, --seed + 1, ...
    #[arg(long, value_name = "N", default_value_t = 1)]
    restarts: usize,
    /// The restarts agree (the tuning converged) when their held-out costs lie within this
    /// many per cent of the lowest.
    #[arg(long, value_name = "PCT", default_value = "2", value_parser = percent)]
    agree: f64,
    /// Hard limit of a widened bound: a multiplier stays within [1/F, F].
    #[arg(long, value_name = "F", default_value_t = MAX_FACTOR, value_parser = max_factor)]
    max_factor: f64,
    /// A numeric scene key and its values (as `uam sweep --vary`), repeatable: the objective
    /// is averaged over every combination x training seed.
    #[arg(long, value_name = "KEY=SPEC", value_parser = vary)]
    vary: Vec<Vary>,
    /// Training seeds (kept apart from `uam study`'s 0..N by default).
    #[arg(long, default_value = "1000..1003", value_parser = seeds, allow_hyphen_values = true)]
    seeds: SeedRange,
    /// Held-out seeds on which the restarts are compared and the tuned gains reported.
    #[arg(long, default_value = "2000..2010", value_parser = seeds, allow_hyphen_values = true)]
    holdout: SeedRange,
    /// Seeds of the report on the Rapier engine.
    #[arg(long, default_value = "2000..2003", value_parser = seeds, allow_hyphen_values = true)]
    rapier_seeds: SeedRange,
    /// Skip the report on the Rapier engine.
    #[arg(long)]
    no_rapier: bool,
    /// Engine of the search.
    #[arg(long, default_value = "analytic", value_parser = engine)]
    engine: EngineKind,
    /// Seed of the first restart's swarm.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Simulated duration in seconds (default: the scene's).
    #[arg(long, value_parser = positive_seconds)]
    duration: Option<f64>,
    /// Robot URDF (default: the scene's, else robot/aerial_manipulator.urdf where it exists, else
    /// the robot compiled in).
    #[arg(long, value_name = "PATH")]
    robot: Option<PathBuf>,
    #[command(flatten)]
    packages: crate::args::PackagePathArg,
    /// On a scene of any robot: its robot data file (default: the URDF's path with `.toml`).
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<PathBuf>,
    /// On a scene of any robot: a gains file of the robot the tuning starts from.
    #[arg(long, value_name = "FILE", requires = "robot")]
    gains: Option<PathBuf>,
    /// Runs at once (default 0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

pub(crate) fn tune(a: &TuneArgs) -> Result<Value, Failure> {
    let req = TuneRequest {
        scene: a.scene.clone(),
        controller: a.controller,
        out: a.out.clone(),
        budget: a.budget,
        particles: a.particles,
        tol: a.tol,
        patience: a.patience,
        restarts: a.restarts,
        agree: a.agree,
        max_factor: a.max_factor,
        vary: a.vary.clone(),
        seeds: a.seeds,
        holdout: a.holdout,
        rapier_seeds: a.rapier_seeds,
        no_rapier: a.no_rapier,
        engine: a.engine,
        seed: a.seed,
        duration: a.duration,
        robot: a.robot.clone(),
        package_paths: a.packages.dirs.clone(),
        jobs: a.jobs,
        command: std::env::args().collect(),
    };
    let text = uam_run::scene::Scene::read_text(&a.scene).map_err(|e| Failure::Usage(e.into()))?;
    if uam_run::scene::any_robot::is_any_robot_scene(&text) {
        return any_tune(a, req.search_options());
    }
    for (given, flag) in [(a.data.is_some(), "--data"), (a.gains.is_some(), "--gains")] {
        if given {
            return Err(Failure::Usage(anyhow::anyhow!(
                "{flag}: only on a scene of any robot ([[body_waypoints]] or [tool]); {} is a \
                 scene of the paper robot",
                a.scene.display()
            )));
        }
    }
    signals::install()?;
    let report = run_tune(&req, &interrupted_by, &StderrProgress::default())?;
    Ok(brief(&a.out, &report))
}

/// `uam tune` of a scene of any robot (`uam_study::any_tune`).
fn any_tune(a: &TuneArgs, search: uam_study::tune_search::SearchOptions) -> Result<Value, Failure> {
    use uam_study::any_tune::{AnyTuneInterrupted, AnyTuneRequest, run_any_tune};
    let usage = |m: String| Failure::Usage(anyhow::anyhow!(m));
    let Some(urdf) = a.robot.clone() else {
        return Err(usage(format!(
            "{}: a scene of any robot needs its robot: --robot URDF",
            a.scene.display()
        )));
    };
    if !a.vary.is_empty() {
        return Err(usage(
            "--vary: not yet in a tuning of a scene of any robot (it tunes on seeds)".into(),
        ));
    }
    let range = |s: &SeedRange| s.start..s.end;
    let req = AnyTuneRequest {
        scene: a.scene.clone(),
        data: a
            .data
            .clone()
            .unwrap_or_else(|| urdf.with_extension("toml")),
        urdf,
        packages: a.packages.path(),
        controller: a.controller.name().to_owned(),
        gains: a.gains.clone(),
        seeds: range(&a.seeds),
        holdout: range(&a.holdout),
        rapier_seeds: (!a.no_rapier).then(|| range(&a.rapier_seeds)),
        duration: a.duration,
        engine: a.engine,
        jobs: a.jobs,
        search,
        agree: a.agree / 100.0,
        out: a.out.clone(),
        command: std::iter::once("uam".to_owned())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
    };
    signals::install()?;
    let progress = |k: usize| {
        if k.is_multiple_of(a.particles.max(1)) {
            eprintln!("tune: {k} evaluations");
        }
    };
    let stop = || interrupted_by();
    let t = run_any_tune(&req, &stop, &progress).map_err(|e| {
        match e.downcast_ref::<AnyTuneInterrupted>() {
            Some(i) => Failure::Interrupted(format!(
                "{}; the finished evaluations are in {} (and, once the search had finished, \
                 its best training gains in {})",
                i.0,
                a.out.join(uam_study::any_tune::TUNE_CSV).display(),
                a.out.join(uam_study::any_tune::GAINS_FILE).display()
            )),
            None => Failure::from(e),
        }
    })?;
    Ok(json!({
        "out": a.out, "controller": t.controller, "robot": t.robot,
        "restarts": t.restarts.iter().map(|r| json!({"stop": r.stop, "evaluations": r.evaluations,
            "train": r.train, "holdout": r.holdout, "multipliers": r.multipliers})).collect::<Vec<_>>(),
        "chosen_restart": t.chosen, "converged": t.converged,
        "train": {"untuned": t.train[0], "tuned": t.train[1]},
        "holdout": {"untuned": t.holdout_cost[0], "tuned": t.holdout_cost[1]},
        "rapier": t.rapier.map(|r| json!({"untuned": r[0], "tuned": r[1]})),
    }))
}

/// What `uam tune` prints: the folder, each restart's stop and costs, the verdict, the costs
/// of the untuned and the chosen gains.
fn brief(out: &std::path::Path, report: &TuneReport) -> Value {
    let Some(r) = &report.result else {
        return json!({"out": out, "controller": report.controller});
    };
    let pair = |s: &Option<uam_study::tune_report::SeedsResult>| {
        s.as_ref()
            .map(|s| json!({"default": s.result.default.cost, "tuned": s.result.tuned.cost}))
    };
    json!({
        "out": out, "controller": report.controller, "evaluations": r.evaluations,
        "restarts": r.restarts.iter().map(|x| json!({"stop": x.stop, "generation": x.stop_generation,
            "train": x.train.as_ref().map(|e| e.cost), "holdout": x.holdout.as_ref().map(|e| e.cost)})).collect::<Vec<_>>(),
        "converged": r.converged,
        "chosen_restart": r.chosen_restart,
        "train": {"default": r.train.default.as_ref().map(|e| e.cost), "tuned": r.train.tuned.cost},
        "holdout": pair(&r.holdout),
        "rapier": pair(&r.rapier),
    })
}
