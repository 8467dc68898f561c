//! The paired study as one call ([`run_study`]): the request checked, the sweep of every seed
//! x controller (x condition) run or resumed, the statistics, and the folder's `study.json`
//! ([`StudyReport`]), `report.md` and figures written. `uam study` and `uam.study` (Python)
//! are this function; they differ only in how they read their inputs and show progress.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use uam_control::ControllerKind;
use uam_run::gains::LoadedGains;
use uam_run::limits;
use uam_run::output::{output_failed, write_atomic};
use uam_run::scene::EngineKind;

use crate::batch::StopCheck;
use crate::conditions::{ConditionStudy, conditions_until};
use crate::driver::{DriverError, Progress, check_interrupted, run_sweep};
use crate::run_table::RunRow;
use crate::study::{Lineup, Study, StudyOptions, study_until};
use crate::study_plots::{condition_plot, study_boxes, study_relative};
use crate::study_report::{GainsFile, StudyReport};
use crate::sweep::SeedRange;
use crate::sweep_exec::{SweepRequest, SweepSetup};
use crate::vary::Vary;

/// A study's inputs (the options of `uam study`).
#[derive(Debug, Clone)]
pub struct StudyRequest {
    /// The scene file.
    pub scene: PathBuf,
    /// The study's folder (created; the same request on the same folder resumes).
    pub out: PathBuf,
    /// The engine, overriding the scene's.
    pub engine: Option<EngineKind>,
    /// Simulated duration (s), overriding the scene's.
    pub duration: Option<f64>,
    /// The robot's URDF, overriding the scene's.
    pub robot: Option<PathBuf>,
    /// `--package-path`: folders searched first for the robot's `package://` meshes.
    pub package_paths: Vec<PathBuf>,
    /// Runs at once (0: one per core).
    pub jobs: usize,
    /// The seeds (two at least).
    pub seeds: SeedRange,
    /// The controllers compared and the baseline.
    pub lineup: Lineup,
    /// A gains file per controller (each of the lineup; the others run the scene's gains).
    pub gains: BTreeMap<ControllerKind, LoadedGains>,
    /// Bootstrap resamples per interval.
    pub resamples: usize,
    /// Seed of the bootstrap.
    pub bootstrap_seed: u64,
    /// Significance level of the verdicts, in (0, 1).
    pub alpha: f64,
    /// Equivalence margin in per cent of the baseline's mean, in (0, 100).
    pub margin_pct: f64,
    /// Varied scene keys: the comparison runs at each combination of their values.
    pub vary: Vec<Vary>,
    /// The command line (or call) recorded in the sweep's `sweep.json`.
    pub command: Vec<String>,
}

/// A finished study.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// `study.json` as written.
    pub report: StudyReport,
    /// The figures of a study over conditions (`<key>.png`, ...); empty without `--vary`.
    pub plots: Vec<PathBuf>,
}

/// Checks the settings that the sweep does not (`--alpha`, `--resamples`, `--margin`,
/// `--seeds`), with the CLI's messages.
fn check(req: &StudyRequest) -> anyhow::Result<()> {
    check_settings(
        req.alpha,
        req.resamples,
        req.margin_pct,
        &req.seeds.to_string(),
        req.seeds.len(),
    )?;
    // The study's own files (the sweep checks its own): none may be a link or a folder.
    uam_run::nofollow::check_outputs(
        &["study.json", "report.md", "study.png", "relative.png"]
            .map(|f| (req.out.join(f), uam_run::nofollow::Expect::File)),
    )?;
    Ok(())
}

