//! `uam study` of any robot (issue 30, item 7): a paired comparison over seeds of the arms of
//! a scene of any robot (`uam_run::any_run`), each arm a controller of any robot (`dob-pd`,
//! `dob-task`) on a robot data file of the same URDF, so that one study compares the
//! controllers on one platform and another the platforms (a robot and its tilted-rotor twin)
//! under one controller. The same seed gives every arm the same noise and gust sequence.
//!
//! Every arm is prepared (scene, robot, tool reference, controller) before any run starts, so a
//! fault is reported before any work. The runs write no folder of their own
//! ([`uam_run::any_run::run_any_quiet`]); each finished run's figures are appended to
//! `runs.csv` as one whole line as it ends (a stopped study keeps every finished run), and the
//! comparison is written to `study.json` and `study.md` at the end. The statistics are the
//! paper study's ([`crate::study::paired`]: the bootstrap intervals, the Wilcoxon signed-rank
//! test, the win rate, the relative difference and its TOST), with Holm's adjustment over
//! every metric and compared arm; every metric here is an error, lower is better. Pairs: the
//! seeds where both arms' runs completed.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::ops::Range;
use std::path::PathBuf;
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use uam_model::aerial_robot::AerialRobot;
use uam_model::robot::PackagePath;
use uam_run::any_run::{AnyOverrides, AnySummary, prepare_any, run_any_quiet};
use uam_run::metric::Better;
use uam_run::output;
use uam_run::run_folder::FolderObserver;
use uam_run::scene::EngineKind;
use uam_sim::run_types::StopRequest;

use crate::batch::pool;
use crate::study::{Paired, StudyOptions, Verdict, cell, holm, paired};

/// The study's runs table.
pub const RUNS_FILE: &str = "runs.csv";
/// The comparison, typed.
pub const STUDY_FILE: &str = "study.json";
/// The comparison, as a report.
pub const REPORT_FILE: &str = "study.md";

/// One arm of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyArm {
    /// Its name in the reports (`dob-task`, `hexarm_tilted`).
    pub label: String,
    /// The controller (`dob-pd`, `dob-flc`, `dob-task`; none: the scene's).
    pub controller: Option<String>,
    /// The robot data file.
    pub data: PathBuf,
    /// A gains file of the robot for this arm's runs (`uam run --gains`'s), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<PathBuf>,
}

/// A study of any robot to run.
#[derive(Debug, Clone)]
pub struct AnyStudyRequest {
    /// The scene of any robot.
    pub scene: PathBuf,
    /// The robot's URDF.
    pub urdf: PathBuf,
    /// Where its meshes are searched.
    pub packages: PackagePath,
    /// The arms, at least two, labels distinct; the last the baseline every other is
    /// compared with.
    pub arms: Vec<AnyArm>,
    /// The seeds (half-open).
    pub seeds: Range<u64>,
    /// The duration (s), over the scene's.
    pub duration: Option<f64>,
    /// The engine, over the scene's.
    pub engine: Option<EngineKind>,
    /// Runs at once (0: one per core).
    pub jobs: usize,
    /// The study's folder.
    pub out: PathBuf,
    /// The statistics' settings.
    pub options: StudyOptions,
    /// The command line, for the folder's lock and the report.
    pub command: String,
}

/// A metric of a run of any robot: its column in `runs.csv` and how it is read.
struct AnyMetric {
    name: &'static str,
    unit: &'static str,
    read: fn(&AnySummary) -> Option<f64>,
}

