//! Running a sweep into its folder, resumably.
//!
//! [`SweepSetup::prepare`] checks everything before a run starts: the plan's size
//! ([`uam_run::limits`]), every variant's scene text through the scene checks and its first
//! control period; then it claims the folder (an exclusive lock held as long as the setup
//! lives) and refuses one that holds another sweep. [`SweepSetup::execute`] runs what is left
//! on a pool: each finished run's row is written atomically to `rows/<run_id>.csv` when it
//! ends; `runs.csv` (in run-id order) and `sweep.json`'s progress are rebuilt atomically as
//! runs end (at most once a second) and at the end, interrupted or not, so an interrupted or
//! crashed sweep loses at most the runs in flight, and the same command resumes it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, anyhow};
use rayon::prelude::*;
use uam_control::ControllerKind;
use uam_sim::run_types::StopKind;

use crate::batch::{self, StopCheck};
use crate::run_table::{self, RUNS_FILE, RunRow};
use crate::sweep::{
    FORMAT, GainsHashes, Manifest, PlannedRun, Progress, ROWS_DIR, RUNS_DIR, SCENES_DIR, SeedRange,
    Shard, SweepSpec,
};
use crate::sweep_error::SweepError;
use crate::vary::{SceneText, Vary};
use uam_run::gains::LoadedGains;
use uam_run::limits;
use uam_run::output::{output_failed, remove_stale_temporaries, write_atomic};
use uam_run::scene::{EngineKind, Scene};
use uam_run::simulate::{Overrides, Prepared, RobotChoice, prepare, prepare_text, scene_hash};
use uam_run::summary::{RunSummary, SUMMARY_FILE};

/// What a sweep command asks for.
#[derive(Debug, Clone)]
pub struct SweepRequest {
    /// The scene file.
    pub scene: PathBuf,
    /// The sweep folder.
    pub out: PathBuf,
    /// The seeds.
    pub seeds: SeedRange,
    /// The controllers.
    pub controllers: Vec<ControllerKind>,
    /// `--engine`.
    pub engine: Option<EngineKind>,
    /// `--duration` (s).
    pub duration: Option<f64>,
    /// `--robot`.
    pub robot: Option<PathBuf>,
    /// `--package-path`: folders searched first for the robot's `package://` meshes.
    pub package_paths: Vec<PathBuf>,
    /// `--vary`.
    pub vary: Vec<Vary>,
    /// Gains applied to each controller's runs (none: the scene's).
    pub gains: BTreeMap<ControllerKind, LoadedGains>,
    /// `--shard`.
    pub shard: Option<Shard>,
    /// `--keep-runs`: a `summary.json` per run under `runs/<run_id>/`.
    pub keep_runs: bool,
    /// The command line, for `sweep.json`.
    pub command: Vec<String>,
}

/// One pending run.
struct Job {
    run: PlannedRun,
    prepared: Prepared,
}

/// A sweep folder's rows: those on disk and those written since, rebuilt into `runs.csv`.
pub struct Store {
    dir: PathBuf,
    keys: Vec<String>,
    seal: String,
    rows: Mutex<BTreeMap<String, RunRow>>,
}

/// Reads the row file of `run` in `dir`'s `rows/` if there is one: sealed under `seal` (the
/// sweep's) and consistent with the plan (the run's id, seed, controller and varied values), or
/// an error naming the file and line.
pub fn read_planned_row(
    dir: &Path,
    keys: &[String],
    seal: &str,
    run: &PlannedRun,
) -> anyhow::Result<Option<RunRow>> {
    let path = dir.join(ROWS_DIR).join(format!("{}.csv", run.run_id));
    if std::fs::symlink_metadata(&path).is_err() {
        return Ok(None);
    }
    let row = run_table::read_row_file(&path, keys, seal)?;
    let same_values = row.values.len() == run.values.len()
        && row
            .values
            .iter()
            .zip(&run.values)
            .all(|(a, b)| a.to_bits() == b.to_bits());
    let differs = if row.run_id != run.run_id {
        Some(format!("run id `{}`", row.run_id))
    } else if row.seed != run.seed {
        Some(format!("seed {}", row.seed))
    } else if row.controller != run.controller {
        Some(format!("controller {}", row.controller.name()))
    } else if !same_values {
        Some(format!("varied values {:?}", row.values))
    } else {
        None
    };
    if let Some(what) = differs {
        return Err(SweepError::BadFile {
            path: PathBuf::from(format!("{}:2", path.display())),
            why: format!(
                "{what} is not the plan's for run {} (seed {}, {}, values {:?}): remove the file and the same command runs that run again",
                run.run_id,
                run.seed,
                run.controller.name(),
                run.values
            ),
        }
        .into());
    }
    Ok(Some(row))
}

