//! `uam tune` as one call ([`run_tune`]): one controller's gains tuned on training runs by
//! particle swarm, with a stopping rule, bounds that widen, restarts, conditions (`--vary`)
//! and resumption, then checked on held-out seeds and on Rapier (documented in
//! `docs/studies.md`). `uam tune` and `uam.tune` (Python) are this function.

use std::path::PathBuf;
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use uam_control::ControllerKind;
use uam_run::limits;
use uam_run::output::{
    FolderLock, check_distinct, lock_folder, output_failed, remove_stale_temporaries, write_atomic,
};
use uam_run::scene::{EngineKind, Scene};
use uam_run::simulate::{Overrides, Prepared, prepare};

use crate::batch::{self, StopCheck};
use crate::driver::{DriverError, Progress};
use crate::sweep::SeedRange;
use crate::tune::{
    EvalStop, Evaluation, GainSpace, LineFile, Objective, Resumed, TUNE_FORMAT, Trial, TrialTable,
    TuneSpec, check_folder, evaluate, gains_key,
};
use crate::tune_conditions::Conditions;
use crate::tune_markdown::{ReportParts, markdown};
use crate::tune_plots::tune_convergence;
use crate::tune_report::{
    AgreementReport, BindingReport, DefaultTuned, RestartReport, SeedsResult, TrainResult,
    TuneReport, TuneResult, WideningReport,
};
use crate::tune_search::{
    INITIAL_FACTOR, Restart, SearchOptions, StopReason, Tuned, search, spread,
};
use crate::vary::Vary;

/// A tuning's inputs (the options of `uam tune`).
#[derive(Debug, Clone)]
pub struct TuneRequest {
    /// The scene file.
    pub scene: PathBuf,
    /// Whose gains.
    pub controller: ControllerKind,
    /// The folder (created; the same request on the same folder resumes).
    pub out: PathBuf,
    /// Evaluations per restart at most.
    pub budget: usize,
    /// Particles of the swarm.
    pub particles: usize,
    /// A restart stops when its best cost improved by at most this fraction over `patience`
    /// generations.
    pub tol: f64,
    /// Generations of the stopping rule.
    pub patience: usize,
    /// Restarts (swarm seeds `seed`, `seed + 1`, ...).
    pub restarts: usize,
    /// The restarts agree when their held-out costs lie within this many per cent.
    pub agree: f64,
    /// Hard limit of a widened bound: a multiplier stays within [1/F, F].
    pub max_factor: f64,
    /// Varied scene keys: the objective is averaged over every combination.
    pub vary: Vec<Vary>,
    /// Training seeds.
    pub seeds: SeedRange,
    /// Held-out seeds.
    pub holdout: SeedRange,
    /// Seeds of the report on Rapier.
    pub rapier_seeds: SeedRange,
    /// Skip the report on Rapier.
    pub no_rapier: bool,
    /// Engine of the search.
    pub engine: EngineKind,
    /// Seed of the first restart's swarm.
    pub seed: u64,
    /// Simulated duration (s), overriding the scene's.
    pub duration: Option<f64>,
    /// The robot's URDF, overriding the scene's.
    pub robot: Option<PathBuf>,
    /// `--package-path`: folders searched first for the robot's `package://` meshes.
    pub package_paths: Vec<PathBuf>,
    /// Runs at once (0: one per core).
    pub jobs: usize,
    /// The command line (or call), recorded in `tune.json`, `report.md` and `gains.toml`.
    pub command: Vec<String>,
}

/// The most restarts of one tuning.
const MAX_RESTARTS: usize = 1000;

impl TuneRequest {
    /// The search's settings this request asks for (the initial bound the default).
    pub fn search_options(&self) -> SearchOptions {
        SearchOptions {
            budget: self.budget,
            particles: self.particles,
            seed: self.seed,
            restarts: self.restarts,
            tol: self.tol,
            patience: self.patience,
            initial_factor: INITIAL_FACTOR,
            max_factor: self.max_factor,
        }
    }
}