/// The metrics, in the order of `runs.csv` and the reports; every one an error (lower is
/// better).
const METRICS: [AnyMetric; 6] = [
    AnyMetric {
        name: "tool_position_rms",
        unit: "mm",
        read: |s| s.tool.as_ref().map(|t| 1e3 * t.position_rms),
    },
    AnyMetric {
        name: "tool_position_max",
        unit: "mm",
        read: |s| s.tool.as_ref().map(|t| 1e3 * t.position_max),
    },
    AnyMetric {
        name: "tool_orientation_rms",
        unit: "mrad",
        read: |s| s.tool.as_ref().map(|t| 1e3 * t.orientation_rms),
    },
    AnyMetric {
        name: "tool_orientation_max",
        unit: "mrad",
        read: |s| s.tool.as_ref().map(|t| 1e3 * t.orientation_max),
    },
    AnyMetric {
        name: "base_position_rms",
        unit: "mm",
        read: |s| {
            let sq: Option<f64> = ["x", "y", "z"]
                .iter()
                .map(|c| s.errors.get(*c).map(|e| e.rms * e.rms))
                .sum();
            sq.map(|v| 1e3 * v.sqrt())
        },
    },
    AnyMetric {
        name: "saturated_periods",
        unit: "periods",
        read: |s| Some(s.thrust_saturated_periods as f64),
    },
];

/// One run's figures (a line of `runs.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyRunRow {
    /// The seed.
    pub seed: u64,
    /// The arm's label.
    pub arm: String,
    /// Whether the run reached its duration.
    pub complete: bool,
    /// How it ended (`completed`, `diverged`, ...).
    pub stop: String,
    /// The metrics, in [`METRICS`]' order (none: the run has no such figure, e.g. no tool).
    pub metrics: Vec<Option<f64>>,
    /// Wall-clock time of the run's loop (s).
    pub wall_time_s: f64,
}

/// One arm in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmReport {
    /// The arm.
    #[serde(flatten)]
    pub arm: AnyArm,
    /// Its runs.
    pub runs: usize,
    /// Its runs that did not complete.
    pub incomplete: usize,
}

/// One metric of one arm against the baseline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyMetricStudy {
    /// The column of `runs.csv`.
    pub metric: String,
    /// Its unit.
    pub unit: String,
    /// The compared arm.
    pub arm: String,
    /// The baseline arm.
    pub baseline: String,
    /// The comparison.
    #[serde(flatten)]
    pub paired: Paired,
    /// The p-value after Holm's adjustment over every metric and compared arm.
    pub p_holm: Option<f64>,
}

/// The whole study (`study.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyStudy {
    /// The scene's name.
    pub scene: String,
    /// The robot's name.
    pub robot: String,
    /// The engine.
    pub engine: String,
    /// The command that made it.
    pub command: String,
    /// The seeds run (half-open).
    pub seeds: [u64; 2],
    /// The settings of the statistics.
    pub options: StudyOptions,
    /// The arms, the baseline last.
    pub arms: Vec<ArmReport>,
    /// Seeds where every arm's run completed.
    pub all_complete: usize,
    /// One entry per compared arm and metric.
    pub metrics: Vec<AnyMetricStudy>,
}

/// A study stopped by its stop check (a signal): the reason. The finished runs' rows are in
/// `runs.csv`; no `study.json` or `study.md` is written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct AnyStudyInterrupted(pub String);

/// A stop of the study (or of a tuning, `crate::any_tune`): the runs ask it each period.
pub(crate) struct Stopper<'a>(pub(crate) &'a (dyn Fn() -> Option<String> + Sync));

impl FolderObserver for Stopper<'_> {
    fn poll(&mut self) -> Option<StopRequest> {
        (self.0)().map(StopRequest::Interrupt)
    }
}

