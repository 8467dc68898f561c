//! `uam sweep`, `uam sweep-merge`, `uam study`, `uam tune`: many runs of a scene (documented in
//! `docs/studies.md`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_run::batch;
use uam_run::conditions::{ConditionStudy, conditions_until};
use uam_run::gains::LoadedGains;
use uam_run::limits;
use uam_run::merge::merge;
use uam_run::output::write_atomic;
use uam_run::run_table::RunRow;
use uam_run::scene::EngineKind;
use uam_run::simulate::{Overrides, Prepared, prepare};
use uam_run::study::{Study, StudyOptions, Verdict, study_until};
use uam_run::study_plots::{condition_plot, convergence, robustness, study_boxes, study_relative};
use uam_run::sweep::{SeedRange, Shard};
use uam_run::sweep_exec::{SweepEnd, SweepRequest, SweepSetup};
use uam_run::tune::{
    EvalStop, Evaluation, GainSpace, Objective, SearchOptions, Trial, evaluate, search,
    trial_columns, trial_line,
};
use uam_run::vary::{SceneText, Vary};

use crate::Failure;
use clap::builder::TypedValueParser as _;

use crate::args::{ControllerArg, positive_seconds};
use crate::batch_progress::RunsProgress;
use crate::signals;

fn seeds(s: &str) -> Result<SeedRange, String> {
    SeedRange::parse(s).map_err(|e| e.to_string())
}

fn shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s).map_err(|e| e.to_string())
}

fn vary(s: &str) -> Result<Vary, String> {
    Vary::parse(s).map_err(|e| e.to_string())
}

fn engine(s: &str) -> Result<EngineKind, String> {
    EngineKind::parse(s)
        .ok_or_else(|| format!("unknown engine `{s}` (expected rapier or analytic)"))
}

/// `--controller dob-flc|dob-pd|both`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Controllers(Vec<ControllerKind>);

fn controllers(s: &str) -> Result<Controllers, String> {
    if s == "both" {
        return Ok(Controllers(vec![
            ControllerKind::DobFlc,
            ControllerKind::DobPd,
        ]));
    }
    ControllerKind::parse(s)
        .map(|k| Controllers(vec![k]))
        .ok_or_else(|| format!("unknown controller `{s}` (expected dob-flc, dob-pd or both)"))
}

/// Options of every batch command.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct BatchArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Output folder (created; the same command on the same folder resumes).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Engine, overriding the scene's.
    #[arg(long, value_parser = engine)]
    engine: Option<EngineKind>,
    /// Simulated duration in seconds (default: the scene's).
    #[arg(long, value_parser = positive_seconds)]
    duration: Option<f64>,
    /// Robot URDF (default: the scene's, else robot/aerial_manipulator.urdf).
    #[arg(long, value_name = "PATH")]
    robot: Option<PathBuf>,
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
    /// Controllers: dob-flc, dob-pd or both.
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
    /// Gains file for the DOb-FLC runs.
    #[arg(long, value_name = "FILE")]
    gains_flc: Option<PathBuf>,
    /// Gains file for the DOb-PD runs.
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
    /// Equivalence margin in per cent of DOb-PD's mean (the TOST verdict "equivalent within").
    #[arg(long, value_name = "PCT", default_value_t = 2.0)]
    margin: f64,
    /// A numeric scene key and its values, as in `uam sweep`: `KEY=A:B:N` or `KEY=a,b,c`;
    /// repeatable. The paired comparison runs at each value (each combination), with a verdict
    /// per value, p adjusted by Holm over every value and metric, and DIR/<key>.png.
    #[arg(long, value_name = "KEY=SPEC", value_parser = vary)]
    vary: Vec<Vary>,
}