/// The scenes of one engine: one prepared scene per condition, written to
/// `DIR/scenes/<name><suffix>.toml`.
fn engine_scenes(
    a: &TuneRequest,
    conditions: &Conditions,
    texts: &[String],
    name: &str,
) -> anyhow::Result<Vec<Prepared>> {
    let dir = a.out.join("scenes");
    uam_run::nofollow::create_dir_all(&dir)
        .with_context(|| format!("cannot create {}", dir.display()))?;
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
                    package_paths: a.package_paths.clone(),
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

/// The comparison of the restarts on the held-out runs.
pub(crate) struct Agreement {
    pub(crate) holdout: Vec<f64>,
    pub(crate) train: Vec<f64>,
    pub(crate) chosen: usize,
    pub(crate) spread_holdout: Option<f64>,
    pub(crate) spread_train: f64,
    pub(crate) converged: bool,
    pub(crate) why: String,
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

fn check_options(a: &TuneRequest, runs_per_eval: u64) -> Result<(), DriverError> {
    let o = a.search_options();
    // The default and each restart's gains, over every seed and condition.
    let variants = runs_per_eval / a.seeds.len().max(1);
    check_search(
        &o,
        a.agree,
        runs_per_eval,
        &[
            ("--holdout", a.holdout.len()),
            ("--rapier-seeds", a.rapier_seeds.len()),
        ],
        variants,
    )
    .map_err(DriverError::Usage)
}

/// The search's settings checked, as every tuning (the paper robot's and any robot's) checks
/// them before any work: `tol` in [0, 1), `agree_pct` > 0, `max_factor` from the initial bound
/// to 1e6, 1 to 1000 restarts, a patience of 1 to 10000 generations, the swarm and the budget
/// within `limits::tuning` for `runs_per_eval` runs an evaluation, and each report's seeds
/// (`reports`: its option and its number of seeds, run `variants` times each for the untuned
/// and every restart's gains) within `limits::plan_runs`. The CLI's parsers check the first
/// three first, with their own messages; a library caller (Python) hears of them here.
pub fn check_search(
    o: &SearchOptions,
    agree_pct: f64,
    runs_per_eval: u64,
    reports: &[(&str, u64)],
    variants: u64,
) -> anyhow::Result<()> {
    if !(o.tol.is_finite() && (0.0..1.0).contains(&o.tol)) {
        return Err(anyhow!(
            "tol {}: a relative improvement in [0, 1) (1e-3 is 0.1 %)",
            o.tol
        ));
    }
    if !(agree_pct.is_finite() && agree_pct > 0.0) {
        return Err(anyhow!("agree {agree_pct} %: must be positive"));
    }
    if !(o.max_factor.is_finite() && (INITIAL_FACTOR..=1e6).contains(&o.max_factor)) {
        return Err(anyhow!(
            "max_factor {}: must be at least the initial bound {INITIAL_FACTOR} and at most 1e6",
            o.max_factor
        ));
    }
    if o.restarts == 0 || o.restarts > MAX_RESTARTS {
        return Err(anyhow!(
            "--restarts {}: must be 1 to {MAX_RESTARTS}",
            o.restarts
        ));
    }
    if o.patience == 0 || o.patience > 10_000 {
        return Err(anyhow!(
            "--patience {}: must be 1 to 10000 generations",
            o.patience
        ));
    }
    let runs = runs_per_eval.saturating_mul(o.restarts as u64);
    limits::tuning(o.particles as u64, o.budget as u64, runs).map_err(|e| anyhow!(e))?;
    for (option, seeds) in reports {
        limits::plan_runs(option, *seeds, o.restarts + 1, variants).map_err(anyhow::Error::from)?;
    }
    Ok(())
}

/// Tunes `a.controller`'s gains into `a.out` (or resumes a tuning there): `tune.csv`, the
/// scenes, `convergence.png`, `report.md`, `gains.toml` and `tune.json` ([`TuneReport`], also
/// returned). `stop` is asked before each run and every control period; a stop ends it with
/// [`DriverError::Interrupted`] after writing the best gains so far (the same request
/// resumes).
///
/// The stages, in order: `plan` (every input checked before `--out` is created),
/// `open_folder` (the folder claimed, its scenes written, `tune.csv` read back),
/// `search_gains` (the swarm's generations evaluated and appended to `tune.csv`),
/// `rewrite_csv` (`tune.csv` whole and in order), `plot_convergence`,
/// `check_gains` (held-out seeds, the restarts' agreement, Rapier), `tune_report`
/// (`tune.json`'s content), `write_outputs` (`report.md`, `gains.toml`, `tune.json`) and
/// `ending` (an interrupted tuning's error).
pub fn run_tune(
    a: &TuneRequest,
    stop: StopCheck<'_>,
    progress: &dyn Progress,
) -> Result<TuneReport, DriverError> {
    let plan = plan(a)?;
    let folder = open_folder(a, &plan, progress)?;
    write_json(a, &head(a, &plan, false, "not run"))?;
    let searched = search_gains(a, &plan, &folder, stop, progress)?;
    let trials = searched.tuned.trials();
    rewrite_csv(a, &folder, &searched.tuned, &trials, progress)?;
    if let Some(why) = &searched.tuned.failed {
        return Err(DriverError::Usage(anyhow!("tune: {why}")));
    }
    let Some(overall) = trials
        .iter()
        .copied()
        .min_by(|x, y| x.eval.cost.total_cmp(&y.eval.cost))
    else {
        return Err(DriverError::Interrupted(format!(
            "{}: no evaluation finished",
            stop().unwrap_or_default()
        )));
    };
    // Every write from here on comes after the search: a failure is an output failure.
    plot_convergence(a, &folder, &searched.tuned)?;
    let checked = check_gains(a, &plan, &folder, &searched.tuned, overall, stop, progress)?;
    let result = tune_report(a, &plan, &folder, &searched, &checked);
    write_outputs(a, &plan, &folder, &searched, &checked, &result, progress)?;
    ending(a, &folder, &searched.tuned, &checked, stop)?;
    Ok(result)
}

/// What [`plan`] checked before `--out` is touched.
struct Plan {
    /// The combinations of `--vary`.
    conditions: Conditions,
    /// Each engine's scene text per condition: the search's engine first, then Rapier unless
    /// `--no-rapier`.
    texts: Vec<Vec<String>>,
    /// The swarm's options.
    options: SearchOptions,
    /// What `tune.csv` and `tune.json` are sealed with (a resumed tuning must match it).
    spec: TuneSpec,
}

/// The files of a tuning's folder, relative to it: `tune.json`, `tune.csv`, ... and each
/// engine's scene per condition.
fn output_names(conditions: &Conditions) -> Vec<String> {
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
    names
}

/// Stage 1, before `--out` is created: the options, `--vary`'s keys, the scene, robot and
/// sizes on every engine of the tuning, the outputs apart from the inputs; the scene texts of
/// every condition and the spec of the tuning.
fn plan(a: &TuneRequest) -> Result<Plan, DriverError> {
    crate::vary::check_distinct(&a.vary).map_err(anyhow::Error::from)?;
    let variant_count =
        limits::variants(a.vary.iter().map(|v| v.values.len())).map_err(anyhow::Error::from)?;
    check_options(a, a.seeds.len().saturating_mul(variant_count))?;
    let conditions = Conditions::new(&a.vary);
    let engines = if a.no_rapier {
        vec![a.engine]
    } else {
        vec![a.engine, EngineKind::Rapier]
    };
    let names = output_names(&conditions);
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
                package_paths: a.package_paths.clone(),
            },
        )?;
        batch::check_runs(&p)?;
        check_distinct(&outputs, &p.input_files())?;
        scene_hash = p.scene_hash.clone();
        let base_text = Scene::read_text(&a.scene).map_err(anyhow::Error::from)?;
        let run = crate::tune_conditions::RunOptions {
            robot: a.robot.as_deref(),
            package_paths: &a.package_paths,
            duration: a.duration,
            controller: a.controller,
        };
        texts.push(conditions.texts(&base_text, &a.scene, *engine, &run)?);
    }
    let options = a.search_options();
    let spec = TuneSpec {
        scene_hash,
        controller: a.controller,
        engine: a.engine,
        duration: a.duration,
        robot: a.robot.clone(),
        seeds: a.seeds,
        vary: a.vary.clone(),
        objective: Objective::default(),
        search: options,
    };
    Ok(Plan {
        conditions,
        texts,
        options,
        spec,
    })
}

