//! `uam tune`: one controller's gains tuned on training runs by particle swarm, with a
//! stopping rule, bounds that widen, restarts, conditions (`--vary`) and resumption
//! (documented in `docs/studies.md`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_study::batch;
use uam_run::limits;
use uam_run::output::write_atomic;
use uam_run::scene::{EngineKind, Scene};
use uam_run::simulate::{Overrides, Prepared, prepare};
use uam_study::sweep::SeedRange;
use uam_study::sweep_error::SweepError;
use uam_study::sweep_exec::variant_text;
use uam_study::tune::{
    EvalStop, Evaluation, GainSpace, Objective, Resumed, TUNE_FORMAT, Trial, TrialTable, TuneSpec,
    append_line, check_folder, evaluate, gains_key,
};
use uam_study::tune_plots::tune_convergence;
use uam_study::tune_search::{
    INITIAL_FACTOR, MAX_FACTOR, Restart, SearchOptions, Side, StopReason, Tuned, search, spread,
};
use uam_study::vary::{Vary, combinations};

use crate::Failure;
use crate::args::{ControllerArg, positive_seconds};
use crate::signals;
use crate::study_cmds::{engine, seeds, vary};
use clap::builder::TypedValueParser as _;

/// The most restarts of one tuning.
const MAX_RESTARTS: usize = 1000;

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
    /// Whose gains: dob-flc or dob-pd.
    #[arg(long, value_parser = clap::builder::EnumValueParser::<ControllerArg>::new().map(|c| c.0))]
    controller: ControllerKind,
    /// Output folder (created; the same command on the same folder resumes).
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
    /// Runs at once (default 0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

fn interrupted_by() -> Option<String> {
    signals::received().map(|s| format!("interrupted by {s}"))
}

/// The conditions of a tuning: every combination of the `--vary` values (one, empty, without).
struct Conditions {
    vary: Vec<Vary>,
    values: Vec<Vec<f64>>,
}

impl Conditions {
    fn new(vary: &[Vary]) -> Self {
        let values = combinations(vary)
            .into_iter()
            .map(|c| c.iter().zip(vary).map(|(i, v)| v.values[*i]).collect())
            .collect();
        Self {
            vary: vary.to_vec(),
            values,
        }
    }

    fn len(&self) -> usize {
        self.values.len()
    }

    /// `-v<i>`, zero-padded, or nothing without `--vary`.
    fn suffix(&self, i: usize) -> String {
        if self.vary.is_empty() {
            String::new()
        } else {
            let w = (self.len().max(2) - 1).ilog10() as usize + 1;
            format!("-v{i:0w$}")
        }
    }

    fn pairs(&self, i: usize) -> Vec<(&str, f64)> {
        self.vary
            .iter()
            .zip(&self.values[i])
            .map(|(v, x)| (v.key.as_str(), *x))
            .collect()
    }

