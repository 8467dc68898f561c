//! `uam sweep`, `uam sweep-merge`, `uam study`: many runs of a scene (documented in
//! `docs/studies.md`; `uam tune` is in `tune_cmds.rs`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_run::gains::LoadedGains;
use uam_run::output::output_failed;
use uam_run::scene::EngineKind;
use uam_study::driver::{check_interrupted, run_sweep};
use uam_study::merge::merge;
use uam_study::run_table::RunRow;
use uam_study::study::Lineup;
use uam_study::study_driver::{StudyOutcome, StudyRequest, run_study};
use uam_study::study_plots::robustness;
use uam_study::study_report::verdict_counts;
use uam_study::sweep::{SeedRange, Shard};
use uam_study::sweep_exec::{SweepRequest, SweepSetup};
use uam_study::vary::Vary;

use crate::Failure;

use crate::args::positive_seconds;
use crate::batch_progress::StderrProgress;
use crate::signals;

pub(crate) fn seeds(s: &str) -> Result<SeedRange, String> {
    SeedRange::parse(s).map_err(|e| e.to_string())
}

fn shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| e.to_string())
}

pub(crate) fn vary(s: &str) -> Result<Vary, String> {
    Vary::parse(s).map_err(|e| e.to_string())
}

pub(crate) fn engine(s: &str) -> Result<EngineKind, String> {
    EngineKind::parse(s)
        .ok_or_else(|| format!("unknown engine `{s}` (expected rapier or analytic)"))
}

/// `--controller NAME|both`, `--controllers A,B,...`: controller kinds by name (`both`: the
/// paper's pair).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Controllers(pub(crate) Vec<ControllerKind>);

pub(crate) fn controller(s: &str) -> Result<ControllerKind, String> {
    ControllerKind::parse(s.trim()).ok_or_else(|| {
        format!(
            "unknown controller `{s}` (expected one of {})",
            ControllerKind::names()
        )
    })
}

pub(crate) fn controllers(s: &str) -> Result<Controllers, String> {
    if s == "both" {
        return Ok(Controllers(ControllerKind::PAPER_PAIR.to_vec()));
    }
    let kinds = s
        .split(',')
        .map(controller)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("{e}, a comma-separated list of them, or both"))?;
    for (i, k) in kinds.iter().enumerate() {
        if kinds[..i].contains(k) {
            return Err(format!("`{}` is named twice", k.name()));
        }
    }
    Ok(Controllers(kinds))
}

/// `--gains NAME=FILE`: a gains file for one controller's runs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NamedGains(ControllerKind, PathBuf);

fn named_gains(s: &str) -> Result<NamedGains, String> {
    let (name, file) = s.split_once('=').ok_or_else(|| {
        format!("`{s}`: expected NAME=FILE (a controller's name and a gains file)")
    })?;
    Ok(NamedGains(controller(name)?, PathBuf::from(file)))
}

/// The gains files of a study's controllers, read: `--gains NAME=FILE` and the aliases
/// `--gains-flc`, `--gains-pd`; a controller named twice or not in the lineup is refused.
fn study_gains(
    a: &StudyArgs,
    lineup: &Lineup,
) -> Result<BTreeMap<ControllerKind, LoadedGains>, Failure> {
    let [flc, pd] = ControllerKind::PAPER_PAIR;
    let mut named: Vec<NamedGains> = Vec::new();
    named.extend(a.gains_flc.iter().map(|f| NamedGains(flc, f.clone())));
    named.extend(a.gains_pd.iter().map(|f| NamedGains(pd, f.clone())));
    named.extend(a.gains.iter().cloned());
    let mut out = BTreeMap::new();
    for NamedGains(k, file) in named {
        if !lineup.controllers.contains(&k) {
            return Err(Failure::Usage(anyhow!(
                "--gains {}={}: {} is not among --controllers",
                k.name(),
                file.display(),
                k.name()
            )));
        }
        if out.contains_key(&k) {
            return Err(Failure::Usage(anyhow!(
                "--gains: two gains files for {}",
                k.name()
            )));
        }
        out.insert(k, LoadedGains::read(&file)?);
    }
    Ok(out)
}