/// Runs the study: every arm prepared first, then every (seed, arm) run on a pool of
/// `jobs` threads, `progress(done, total)` after each, `stop` asked every period; a stop ends
/// it with [`AnyStudyInterrupted`] after the finished runs' rows are written.
pub fn run_any_study(
    req: &AnyStudyRequest,
    stop: &(dyn Fn() -> Option<String> + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<AnyStudy> {
    check_arms(&req.arms)?;
    let o = &req.options;
    crate::study_driver::check_settings(
        o.alpha,
        o.resamples,
        100.0 * o.margin,
        &format!("{}..{}", req.seeds.start, req.seeds.end),
        req.seeds.end.saturating_sub(req.seeds.start),
    )?;
    // Each arm's robot loaded and its scene prepared (and so checked) once, before any run.
    let mut prepared = Vec::new();
    let mut inputs: Vec<(&'static str, PathBuf)> = Vec::new();
    let mut scene_name = String::new();
    let mut robot_name = String::new();
    let mut engine = String::new();
    for arm in &req.arms {
        let robot = AerialRobot::load_with(&req.urdf, Some(&arm.data), &req.packages)
            .with_context(|| {
                format!(
                    "arm `{}`: robot {} with data {}",
                    arm.label,
                    req.urdf.display(),
                    arm.data.display()
                )
            })?;
        let p = prepare_any(
            &req.scene,
            robot,
            &req.urdf,
            &arm.data,
            &overrides(req, arm),
        )
        .with_context(|| format!("arm `{}`", arm.label))?;
        inputs.extend(p.input_files());
        scene_name = p.scene.name.clone();
        robot_name = p.robot.model.name().to_owned();
        engine = p.scene.engine.name().to_owned();
        prepared.push(p);
    }
    let outputs: Vec<(String, PathBuf)> = [RUNS_FILE, STUDY_FILE, REPORT_FILE]
        .iter()
        .map(|f| (format!("the study's {f}"), req.out.join(f)))
        .collect();
    let outputs: Vec<(&str, &PathBuf)> = outputs.iter().map(|(w, f)| (w.as_str(), f)).collect();
    output::check_distinct(&outputs, &inputs)?;
    output::check_run_dir(&req.out)?;
    let _lock = output::lock_folder(&req.out, &req.command)?;
    // A folder holding a study already is refused, never overwritten (no resuming yet: a
    // stopped study keeps its runs.csv for the user to read).
    for (_, path) in &outputs {
        if std::fs::symlink_metadata(path).is_ok() {
            return Err(anyhow!(
                "{} holds a study already ({} exists): choose another output folder (a study \
                 of a scene of any robot does not resume yet)",
                req.out.display(),
                path.display()
            ));
        }
    }
    let runs_path = req.out.join(RUNS_FILE);
    // A link or a non-regular file planted at runs.csv is refused, not followed.
    let mut file = uam_run::nofollow::create_new(&runs_path)
        .with_context(|| format!("cannot create {}", runs_path.display()))?;
    let mut header = vec!["seed", "arm", "complete", "stop"];
    header.extend(METRICS.iter().map(|m| m.name));
    header.push("wall_time_s");
    writeln!(file, "{}", header.join(","))
        .with_context(|| format!("cannot write {}", runs_path.display()))
        .map_err(output::output_failed)?;
    let file = Mutex::new(file);
    let plan: Vec<(u64, usize)> = req
        .seeds
        .clone()
        .flat_map(|s| (0..req.arms.len()).map(move |a| (s, a)))
        .collect();
    let (threads, _, _) = pool(req.jobs, plan.len())?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<anyhow::Result<AnyRunRow>> = threads.install(|| {
        plan.par_iter()
            .map(|&(seed, a)| {
                if let Some(why) = stop() {
                    return Err(AnyStudyInterrupted(why).into());
                }
                let arm = &req.arms[a];
                let p = prepared[a]
                    .with_seed(seed)
                    .with_context(|| format!("arm `{}`, seed {seed}", arm.label))?;
                let s = run_any_quiet(&p, &mut Stopper(stop))
                    .with_context(|| format!("arm `{}`, seed {seed}", arm.label))?;
                if s.stop.kind == uam_sim::run_types::StopKind::Interrupted {
                    return Err(AnyStudyInterrupted(s.stop.reason.clone()).into());
                }
                let row = AnyRunRow {
                    seed,
                    arm: arm.label.clone(),
                    complete: s.complete,
                    stop: s.stop.kind.name().to_owned(),
                    metrics: METRICS.iter().map(|m| (m.read)(&s)).collect(),
                    wall_time_s: s.wall_time_s,
                };
                let line = csv_line(&row);
                let mut f = file
                    .lock()
                    .map_err(|_| anyhow!("runs.csv's writer panicked"))?;
                writeln!(f, "{line}")
                    .and_then(|()| f.flush())
                    .with_context(|| format!("cannot write {}", runs_path.display()))
                    .map_err(output::output_failed)?;
                drop(f);
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(k, plan.len());
                Ok(row)
            })
            .collect()
    });
    // A fault before an interruption: the fault is what the user must fix.
    let mut rows = Vec::with_capacity(results.len());
    let mut interrupted = None;
    for r in results {
        match r {
            Ok(row) => rows.push(row),
            Err(e) if e.is::<AnyStudyInterrupted>() => interrupted = interrupted.or(Some(e)),
            Err(e) => return Err(e),
        }
    }
    if let Some(e) = interrupted {
        return Err(e);
    }
    file.into_inner()
        .map_err(|_| anyhow!("runs.csv's writer panicked"))?
        .sync_all()
        .with_context(|| format!("cannot write {}", runs_path.display()))
        .map_err(output::output_failed)?;
    let mut study = compare(
        &rows,
        &req.arms,
        &req.options,
        (scene_name, robot_name, engine),
        [req.seeds.start, req.seeds.end],
    );
    study.command.clone_from(&req.command);
    let json = serde_json::to_string_pretty(&study)?;
    output::write_atomic(&req.out.join(STUDY_FILE), json.as_bytes())
        .map_err(output::output_failed)?;
    output::write_atomic(&req.out.join(REPORT_FILE), markdown(&study).as_bytes())
        .map_err(output::output_failed)?;
    Ok(study)
}

/// The overrides of `arm`'s runs (the study's duration and engine, the arm's controller and
/// gains; the seed set per run by `AnyPrepared::with_seed`).
fn overrides(req: &AnyStudyRequest, arm: &AnyArm) -> AnyOverrides {
    AnyOverrides {
        seed: None,
        duration: req.duration,
        engine: req.engine,
        controller: arm.controller.clone(),
        gains: arm.gains.clone(),
    }
}

/// The arms of a study (the CLI's `--controllers`, `--data` and `--gains NAME=FILE`, Python's
/// `controllers`, `data` and `gains`): two or more `controllers` on one robot data file (`data`'s
/// one, or `default_data`), each labelled by its name; or two or more `data` files under one
/// controller (`controllers`' one, or the scene's), each labelled by its file's stem. `gains`
/// gives every arm flying controller NAME the gains file FILE.
pub fn arms(
    controllers: &[String],
    data: &[PathBuf],
    default_data: &std::path::Path,
    gains: &[(String, PathBuf)],
) -> anyhow::Result<Vec<AnyArm>> {
    let mut arms: Vec<AnyArm> = match (data.len(), controllers.len()) {
        (0 | 1, n) => {
            if n < 2 {
                return Err(anyhow!(
                    "controllers: a study of a scene of any robot compares two or more \
                     controllers (of dob-pd, dob-flc, dob-task) on one robot data file, or two \
                     or more robot data files (data, repeated) under one controller"
                ));
            }
            let file = data
                .first()
                .cloned()
                .unwrap_or_else(|| default_data.to_path_buf());
            controllers
                .iter()
                .map(|c| AnyArm {
                    label: c.clone(),
                    controller: Some(c.clone()),
                    data: file.clone(),
                    gains: None,
                })
                .collect()
        }
        (_, 0 | 1) => data
            .iter()
            .map(|d| AnyArm {
                label: d.file_stem().map_or_else(
                    || d.display().to_string(),
                    |s| s.to_string_lossy().into_owned(),
                ),
                controller: controllers.first().cloned(),
                data: d.clone(),
                gains: None,
            })
            .collect(),
        _ => {
            return Err(anyhow!(
                "controllers and data: a study varies the controllers or the robot data files, \
                 not both"
            ));
        }
    };
    for (name, file) in gains {
        let mut found = false;
        for arm in arms
            .iter_mut()
            .filter(|arm| arm.controller.as_deref() == Some(name.as_str()))
        {
            if arm.gains.is_some() {
                return Err(anyhow!("gains {name}: given twice"));
            }
            arm.gains = Some(file.clone());
            found = true;
        }
        if !found {
            return Err(anyhow!(
                "gains {name}={}: no arm flies {name} (give it in the controllers)",
                file.display()
            ));
        }
    }
    check_arms(&arms)?;
    Ok(arms)
}

/// At least two arms, their labels distinct.
fn check_arms(arms: &[AnyArm]) -> anyhow::Result<()> {
    if arms.len() < 2 {
        return Err(anyhow!(
            "a paired study needs at least two arms (controllers or robot data files), got {}",
            arms.len()
        ));
    }
    for (i, a) in arms.iter().enumerate() {
        if let Some(b) = arms[..i].iter().find(|b| b.label == a.label) {
            return Err(anyhow!(
                "arm `{}` is named twice (robot data {} and {}): give distinct controllers or \
                 robot data files with distinct names",
                a.label,
                b.data.display(),
                a.data.display()
            ));
        }
    }
    Ok(())
}

/// A row of `runs.csv`.
fn csv_line(r: &AnyRunRow) -> String {
    let mut cells = vec![
        r.seed.to_string(),
        r.arm.clone(),
        r.complete.to_string(),
        r.stop.clone(),
    ];
    cells.extend(
        r.metrics
            .iter()
            .map(|m| m.map_or_else(String::new, |v| format!("{v:?}"))),
    );
    cells.push(format!("{:?}", r.wall_time_s));
    cells.join(",")
}

/// Compares every arm but the last with the last over `rows` (see the module docs).
pub fn compare(
    rows: &[AnyRunRow],
    arms: &[AnyArm],
    o: &StudyOptions,
    (scene, robot, engine): (String, String, String),
    seeds: [u64; 2],
) -> AnyStudy {
    let n = arms.len();
    let at = |label: &str| arms.iter().position(|a| a.label == label);
    let mut by_seed: BTreeMap<u64, Vec<Option<&AnyRunRow>>> = BTreeMap::new();
    for r in rows {
        if let Some(i) = at(&r.arm) {
            by_seed.entry(r.seed).or_insert_with(|| vec![None; n])[i] = Some(r);
        }
    }
    let base = n - 1;
    let never = || None::<std::convert::Infallible>;
    let mut metrics = Vec::new();
    for (ci, cand) in arms[..base].iter().enumerate() {
        for (mi, m) in METRICS.iter().enumerate() {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for v in by_seed.values() {
                if let (Some(x), Some(y)) = (v[ci], v[base])
                    && x.complete
                    && y.complete
                    && let (Some(x), Some(y)) = (x.metrics[mi], y.metrics[mi])
                {
                    a.push(x);
                    b.push(y);
                }
            }
            let seed = o
                .bootstrap_seed
                .wrapping_add(3 * (ci * METRICS.len() + mi) as u64);
            let Ok(paired) = paired(&a, &b, Better::Lower, o, seed, &never);
            metrics.push(AnyMetricStudy {
                metric: m.name.to_owned(),
                unit: m.unit.to_owned(),
                arm: cand.label.clone(),
                baseline: arms[base].label.clone(),
                paired,
                p_holm: None,
            });
        }
    }
    let adjusted = holm(
        &metrics
            .iter()
            .map(|m| m.paired.wilcoxon.map(|w| w.p_value))
            .collect::<Vec<_>>(),
    );
    for (m, p) in metrics.iter_mut().zip(adjusted) {
        m.p_holm = p;
    }
    AnyStudy {
        scene,
        robot,
        engine,
        command: String::new(),
        seeds,
        options: *o,
        arms: arms
            .iter()
            .map(|a| ArmReport {
                arm: a.clone(),
                runs: rows.iter().filter(|r| r.arm == a.label).count(),
                incomplete: rows
                    .iter()
                    .filter(|r| r.arm == a.label && !r.complete)
                    .count(),
            })
            .collect(),
        all_complete: by_seed
            .values()
            .filter(|v| v.iter().all(|r| r.is_some_and(|r| r.complete)))
            .count(),
        metrics,
    }
}

/// `study.md`.
pub fn markdown(s: &AnyStudy) -> String {
    let mut out = format!(
        "# Study: {} on robot `{}` ({})\n\nMade by `{}`.\n\nSeeds {}..{}; every arm flies the same seeds (the same noise and gusts). Arms:\n\n",
        s.scene, s.robot, s.engine, s.command, s.seeds[0], s.seeds[1]
    );
    for a in &s.arms {
        out += &format!(
            "- `{}`: controller {}, robot data `{}`{}; {} runs, {} incomplete\n",
            a.arm.label,
            a.arm.controller.as_deref().unwrap_or("the scene's"),
            a.arm.data.display(),
            a.arm
                .gains
                .as_ref()
                .map_or_else(String::new, |g| format!(", gains `{}`", g.display())),
            a.runs,
            a.incomplete
        );
    }
    out += &format!(
        "\nSeeds with every run complete: {}. Each cell: mean ± standard deviation [{:.0} % \
         bootstrap interval of the mean] over the pairs (seeds where both runs completed); p: the \
         Wilcoxon signed-rank test of the paired differences, p (Holm) adjusted over every metric \
         and compared arm; relative: the mean difference over the baseline's mean, with its \
         bootstrap interval; verdict at alpha = {} on the unadjusted p (lower is better on every \
         metric).\n",
        s.all_complete,
        100.0 * s.options.level,
        s.options.alpha
    );
    let baseline = s.arms.last().map_or("", |a| a.arm.label.as_str());
    for cand in &s.arms[..s.arms.len().saturating_sub(1)] {
        let label = &cand.arm.label;
        out += &format!(
            "\n## `{label}` against `{baseline}`\n\n| metric | `{label}` | `{baseline}` | difference | relative | win rate | p | p (Holm) | verdict |\n|---|---|---|---|---|---|---|---|---|\n"
        );
        for m in s.metrics.iter().filter(|m| &m.arm == label) {
            let c = &m.paired;
            let relative = c.relative.map_or_else(
                || "-".to_owned(),
                |r| match r.ci {
                    Some(ci) => format!(
                        "{:+.1} % [{:+.1}, {:+.1}]",
                        100.0 * r.estimate,
                        100.0 * ci.lo,
                        100.0 * ci.hi
                    ),
                    None => format!("{:+.1} %", 100.0 * r.estimate),
                },
            );
            let p = |x: Option<f64>| x.map_or_else(|| "-".to_owned(), |p| format!("{p:.3e}"));
            let verdict = match c.verdict {
                Verdict::NoDifference => "no difference".to_owned(),
                v => format!("`{label}` {}", v.key()),
            };
            out += &format!(
                "| {} ({}) | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                m.metric,
                m.unit,
                cell(c.of_candidate.as_ref()),
                cell(c.of_baseline.as_ref()),
                cell(c.difference.as_ref()),
                relative,
                c.win_rate
                    .map_or_else(|| "-".to_owned(), |w| format!("{:.0} %", 100.0 * w)),
                p(c.wilcoxon.map(|w| w.p_value)),
                p(m.p_holm),
                verdict
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm(label: &str) -> AnyArm {
        AnyArm {
            label: label.into(),
            controller: Some(label.into()),
            data: PathBuf::from("robot/hexarm.toml"),
            gains: None,
        }
    }

    fn row(seed: u64, arm: &str, complete: bool, rms: f64) -> AnyRunRow {
        AnyRunRow {
            seed,
            arm: arm.into(),
            complete,
            stop: if complete { "completed" } else { "diverged" }.into(),
            metrics: vec![Some(rms), Some(2.0 * rms), None, None, Some(rms), Some(0.0)],
            wall_time_s: 0.1,
        }
    }

    #[test]
    fn pairs_are_the_seeds_both_arms_completed_and_every_metric_is_an_error() {
        // Arm `a` is 1 mm better than `b` on seeds 0..9 but for seed 3, where its run
        // diverged (left out of every pair); seed 9 has no run of `b` (unpaired).
        let mut rows = Vec::new();
        for s in 0..10u64 {
            let base = 5.0 + 0.1 * s as f64;
            rows.push(row(s, "a", s != 3, base - 1.0 - 0.01 * s as f64));
            if s != 9 {
                rows.push(row(s, "b", true, base));
            }
        }
        let o = StudyOptions {
            resamples: 500,
            ..StudyOptions::default()
        };
        let s = compare(
            &rows,
            &[arm("a"), arm("b")],
            &o,
            ("scene".into(), "robot".into(), "rapier".into()),
            [0, 10],
        );
        assert_eq!(s.all_complete, 8, "seeds 0..9 less 3 and 9");
        assert_eq!((s.arms[0].runs, s.arms[0].incomplete), (10, 1));
        assert_eq!((s.arms[1].runs, s.arms[1].incomplete), (9, 0));
        assert_eq!(s.metrics.len(), METRICS.len());
        let rms = &s.metrics[0];
        assert_eq!((rms.arm.as_str(), rms.baseline.as_str()), ("a", "b"));
        assert_eq!(rms.paired.pairs, 8);
        assert_eq!(rms.paired.win_rate, Some(1.0));
        assert_eq!(rms.paired.verdict, Verdict::Better);
        // Eight differences of one sign: the exact two-sided p of the signed-rank test is
        // 2 / 2^8 (SciPy's `wilcoxon` gives 0.0078125).
        let p = rms.paired.wilcoxon.unwrap().p_value;
        assert!((p - 0.0078125).abs() < 1e-12, "{p}");
        let d = rms.paired.difference.as_ref().unwrap().mean;
        let want: f64 = [0, 1, 2, 4, 5, 6, 7, 8]
            .iter()
            .map(|s| -1.0 - 0.01 * *s as f64)
            .sum::<f64>()
            / 8.0;
        assert!((d - want).abs() < 1e-12, "{d} {want}");
        // No value (no tool orientation here): no pairs, no test; equal values: no test.
        assert_eq!(s.metrics[2].paired.pairs, 0);
        assert!(s.metrics[2].paired.wilcoxon.is_none());
        assert!(s.metrics[5].paired.wilcoxon.is_none());
        assert_eq!(s.metrics[5].paired.verdict, Verdict::NoDifference);
        // Holm over the three tests (rms, max, base): each p times 3 at most, never below p.
        let holm: Vec<f64> = s.metrics.iter().filter_map(|m| m.p_holm).collect();
        assert_eq!(holm.len(), 3);
        assert!(holm.iter().all(|h| (h - 3.0 * p).abs() < 1e-12), "{holm:?}");
        let md = markdown(&s);
        assert!(md.contains("## `a` against `b`"), "{md}");
        assert!(md.contains("| tool_position_rms (mm) |"), "{md}");
        assert!(md.contains("`a` better"), "{md}");
    }

    #[test]
    fn a_study_needs_two_distinct_arms() {
        assert!(
            check_arms(&[arm("a")])
                .unwrap_err()
                .to_string()
                .contains("at least two arms")
        );
        assert!(
            check_arms(&[arm("a"), arm("a")])
                .unwrap_err()
                .to_string()
                .contains("named twice")
        );
        assert!(check_arms(&[arm("a"), arm("b")]).is_ok());
    }
}