/// `uam tune`.
#[derive(Debug, clap::Args)]
pub(crate) struct TuneArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Whose gains: dob-flc or dob-pd.
    #[arg(long, value_parser = clap::builder::EnumValueParser::<ControllerArg>::new().map(|c| c.0))]
    controller: ControllerKind,
    /// Output folder (created).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Evaluations in all (each runs every training seed).
    #[arg(long, default_value_t = 160)]
    budget: usize,
    /// Particles of the swarm (evaluations per generation).
    #[arg(long, default_value_t = 16)]
    particles: usize,
    /// Training seeds (kept apart from `uam study`'s 0..N by default).
    #[arg(long, default_value = "1000..1003", value_parser = seeds, allow_hyphen_values = true)]
    seeds: SeedRange,
    /// Held-out seeds on which the tuned gains are reported.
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
    /// Seed of the swarm.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Simulated duration in seconds (default: the scene's).
    #[arg(long, value_parser = positive_seconds)]
    duration: Option<f64>,
    /// Robot URDF (default: the scene's, else robot/aerial_manipulator.urdf).
    #[arg(long, value_name = "PATH")]
    robot: Option<PathBuf>,
    /// Runs at once (default 0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

fn interrupted_by() -> Option<String> {
    signals::received().map(|s| format!("interrupted by {s}"))
}

/// Prepares and runs a sweep with progress on stderr.
fn run_sweep(
    req: &SweepRequest,
    jobs: usize,
    label: &str,
) -> Result<(SweepSetup, SweepEnd), Failure> {
    signals::install()?;
    let mut setup = SweepSetup::prepare(req)?;
    let total = setup.manifest.progress.total;
    let before = setup.manifest.progress.finished;
    let (pool, jobs, capped) = batch::pool(jobs, setup.pending())?;
    if let Some(why) = capped {
        eprintln!("warning: {why}");
    }
    if before > 0 {
        eprintln!(
            "{label}: resuming {}: {before} of {total} runs already done, {} to run",
            req.out.display(),
            setup.pending()
        );
    } else {
        eprintln!("{label}: {total} runs on {jobs} threads");
    }
    let progress = RunsProgress::new(label, total, before);
    let end = setup.execute(&req.out, &pool, &interrupted_by, &|e| progress.run_ended(e))?;
    progress.finish();
    Ok((setup, end))
}