/// Options of every batch command.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct BatchArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Output folder (created; the same command on the same folder resumes, but for a study of
    /// a scene of any robot, which refuses a folder that holds a study already).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Engine, overriding the scene's.
    #[arg(long, value_parser = engine)]
    engine: Option<EngineKind>,
    /// Simulated duration in seconds (default: the scene's).
    #[arg(long, value_parser = positive_seconds)]
    duration: Option<f64>,
    /// Robot URDF (default: the scene's, else robot/aerial_manipulator.urdf where it exists, else
    /// the robot compiled in).
    #[arg(long, value_name = "PATH")]
    robot: Option<PathBuf>,
    #[command(flatten)]
    packages: crate::args::PackagePathArg,
    /// Runs at once (default 0: one per core; capped to the runs and to 4 per core); each run
    /// is single-threaded and its result does not depend on this.
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

/// `uam sweep`.
#[derive(Debug, clap::Args)]
pub(crate) struct SweepArgs {
    #[command(flatten)]
    batch: BatchArgs,
    /// Seeds, half-open `A..B` (or `N` for `0..N`).
    #[arg(long, default_value = "0..10", value_parser = seeds, allow_hyphen_values = true)]
    seeds: SeedRange,
    /// Controllers: a name, a comma-separated list of names, or both (dob-flc,dob-pd).
    #[arg(long, default_value = "both", value_parser = controllers)]
    controller: Controllers,
    /// A numeric scene key and its values: `KEY=A:B:N` (N values, ends included) or
    /// `KEY=a,b,c`; repeatable (every combination runs).
    #[arg(long, value_name = "KEY=SPEC", value_parser = vary)]
    vary: Vec<Vary>,
    /// Gains file (a `[controller]` table, as `uam tune` writes) applied to every run.
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
    /// Run only the K-th of N deterministic slices (K from 0); merge with `uam sweep-merge`.
    #[arg(long, value_name = "K/N", value_parser = shard, allow_hyphen_values = true)]
    shard: Option<Shard>,
    /// Also write each run's summary.json under DIR/runs/<run_id>/.
    #[arg(long)]
    keep_runs: bool,
}

/// `uam sweep-merge`.
#[derive(Debug, clap::Args)]
pub(crate) struct MergeArgs {
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The shards' folders.
    #[arg(required = true, value_name = "SHARD_DIR")]
    shards: Vec<PathBuf>,
}

/// `uam study`.
#[derive(Debug, clap::Args)]
pub(crate) struct StudyArgs {
    #[command(flatten)]
    batch: BatchArgs,
    /// Seeds: `N` (0..N) or `A..B`.
    #[arg(long, value_parser = seeds, allow_hyphen_values = true)]
    seeds: SeedRange,
    /// The controllers compared, comma-separated (each against the baseline; default
    /// dob-flc,dob-pd; on a scene of any robot required: two or more of dob-pd, dob-flc and
    /// dob-task, or one controller for a study of robot data files).
    #[arg(long, value_name = "A,B,...", value_parser = controllers)]
    controllers: Option<Controllers>,
    /// On a scene of any robot: a robot data file of `--robot`'s URDF; repeatable, two or more
    /// make the study's arms (one per file, the last the baseline, under one controller).
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Vec<PathBuf>,
    /// The controller every other is compared against (default: the last of --controllers).
    #[arg(long, value_name = "NAME", value_parser = controller)]
    baseline: Option<ControllerKind>,
    /// A gains file for one controller's runs: `NAME=FILE`; repeatable.
    #[arg(long, value_name = "NAME=FILE", value_parser = named_gains)]
    gains: Vec<NamedGains>,
    /// Gains file for the DOb-FLC runs (the same as `--gains dob-flc=FILE`).
    #[arg(long, value_name = "FILE")]
    gains_flc: Option<PathBuf>,
    /// Gains file for the DOb-PD runs (the same as `--gains dob-pd=FILE`).
    #[arg(long, value_name = "FILE")]
    gains_pd: Option<PathBuf>,
    /// Bootstrap resamples per interval.
    #[arg(long, default_value_t = 10_000)]
    resamples: usize,
    /// Seed of the bootstrap.
    #[arg(long, default_value_t = 1)]
    bootstrap_seed: u64,
    /// Significance level of the verdicts.
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    /// Equivalence margin in per cent of the baseline's mean (the TOST verdict "equivalent
    /// within").
    #[arg(long, value_name = "PCT", default_value_t = 2.0)]
    margin: f64,
    /// A numeric scene key and its values, as in `uam sweep`: `KEY=A:B:N` or `KEY=a,b,c`;
    /// repeatable. The paired comparison runs at each value (each combination), with a verdict
    /// per value, p adjusted by Holm over every value and metric, and DIR/<key>.png.
    #[arg(long, value_name = "KEY=SPEC", value_parser = vary)]
    vary: Vec<Vary>,
}

pub(crate) fn interrupted_by() -> Option<String> {
    signals::received().map(|s| format!("interrupted by {s}"))
}