    fn describe(&self, i: usize) -> String {
        self.pairs(i)
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn json(&self) -> Value {
        Value::Array(
            (0..self.len())
                .map(|i| {
                    let values: serde_json::Map<String, Value> = self
                        .pairs(i)
                        .iter()
                        .map(|(k, v)| (k.to_string(), json!(v)))
                        .collect();
                    json!({"condition": self.suffix(i).trim_start_matches('-'), "values": values})
                })
                .collect(),
        )
    }

    /// Checks every varied value alone, then every combination, on `engine` (as `uam sweep`
    /// does, so an error names the key and value); returns the combinations' scene texts.
    fn texts(&self, base: &str, scene: &Path, engine: EngineKind) -> anyhow::Result<Vec<String>> {
        let check = |t: &str| {
            Scene::parse(t, scene)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        for v in &self.vary {
            for x in &v.values {
                let t = variant_text(base, scene, Some(engine), &[(&v.key, *x)])?;
                check(&t).map_err(|why| SweepError::VaryValue {
                    key: v.key.clone(),
                    value: *x,
                    why,
                })?;
            }
        }
        (0..self.len())
            .map(|i| {
                let t = variant_text(base, scene, Some(engine), &self.pairs(i))?;
                check(&t).map_err(|e| anyhow!("--vary {}: {e}", self.describe(i)))?;
                Ok(t)
            })
            .collect()
    }
}

/// The scenes of one engine: one prepared scene per condition, written to
/// `DIR/scenes/<name><suffix>.toml`.
fn engine_scenes(
    a: &TuneArgs,
    conditions: &Conditions,
    texts: &[String],
    name: &str,
) -> anyhow::Result<Vec<Prepared>> {
    let dir = a.out.join("scenes");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    texts
        .iter()
        .enumerate()
        .map(|(i, text)| {
            let path = dir.join(format!("{name}{}.toml", conditions.suffix(i)));
            write_atomic(&path, text.as_bytes())?;
            let p = prepare(
                &path,
                a.robot.as_deref(),
                &Overrides {
                    controller: Some(a.controller),
                    seed: None,
                    duration: a.duration,
                    engine: None,
                },
            )?;
            batch::check_runs(&p).map_err(|e| {
                if conditions.vary.is_empty() {
                    e
                } else {
                    anyhow!("{}: {e:#}", conditions.describe(i))
                }
            })?;
            Ok(p)
        })
        .collect()
}

/// Every condition x seed, seeds slowest, with the runs' names (`s<seed><suffix>`).
fn run_set(
    scenes: &[Prepared],
    conditions: &Conditions,
    seeds: SeedRange,
) -> (Vec<Prepared>, Vec<String>) {
    let mut set = Vec::new();
    let mut names = Vec::new();
    for s in seeds.seeds() {
        for (i, p) in scenes.iter().enumerate() {
            set.push(p.with_seed(s));
            names.push(format!("s{s}{}", conditions.suffix(i)));
        }
    }
    (set, names)
}

fn eval_json(e: &Evaluation) -> Value {
    json!({"cost": e.cost, "tracking": e.tracking, "saturated": e.saturated,
           "diverged": e.diverged, "dropped": e.dropped, "per_run": e.per_run})
}

fn side_name(s: Side) -> &'static str {
    match s {
        Side::Lower => "lower",
        Side::Upper => "upper",
    }
}

/// A restart's bounds as text: widened ones and those that still bind.
fn bounds_text(r: &Restart, names: &[String], hard: f64) -> String {
    let mut s = String::new();
    if r.widened.is_empty() {
        s.push_str("no bound widened");
    } else {
        let w: Vec<String> = r
            .widened
            .iter()
            .map(|w| {
                format!(
                    "{} {} x{:.0} -> x{:.0} (generation {})",
                    names[w.parameter],
                    side_name(w.side),
                    w.from,
                    w.to,
                    w.generation
                )
            })
            .collect();
        let _ = write!(s, "widened: {}", w.join(", "));
    }
    if r.binding.is_empty() {
        s.push_str("; no bound binds at the end");
    } else {
        let b: Vec<String> = r
            .binding
            .iter()
            .map(|b| {
                format!(
                    "{} {} x{:.0}{}",
                    names[b.parameter],
                    side_name(b.side),
                    b.factor,
                    if b.at_hard_limit {
                        format!(" (the hard limit x{hard:.0}: widened no further)")
                    } else {
                        " (reached in the last generation; the budget or the stopping rule ended the search first)".into()
                    }
                )
            })
            .collect();
        let _ = write!(s, "; binding at the end: {}", b.join(", "));
    }
    s
}

/// The comparison of the restarts on the held-out runs.
struct Agreement {
    holdout: Vec<f64>,
    train: Vec<f64>,
    chosen: usize,
    spread_holdout: Option<f64>,
    spread_train: f64,
    converged: bool,
    why: String,
}

fn agreement(tuned: &Tuned, holdout: &[Option<Evaluation>], agree_pct: f64) -> Option<Agreement> {
    let best: Vec<&Trial> = tuned.restarts.iter().filter_map(Restart::best).collect();
    if best.len() != tuned.restarts.len() || best.is_empty() {
        return None;
    }
    let train: Vec<f64> = best.iter().map(|t| t.eval.cost).collect();
    let ho: Option<Vec<f64>> = holdout.iter().map(|e| e.as_ref().map(|e| e.cost)).collect();
    let by = |v: &[f64]| {
        (0..v.len())
            .min_by(|a, b| v[*a].total_cmp(&v[*b]))
            .unwrap_or(0)
    };
    let (chosen, spread_holdout) = match &ho {
        Some(h) => (by(h), Some(spread(h))),
        None => (by(&train), None),
    };
    let n = tuned.restarts.len();
    let stops: Vec<&str> = tuned.restarts.iter().map(|r| r.stop.name()).collect();
    let (converged, why) = match spread_holdout {
        Some(s) if n >= 2 => {
            let ok = s * 100.0 <= agree_pct;
            (
                ok,
                format!(
                    "the {n} restarts' held-out costs {} within {agree_pct} % (spread {:.2} %; the restarts stopped by: {})",
                    if ok { "agree" } else { "do not agree" },
                    s * 100.0,
                    stops.join(", ")
                ),
            )
        }
        _ => {
            let r = &tuned.restarts[0];
            let ok = n == 1 && r.stop == StopReason::Converged;
            (
                ok,
                if n == 1 {
                    format!(
                        "one restart: {} by its stopping rule (--restarts 2 or more checks agreement on held-out seeds)",
                        if ok { "converged" } else { "not converged" }
                    )
                } else {
                    "the held-out report did not run".into()
                },
            )
        }
    };
    Some(Agreement {
        holdout: ho.unwrap_or_default(),
        spread_train: spread(&train),
        train,
        chosen,
        spread_holdout,
        converged,
        why,
    })
}

fn check_options(a: &TuneArgs, runs_per_eval: u64) -> Result<(), Failure> {
    let usage = |m: String| Failure::Usage(anyhow!(m));
    if a.restarts == 0 || a.restarts > MAX_RESTARTS {
        return Err(usage(format!(
            "--restarts {}: must be 1 to {MAX_RESTARTS}",
            a.restarts
        )));
    }
    if a.patience == 0 || a.patience > 10_000 {
        return Err(usage(format!(
            "--patience {}: must be 1 to 10000 generations",
            a.patience
        )));
    }
    let runs = runs_per_eval.saturating_mul(a.restarts as u64);
    limits::tuning(a.particles as u64, a.budget as u64, runs).map_err(usage)?;
    for (option, seeds) in [("--holdout", a.holdout), ("--rapier-seeds", a.rapier_seeds)] {
        // The default and each restart's gains, over every seed and condition.
        let variants = runs_per_eval / a.seeds.len().max(1);
        limits::plan_runs(option, seeds.len(), a.restarts + 1, variants)
            .map_err(anyhow::Error::from)?;
    }
    Ok(())
}

pub(crate) fn tune(a: &TuneArgs) -> Result<Value, Failure> {
    let variant_count =
        limits::variants(a.vary.iter().map(|v| v.values.len())).map_err(anyhow::Error::from)?;
    check_options(a, a.seeds.len().saturating_mul(variant_count))?;
    let conditions = Conditions::new(&a.vary);
    // The scene, robot and sizes on every engine of the tuning, before --out is created.
    let engines = if a.no_rapier {
        vec![a.engine]
    } else {
        vec![a.engine, EngineKind::Rapier]
    };
    let mut names: Vec<String> = [
        "gains.toml",
        "tune.csv",
        "tune.json",
        "report.md",
        "convergence.png",
    ]
    .map(String::from)
    .to_vec();
    for e in ["train", "rapier"] {
        for i in 0..conditions.len() {
            names.push(format!("scenes/{e}{}.toml", conditions.suffix(i)));
        }
    }
    let outputs: Vec<(&str, PathBuf)> = names.iter().map(|n| (n.as_str(), a.out.join(n))).collect();
    let mut texts = Vec::new();
    let mut scene_hash = String::new();
    for engine in &engines {
        let p = prepare(
            &a.scene,
            a.robot.as_deref(),
            &Overrides {
                controller: Some(a.controller),
                seed: None,
                duration: a.duration,
                engine: Some(*engine),
            },
        )?;
        batch::check_runs(&p)?;
        uam_run::output::check_distinct(&outputs, &p.input_files())?;
        scene_hash = p.scene_hash.clone();
        let base_text = Scene::read_text(&a.scene).map_err(anyhow::Error::from)?;
        texts.push(conditions.texts(&base_text, &a.scene, *engine)?);
    }
    let objective = Objective::default();
    let options = SearchOptions {
        budget: a.budget,
        particles: a.particles,
        seed: a.seed,
        restarts: a.restarts,
        tol: a.tol,
        patience: a.patience,
        initial_factor: INITIAL_FACTOR,
        max_factor: a.max_factor,
    };
    let spec = TuneSpec {
        scene_hash,
        controller: a.controller,
        engine: a.engine,
        duration: a.duration,
        robot: a.robot.clone(),
        seeds: a.seeds,
        vary: a.vary.clone(),
        objective,
        search: options,
    };
    let command: Vec<String> = std::env::args().collect();
    let _lock = uam_run::output::lock_folder(&a.out, &crate::run_cmds::command_line())?;
    let resuming = check_folder(&a.out, &spec)?;
    let train_scenes = engine_scenes(a, &conditions, &texts[0], "train")?;
    let rapier_scenes = if a.no_rapier {
        None
    } else {
        Some(engine_scenes(a, &conditions, &texts[1], "rapier")?)
    };
    let space = GainSpace::new(a.controller, &train_scenes[0].controller);
    let (train_set, run_names) = run_set(&train_scenes, &conditions, a.seeds);
    let table = TrialTable::new(&space, &run_names);
    let csv_path = a.out.join("tune.csv");
    let (resumed, whole_len) = if resuming {
        let (rows, len) = table.read(&csv_path)?;
        (Resumed::new(rows), len)
    } else {
        (Resumed::default(), 0)
    };
    signals::install()?;
    // A generation's runs at once at most: its particles on every training run.
    let (pool, jobs, capped) = batch::pool(a.jobs, a.particles.saturating_mul(train_set.len()))?;
    if let Some(why) = capped {
        eprintln!("warning: {why}");
    }
    let head = |complete: bool, report: &str| {
        json!({
            "format": TUNE_FORMAT, "spec": spec, "command": command, "scene_file": a.scene,
            "controller": a.controller.name(), "engine": a.engine.name(),
            "training_seeds": a.seeds, "conditions": conditions.json(),
            "complete": complete, "report": report,
        })
    };
    let write_json = |v: &Value| -> anyhow::Result<()> {
        write_atomic(
            &a.out.join("tune.json"),
            serde_json::to_string_pretty(v)?.as_bytes(),
        )
    };
    write_json(&head(false, "not run"))?;
    // tune.csv: its whole lines kept and appended to when resuming (a line cut short by a
    // crash is dropped), else begun with its header.
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&csv_path)
        .with_context(|| format!("cannot open {}", csv_path.display()))?;
    file.set_len(whole_len)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    if whole_len == 0 {
        use std::io::Write;
        writeln!(file, "{}", table.header())
            .with_context(|| format!("cannot write {}", csv_path.display()))?;
    }
    let csv = Mutex::new(file);
    let started = std::time::Instant::now();
    let best_so_far = Mutex::new((usize::MAX, f64::INFINITY));
    let sink = |t: &Trial| -> anyhow::Result<()> {
        if !resumed.rows.contains(&(t.restart, t.index)) {
            append_line(&csv, &csv_path, &table.line(&space, t))?;
        }
        let mut best = best_so_far.lock().unwrap_or_else(|e| e.into_inner());
        if best.0 != t.restart {
            *best = (t.restart, f64::INFINITY);
        }
        best.1 = best.1.min(t.eval.cost);
        if (t.index + 1).is_multiple_of(a.particles) {
            eprintln!(
                "tune {} restart {}: generation {}, {} of at most {} evaluations, best cost {:.4}, {:.0} s",
                a.controller.name(),
                t.restart,
                t.generation,
                t.index + 1,
                a.budget,
                best.1,
                started.elapsed().as_secs_f64()
            );
        }
        Ok(())
    };
    let evaluator = |x: &[f64]| -> Result<Evaluation, EvalStop> {
        let key = gains_key(&space.values(x));
        if let Some(e) = resumed.cache.get(&key) {
            return Ok(e);
        }
        let e = evaluate(&space.gains(x), &train_set, &objective, &interrupted_by)?;
        resumed.cache.insert(key, e.clone());
        Ok(e)
    };
    if resuming {
        eprintln!(
            "tune {}: resuming {}: {} evaluations read back from tune.csv",
            a.controller.name(),
            a.out.display(),
            resumed.rows.len()
        );
    }
    eprintln!(
        "tune {}: {} parameters, {} restart(s) of at most {} evaluations x {} training runs ({} seeds x {} conditions) on {} ({} threads); stop after {} generations without a relative improvement above {}",
        a.controller.name(),
        space.dim(),
        a.restarts,
        a.budget,
        train_set.len(),
        a.seeds.len(),
        conditions.len(),
        a.engine.name(),
        jobs,
        a.patience,
        a.tol
    );
    let tuned = pool.install(|| search(space.dim(), &options, &evaluator, &sink));
    drop(csv);
    let search_s = started.elapsed().as_secs_f64();
    // tune.csv again, whole and in order (restart, evaluation), unless a row read back was
    // not asked for again (then the appended file is kept as it is).
    let trials = tuned.trials();
    let asked: std::collections::HashSet<(usize, usize)> =
        trials.iter().map(|t| (t.restart, t.index)).collect();
    if resumed.rows.iter().all(|k| asked.contains(k)) {
        write_atomic(&csv_path, table.text(&space, &trials).as_bytes())?;
    }
    if let Some(why) = &tuned.failed {
        return Err(Failure::Usage(anyhow!("tune: {why}")));
    }
    let Some(overall) = trials
        .iter()
        .min_by(|x, y| x.eval.cost.total_cmp(&y.eval.cost))
    else {
        return Err(Failure::Interrupted(format!(
            "{}: no evaluation finished",
            interrupted_by().unwrap_or_default()
        )));
    };
    let p_names = space.names();
    tune_convergence(
        &a.out.join("convergence.png"),
        &format!(
            "tuning {} on {} ({} training runs)",
            a.controller.name(),
            a.engine.name(),
            train_set.len()
        ),
        a.particles,
        &tuned.restarts,
    )?;
    let default_x = vec![0.0; space.dim()];
    let default_train = tuned
        .restarts
        .first()
        .and_then(|r| r.trials.iter().find(|t| t.index == 0))
        .map(|t| t.eval.clone());
    let interrupted = tuned.interrupted.is_some();
    // Reports on held-out runs (every restart's best) and on Rapier (the chosen one), skipped
    // when interrupted; a signal during them ends them.
    let run_report = |set: &[Prepared], x: &[f64]| -> Result<Option<Evaluation>, Failure> {
        match pool.install(|| evaluate(&space.gains(x), set, &objective, &interrupted_by)) {
            Ok(e) => Ok(Some(e)),
            Err(EvalStop::Interrupted(_)) => Ok(None),
            Err(EvalStop::Failed(w)) => Err(Failure::Usage(anyhow!(w))),
        }
    };
    let mut report_stopped = false;
    let mut holdout_default = None;
    let mut holdout: Vec<Option<Evaluation>> = vec![None; tuned.restarts.len()];
    let (holdout_set, _) = run_set(&train_scenes, &conditions, a.holdout);
    if !interrupted {
        eprintln!(
            "tune {}: held-out seeds {} ({} runs per gains)",
            a.controller.name(),
            a.holdout,
            holdout_set.len()
        );
        holdout_default = run_report(&holdout_set, &default_x)?;
        report_stopped = holdout_default.is_none();
        for (i, r) in tuned.restarts.iter().enumerate() {
            if report_stopped {
                break;
            }
            if let Some(b) = r.best() {
                holdout[i] = run_report(&holdout_set, &b.x)?;
                report_stopped = holdout[i].is_none();
            }
        }
    }
    let agreement = if interrupted || report_stopped {
        None
    } else {
        agreement(&tuned, &holdout, a.agree)
    };
    // The chosen gains: the restart best on held-out runs, else the best trial so far.
    let chosen = agreement
        .as_ref()
        .and_then(|g| tuned.restarts[g.chosen].best())
        .unwrap_or(overall);
    let mut on_rapier = None;
    if let Some(scenes) = rapier_scenes.as_ref().filter(|_| agreement.is_some()) {
        let (set, _) = run_set(scenes, &conditions, a.rapier_seeds);
        eprintln!(
            "tune {}: Rapier, seeds {} ({} runs per gains)",
            a.controller.name(),
            a.rapier_seeds,
            set.len()
        );
        let d = run_report(&set, &default_x)?;
        let t = match d {
            Some(_) => run_report(&set, &chosen.x)?,
            None => None,
        };
        match (d, t) {
            (Some(d), Some(t)) => on_rapier = Some((d, t)),
            _ => report_stopped = true,
        }
    }
    let report_state = if interrupted {
        "not run"
    } else if report_stopped {
        "interrupted"
    } else {
        "done"
    };
    let hard = a.max_factor;
    let restarts_json: Vec<Value> = tuned
        .restarts
        .iter()
        .enumerate()
        .map(|(i, r)| {
            json!({
                "restart": r.restart, "seed": r.seed, "stop": r.stop,
                "stop_generation": r.stop_generation(), "generations": r.generations,
                "evaluations": r.trials.len(),
                "best_evaluation": r.best().map(|b| b.index),
                "train": r.best().map(|b| eval_json(&b.eval)),
                "holdout": holdout[i].as_ref().map(eval_json),
                "best_by_generation": r.best_by_generation,
                "widened": r.widened.iter().map(|w| json!({
                    "parameter": p_names[w.parameter], "side": w.side, "generation": w.generation,
                    "from": w.from, "to": w.to})).collect::<Vec<_>>(),
                "binding": r.binding.iter().map(|b| json!({
                    "parameter": p_names[b.parameter], "side": b.side, "factor": b.factor,
                    "at_hard_limit": b.at_hard_limit})).collect::<Vec<_>>(),
                "tuned_gains": r.best().map(|b| space.values(&b.x)),
            })
        })
        .collect();
    let agreement_json = agreement.as_ref().map(|g| {
        json!({
            "holdout_costs": g.holdout, "train_costs": g.train,
            "spread_holdout": g.spread_holdout, "spread_train": g.spread_train,
            "tolerance": a.agree / 100.0, "converged": g.converged, "why": g.why,
            "chosen_restart": g.chosen,
        })
    });
    let chosen_holdout = agreement.as_ref().and_then(|g| holdout[g.chosen].clone());
    let mut result = head(!interrupted && !report_stopped, report_state);
    let extra = json!({
        "objective": objective,
        "search": options,
        "search_wall_s": search_s,
        "parameters": p_names,
        "base_gains": space.values(&default_x),
        "tuned_gains": space.values(&chosen.x),
        "chosen_restart": chosen.restart,
        "evaluations": trials.len(),
        "best_evaluation": chosen.index,
        "converged": agreement.as_ref().map(|g| g.converged),
        "agreement": agreement_json,
        "restarts": restarts_json,
        "train": {"default": default_train.as_ref().map(eval_json), "tuned": eval_json(&chosen.eval)},
        "holdout": holdout_default.as_ref().zip(chosen_holdout.as_ref()).map(|(d, t)| json!({
            "seeds": a.holdout, "result": {"default": eval_json(d), "tuned": eval_json(t)}})),
        "rapier": on_rapier.as_ref().map(|(d, t)| json!({
            "seeds": a.rapier_seeds, "result": {"default": eval_json(d), "tuned": eval_json(t)}})),
    });
    if let (Some(r), Some(e)) = (result.as_object_mut(), extra.as_object()) {
        r.extend(e.clone());
    }
    // The report, printed and written.
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Tuning {} on `{}`\n",
        a.controller.name(),
        a.scene.display()
    );
    let _ = writeln!(
        md,
        "`{}`\n\nScene hash {}, search on {}, training seeds {}{}, held-out seeds {}. Particle swarm of {} particles, at most {} evaluations per restart; a restart stops when its best cost improves by at most {} (relative) over {} generations. Multipliers start within x{INITIAL_FACTOR:.0}; a bound the best point sits on is widened x2, up to x{hard:.0}. Search wall time {:.0} s ({} evaluations, {} read back).\n",
        command.join(" "),
        spec.scene_hash,
        a.engine.name(),
        a.seeds,
        if conditions.vary.is_empty() {
            String::new()
        } else {
            format!(
                " x {} conditions ({})",
                conditions.len(),
                (0..conditions.len())
                    .map(|i| conditions.describe(i))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        },
        a.holdout,
        a.particles,
        a.budget,
        a.tol,
        a.patience,
        search_s,
        trials.len(),
        resumed.rows.len()
    );
    let _ = writeln!(
        md,
        "| restart | swarm seed | stop | at generation | evaluations | best (evaluation) | training cost | held-out cost |\n|---|---|---|---|---|---|---|---|"
    );
    let f4 = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
    for (i, r) in tuned.restarts.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            r.restart,
            r.seed,
            r.stop.name(),
            r.stop_generation(),
            r.trials.len(),
            r.best().map_or("-".into(), |b| b.index.to_string()),
            f4(r.best().map(|b| b.eval.cost)),
            f4(holdout[i].as_ref().map(|e| e.cost)),
        );
    }
    let _ = writeln!(
        md,
        "| untuned | | | | | | {} | {} |\n",
        f4(default_train.as_ref().map(|e| e.cost)),
        f4(holdout_default.as_ref().map(|e| e.cost))
    );
    match &agreement {
        Some(g) => {
            let _ = writeln!(
                md,
                "Spread of the restarts' best costs ((max - min) / min): training {:.2} %, held-out {}. **{}**: {}. Chosen: restart {} (the lowest held-out cost).\n",
                g.spread_train * 100.0,
                g.spread_holdout
                    .map_or("-".into(), |s| format!("{:.2} %", s * 100.0)),
                if g.converged {
                    "Converged"
                } else {
                    "Not converged"
                },
                g.why,
                g.chosen
            );
        }
        None => {
            let _ = writeln!(
                md,
                "Interrupted ({report_state} report): no verdict on convergence; the best gains so far (restart {}, evaluation {}) are in gains.toml; the same command resumes.\n",
                chosen.restart, chosen.index
            );
        }
    }
    if let Some((d, t)) = &on_rapier {
        let _ = writeln!(
            md,
            "On Rapier, seeds {}: untuned {:.4}, tuned {:.4}.\n",
            a.rapier_seeds, d.cost, t.cost
        );
    }
    let _ = writeln!(md, "## Bounds\n");
    for r in &tuned.restarts {
        let _ = writeln!(
            md,
            "- restart {}: {}.",
            r.restart,
            bounds_text(r, &p_names, hard)
        );
    }
    let _ = writeln!(
        md,
        "\n## Tuned gains (restart {}, evaluation {})\n\n| gain | untuned | tuned | multiplier |\n|---|---|---|---|",
        chosen.restart, chosen.index
    );
    let base = space.values(&default_x);
    let tunedv = space.values(&chosen.x);
    for ((n, b), t) in p_names.iter().zip(&base).zip(&tunedv) {
        let _ = writeln!(md, "| {n} | {b:.5} | {t:.5} | {:.3} |", t / b);
    }
    write_atomic(&a.out.join("report.md"), md.as_bytes())?;
    for r in &tuned.restarts {
        eprintln!(
            "tune {} restart {} (seed {}): {} at generation {}, {} evaluations, best training cost {:.4}{}",
            a.controller.name(),
            r.restart,
            r.seed,
            r.stop.name(),
            r.stop_generation(),
            r.trials.len(),
            r.best().map_or(f64::NAN, |b| b.eval.cost),
            holdout[r.restart]
                .as_ref()
                .map_or(String::new(), |e| format!(", held-out {:.4}", e.cost))
        );
    }
    if let Some(g) = &agreement {
        eprintln!(
            "tune {}: {}: {}; chosen restart {}",
            a.controller.name(),
            if g.converged {
                "converged"
            } else {
                "not converged"
            },
            g.why,
            g.chosen
        );
    }
    let header = format!(
        "{} gains tuned by `{}`\nrestart {} of {}, evaluation {}: mean cost on the training runs {:.6} (untuned {:.6}){}",
        a.controller.name(),
        command.join(" "),
        chosen.restart,
        tuned.restarts.len(),
        chosen.index,
        chosen.eval.cost,
        default_train.as_ref().map_or(f64::NAN, |e| e.cost),
        match (&holdout_default, &chosen_holdout) {
            (Some(d), Some(t)) => format!(
                "\nheld-out seeds {}: {:.6} (untuned {:.6}); {}",
                a.holdout,
                t.cost,
                d.cost,
                agreement.as_ref().map_or("", |g| g.why.as_str())
            ),
            _ if report_stopped => {
                "\ninterrupted during the report: not checked on held-out seeds".into()
            }
            _ => "\ninterrupted: not checked on held-out seeds".into(),
        }
    );
    write_atomic(
        &a.out.join("gains.toml"),
        space.gains(&chosen.x).to_toml(&header).as_bytes(),
    )?;
    write_json(&result)?;
    if report_stopped {
        return Err(Failure::Interrupted(format!(
            "{} during the report: the search finished ({} evaluations); tuned gains in {}; the same command redoes the report",
            interrupted_by().unwrap_or_else(|| "interrupted".into()),
            trials.len(),
            a.out.join("gains.toml").display(),
        )));
    }
    if let Some(why) = &tuned.interrupted {
        return Err(Failure::Interrupted(format!(
            "{why}: {} evaluations done (rows in {}); best gains so far in {}; the same command resumes",
            trials.len(),
            csv_path.display(),
            a.out.join("gains.toml").display()
        )));
    }
    Ok(json!({
        "out": a.out, "controller": a.controller.name(), "evaluations": trials.len(),
        "restarts": tuned.restarts.iter().map(|r| json!({"stop": r.stop, "generation": r.stop_generation(),
            "train": r.best().map(|b| b.eval.cost), "holdout": holdout[r.restart].as_ref().map(|e| e.cost)})).collect::<Vec<_>>(),
        "converged": agreement.as_ref().map(|g| g.converged),
        "chosen_restart": chosen.restart,
        "train": {"default": default_train.map(|e| e.cost), "tuned": chosen.eval.cost},
        "holdout": holdout_default.zip(chosen_holdout).map(|(d, t)| json!({"default": d.cost, "tuned": t.cost})),
        "rapier": on_rapier.map(|(d, t)| json!({"default": d.cost, "tuned": t.cost})),
    }))
}