fn check_interrupted(end: &SweepEnd, out: &Path) -> Result<(), Failure> {
    if let Some(why) = &end.interrupted {
        return Err(Failure::Interrupted(format!(
            "{why}: {} of {} runs finished (rows in {}); the same command resumes",
            end.finished,
            end.total,
            out.display()
        )));
    }
    Ok(())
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
        vary: a.vary.clone(),
        gains_flc: gains.clone(),
        gains_pd: gains,
        shard: a.shard,
        keep_runs: a.keep_runs,
        command: std::env::args().collect(),
    };
    let (setup, end) = run_sweep(&req, b.jobs, "sweep")?;
    check_interrupted(&end, &b.out)?;
    let plot = if a.shard.is_none() {
        robustness_plot(&b.out, &setup, &setup.store.rows())?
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
        robustness(&path, &v.key, &v.values, &m.rows)?;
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
    let flc = a.gains_flc.as_deref().map(LoadedGains::read).transpose()?;
    let pd = a.gains_pd.as_deref().map(LoadedGains::read).transpose()?;
    if !(a.alpha > 0.0 && a.alpha < 1.0) {
        return Err(Failure::Usage(anyhow!(
            "--alpha {}: must be in (0, 1)",
            a.alpha
        )));
    }
    limits::resamples(a.resamples as u64).map_err(|e| Failure::Usage(anyhow!(e)))?;
    if !(a.margin > 0.0 && a.margin < 100.0) {
        return Err(Failure::Usage(anyhow!(
            "--margin {}: must be a percentage in (0, 100)",
            a.margin
        )));
    }
    if a.seeds.len() < 2 {
        return Err(Failure::Usage(anyhow!(
            "--seeds {}: a paired study needs at least 2 seeds (its statistics are undefined for one; a Wilcoxon p-value below 0.05 needs at least 6)",
            a.seeds
        )));
    }
    let req = SweepRequest {
        scene: b.scene.clone(),
        out: b.out.clone(),
        seeds: a.seeds,
        controllers: vec![ControllerKind::DobFlc, ControllerKind::DobPd],
        engine: b.engine,
        duration: b.duration,
        robot: b.robot.clone(),
        vary: a.vary.clone(),
        gains_flc: flc.clone(),
        gains_pd: pd.clone(),
        shard: None,
        keep_runs: false,
        command: std::env::args().collect(),
    };
    let (setup, end) = run_sweep(&req, b.jobs, "study")?;
    check_interrupted(&end, &b.out)?;
    let rows = setup.store.rows();
    let options = StudyOptions {
        resamples: a.resamples,
        level: 0.95,
        alpha: a.alpha,
        bootstrap_seed: a.bootstrap_seed,
        margin: a.margin / 100.0,
    };
    eprintln!(
        "study: statistics of {} runs ({} bootstrap resamples per interval)",
        rows.len(),
        options.resamples
    );
    let stopped = |why| {
        Failure::Interrupted(format!(
            "{why} during the statistics: all {} runs are in {}; the same command resumes",
            rows.len(),
            b.out.join(uam_run::run_table::RUNS_FILE).display()
        ))
    };
    let engine = rows.first().map_or("-", |r| r.engine.name());
    let gains = |g: &Option<LoadedGains>| {
        g.as_ref().map_or("default".to_string(), |g| {
            format!("`{}` ({})", g.path.display(), g.hash)
        })
    };
    let title = format!(
        "# Study: DOb-FLC vs DOb-PD on `{}`\n\nScene hash {}, seeds {}, engine {engine}. Gains: DOb-FLC {}, DOb-PD {}.",
        b.scene.display(),
        setup.manifest.spec.scene_hash,
        a.seeds,
        gains(&flc),
        gains(&pd)
    );
    let counts = |s: &Study| {
        let mut c = serde_json::Map::new();
        for v in Verdict::ALL {
            c.insert(v.key().into(), json!(s.count(v)));
        }
        c.insert(
            "equivalent".into(),
            json!(s.metrics.iter().filter(|m| m.equivalent).count()),
        );
        Value::Object(c)
    };
    if !a.vary.is_empty() {
        let keys: Vec<String> = a.vary.iter().map(|v| v.key.clone()).collect();
        let variants = setup.manifest.spec.variants();
        let cs = conditions_until(&rows, &keys, &variants, &options, &interrupted_by)
            .map_err(stopped)?;
        let plots = write_conditions(&b.out, &cs, &title, &rows, &setup, &flc, &pd)?;
        let per: Vec<Value> = cs
            .conditions
            .iter()
            .map(|c| {
                json!({"values": keys.iter().cloned().zip(c.values.iter().map(|v| json!(v))).collect::<serde_json::Map<String, Value>>(),
                       "seeds": c.study.seeds, "verdicts": counts(&c.study), "incomplete": c.study.incomplete})
            })
            .collect();
        return Ok(json!({
            "out": b.out, "seeds": a.seeds.len(), "conditions": per, "holm_tests": cs.holm_tests,
            "plots": plots,
        }));
    }
    let s = study_until(&rows, &options, &interrupted_by).map_err(stopped)?;
    write_study(&b.out, &s, &title, &rows, &setup, &flc, &pd)?;
    Ok(json!({
        "out": b.out, "seeds": s.seeds, "verdicts": counts(&s),
        "incomplete": s.incomplete,
    }))
}

/// `study.json`, `report.md` and one `<key>.png` per varied key of a study over conditions;
/// returns the plots' paths.
fn write_conditions(
    out: &Path,
    cs: &ConditionStudy,
    title: &str,
    rows: &[RunRow],
    setup: &SweepSetup,
    flc: &Option<LoadedGains>,
    pd: &Option<LoadedGains>,
) -> anyhow::Result<Vec<PathBuf>> {
    let json = json!({
        "scene_file": setup.manifest.scene_file,
        "scene_hash": setup.manifest.spec.scene_hash,
        "seeds": setup.manifest.spec.seeds,
        "engine": rows.first().map(|r| r.engine),
        "gains": {"dob-flc": flc.as_ref().map(|g| json!({"file": g.path, "hash": g.hash})),
                  "dob-pd": pd.as_ref().map(|g| json!({"file": g.path, "hash": g.hash}))},
        "vary": setup.manifest.spec.vary,
        "conditions": cs,
    });
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    write_atomic(&out.join("report.md"), cs.markdown(title).as_bytes())?;
    let mut plots = Vec::new();
    for (i, k) in cs.keys.iter().enumerate() {
        let path = out.join(format!("{k}.png"));
        condition_plot(&path, i, cs)?;
        plots.push(path);
    }
    Ok(plots)
}