fn robustness_plot(
    out: &Path,
    setup: &SweepSetup,
    rows: &[RunRow],
) -> anyhow::Result<Option<PathBuf>> {
    let spec = &setup.manifest.spec;
    if spec.vary.len() != 1 {
        return Ok(None);
    }
    let v = &spec.vary[0];
    let path = out.join(format!("{}.png", v.key));
    robustness(&path, &v.key, &v.values, rows)?;
    Ok(Some(path))
}

pub(crate) fn sweep(a: &SweepArgs) -> Result<Value, Failure> {
    let gains = a.gains.as_deref().map(LoadedGains::read).transpose()?;
    let b = &a.batch;
    let req = SweepRequest {
        scene: b.scene.clone(),
        out: b.out.clone(),
        seeds: a.seeds,
        controllers: a.controller.0.clone(),
        engine: b.engine,
        duration: b.duration,
        robot: b.robot.clone(),
        package_paths: b.packages.dirs.clone(),
        vary: a.vary.clone(),
        gains: gains
            .map(|g| a.controller.0.iter().map(|c| (*c, g.clone())).collect())
            .unwrap_or_default(),
        shard: a.shard,
        keep_runs: a.keep_runs,
        command: std::env::args().collect(),
    };
    signals::install()?;
    let (setup, end) = run_sweep(
        &req,
        b.jobs,
        "sweep",
        &interrupted_by,
        &StderrProgress::default(),
    )?;
    check_interrupted(&end, &b.out)?;
    let plot = if a.shard.is_none() {
        robustness_plot(&b.out, &setup, &setup.store.rows()).map_err(output_failed)?
    } else {
        None
    };
    Ok(json!({
        "out": b.out, "runs": end.total, "ran": end.ran, "skipped": end.total - end.ran,
        "finished": end.finished, "diverged": end.diverged, "shard": a.shard.map(|s| s.to_string()),
        "robustness_plot": plot,
    }))
}

pub(crate) fn sweep_merge(a: &MergeArgs) -> Result<Value, Failure> {
    let m = merge(&a.out, &a.shards, std::env::args().collect())?;
    let spec = &m.manifest.spec;
    let plot = if spec.vary.len() == 1 {
        let v = &spec.vary[0];
        let path = a.out.join(format!("{}.png", v.key));
        robustness(&path, &v.key, &v.values, &m.rows).map_err(output_failed)?;
        Some(path)
    } else {
        None
    };
    Ok(
        json!({"out": a.out, "runs": m.rows.len(), "shards": a.shards.len(), "robustness_plot": plot}),
    )
}

pub(crate) fn study_cmd(a: &StudyArgs) -> Result<Value, Failure> {
    let b = &a.batch;
    let text = uam_run::scene::Scene::read_text(&b.scene).map_err(|e| Failure::Usage(e.into()))?;
    if uam_run::scene::any_robot::is_any_robot_scene(&text) {
        return any_study_cmd(a);
    }
    if let Some(d) = a.data.first() {
        return Err(Failure::Usage(anyhow!(
            "--data {}: robot data files make the arms of a study of a scene of any robot \
             ([[body_waypoints]] or [tool]); {} is a scene of the paper robot",
            d.display(),
            b.scene.display()
        )));
    }
    let controllers = a
        .controllers
        .clone()
        .unwrap_or_else(|| Controllers(ControllerKind::PAPER_PAIR.to_vec()));
    let lineup = Lineup::new(controllers.0, a.baseline).map_err(|e| Failure::Usage(anyhow!(e)))?;
    let gains = study_gains(a, &lineup)?;
    let req = StudyRequest {
        scene: b.scene.clone(),
        out: b.out.clone(),
        engine: b.engine,
        duration: b.duration,
        robot: b.robot.clone(),
        package_paths: b.packages.dirs.clone(),
        jobs: b.jobs,
        seeds: a.seeds,
        lineup,
        gains,
        resamples: a.resamples,
        bootstrap_seed: a.bootstrap_seed,
        alpha: a.alpha,
        margin_pct: a.margin,
        vary: a.vary.clone(),
        command: std::env::args().collect(),
    };
    signals::install()?;
    let done = run_study(&req, &interrupted_by, &StderrProgress::default())?;
    study_brief(&b.out, &done)
}