/// The tuning's folder once [`open_folder`] claimed it.
struct Folder {
    /// Held until the tuning ends.
    _lock: FolderLock,
    /// The folder holds this tuning's earlier rows.
    resuming: bool,
    /// The search engine's scene per condition.
    train_scenes: Vec<Prepared>,
    /// Rapier's scene per condition, unless `--no-rapier`.
    rapier_scenes: Option<Vec<Prepared>>,
    /// The gains searched.
    space: GainSpace,
    /// Every training run (condition x seed, seeds slowest).
    train_set: Vec<Prepared>,
    /// `tune.csv`'s columns.
    table: TrialTable,
    /// `DIR/tune.csv`.
    csv_path: PathBuf,
    /// The rows read back from `tune.csv` (none when not resuming).
    resumed: Resumed,
    /// Bytes of `tune.csv`'s whole lines read back.
    whole_len: u64,
    /// The runs' thread pool.
    pool: rayon::ThreadPool,
    /// Its threads.
    jobs: usize,
}

/// Stage 2: the folder claimed (its scenes' folder never a link, its lock taken, a resumed
/// tuning checked to be this one, dead writers' temporaries removed), each engine's scenes
/// written and prepared, and `tune.csv`'s whole rows read back when resuming; the pool of at
/// most a generation's runs at once.
fn open_folder(
    a: &TuneRequest,
    plan: &Plan,
    progress: &dyn Progress,
) -> Result<Folder, DriverError> {
    // The scenes' folder is the tuning's own: never one reached through a link (its files and
    // the tuning's were checked with the inputs in `plan`).
    uam_run::nofollow::check_outputs(&[(a.out.join("scenes"), uam_run::nofollow::Expect::Folder)])?;
    let lock = lock_folder(&a.out, &a.command.join(" "))?;
    let resuming = check_folder(&a.out, &plan.spec)?;
    // The folder is ours: a temporary file in it is a dead writer's.
    for d in [a.out.clone(), a.out.join("scenes")] {
        remove_stale_temporaries(&d)?;
    }
    let train_scenes = engine_scenes(a, &plan.conditions, &plan.texts[0], "train")?;
    let rapier_scenes = if a.no_rapier {
        None
    } else {
        Some(engine_scenes(
            a,
            &plan.conditions,
            &plan.texts[1],
            "rapier",
        )?)
    };
    let space = GainSpace::new(a.controller, &train_scenes[0].controller);
    let (train_set, run_names) = run_set(&train_scenes, &plan.conditions, a.seeds);
    let table = TrialTable::new(&space, &run_names, &plan.spec.seal());
    let csv_path = a.out.join("tune.csv");
    let (resumed, whole_len) = if resuming {
        let (rows, len) = table.read(&csv_path)?;
        (Resumed::new(rows), len)
    } else {
        (Resumed::default(), 0)
    };
    // A generation's runs at once at most: its particles on every training run.
    let (pool, jobs, capped) = batch::pool(a.jobs, a.particles.saturating_mul(train_set.len()))?;
    if let Some(why) = capped {
        progress.note(&format!("warning: {why}"));
    }
    Ok(Folder {
        _lock: lock,
        resuming,
        train_scenes,
        rapier_scenes,
        space,
        train_set,
        table,
        csv_path,
        resumed,
        whole_len,
        pool,
        jobs,
    })
}