fn write_study(
    out: &Path,
    s: &Study,
    title: &str,
    rows: &[RunRow],
    setup: &SweepSetup,
    flc: &Option<LoadedGains>,
    pd: &Option<LoadedGains>,
) -> anyhow::Result<()> {
    let json = json!({
        "scene_file": setup.manifest.scene_file,
        "scene_hash": setup.manifest.spec.scene_hash,
        "seeds": setup.manifest.spec.seeds,
        "engine": rows.first().map(|r| r.engine),
        "gains": {"dob-flc": flc.as_ref().map(|g| json!({"file": g.path, "hash": g.hash})),
                  "dob-pd": pd.as_ref().map(|g| json!({"file": g.path, "hash": g.hash}))},
        "study": s,
    });
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    write_atomic(&out.join("report.md"), s.markdown(title).as_bytes())?;
    study_boxes(
        &out.join("study.png"),
        &format!("DOb-FLC vs DOb-PD over {} seeds (completed runs)", s.seeds),
        rows,
    )?;
    study_relative(
        &out.join("relative.png"),
        &format!(
            "DOb-FLC relative to DOb-PD over {} seeds: mean and {} % CI, margin ±{} %",
            s.seeds,
            (s.options.level * 100.0).round(),
            s.options.margin * 100.0
        ),
        s,
    )
}

/// A scene variant for tuning: `engine` set, written to `DIR/scenes/<name>.toml`.
fn tune_scene(a: &TuneArgs, engine: EngineKind, name: &str) -> anyhow::Result<Prepared> {
    let text = uam_run::scene::Scene::read_text(&a.scene)?;
    let mut t = SceneText::parse(&text, &a.scene)?;
    t.absolute_robot(a.scene.parent().unwrap_or(Path::new(".")));
    t.set_engine(engine);
    uam_run::scene::Scene::parse(&t.text(), &a.scene)?;
    let dir = a.out.join("scenes");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let path = dir.join(format!("{name}.toml"));
    write_atomic(&path, t.text().as_bytes())?;
    // Checked by its first period already, as the scene given with this engine (`tune`).
    prepare(
        &path,
        a.robot.as_deref(),
        &Overrides {
            controller: Some(a.controller),
            seed: None,
            duration: a.duration,
            engine: None,
        },
    )
}

fn per_seed(p: &Prepared, seeds: SeedRange) -> Vec<Prepared> {
    seeds
        .seeds()
        .map(|s| {
            let mut q = p.clone();
            q.scene.seed = s;
            q
        })
        .collect()
}

fn eval_json(e: &Evaluation) -> Value {
    json!({"cost": e.cost, "tracking": e.tracking, "saturated": e.saturated,
           "diverged": e.diverged, "dropped": e.dropped, "per_seed": e.per_seed})
}