/// The statistics' settings of a paired study, checked before any run (this study's and the
/// study of a scene of any robot, `crate::any_study`): `alpha` in (0, 1), `resamples` within
/// [`limits::resamples`], the margin in per cent in (0, 100), at least two seeds (`seeds` as
/// written, `count` of them).
pub fn check_settings(
    alpha: f64,
    resamples: usize,
    margin_pct: f64,
    seeds: &str,
    count: u64,
) -> anyhow::Result<()> {
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(anyhow!("--alpha {alpha}: must be in (0, 1)"));
    }
    limits::resamples(resamples as u64).map_err(|e| anyhow!(e))?;
    if !(margin_pct > 0.0 && margin_pct < 100.0) {
        return Err(anyhow!(
            "--margin {margin_pct}: must be a percentage in (0, 100)"
        ));
    }
    if count < 2 {
        return Err(anyhow!(
            "--seeds {seeds}: a paired study needs at least 2 seeds (its statistics are undefined for one; a Wilcoxon p-value below 0.05 needs at least 6)"
        ));
    }
    Ok(())
}

/// Runs (or resumes) the study of `req` into `req.out`: `runs.csv` and the sweep's files,
/// then `study.json`, `report.md` and the figures. `stop` is asked before each run, every
/// control period and during the statistics; a stop ends it with
/// [`DriverError::Interrupted`] (the rows kept; the same request resumes).
pub fn run_study(
    req: &StudyRequest,
    stop: StopCheck<'_>,
    progress: &dyn Progress,
) -> Result<StudyOutcome, DriverError> {
    check(req)?;
    let lineup = &req.lineup;
    let sweep = SweepRequest {
        scene: req.scene.clone(),
        out: req.out.clone(),
        seeds: req.seeds,
        controllers: lineup.controllers.clone(),
        engine: req.engine,
        duration: req.duration,
        robot: req.robot.clone(),
        package_paths: req.package_paths.clone(),
        vary: req.vary.clone(),
        gains: req.gains.clone(),
        shard: None,
        keep_runs: false,
        command: req.command.clone(),
    };
    let (setup, end) = run_sweep(&sweep, req.jobs, "study", stop, progress)?;
    check_interrupted(&end, &req.out)?;
    let rows = setup.store.rows();
    let options = StudyOptions {
        resamples: req.resamples,
        level: 0.95,
        alpha: req.alpha,
        bootstrap_seed: req.bootstrap_seed,
        margin: req.margin_pct / 100.0,
    };
    progress.note(&format!(
        "study: statistics of {} runs ({} bootstrap resamples per interval)",
        rows.len(),
        options.resamples
    ));
    let stopped = |why| {
        DriverError::Interrupted(format!(
            "{why} during the statistics: all {} runs are in {}; the same command resumes",
            rows.len(),
            req.out.join(crate::run_table::RUNS_FILE).display()
        ))
    };
    let title = title(req, &setup, &rows);
    let mut report = header(&rows, &setup, lineup, &req.gains);
    if !req.vary.is_empty() {
        let keys: Vec<String> = req.vary.iter().map(|v| v.key.clone()).collect();
        let variants = setup.manifest.spec.variants();
        let cs =
            conditions_until(&rows, &keys, &variants, lineup, &options, stop).map_err(stopped)?;
        report.vary = Some(setup.manifest.spec.vary.clone());
        report.conditions = Some(cs);
        // Every write from here on comes after the work: a failure is an output failure.
        let plots = write_conditions(&req.out, &report, &title).map_err(output_failed)?;
        return Ok(StudyOutcome { report, plots });
    }
    let s = study_until(&rows, lineup, &options, stop).map_err(stopped)?;
    report.study = Some(s);
    write_study(&req.out, &report, &title, &rows).map_err(output_failed)?;
    Ok(StudyOutcome {
        report,
        plots: Vec::new(),
    })
}

/// `report.md`'s heading: the lineup, the scene, its hash, the seeds, the engine, the gains.
fn title(req: &StudyRequest, setup: &SweepSetup, rows: &[RunRow]) -> String {
    let engine = rows.first().map_or("-", |r| r.engine.name());
    let gains_text = req
        .lineup
        .controllers
        .iter()
        .map(|k| {
            let g = req.gains.get(k).map_or("default".to_string(), |g| {
                format!("`{}` ({})", g.path.display(), g.hash)
            });
            format!("{} {g}", k.label())
        })
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        "# Study: {} on `{}`\n\nScene hash {}, seeds {}, engine {engine}. Gains: {gains_text}.",
        versus(&req.lineup),
        req.scene.display(),
        setup.manifest.spec.scene_hash,
        req.seeds,
    )
}