/// `tune.json`'s part known before the search: the request, `complete` and the report's
/// state (`report`), without a result.
fn head(a: &TuneRequest, plan: &Plan, complete: bool, report: &str) -> TuneReport {
    TuneReport {
        format: TUNE_FORMAT.to_string(),
        spec: plan.spec.clone(),
        command: a.command.clone(),
        scene_file: a.scene.clone(),
        controller: a.controller.name().to_string(),
        engine: a.engine.name().to_string(),
        training_seeds: a.seeds,
        conditions: plan.conditions.entries(),
        complete,
        report: report.to_string(),
        result: None,
    }
}

/// Writes `DIR/tune.json`.
fn write_json(a: &TuneRequest, v: &TuneReport) -> anyhow::Result<()> {
    write_atomic(&a.out.join("tune.json"), v.to_json()?.as_bytes())
}

/// What [`search_gains`] left.
struct Searched {
    /// The restarts, their trials and why each stopped.
    tuned: Tuned,
    /// Wall time of the search (s).
    search_s: f64,
}

/// Stage 3: the swarm's restarts and generations, each particle's gains evaluated on every
/// training run on the pool (an evaluation read back from `tune.csv` is reused, not rerun),
/// each trial appended to `tune.csv` as it finishes (a row that cannot be appended stops the
/// search: an output failure) and a progress line per generation.
fn search_gains(
    a: &TuneRequest,
    plan: &Plan,
    folder: &Folder,
    stop: StopCheck<'_>,
    progress: &dyn Progress,
) -> Result<Searched, DriverError> {
    let Folder {
        space,
        table,
        csv_path,
        resumed,
        train_set,
        ..
    } = folder;
    let objective = plan.spec.objective;
    // tune.csv: its whole lines kept and appended to when resuming (a line cut short by a
    // crash is dropped), else begun with its header.
    let csv = LineFile::open(csv_path, folder.whole_len, &table.header())?;
    let started = std::time::Instant::now();
    let best_so_far = Mutex::new((usize::MAX, f64::INFINITY));
    // The first row that could not be appended (the search stops at it): an output failure.
    let append_failed: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let sink = |t: &Trial| -> anyhow::Result<()> {
        if !resumed.has(t, &space.values(&t.x), csv_path)?
            && let Err(e) = csv.append(&table.line(space, t))
        {
            let why = format!("{e:#}");
            append_failed
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get_or_insert(e);
            return Err(anyhow!(why));
        }
        let mut best = best_so_far.lock().unwrap_or_else(|e| e.into_inner());
        if best.0 != t.restart {
            *best = (t.restart, f64::INFINITY);
        }
        best.1 = best.1.min(t.eval.cost);
        if (t.index + 1).is_multiple_of(a.particles) {
            progress.note(&format!(
                "tune {} restart {}: generation {}, {} of at most {} evaluations, best cost {:.4}, {:.0} s",
                a.controller.name(),
                t.restart,
                t.generation,
                t.index + 1,
                a.budget,
                best.1,
                started.elapsed().as_secs_f64()
            ));
        }
        Ok(())
    };
    let evaluator = |x: &[f64]| -> Result<Evaluation, EvalStop> {
        let key = gains_key(&space.values(x));
        if let Some(e) = resumed.cache.get(&key) {
            return Ok(e);
        }
        let e = evaluate(&space.gains(x), train_set, &objective, stop)?;
        resumed.cache.insert(key, e.clone());
        Ok(e)
    };
    if folder.resuming {
        progress.note(&format!(
            "tune {}: resuming {}: {} evaluations read back from tune.csv",
            a.controller.name(),
            a.out.display(),
            resumed.rows.len()
        ));
    }
    progress.note(&format!(
        "tune {}: {} parameters, {} restart(s) of at most {} evaluations x {} training runs ({} seeds x {} conditions) on {} ({} threads); stop after {} generations without a relative improvement above {}",
        a.controller.name(),
        space.dim(),
        a.restarts,
        a.budget,
        train_set.len(),
        a.seeds.len(),
        plan.conditions.len(),
        a.engine.name(),
        folder.jobs,
        a.patience,
        a.tol
    ));
    let tuned = folder
        .pool
        .install(|| search(space.dim(), &plan.options, &evaluator, &sink));
    drop(csv);
    if let Some(e) = append_failed
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
    {
        return Err(DriverError::Output(output_failed(anyhow!(
            "{e:#}; the search stopped there (the whole rows before it are kept; the same command resumes)"
        ))));
    }
    Ok(Searched {
        tuned,
        search_s: started.elapsed().as_secs_f64(),
    })
}