impl Store {
    /// Opens `dir`'s rows of the runs in `plan` (rows of other runs are ignored), each checked
    /// by [`read_planned_row`] under `seal`.
    pub fn open(
        dir: &Path,
        keys: &[String],
        seal: &str,
        plan: &[PlannedRun],
    ) -> anyhow::Result<Self> {
        let mut rows = BTreeMap::new();
        for r in plan {
            if let Some(row) = read_planned_row(dir, keys, seal, r)? {
                rows.insert(row.run_id.clone(), row);
            }
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            keys: keys.to_vec(),
            seal: seal.to_string(),
            rows: Mutex::new(rows),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<String, RunRow>> {
        self.rows.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether run `id` has a row.
    pub fn has(&self, id: &str) -> bool {
        self.lock().contains_key(id)
    }

    /// Rows held.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether no row is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The rows, in run-id order.
    pub fn rows(&self) -> Vec<RunRow> {
        self.lock().values().cloned().collect()
    }

    /// Writes `row` to `rows/<run_id>.csv` (atomically) and holds it; `runs.csv` is rebuilt
    /// by [`Store::rebuild`].
    pub fn record(&self, row: RunRow) -> anyhow::Result<()> {
        let mut rows = self.lock();
        let text = run_table::row_file_text(&self.keys, &self.seal, &row);
        write_atomic(
            &self.dir.join(ROWS_DIR).join(format!("{}.csv", row.run_id)),
            text.as_bytes(),
        )?;
        rows.insert(row.run_id.clone(), row);
        Ok(())
    }

    /// Rebuilds `runs.csv` from the rows held.
    pub fn rebuild(&self) -> anyhow::Result<()> {
        let rows = self.lock();
        Self::write_table(&self.dir, &self.keys, &rows)
    }

    fn write_table(
        dir: &Path,
        keys: &[String],
        rows: &BTreeMap<String, RunRow>,
    ) -> anyhow::Result<()> {
        write_atomic(
            &dir.join(RUNS_FILE),
            run_table::table_text(keys, rows.values()).as_bytes(),
        )
    }
}

/// A sweep ready to run: checked, its folder claimed, its finished runs known.
pub struct SweepSetup {
    /// `sweep.json` as written.
    pub manifest: Manifest,
    /// The rows.
    pub store: Store,
    jobs: Vec<Job>,
    keep_runs: bool,
    /// The folder's lock, held as long as the setup lives.
    _lock: uam_run::output::FolderLock,
}

/// How a sweep's execution ended.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepEnd {
    /// Runs finished by this command.
    pub ran: usize,
    /// Runs of this folder's slice with a row.
    pub finished: usize,
    /// Runs of this folder's slice.
    pub total: usize,
    /// Finished runs that diverged.
    pub diverged: usize,
    /// The signal that stopped it, if one did.
    pub interrupted: Option<String>,
}

/// One run's end, for progress.
#[derive(Debug, Clone)]
pub struct RunEnd<'a> {
    /// The run.
    pub run: &'a PlannedRun,
    /// Its stop kind (`interrupted` for a run stopped by a signal; it has no row).
    pub stop: StopKind,
    /// Wall time of the run (s).
    pub wall_time_s: f64,
}

fn check_text(text: &str, path: &Path) -> Result<(), String> {
    Scene::parse(text, path)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn variant_name(spec: &SweepSpec, variant: usize) -> String {
    if spec.vary.is_empty() {
        "scene.toml".into()
    } else {
        let w = (spec.variants().len().max(2) - 1).ilog10() as usize + 1;
        format!("v{variant:0w$}.toml")
    }
}

/// The scene text of one combination of varied values (`engine` set if given; a relative
/// `robot` made absolute, since the text is written into another folder).
pub fn variant_text(
    base: &str,
    scene: &Path,
    engine: Option<EngineKind>,
    vary: &[(&str, f64)],
) -> Result<String, SweepError> {
    let mut t = SceneText::parse(base, scene)?;
    t.absolute_robot(scene.parent().unwrap_or(Path::new(".")));
    if let Some(e) = engine {
        t.set_engine(e);
    }
    for (k, v) in vary {
        t.set_number(k, *v)?;
    }
    Ok(t.text())
}

/// Removes the temporary files of dead writers from a sweep folder that this process holds
/// the lock of: in the folder, `rows/`, `scenes/` and each `runs/<run_id>/`.
pub fn remove_temporaries(dir: &Path) -> anyhow::Result<usize> {
    let mut n = 0;
    for d in [dir.to_path_buf(), dir.join(ROWS_DIR), dir.join(SCENES_DIR)] {
        n += remove_stale_temporaries(&d)?;
    }
    if let Ok(runs) = std::fs::read_dir(dir.join(RUNS_DIR)) {
        for e in runs.flatten() {
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                n += remove_stale_temporaries(&e.path())?;
            }
        }
    }
    Ok(n)
}

impl SweepSetup {
    /// Checks the request and claims the folder: every variant is checked (scene checks, then
    /// its first control period) before anything else, a folder of another sweep (or slice) is
    /// refused, and the runs with a row in the folder are skipped.
    pub fn prepare(req: &SweepRequest) -> anyhow::Result<Self> {
        crate::vary::check_distinct(&req.vary)?;
        // The plan's size from its counts alone, before anything is read or built.
        let variant_count = limits::variants(req.vary.iter().map(|v| v.values.len()))?;
        let planned = limits::plan_runs(
            "--seeds x controllers x --vary",
            req.seeds.len(),
            req.controllers.len(),
            variant_count,
        )?;
        let runs_per_variant = req.shard.map_or(req.seeds.len(), |s| {
            req.seeds.len().div_ceil(s.count as u64)
        });
        let bytes = uam_model::input::read_bytes(&req.scene)
            .map_err(|e| anyhow!("{}: {e}", req.scene.display()))?;
        let base = String::from_utf8(bytes.clone())
            .map_err(|_| anyhow!("{}: not UTF-8 text", req.scene.display()))?;
        let spec = SweepSpec {
            scene_hash: scene_hash(&bytes),
            seeds: req.seeds,
            controllers: req.controllers.clone(),
            engine: req.engine,
            duration: req.duration,
            robot: req.robot.clone(),
            vary: req.vary.clone(),
            gains: req
                .controllers
                .iter()
                .map(|c| (*c, req.gains.get(c).map(|g| g.hash.clone())))
                .collect::<GainsHashes>(),
        };
        // Every check of a run (the scene's, against the robot, with --duration and
        // --engine, its first control period), on each varied value alone first, so that an
        // error names its key and value, then on every variant with every controller: all
        // before the folder is touched.
        let robot = req
            .robot
            .as_deref()
            .map_or(RobotChoice::Scene, RobotChoice::File);
        let overrides = |controller: Option<ControllerKind>| Overrides {
            controller,
            seed: None,
            duration: req.duration,
            engine: None,
            package_paths: req.package_paths.clone(),
        };
        let plain = variant_text(&base, &req.scene, req.engine, &[])?;
        check_text(&plain, &req.scene).map_err(|e| anyhow!("{e}"))?;
        for v in &req.vary {
            for x in &v.values {
                let t = variant_text(&base, &req.scene, req.engine, &[(&v.key, *x)])?;
                prepare_text(&t, &req.scene, robot, &overrides(None)).map_err(|e| {
                    SweepError::VaryValue {
                        key: v.key.clone(),
                        value: *x,
                        why: format!("{e:#}"),
                    }
                })?;
            }
        }
        let describe = |values: &[f64]| -> String {
            spec.vary
                .iter()
                .zip(values)
                .map(|(v, x)| format!("{}={x}", v.key))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let variants = spec.variants();
        let mut texts = Vec::with_capacity(variants.len());
        for values in &variants {
            let pairs: Vec<(&str, f64)> = spec
                .vary
                .iter()
                .zip(values)
                .map(|(v, x)| (v.key.as_str(), *x))
                .collect();
            let t = variant_text(&base, &req.scene, req.engine, &pairs)?;
            check_text(&t, &req.scene).map_err(|e| anyhow!("--vary {}: {e}", describe(values)))?;
            texts.push(t);
        }
        // The plan's physics steps, from the scene as given (each variant's own steps are
        // added up below).
        let base = prepare(
            &req.scene,
            req.robot.as_deref(),
            &Overrides {
                controller: None,
                seed: None,
                duration: req.duration,
                engine: req.engine,
                package_paths: req.package_paths.clone(),
            },
        )?;
        limits::plan_steps(
            "--seeds x --duration",
            planned,
            base.size().physics_steps * planned as f64,
        )?;
        // Prepared scenes, one per variant and controller, each checked by one period.
        let mut prepared: Vec<Vec<Prepared>> = Vec::new();
        // Physics steps of the plan's runs of the variants and controllers prepared so far.
        let mut planned_steps = 0.0;
        for (vi, text) in texts.iter().enumerate() {
            let mut per = Vec::new();
            for c in &spec.controllers {
                let what = if spec.vary.is_empty() {
                    c.name().to_string()
                } else {
                    format!("{} with {}", c.name(), describe(&variants[vi]))
                };
                let mut p = prepare_text(text, &req.scene, robot, &overrides(Some(*c)))
                    .map_err(|e| anyhow!("{what}: {e:#}"))?;
                if let Some(g) = req.gains.get(c) {
                    g.apply_to(&mut p.controller)?;
                }
                // Every seed of the slice runs this variant with this controller.
                planned_steps += p.size().physics_steps * runs_per_variant as f64;
                limits::plan_steps("--seeds x --duration", planned, planned_steps)?;
                batch::check_runs(&p).map_err(|e| anyhow!("{what}: {e:#}"))?;
                per.push(p);
            }
            prepared.push(per);
        }
        // Nothing the sweep writes may be a link or of the wrong kind (checked again as each is
        // created, through the folder's handle).
        crate::sweep::check_sweep_outputs(&req.out)?;
        // The folder: claimed for this command's life, then ours, new, or refused.
        let lock = uam_run::output::lock_folder(&req.out, &req.command.join(" "))?;
        let existing = Manifest::read(&req.out)?;
        match &existing {
            Some(m) => m.check_same(&req.out, &spec, req.shard)?,
            None => {
                let rows = req.out.join(ROWS_DIR);
                if rows.is_dir() && std::fs::read_dir(&rows)?.next().is_some() {
                    return Err(SweepError::BadFile {
                        path: req.out.join(crate::sweep::MANIFEST_FILE),
                        why: "missing, but the folder holds rows: not a sweep folder of this uam version".into(),
                    }
                    .into());
                }
            }
        }
        for d in [SCENES_DIR, ROWS_DIR] {
            uam_run::nofollow::create_dir_all(&req.out.join(d))
                .with_context(|| format!("cannot create {}", req.out.join(d).display()))?;
        }
        // The folder is ours: a temporary file in it is a dead writer's.
        remove_temporaries(&req.out)?;
        // Each variant's scene file, which its runs name from now on.
        for (vi, (text, per)) in texts.iter().zip(&mut prepared).enumerate() {
            let path = req.out.join(SCENES_DIR).join(variant_name(&spec, vi));
            write_atomic(&path, text.as_bytes())?;
            for p in per {
                p.scene_path = path.clone();
            }
        }
        let plan = spec.plan();
        let slice = spec.slice(req.shard);
        let store = Store::open(&req.out, &spec.keys(), &spec.seal(), &slice)?;
        let jobs = slice
            .iter()
            .filter(|r| !store.has(&r.run_id))
            .map(|r| {
                let ci = spec
                    .controllers
                    .iter()
                    .position(|c| *c == r.controller)
                    .expect("planned controllers");
                Job {
                    run: r.clone(),
                    prepared: prepared[r.variant][ci].with_seed(r.seed),
                }
            })
            .collect();
        let manifest = Manifest {
            format: FORMAT.into(),
            command: req.command.clone(),
            scene_file: req.scene.clone(),
            spec,
            shard: req.shard,
            sweep_runs: plan.len(),
            progress: Progress {
                finished: store.len(),
                total: slice.len(),
            },
            runs: slice,
        };
        manifest.write(&req.out)?;
        store.rebuild()?;
        Ok(Self {
            manifest,
            store,
            jobs,
            keep_runs: req.keep_runs,
            _lock: lock,
        })
    }

    /// Runs left to run.
    pub fn pending(&self) -> usize {
        self.jobs.len()
    }

    /// Runs the pending runs on `pool`. `stop` is polled before each run and every control
    /// period; `on_end` hears of every run's end (from the pool's threads). Returns after the
    /// last run, or after the runs in flight stopped; `runs.csv` and `sweep.json` are rewritten
    /// either way. A write that fails (a row, a kept summary, the table) stops the runs and is
    /// the error returned, marked by [`output_failed`] (the CLI's exit 4).
    pub fn execute(
        &mut self,
        dir: &Path,
        pool: &rayon::ThreadPool,
        stop: StopCheck<'_>,
        on_end: &(dyn Fn(&RunEnd<'_>) + Sync),
    ) -> anyhow::Result<SweepEnd> {
        let failure: Mutex<Option<anyhow::Error>> = Mutex::new(None);
        let failed = AtomicBool::new(false);
        let halt = || -> Option<String> {
            if failed.load(Ordering::Relaxed) {
                return Some("an output failed".into());
            }
            stop()
        };
        let store = &self.store;
        let keep = self.keep_runs;
        let fail = |e: anyhow::Error| {
            failed.store(true, Ordering::Relaxed);
            let mut f = failure.lock().unwrap_or_else(|e| e.into_inner());
            f.get_or_insert(e);
        };
        let ran = std::sync::atomic::AtomicUsize::new(0);
        // `runs.csv` and `sweep.json`'s progress follow the rows as runs end: rewritten at
        // most once a second, and never more often than ten times the last rewrite's cost, so
        // that a large plan does not spend its time rewriting them (rows/ has every row at
        // once; the end rewrites both whatever happens).
        let refresh = Mutex::new((std::time::Instant::now(), std::time::Duration::ZERO));
        let manifest = Mutex::new(self.manifest.clone());
        let refreshed = || -> anyhow::Result<()> {
            let mut r = refresh.lock().unwrap_or_else(|e| e.into_inner());
            let due = std::time::Duration::from_secs(1).max(r.1 * 10);
            if r.0.elapsed() < due {
                return Ok(());
            }
            let started = std::time::Instant::now();
            store.rebuild()?;
            let mut m = manifest.lock().unwrap_or_else(|e| e.into_inner());
            m.progress.finished = store.len();
            m.write(dir)?;
            *r = (std::time::Instant::now(), started.elapsed());
            Ok(())
        };
        pool.install(|| {
            self.jobs.par_iter().with_max_len(1).for_each(|job| {
                if halt().is_some() {
                    return;
                }
                let out = match batch::run_quiet(&job.prepared, &halt) {
                    Ok(o) => o,
                    Err(e) => return fail(e.context(format!("run {}", job.run.run_id))),
                };
                let end = RunEnd {
                    run: &job.run,
                    stop: out.stop.kind,
                    wall_time_s: out.wall_time,
                };
                if out.stop.kind != StopKind::Interrupted {
                    let mut summary = RunSummary::new(&job.prepared, &out);
                    let row = RunRow::new(
                        &job.run.run_id,
                        job.run.controller,
                        &job.run.values,
                        &summary,
                    );
                    if keep {
                        summary.files = vec![SUMMARY_FILE.to_string()];
                        let d = dir.join(RUNS_DIR).join(&job.run.run_id);
                        let written = uam_run::nofollow::create_dir_all(&d)
                            .with_context(|| format!("cannot create {}", d.display()))
                            .and_then(|_| {
                                let text = serde_json::to_string_pretty(&summary)?;
                                write_atomic(&d.join(SUMMARY_FILE), text.as_bytes())
                            });
                        if let Err(e) = written {
                            return fail(output_failed(e));
                        }
                    }
                    if let Err(e) = store.record(row).and_then(|_| refreshed()) {
                        return fail(output_failed(e));
                    }
                    ran.fetch_add(1, Ordering::Relaxed);
                }
                on_end(&end);
            });
        });
        // The table and the progress whatever happened; a failure here comes after any
        // earlier one, which is the one reported.
        let rows = store.rows();
        self.manifest.progress.finished = rows.len();
        if let Err(e) = store.rebuild().and_then(|_| self.manifest.write(dir)) {
            fail(output_failed(e));
        }
        if let Some(e) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
            return Err(e);
        }
        Ok(SweepEnd {
            ran: ran.into_inner(),
            finished: rows.len(),
            total: self.manifest.progress.total,
            diverged: rows.iter().filter(|r| r.stop == StopKind::Diverged).count(),
            interrupted: stop(),
        })
    }
}