/// `DOb-FLC vs DOb-PD`: the lineup's labels.
fn versus(lineup: &Lineup) -> String {
    lineup
        .controllers
        .iter()
        .map(|k| k.label())
        .collect::<Vec<_>>()
        .join(" vs ")
}

/// What `study.json` says of a study's inputs: the scene, the seeds, the engine and the gains
/// files (the statistics follow).
fn header(
    rows: &[RunRow],
    setup: &SweepSetup,
    lineup: &Lineup,
    gains: &BTreeMap<ControllerKind, LoadedGains>,
) -> StudyReport {
    StudyReport {
        scene_file: setup.manifest.scene_file.clone(),
        scene_hash: setup.manifest.spec.scene_hash.clone(),
        seeds: setup.manifest.spec.seeds,
        engine: rows.first().map(|r| r.engine),
        gains: lineup
            .controllers
            .iter()
            .map(|k| {
                let g = gains.get(k).map(|g| GainsFile {
                    file: g.path.clone(),
                    hash: g.hash.clone(),
                });
                (k.name().to_string(), g)
            })
            .collect(),
        vary: None,
        conditions: None,
        study: None,
    }
}

/// `study.json`, `report.md` and one `<key>.png` per varied key (per key and compared
/// controller, `<key>-<controller>.png`, where more than one is compared) of a study over
/// conditions; returns the plots' paths.
fn write_conditions(out: &Path, report: &StudyReport, title: &str) -> anyhow::Result<Vec<PathBuf>> {
    let Some(cs) = &report.conditions else {
        return Ok(Vec::new());
    };
    write_atomic(&out.join("study.json"), report.to_json()?.as_bytes())?;
    write_atomic(&out.join("report.md"), cs.markdown(title).as_bytes())?;
    condition_plots(out, cs)
}

fn condition_plots(out: &Path, cs: &ConditionStudy) -> anyhow::Result<Vec<PathBuf>> {
    let mut plots = Vec::new();
    let candidates = cs.lineup.candidates();
    for (i, k) in cs.keys.iter().enumerate() {
        for c in &candidates {
            let path = if candidates.len() == 1 {
                out.join(format!("{k}.png"))
            } else {
                out.join(format!("{k}-{}.png", c.name()))
            };
            condition_plot(&path, i, cs, *c)?;
            plots.push(path);
        }
    }
    Ok(plots)
}

/// `study.json`, `report.md`, `study.png` and `relative.png` of a paired study.
fn write_study(
    out: &Path,
    report: &StudyReport,
    title: &str,
    rows: &[RunRow],
) -> anyhow::Result<()> {
    let Some(s) = &report.study else {
        return Ok(());
    };
    write_atomic(&out.join("study.json"), report.to_json()?.as_bytes())?;
    write_atomic(&out.join("report.md"), s.markdown(title).as_bytes())?;
    figures(out, s, rows)
}

fn figures(out: &Path, s: &Study, rows: &[RunRow]) -> anyhow::Result<()> {
    study_boxes(
        &out.join("study.png"),
        &format!(
            "{} over {} seeds (completed runs)",
            versus(&s.lineup),
            s.seeds
        ),
        rows,
        &s.lineup,
    )?;
    let compared = s
        .lineup
        .candidates()
        .iter()
        .map(|k| k.label())
        .collect::<Vec<_>>()
        .join(", ");
    study_relative(
        &out.join("relative.png"),
        &format!(
            "{compared} relative to {} over {} seeds: mean and {} % CI, margin ±{} %",
            s.lineup.baseline.label(),
            s.seeds,
            (s.options.level * 100.0).round(),
            s.options.margin * 100.0
        ),
        s,
    )
}