/// Stage 4: `tune.csv` again, whole and in order (restart, evaluation). A finished search
/// asked for every row this tuning wrote, so a row read back that it did not ask for is none
/// of this tuning's and is dropped; an interrupted one may not have reached a row yet, so the
/// appended file is then kept as it is.
fn rewrite_csv(
    a: &TuneRequest,
    folder: &Folder,
    tuned: &Tuned,
    trials: &[&Trial],
    progress: &dyn Progress,
) -> Result<(), DriverError> {
    let asked: std::collections::HashSet<(usize, usize)> =
        trials.iter().map(|t| (t.restart, t.index)).collect();
    let stray: Vec<usize> = folder
        .resumed
        .rows
        .iter()
        .filter(|(k, _)| !asked.contains(k))
        .map(|(_, (_, line))| *line)
        .collect();
    let finished = tuned.interrupted.is_none() && tuned.failed.is_none();
    if stray.is_empty() || finished {
        if !stray.is_empty() {
            let mut lines = stray.clone();
            lines.sort_unstable();
            progress.note(&format!(
                "tune {}: dropped {} row(s) of {} that the search never asked for (lines {})",
                a.controller.name(),
                lines.len(),
                folder.csv_path.display(),
                lines
                    .iter()
                    .map(|l| l.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        write_atomic(
            &folder.csv_path,
            folder.table.text(&folder.space, trials).as_bytes(),
        )
        .map_err(output_failed)?;
    }
    Ok(())
}

/// Stage 5: `convergence.png`, each restart's best cost by generation.
fn plot_convergence(a: &TuneRequest, folder: &Folder, tuned: &Tuned) -> Result<(), DriverError> {
    tune_convergence(
        &a.out.join("convergence.png"),
        &format!(
            "tuning {} on {} ({} training runs)",
            a.controller.name(),
            a.engine.name(),
            folder.train_set.len()
        ),
        a.particles,
        &tuned.restarts,
    )
    .map_err(output_failed)?;
    Ok(())
}

/// What [`check_gains`] found.
struct Checked<'t> {
    /// The untuned gains on the training runs (restart 0's first evaluation).
    default_train: Option<Evaluation>,
    /// The untuned gains on the held-out runs.
    holdout_default: Option<Evaluation>,
    /// Each restart's best gains on the held-out runs.
    holdout: Vec<Option<Evaluation>>,
    /// The restarts compared on the held-out runs (none when interrupted).
    agreement: Option<Agreement>,
    /// The chosen gains: the restart best on held-out runs, else the best trial so far.
    chosen: &'t Trial,
    /// The chosen restart's gains on the held-out runs.
    chosen_holdout: Option<Evaluation>,
    /// The untuned and the chosen gains on Rapier.
    on_rapier: Option<(Evaluation, Evaluation)>,
    /// The search was interrupted (no report ran).
    interrupted: bool,
    /// A stop came during the reports.
    report_stopped: bool,
}

impl Checked<'_> {
    /// `tune.json`'s `report`: `not run`, `interrupted` or `done`.
    fn report_state(&self) -> &'static str {
        if self.interrupted {
            "not run"
        } else if self.report_stopped {
            "interrupted"
        } else {
            "done"
        }
    }
}

/// Stage 6, the converge check: every restart's best gains and the untuned ones on the
/// held-out seeds, whether the restarts agree there ([`agreement`]) and which gains are
/// chosen, then the untuned and the chosen gains on Rapier; skipped when the search was
/// interrupted, and a stop during them ends them.
fn check_gains<'t>(
    a: &TuneRequest,
    plan: &Plan,
    folder: &Folder,
    tuned: &'t Tuned,
    overall: &'t Trial,
    stop: StopCheck<'_>,
    progress: &dyn Progress,
) -> Result<Checked<'t>, DriverError> {
    let conditions = &plan.conditions;
    let objective = plan.spec.objective;
    let default_x = vec![0.0; folder.space.dim()];
    let default_train = tuned
        .restarts
        .first()
        .and_then(|r| r.trials.iter().find(|t| t.index == 0))
        .map(|t| t.eval.clone());
    let interrupted = tuned.interrupted.is_some();
    let run_report = |set: &[Prepared], x: &[f64]| -> Result<Option<Evaluation>, DriverError> {
        match folder
            .pool
            .install(|| evaluate(&folder.space.gains(x), set, &objective, stop))
        {
            Ok(e) => Ok(Some(e)),
            Err(EvalStop::Interrupted(_)) => Ok(None),
            Err(EvalStop::Failed(w)) => Err(DriverError::Usage(anyhow!(w))),
        }
    };
    let mut report_stopped = false;
    let mut holdout_default = None;
    let mut holdout: Vec<Option<Evaluation>> = vec![None; tuned.restarts.len()];
    let (holdout_set, _) = run_set(&folder.train_scenes, conditions, a.holdout);
    if !interrupted {
        progress.note(&format!(
            "tune {}: held-out seeds {} ({} runs per gains)",
            a.controller.name(),
            a.holdout,
            holdout_set.len()
        ));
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
        agreement(tuned, &holdout, a.agree)
    };
    let chosen = agreement
        .as_ref()
        .and_then(|g| tuned.restarts[g.chosen].best())
        .unwrap_or(overall);
    let mut on_rapier = None;
    if let Some(scenes) = folder
        .rapier_scenes
        .as_ref()
        .filter(|_| agreement.is_some())
    {
        let (set, _) = run_set(scenes, conditions, a.rapier_seeds);
        progress.note(&format!(
            "tune {}: Rapier, seeds {} ({} runs per gains)",
            a.controller.name(),
            a.rapier_seeds,
            set.len()
        ));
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
    let chosen_holdout = agreement.as_ref().and_then(|g| holdout[g.chosen].clone());
    Ok(Checked {
        default_train,
        holdout_default,
        holdout,
        agreement,
        chosen,
        chosen_holdout,
        on_rapier,
        interrupted,
        report_stopped,
    })
}