/// `uam study` of a scene of any robot (`uam_study::any_study`): the arms are the controllers
/// (`--controllers`, two or more) on one robot data file, or the robot data files (`--data`,
/// two or more) under one controller.
fn any_study_cmd(a: &StudyArgs) -> Result<Value, Failure> {
    use uam_study::any_study::{AnyStudyRequest, run_any_study};
    let b = &a.batch;
    let usage = |m: String| Failure::Usage(anyhow!(m));
    let Some(urdf) = b.robot.clone() else {
        return Err(usage(format!(
            "{}: a scene of any robot needs its robot: --robot URDF",
            b.scene.display()
        )));
    };
    for (given, flag) in [
        (
            a.gains_flc.is_some() || a.gains_pd.is_some(),
            "--gains-flc/--gains-pd",
        ),
        (!a.vary.is_empty(), "--vary"),
        (a.baseline.is_some(), "--baseline"),
    ] {
        if given {
            return Err(usage(format!(
                "{flag}: not yet in a study of a scene of any robot (its baseline is the last \
                 arm; an arm's gains file is --gains CONTROLLER=FILE)"
            )));
        }
    }
    let names: Vec<String> = a
        .controllers
        .as_ref()
        .map(|c| c.0.iter().map(|k| k.name().to_owned()).collect())
        .unwrap_or_default();
    let gains: Vec<(String, PathBuf)> = a
        .gains
        .iter()
        .map(|NamedGains(k, f)| (k.name().to_owned(), f.clone()))
        .collect();
    let arms = uam_study::any_study::arms(&names, &a.data, &urdf.with_extension("toml"), &gains)
        .map_err(Failure::Usage)?;
    let req = AnyStudyRequest {
        scene: b.scene.clone(),
        urdf,
        packages: b.packages.path(),
        arms,
        seeds: a.seeds.start..a.seeds.end,
        duration: b.duration,
        engine: b.engine,
        jobs: b.jobs,
        out: b.out.clone(),
        options: uam_study::study::StudyOptions {
            resamples: a.resamples,
            level: 0.95,
            alpha: a.alpha,
            bootstrap_seed: a.bootstrap_seed,
            margin: a.margin / 100.0,
        },
        command: std::iter::once("uam".to_owned())
            .chain(std::env::args().skip(1))
            .collect::<Vec<_>>()
            .join(" "),
    };
    signals::install()?;
    let progress = |k: usize, n: usize| {
        if k == n || k.is_multiple_of(20) {
            eprintln!("study: {k}/{n} runs");
        }
    };
    let stop = || interrupted_by();
    let s = run_any_study(&req, &stop, &progress).map_err(|e| {
        match e.downcast_ref::<uam_study::any_study::AnyStudyInterrupted>() {
            Some(i) => Failure::Interrupted(format!(
                "{}; the finished runs are in {}",
                i.0,
                b.out.join(uam_study::any_study::RUNS_FILE).display()
            )),
            None => Failure::from(e),
        }
    })?;
    let verdicts: Vec<Value> = s
        .metrics
        .iter()
        .map(|m| {
            json!({"arm": m.arm, "metric": m.metric, "verdict": m.paired.verdict.key(),
                   "p": m.paired.wilcoxon.map(|w| w.p_value), "p_holm": m.p_holm,
                   "relative": m.paired.relative.map(|r| r.estimate)})
        })
        .collect();
    Ok(json!({
        "out": b.out.display().to_string(),
        "seeds": s.seeds,
        "all_complete": s.all_complete,
        "arms": s.arms.iter().map(|r| json!({"label": r.arm.label, "incomplete": r.incomplete})).collect::<Vec<_>>(),
        "verdicts": verdicts,
    }))
}

/// What `uam study` prints: the folder, the seeds and the verdicts' counts (per condition with
/// `--vary`, with the figures).
fn study_brief(out: &Path, done: &StudyOutcome) -> Result<Value, Failure> {
    let r = &done.report;
    if let Some(cs) = &r.conditions {
        let keys = &cs.keys;
        let per: Vec<Value> = cs
            .conditions
            .iter()
            .map(|c| {
                json!({"values": keys.iter().cloned().zip(c.values.iter().map(|v| json!(v))).collect::<serde_json::Map<String, Value>>(),
                       "seeds": c.study.seeds, "verdicts": verdict_counts(&c.study), "incomplete": c.study.incomplete})
            })
            .collect();
        return Ok(json!({
            "out": out, "seeds": r.seeds.len(), "conditions": per, "holm_tests": cs.holm_tests,
            "plots": done.plots,
        }));
    }
    let Some(s) = &r.study else {
        return Err(Failure::Usage(anyhow!("study: no statistics")));
    };
    Ok(json!({
        "out": out, "seeds": s.seeds, "verdicts": verdict_counts(s),
        "incomplete": s.incomplete,
    }))
}