pub(crate) fn tune(a: &TuneArgs) -> Result<Value, Failure> {
    limits::tuning(a.particles as u64, a.budget as u64, a.seeds.len())
        .map_err(|e| Failure::Usage(anyhow!(e)))?;
    for (option, seeds) in [("--holdout", a.holdout), ("--rapier-seeds", a.rapier_seeds)] {
        // The default and the tuned gains, each over every seed.
        limits::plan_runs(option, seeds.len(), 2, 1).map_err(anyhow::Error::from)?;
    }
    // The scene, robot and sizes on every engine of the tuning, before --out is created.
    let engines = if a.no_rapier {
        vec![a.engine]
    } else {
        vec![a.engine, EngineKind::Rapier]
    };
    let names = [
        "gains.toml",
        "tune.csv",
        "tune.json",
        "convergence.png",
        "scenes/train.toml",
        "scenes/rapier.toml",
    ];
    let outputs: Vec<(&str, PathBuf)> = names.iter().map(|n| (*n, a.out.join(n))).collect();
    for engine in engines {
        let p = prepare(
            &a.scene,
            a.robot.as_deref(),
            &Overrides {
                controller: Some(a.controller),
                seed: None,
                duration: a.duration,
                engine: Some(engine),
            },
        )?;
        batch::check_runs(&p)?;
        uam_run::output::check_distinct(&outputs, &p.input_files())?;
    }
    let _lock = uam_run::output::lock_folder(&a.out, &crate::run_cmds::command_line())?;
    let train = tune_scene(a, a.engine, "train")?;
    let rapier = if a.no_rapier {
        None
    } else {
        Some(tune_scene(a, EngineKind::Rapier, "rapier")?)
    };
    signals::install()?;
    // A generation's runs at once at most: its particles on every training seed.
    let (pool, jobs, capped) =
        batch::pool(a.jobs, a.particles.saturating_mul(a.seeds.len() as usize))?;
    if let Some(why) = capped {
        eprintln!("warning: {why}");
    }
    let space = GainSpace::new(a.controller, &train.controller);
    let objective = Objective::default();
    let options = SearchOptions {
        budget: a.budget,
        particles: a.particles,
        seed: a.seed,
    };
    let train_set = per_seed(&train, a.seeds);
    let csv_path = a.out.join("tune.csv");
    let mut csv = std::fs::File::create(&csv_path)
        .with_context(|| format!("cannot create {}", csv_path.display()))?;
    writeln!(csv, "{}", trial_columns(&space).join(","))
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    let csv = Mutex::new(csv);
    let started = std::time::Instant::now();
    let best_so_far = Mutex::new(f64::INFINITY);
    let sink = |t: &Trial| -> anyhow::Result<()> {
        let mut f = csv.lock().unwrap_or_else(|e| e.into_inner());
        writeln!(f, "{}", trial_line(&space, t))
            .with_context(|| format!("cannot write {}", csv_path.display()))?;
        let mut best = best_so_far.lock().unwrap_or_else(|e| e.into_inner());
        *best = best.min(t.eval.cost);
        if (t.index + 1).is_multiple_of(a.particles) {
            eprintln!(
                "tune {}: {} of {} evaluations, best cost {:.4}, {:.0} s",
                a.controller.name(),
                t.index + 1,
                a.budget,
                *best,
                started.elapsed().as_secs_f64()
            );
        }
        Ok(())
    };
    eprintln!(
        "tune {}: {} parameters, {} evaluations x {} training seeds on {} ({} threads)",
        a.controller.name(),
        space.dim(),
        a.budget,
        a.seeds.len(),
        a.engine.name(),
        jobs
    );
    let tuned = pool.install(|| {
        search(
            &space,
            &train_set,
            &objective,
            &options,
            &interrupted_by,
            &sink,
        )
    });
    drop(csv);
    if let Some(EvalStop::Failed(why)) = &tuned.stopped {
        return Err(Failure::Usage(anyhow!("tune: {why}")));
    }
    let Some(best) = tuned.trials.get(tuned.best) else {
        return Err(Failure::Interrupted(format!(
            "{}: no evaluation finished",
            interrupted_by().unwrap_or_default()
        )));
    };
    let default_x = vec![0.0; space.dim()];
    let tuned_gains = space.gains(&best.x);
    let default_train = tuned.trials.first().map(|t| t.eval.clone());
    let costs: Vec<f64> = tuned.trials.iter().map(|t| t.eval.cost).collect();
    convergence(
        &a.out.join("convergence.png"),
        &format!(
            "tuning {} on {} ({} seeds)",
            a.controller.name(),
            a.engine.name(),
            a.seeds.len()
        ),
        &costs,
    )?;
    let interrupted = matches!(tuned.stopped, Some(EvalStop::Interrupted(_)));
    // Reports on held-out seeds and on Rapier (skipped when interrupted).
    let report = |set: &[Prepared]| -> Result<(Evaluation, Evaluation), Failure> {
        let run = |x: &[f64]| {
            pool.install(|| evaluate(&space.gains(x), set, &objective, &interrupted_by))
                .map_err(|e| match e {
                    EvalStop::Interrupted(w) => Failure::Interrupted(w),
                    EvalStop::Failed(w) => Failure::Usage(anyhow!(w)),
                })
        };
        Ok((run(&default_x)?, run(&best.x)?))
    };
    let mut holdout = None;
    let mut on_rapier = None;
    // A signal during the reports ends them; the search's result is still written below.
    let mut report_stopped: Option<String> = None;
    let mut stopped_or = |r: Result<(Evaluation, Evaluation), Failure>| match r {
        Ok(v) => Ok(Some(v)),
        Err(Failure::Interrupted(why)) => {
            report_stopped = Some(why);
            Ok(None)
        }
        Err(e) => Err(e),
    };
    if !interrupted {
        eprintln!("tune {}: held-out seeds {}", a.controller.name(), a.holdout);
        holdout = stopped_or(report(&per_seed(&train, a.holdout)))?;
        if let Some(r) = rapier.as_ref().filter(|_| holdout.is_some()) {
            eprintln!(
                "tune {}: Rapier, seeds {}",
                a.controller.name(),
                a.rapier_seeds
            );
            on_rapier = stopped_or(report(&per_seed(r, a.rapier_seeds)))?;
        }
    }
    let report_state = if interrupted {
        "not run"
    } else if report_stopped.is_some() {
        "interrupted"
    } else {
        "done"
    };
    let pair = |p: &Option<(Evaluation, Evaluation)>| {
        p.as_ref()
            .map(|(d, t)| json!({"default": eval_json(d), "tuned": eval_json(t)}))
    };
    let command: Vec<String> = std::env::args().collect();
    let header = format!(
        "{} gains tuned by `{}`\nbest of {} evaluations (#{}), mean cost on training seeds {}: {:.6} (untuned {:.6}){}",
        a.controller.name(),
        command.join(" "),
        tuned.trials.len(),
        best.index,
        a.seeds,
        best.eval.cost,
        default_train.as_ref().map_or(f64::NAN, |e| e.cost),
        match &holdout {
            Some((d, t)) => format!(
                "\nheld-out seeds {}: {:.6} (untuned {:.6})",
                a.holdout, t.cost, d.cost
            ),
            None if report_stopped.is_some() => {
                "\ninterrupted during the report: not checked on held-out seeds".into()
            }
            None => "\ninterrupted: not checked on held-out seeds".into(),
        }
    );
    write_atomic(
        &a.out.join("gains.toml"),
        tuned_gains.to_toml(&header).as_bytes(),
    )?;
    let result = json!({
        "controller": a.controller.name(),
        "scene_file": a.scene,
        "scene_hash": train.scene_hash,
        "command": command,
        "complete": !interrupted && report_stopped.is_none(),
        "report": report_state,
        "objective": objective,
        "search": options,
        "engine": a.engine.name(),
        "training_seeds": a.seeds,
        "parameters": space.names(),
        "base_gains": space.values(&default_x),
        "tuned_gains": space.values(&best.x),
        "evaluations": tuned.trials.len(),
        "best_evaluation": best.index,
        "train": {"default": default_train.as_ref().map(eval_json), "tuned": eval_json(&best.eval)},
        "holdout": pair(&holdout).map(|v| json!({"seeds": a.holdout, "result": v})),
        "rapier": pair(&on_rapier).map(|v| json!({"seeds": a.rapier_seeds, "result": v})),
    });
    write_atomic(
        &a.out.join("tune.json"),
        serde_json::to_string_pretty(&result)
            .map_err(anyhow::Error::from)?
            .as_bytes(),
    )?;
    if let Some(why) = &report_stopped {
        return Err(Failure::Interrupted(format!(
            "{why} during the report: the search finished ({} evaluations); tuned gains in {}; {} not done",
            tuned.trials.len(),
            a.out.join("gains.toml").display(),
            match (holdout.is_some(), rapier.is_some()) {
                (false, true) => "the held-out and Rapier reports",
                (false, false) => "the held-out report",
                (true, _) => "the Rapier report",
            }
        )));
    }
    if let Some(EvalStop::Interrupted(why)) = &tuned.stopped {
        return Err(Failure::Interrupted(format!(
            "{why}: {} evaluations done; best gains so far in {}",
            tuned.trials.len(),
            a.out.join("gains.toml").display()
        )));
    }
    Ok(json!({
        "out": a.out, "controller": a.controller.name(), "evaluations": tuned.trials.len(),
        "train": {"default": default_train.map(|e| e.cost), "tuned": best.eval.cost},
        "holdout": holdout.map(|(d, t)| json!({"default": d.cost, "tuned": t.cost})),
        "rapier": on_rapier.map(|(d, t)| json!({"default": d.cost, "tuned": t.cost})),
    }))
}