/// Stage 7: `tune.json`'s content ([`TuneReport`]): the request, each restart (its stop,
/// widened and binding bounds, best gains, training and held-out costs), the agreement and
/// the chosen gains against the untuned ones on the training, held-out and Rapier runs.
fn tune_report(
    a: &TuneRequest,
    plan: &Plan,
    folder: &Folder,
    searched: &Searched,
    checked: &Checked<'_>,
) -> TuneReport {
    let Searched { tuned, search_s } = searched;
    let space = &folder.space;
    let p_names = space.names();
    let chosen = checked.chosen;
    let restarts_report: Vec<RestartReport> = tuned
        .restarts
        .iter()
        .enumerate()
        .map(|(i, r)| RestartReport {
            restart: r.restart,
            seed: r.seed,
            stop: r.stop,
            stop_generation: r.stop_generation(),
            generations: r.generations,
            evaluations: r.trials.len(),
            best_evaluation: r.best().map(|b| b.index),
            train: r.best().map(|b| b.eval.clone()),
            holdout: checked.holdout[i].clone(),
            best_by_generation: r.best_by_generation.clone(),
            widened: r
                .widened
                .iter()
                .map(|w| WideningReport {
                    parameter: p_names[w.parameter].clone(),
                    side: w.side,
                    generation: w.generation,
                    from: w.from,
                    to: w.to,
                })
                .collect(),
            binding: r
                .binding
                .iter()
                .map(|b| BindingReport {
                    parameter: p_names[b.parameter].clone(),
                    side: b.side,
                    factor: b.factor,
                    at_hard_limit: b.at_hard_limit,
                })
                .collect(),
            tuned_gains: r.best().map(|b| space.values(&b.x)),
        })
        .collect();
    let agreement_report = checked.agreement.as_ref().map(|g| AgreementReport {
        holdout_costs: g.holdout.clone(),
        train_costs: g.train.clone(),
        spread_holdout: g.spread_holdout,
        spread_train: g.spread_train,
        tolerance: a.agree / 100.0,
        converged: g.converged,
        why: g.why.clone(),
        chosen_restart: g.chosen,
    });
    let pair = |seeds: SeedRange, d: &Evaluation, t: &Evaluation| SeedsResult {
        seeds,
        result: DefaultTuned {
            default: d.clone(),
            tuned: t.clone(),
        },
    };
    let mut result = head(
        a,
        plan,
        !checked.interrupted && !checked.report_stopped,
        checked.report_state(),
    );
    result.result = Some(TuneResult {
        objective: plan.spec.objective,
        search: plan.options,
        search_wall_s: *search_s,
        parameters: p_names.clone(),
        base_gains: space.values(&vec![0.0; space.dim()]),
        tuned_gains: space.values(&chosen.x),
        chosen_restart: chosen.restart,
        evaluations: tuned.trials().len(),
        best_evaluation: chosen.index,
        converged: checked.agreement.as_ref().map(|g| g.converged),
        agreement: agreement_report,
        restarts: restarts_report,
        train: TrainResult {
            default: checked.default_train.clone(),
            tuned: chosen.eval.clone(),
        },
        holdout: checked
            .holdout_default
            .as_ref()
            .zip(checked.chosen_holdout.as_ref())
            .map(|(d, t)| pair(a.holdout, d, t)),
        rapier: checked
            .on_rapier
            .as_ref()
            .map(|(d, t)| pair(a.rapier_seeds, d, t)),
    });
    result
}

/// Stage 8: `report.md` (written by `tune_markdown.rs`), a progress line per restart and one
/// for the agreement, `gains.toml` (the chosen gains, headed by what they scored) and
/// `tune.json`.
fn write_outputs(
    a: &TuneRequest,
    plan: &Plan,
    folder: &Folder,
    searched: &Searched,
    checked: &Checked<'_>,
    result: &TuneReport,
    progress: &dyn Progress,
) -> Result<(), DriverError> {
    let Searched { tuned, search_s } = searched;
    let space = &folder.space;
    let chosen = checked.chosen;
    let default_x = vec![0.0; space.dim()];
    let md = markdown(&ReportParts {
        a,
        command: &a.command,
        scene_hash: &plan.spec.scene_hash,
        conditions: &plan.conditions,
        search_s: *search_s,
        evaluations: tuned.trials().len(),
        read_back: folder.resumed.rows.len(),
        restarts: &tuned.restarts,
        holdout: &checked.holdout,
        default_train: checked.default_train.as_ref(),
        holdout_default: checked.holdout_default.as_ref(),
        agreement: checked.agreement.as_ref(),
        report_state: checked.report_state(),
        chosen,
        on_rapier: checked.on_rapier.as_ref(),
        names: &space.names(),
        hard: a.max_factor,
        base: space.values(&default_x),
        tuned: space.values(&chosen.x),
    });
    write_atomic(&a.out.join("report.md"), md.as_bytes()).map_err(output_failed)?;
    for r in &tuned.restarts {
        progress.note(&format!(
            "tune {} restart {} (seed {}): {} at generation {}, {} evaluations, best training cost {:.4}{}",
            a.controller.name(),
            r.restart,
            r.seed,
            r.stop.name(),
            r.stop_generation(),
            r.trials.len(),
            r.best().map_or(f64::NAN, |b| b.eval.cost),
            checked.holdout[r.restart]
                .as_ref()
                .map_or(String::new(), |e| format!(", held-out {:.4}", e.cost))
        ));
    }
    if let Some(g) = &checked.agreement {
        progress.note(&format!(
            "tune {}: {}: {}; chosen restart {}",
            a.controller.name(),
            if g.converged {
                "converged"
            } else {
                "not converged"
            },
            g.why,
            g.chosen
        ));
    }
    let header = format!(
        "{} gains tuned by `{}`\nrestart {} of {}, evaluation {}: mean cost on the training runs {:.6} (untuned {:.6}){}",
        a.controller.name(),
        a.command.join(" "),
        chosen.restart,
        tuned.restarts.len(),
        chosen.index,
        chosen.eval.cost,
        checked.default_train.as_ref().map_or(f64::NAN, |e| e.cost),
        match (&checked.holdout_default, &checked.chosen_holdout) {
            (Some(d), Some(t)) => format!(
                "\nheld-out seeds {}: {:.6} (untuned {:.6}); {}",
                a.holdout,
                t.cost,
                d.cost,
                checked.agreement.as_ref().map_or("", |g| g.why.as_str())
            ),
            _ if checked.report_stopped => {
                "\ninterrupted during the report: not checked on held-out seeds".into()
            }
            _ => "\ninterrupted: not checked on held-out seeds".into(),
        }
    );
    write_atomic(
        &a.out.join("gains.toml"),
        space.gains(&chosen.x).to_toml(&header).as_bytes(),
    )
    .map_err(output_failed)?;
    write_json(a, result).map_err(output_failed)?;
    Ok(())
}

/// Stage 9: a stop during the reports or the search is [`DriverError::Interrupted`], saying
/// what was kept and that the same request resumes.
fn ending(
    a: &TuneRequest,
    folder: &Folder,
    tuned: &Tuned,
    checked: &Checked<'_>,
    stop: StopCheck<'_>,
) -> Result<(), DriverError> {
    let evaluations = tuned.trials().len();
    if checked.report_stopped {
        return Err(DriverError::Interrupted(format!(
            "{} during the report: the search finished ({evaluations} evaluations); tuned gains in {}; the same command redoes the report",
            stop().unwrap_or_else(|| "interrupted".into()),
            a.out.join("gains.toml").display(),
        )));
    }
    if let Some(why) = &tuned.interrupted {
        return Err(DriverError::Interrupted(format!(
            "{why}: {evaluations} evaluations done (rows in {}); best gains so far in {}; the same command resumes",
            folder.csv_path.display(),
            a.out.join("gains.toml").display()
        )));
    }
    Ok(())
}
