//! `uam tune SCENE --robot URDF` (issue 30, items 6 and 7): the gains of one controller of any
//! robot (`dob-pd`, `dob-flc`, `dob-task`) tuned on training seeds of a scene of any robot by
//! the paper tuning's own search ([`crate::tune_search::search`]: argmin's particle swarm,
//! its stopping rule, widening bounds and restarts), so that controllers tuned by the same
//! command with the same budget are tuned alike.
//!
//! - **Parameters** ([`knobs`]): log-multipliers on the gains the scene (and its gains file)
//!   fly, by coordinate group: the loop bandwidths of the position, the attitude and (where
//!   the robot has joints) the joints, and the damping ratio; for `dob-flc` also its largest
//!   accelerations by group; for `dob-task` also its task bandwidths (position, orientation).
//!   A group's multiplier scales every coordinate of the group from its own flown value, so a
//!   coordinate the scene keys on its own keeps its ratio to the group. The observer's
//!   bandwidths are not tuned (as the paper robot's tuning leaves them).
//! - **Objective** ([`AnyObjective`], per run, averaged over the training seeds): 100 (1/m)
//!   times the tool's position RMS plus 100 (1/rad) times its orientation RMS (a scene without
//!   a tool frame: the base's position RMS and its yaw RMS), plus 10 times the fraction of
//!   saturated periods, plus 100 (1 + the fraction of the run missed) for a run that did not
//!   complete (the paper tuning's weights).
//! - **Records**: `tune.csv`, one whole line per finished evaluation, written as each
//!   generation ends (restart, index, generation, the multipliers, the cost and its parts, the
//!   cost of every training run); `gains.toml` with the best training gains; then each
//!   restart's best gains scored on held-out seeds, and the untuned and chosen gains on
//!   Rapier's (as the paper tuning, whatever the search's engine); the restart best on
//!   held-out seeds is chosen and written over it as
//!   `gains.toml`, a gains file of the robot (`uam run --gains`'s, every coordinate keyed by
//!   its name), with `tune.json` and `report.md`. The tuning has converged when every
//!   restart's held-out cost lies within `agree` of the lowest (with one restart: when its
//!   stopping rule fired).
//!
//! Not yet (the paper tuning does them): resuming an interrupted tuning (a folder holding
//! one is refused; the finished evaluations stay in `tune.csv`), `--vary` conditions, plots.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::ops::Range;
use std::path::PathBuf;
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use uam_control::any_robot::gains::group_of;
use uam_model::aerial_robot::AerialRobot;
use uam_model::robot::PackagePath;
use uam_run::any_run::{AnyOverrides, AnyPrepared, AnySummary, prepare_any, run_any_quiet};
use uam_run::output;
use uam_run::scene::EngineKind;
use uam_run::scene::any_robot::{AnyGains, TaskGains};
use uam_sim::run_types::StopKind;

use crate::any_study::Stopper;
use crate::batch::pool;
use crate::tune::{EvalStop, Evaluation, Trial};
use crate::tune_search::{SearchOptions, search, spread};

/// The evaluations, streamed.
pub const TUNE_CSV: &str = "tune.csv";
/// The chosen gains, a gains file of the robot.
pub const GAINS_FILE: &str = "gains.toml";
/// The tuning, typed.
pub const TUNE_JSON: &str = "tune.json";
/// The tuning, as a report.
pub const REPORT_FILE: &str = "report.md";

/// A tuning of a controller of any robot to run.
#[derive(Debug, Clone)]
pub struct AnyTuneRequest {
    /// The scene of any robot.
    pub scene: PathBuf,
    /// The robot's URDF.
    pub urdf: PathBuf,
    /// Its robot data file.
    pub data: PathBuf,
    /// Where its meshes are searched.
    pub packages: PackagePath,
    /// The controller tuned (`dob-pd`, `dob-flc`, `dob-task`).
    pub controller: String,
    /// A gains file of the robot the tuning starts from (over the scene's).
    pub gains: Option<PathBuf>,
    /// Training seeds (half-open).
    pub seeds: Range<u64>,
    /// Held-out seeds (half-open), on which the restarts are compared.
    pub holdout: Range<u64>,
    /// Seeds of the report on Rapier (half-open; none: no such report), as the paper
    /// tuning's whatever the search's engine.
    pub rapier_seeds: Option<Range<u64>>,
    /// The duration (s), over the scene's.
    pub duration: Option<f64>,
    /// The engine of the search.
    pub engine: EngineKind,
    /// Runs at once (0: one per core).
    pub jobs: usize,
    /// The search's settings.
    pub search: SearchOptions,
    /// The restarts agree when their held-out costs lie within this fraction of the lowest.
    pub agree: f64,
    /// The tuning's folder.
    pub out: PathBuf,
    /// The command line, for the folder's lock and the report.
    pub command: String,
}

/// The cost of a run of any robot (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnyObjective {
    /// Weight of the position RMS (1/m).
    pub position_weight: f64,
    /// Weight of the orientation (or yaw) RMS (1/rad).
    pub angle_weight: f64,
    /// Weight of the saturated fraction of the control periods.
    pub saturation_weight: f64,
    /// Added for a run that did not complete, plus as much again times the fraction missed.
    pub divergence_penalty: f64,
}

impl Default for AnyObjective {
    /// The paper tuning's weights ([`crate::tune::Objective`]'s).
    fn default() -> Self {
        let o = crate::tune::Objective::default();
        Self {
            position_weight: o.position_weight,
            angle_weight: o.angle_weight,
            saturation_weight: o.saturation_weight,
            divergence_penalty: o.divergence_penalty,
        }
    }
}

impl AnyObjective {
    /// The cost of a finished run and its parts `(cost, tracking, saturated, diverged)`.
    pub fn run_cost(&self, s: &AnySummary) -> (f64, f64, f64, bool) {
        let finite = |v: f64| if v.is_finite() { v } else { 1.0 };
        let tracking = match &s.tool {
            Some(t) => {
                self.position_weight * finite(t.position_rms)
                    + self.angle_weight * finite(t.orientation_rms)
            }
            None => {
                let rms = |c: &str| s.errors.get(c).map_or(1.0, |e| finite(e.rms));
                let position = (rms("x").powi(2) + rms("y").powi(2) + rms("z").powi(2)).sqrt();
                self.position_weight * position + self.angle_weight * rms("psi")
            }
        };
        let saturated = s.thrust_saturated_periods as f64 / s.periods.max(1) as f64;
        let diverged = !s.complete;
        let missed = 1.0 - (s.stop.time_s / s.duration_s).clamp(0.0, 1.0);
        let mut cost = tracking + self.saturation_weight * saturated;
        if diverged {
            cost += self.divergence_penalty * (1.0 + missed);
        }
        (cost, tracking, saturated, diverged)
    }
}

/// One tuned parameter: a multiplier on a group of the flown gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Knob {
    /// The loop bandwidths of a group (`position`, `attitude`, `joints`).
    Loop(&'static str),
    /// The damping ratio.
    Damping,
    /// DOb-FLC's largest accelerations of a group.
    MaxAcceleration(&'static str),
    /// DOb-Task's task bandwidth of its position rows.
    TaskPosition,
    /// DOb-Task's task bandwidth of its orientation rows.
    TaskOrientation,
}

impl Knob {
    /// Its name, as the gains file's key (`loop_bandwidth.position`, `damping`, ...).
    pub fn name(self) -> String {
        match self {
            Knob::Loop(g) => format!("loop_bandwidth.{g}"),
            Knob::Damping => "damping".into(),
            Knob::MaxAcceleration(g) => format!("max_acceleration.{g}"),
            Knob::TaskPosition => "task.position".into(),
            Knob::TaskOrientation => "task.orientation".into(),
        }
    }
}

/// The parameters tuned for `controller` on a robot with `joints` joint coordinates.
pub fn knobs(controller: &str, joints: usize) -> Vec<Knob> {
    let mut groups = vec!["position", "attitude"];
    if joints > 0 {
        groups.push("joints");
    }
    let mut k: Vec<Knob> = groups.iter().map(|g| Knob::Loop(g)).collect();
    k.push(Knob::Damping);
    match controller {
        "dob-flc" => k.extend(groups.iter().map(|g| Knob::MaxAcceleration(g))),
        "dob-task" => k.extend([Knob::TaskPosition, Knob::TaskOrientation]),
        _ => {}
    }
    k
}

/// What the scene's controller flies untuned, by coordinate, for [`candidate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Flown {
    /// The coordinates' names, in order.
    pub coordinates: Vec<String>,
    /// Each coordinate's loop bandwidth (rad/s).
    pub loop_bandwidth: Vec<f64>,
    /// Each coordinate's observer bandwidth (rad/s).
    pub observer_bandwidth: Vec<f64>,
    /// Each coordinate's largest acceleration (`dob-flc` only).
    pub max_acceleration: Option<Vec<f64>>,
    /// The damping ratio.
    pub damping: f64,
    /// DOb-Task's task bandwidths `(position, orientation)` (`dob-task` only).
    pub task: Option<(f64, f64)>,
}

impl Flown {
    /// What `p`'s controller flies.
    pub fn of(p: &AnyPrepared) -> anyhow::Result<Self> {
        let (gains, damping, task) = p.flown_gains()?;
        let coordinates = p.robot.model.coordinates().names().to_vec();
        let get = |f: &dyn Fn(&uam_run::any_run::CoordinateGains) -> f64| -> Vec<f64> {
            coordinates.iter().map(|n| f(&gains[n])).collect()
        };
        let max_acceleration = coordinates
            .iter()
            .map(|n| gains[n].max_acceleration)
            .collect::<Option<Vec<f64>>>();
        Ok(Self {
            loop_bandwidth: get(&|g| g.loop_bandwidth),
            observer_bandwidth: get(&|g| g.observer_bandwidth),
            max_acceleration,
            damping,
            task: task.map(|t| (t.position, t.orientation)),
            coordinates,
        })
    }
}

/// The gains file of the robot `robot` that flies `flown` with the multipliers `exp(x)` on
/// `knobs`: every coordinate keyed by its name.
pub fn candidate(robot: &str, flown: &Flown, knobs: &[Knob], x: &[f64]) -> AnyGains {
    let factor = |k: Knob| {
        knobs
            .iter()
            .position(|&q| q == k)
            .map_or(1.0, |i| x[i].exp())
    };
    let per = |values: &[f64], knob: fn(&'static str) -> Knob| -> BTreeMap<String, f64> {
        flown
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), values[i] * factor(knob(group_of(i)))))
            .collect()
    };
    AnyGains {
        robot: Some(robot.to_owned()),
        damping: Some(flown.damping * factor(Knob::Damping)),
        loop_bandwidth: per(&flown.loop_bandwidth, Knob::Loop),
        observer_bandwidth: flown
            .coordinates
            .iter()
            .cloned()
            .zip(flown.observer_bandwidth.iter().copied())
            .collect(),
        task: flown.task.map(|(p, o)| TaskGains {
            position: Some(p * factor(Knob::TaskPosition)),
            orientation: Some(o * factor(Knob::TaskOrientation)),
        }),
        max_acceleration: flown
            .max_acceleration
            .as_ref()
            .map(|a| per(a, Knob::MaxAcceleration))
            .unwrap_or_default(),
    }
}

/// The mean cost of `gains` on `base` over `seeds` (in parallel on the current pool).
fn evaluate(
    base: &AnyPrepared,
    gains: &AnyGains,
    seeds: &Range<u64>,
    objective: &AnyObjective,
    stop: &(dyn Fn() -> Option<String> + Sync),
) -> Result<Evaluation, EvalStop> {
    let runs: Vec<Result<(f64, f64, f64, bool), EvalStop>> = seeds
        .clone()
        .collect::<Vec<u64>>()
        .par_iter()
        .with_max_len(1)
        .map(|&seed| {
            if let Some(why) = stop() {
                return Err(EvalStop::Interrupted(why));
            }
            let mut p = base
                .with_seed(seed)
                .map_err(|e| EvalStop::Failed(format!("seed {seed}: {e:#}")))?;
            *p.scene.controller.gains_mut() = gains.clone();
            match run_any_quiet(&p, &mut Stopper(stop)) {
                Ok(s) if s.stop.kind == StopKind::Interrupted => {
                    Err(EvalStop::Interrupted(s.stop.reason))
                }
                Ok(s) => Ok(objective.run_cost(&s)),
                // Gains the controller refuses (none here: the multipliers keep every value
                // positive and finite) or a run that cannot start: a fault, named.
                Err(e) => Err(EvalStop::Failed(format!("seed {seed}: {e:#}"))),
            }
        })
        .collect();
    let runs: Vec<(f64, f64, f64, bool)> = runs.into_iter().collect::<Result<_, _>>()?;
    let n = runs.len().max(1) as f64;
    Ok(Evaluation {
        cost: runs.iter().map(|r| r.0).sum::<f64>() / n,
        tracking: runs.iter().map(|r| r.1).sum::<f64>() / n,
        saturated: runs.iter().map(|r| r.2).sum::<f64>() / n,
        diverged: runs.iter().filter(|r| r.3).count(),
        dropped: 0,
        per_run: runs.iter().map(|r| r.0).collect(),
    })
}

/// One restart in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyRestart {
    /// Its swarm seed.
    pub seed: u64,
    /// Why it stopped (`converged`, `budget`).
    pub stop: String,
    /// Its evaluations.
    pub evaluations: usize,
    /// Its best multipliers, by knob name.
    pub multipliers: BTreeMap<String, f64>,
    /// Its best cost on the training seeds.
    pub train: f64,
    /// That point's cost on the held-out seeds.
    pub holdout: f64,
    /// The knobs whose best value sits on a bound at the hard limit.
    pub binding: Vec<String>,
}

/// The whole tuning (`tune.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnyTune {
    /// The scene's name.
    pub scene: String,
    /// The robot's name.
    pub robot: String,
    /// The controller tuned.
    pub controller: String,
    /// The engine of the search.
    pub engine: String,
    /// The command that made it.
    pub command: String,
    /// Training seeds (half-open).
    pub seeds: [u64; 2],
    /// Held-out seeds (half-open).
    pub holdout: [u64; 2],
    /// The objective.
    pub objective: AnyObjective,
    /// The search's settings.
    pub search: SearchOptions,
    /// The knobs, in the order of the multipliers.
    pub knobs: Vec<String>,
    /// The gains flown untuned.
    pub untuned: Flown,
    /// The restarts.
    pub restarts: Vec<AnyRestart>,
    /// The restart chosen (lowest held-out cost).
    pub chosen: usize,
    /// `(max - min) / min` of the restarts' held-out costs.
    pub holdout_spread: f64,
    /// Whether the tuning converged: the restarts agree within [`AnyTuneRequest::agree`];
    /// with one restart, its stopping rule fired (as the paper tuning's).
    pub converged: bool,
    /// The agreement asked (a fraction).
    pub agree: f64,
    /// Untuned and tuned cost on the training seeds.
    pub train: [f64; 2],
    /// Untuned and tuned cost on the held-out seeds.
    pub holdout_cost: [f64; 2],
    /// Untuned and tuned cost on Rapier's seeds, where reported.
    pub rapier: Option<[f64; 2]>,
    /// Rapier's seeds, where reported.
    pub rapier_seeds: Option<[u64; 2]>,
}

/// A tuning stopped by its stop check (a signal): the reason; the finished evaluations are in
/// `tune.csv`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct AnyTuneInterrupted(pub String);

/// The arm's runs prepared: the scene for the robot with the request's overrides.
fn prepare(req: &AnyTuneRequest, engine: EngineKind) -> anyhow::Result<AnyPrepared> {
    let robot =
        AerialRobot::load_with(&req.urdf, Some(&req.data), &req.packages).with_context(|| {
            format!(
                "robot {} with data {}",
                req.urdf.display(),
                req.data.display()
            )
        })?;
    prepare_any(
        &req.scene,
        robot,
        &req.urdf,
        &req.data,
        &AnyOverrides {
            seed: None,
            duration: req.duration,
            engine: Some(engine),
            controller: Some(req.controller.clone()),
            gains: req.gains.clone(),
        },
    )
}

fn check(req: &AnyTuneRequest) -> anyhow::Result<()> {
    let o = &req.search;
    let range = |r: &Range<u64>, what: &str| {
        if r.end <= r.start {
            Err(anyhow!(
                "{what} {}..{}: an empty range of seeds",
                r.start,
                r.end
            ))
        } else {
            Ok(())
        }
    };
    range(&req.seeds, "--seeds")?;
    range(&req.holdout, "--holdout")?;
    if let Some(r) = &req.rapier_seeds {
        range(r, "--rapier-seeds")?;
    }
    if req.seeds.start < req.holdout.end && req.holdout.start < req.seeds.end {
        return Err(anyhow!(
            "--holdout {}..{} overlaps --seeds {}..{}: held-out seeds must not be trained on",
            req.holdout.start,
            req.holdout.end,
            req.seeds.start,
            req.seeds.end
        ));
    }
    if o.particles < 2 || o.budget < o.particles {
        return Err(anyhow!(
            "--budget {} with --particles {}: at least two particles, and a budget of one \
             generation at least",
            o.budget,
            o.particles
        ));
    }
    let len = |r: &Range<u64>| r.end - r.start;
    let mut reports = vec![("--holdout", len(&req.holdout))];
    if let Some(r) = &req.rapier_seeds {
        reports.push(("--rapier-seeds", len(r)));
    }
    // The paper tuning's own checks of the search and of the runs' counts.
    crate::tune_driver::check_search(o, 100.0 * req.agree, len(&req.seeds), &reports, 1)
}

/// Runs the tuning (see the module docs): the scene prepared and checked first, the folder
/// locked, every evaluation streamed to `tune.csv`, then the held-out scores, `gains.toml`,
/// `tune.json` and `report.md`. `progress(evaluations)` after each evaluation; `stop` asked
/// every period of every run: a stop ends it with [`AnyTuneInterrupted`].
pub fn run_any_tune(
    req: &AnyTuneRequest,
    stop: &(dyn Fn() -> Option<String> + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> anyhow::Result<AnyTune> {
    check(req)?;
    let base = prepare(req, req.engine)?;
    let rapier = match &req.rapier_seeds {
        Some(r) => Some((prepare(req, EngineKind::Rapier)?, r.clone())),
        None => None,
    };
    let flown = Flown::of(&base)?;
    let robot_name = base.robot.model.name().to_owned();
    let knobs = knobs(&req.controller, base.robot.model.nv() - 6);
    let names: Vec<String> = knobs.iter().map(|k| k.name()).collect();

    let outputs: Vec<(String, PathBuf)> = [TUNE_CSV, GAINS_FILE, TUNE_JSON, REPORT_FILE]
        .iter()
        .map(|f| (format!("the tuning's {f}"), req.out.join(f)))
        .collect();
    let outputs: Vec<(&str, &PathBuf)> = outputs.iter().map(|(w, f)| (w.as_str(), f)).collect();
    output::check_distinct(&outputs, &base.input_files())?;
    output::check_run_dir(&req.out)?;
    let _lock = output::lock_folder(&req.out, &req.command)?;
    for (_, path) in &outputs {
        if std::fs::symlink_metadata(path).is_ok() {
            return Err(anyhow!(
                "{} holds a tuning already ({} exists): choose another output folder (a \
                 tuning of a scene of any robot does not resume yet)",
                req.out.display(),
                path.display()
            ));
        }
    }
    let csv_path = req.out.join(TUNE_CSV);
    let mut file = uam_run::nofollow::create_new(&csv_path)
        .with_context(|| format!("cannot create {}", csv_path.display()))?;
    let seeds: Vec<u64> = req.seeds.clone().collect();
    let mut header: Vec<String> = ["restart", "index", "generation"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(names.iter().map(|n| format!("x_{n}")));
    header.extend(["cost", "tracking", "saturated", "diverged"].map(String::from));
    header.extend(seeds.iter().map(|s| format!("cost_seed_{s}")));
    writeln!(file, "{}", header.join(","))
        .with_context(|| format!("cannot write {}", csv_path.display()))
        .map_err(output::output_failed)?;
    let file = Mutex::new(file);
    // A write that fails is kept as it is (an output failure, exit 4), not as the search's
    // text of it.
    let write_failure: Mutex<Option<anyhow::Error>> = Mutex::new(None);

    let objective = AnyObjective::default();
    let (threads, _, _) = pool(req.jobs, seeds.len())?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let eval = |x: &[f64]| {
        let g = candidate(&robot_name, &flown, &knobs, x);
        evaluate(&base, &g, &req.seeds, &objective, stop)
    };
    let sink = |t: &Trial| -> anyhow::Result<()> {
        let mut line: Vec<String> = vec![
            t.restart.to_string(),
            t.index.to_string(),
            t.generation.to_string(),
        ];
        line.extend(t.x.iter().map(|v| format!("{v:e}")));
        line.extend([
            format!("{:e}", t.eval.cost),
            format!("{:e}", t.eval.tracking),
            format!("{:e}", t.eval.saturated),
            t.eval.diverged.to_string(),
        ]);
        line.extend(t.eval.per_run.iter().map(|c| format!("{c:e}")));
        let mut f = file
            .lock()
            .map_err(|_| anyhow!("tune.csv's writer panicked"))?;
        if let Err(e) = writeln!(f, "{}", line.join(",")).and_then(|()| f.flush()) {
            let e = output::output_failed(
                anyhow::Error::from(e).context(format!("cannot write {}", csv_path.display())),
            );
            let text = format!("{e:#}");
            if let Ok(mut w) = write_failure.lock() {
                w.get_or_insert(e);
            }
            return Err(anyhow!(text));
        }
        let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(k);
        Ok(())
    };
    let tuned = threads.install(|| search(knobs.len(), &req.search, &eval, &sink));
    if let Some(why) = tuned.interrupted {
        return Err(AnyTuneInterrupted(why).into());
    }
    if let Some(why) = tuned.failed {
        if let Some(e) = write_failure.into_inner().ok().flatten() {
            return Err(e);
        }
        return Err(anyhow!("the tuning stopped: {why}"));
    }
    file.into_inner()
        .map_err(|_| anyhow!("tune.csv's writer panicked"))?
        .sync_all()
        .with_context(|| format!("cannot write {}", csv_path.display()))
        .map_err(output::output_failed)?;

    // The best gains on the training seeds written first, so that a scoring stopped or failed
    // below keeps what the search found (its evaluations are in tune.csv).
    let best_train = tuned
        .restarts
        .iter()
        .filter_map(|r| r.best())
        .min_by(|a, b| a.eval.cost.total_cmp(&b.eval.cost))
        .ok_or_else(|| anyhow!("the search evaluated nothing"))?;
    let text = format!(
        "# Gains of robot `{}` for `{}`, the best on the training seeds of `{}` (cost {:.6}); \
         not yet scored on the held-out seeds.\n{}",
        robot_name,
        req.controller,
        req.command,
        best_train.eval.cost,
        candidate(&robot_name, &flown, &knobs, &best_train.x).to_toml()?
    );
    output::write_atomic(&req.out.join(GAINS_FILE), text.as_bytes())
        .map_err(output::output_failed)?;

    // Each restart's best on the held-out seeds; the untuned gains too.
    let score = |p: &AnyPrepared, x: &[f64], seeds: &Range<u64>| -> anyhow::Result<f64> {
        let g = candidate(&robot_name, &flown, &knobs, x);
        let (threads, _, _) = pool(req.jobs, (seeds.end - seeds.start) as usize)?;
        threads
            .install(|| evaluate(p, &g, seeds, &objective, stop))
            .map(|e| e.cost)
            .map_err(|e| match e {
                EvalStop::Interrupted(why) => AnyTuneInterrupted(why).into(),
                EvalStop::Failed(why) => anyhow!("{why}"),
            })
    };
    let zero = vec![0.0; knobs.len()];
    let mut restarts = Vec::new();
    for r in &tuned.restarts {
        let best = r
            .best()
            .ok_or_else(|| anyhow!("restart {} evaluated nothing", r.restart))?;
        let binding = r
            .binding
            .iter()
            .filter(|b| b.at_hard_limit)
            .map(|b| names[b.parameter].clone())
            .collect();
        restarts.push(AnyRestart {
            seed: r.seed,
            stop: r.stop.name().to_owned(),
            evaluations: r.trials.len(),
            multipliers: names
                .iter()
                .cloned()
                .zip(best.x.iter().map(|v| v.exp()))
                .collect(),
            train: best.eval.cost,
            holdout: score(&base, &best.x, &req.holdout)?,
            binding,
        });
    }
    let chosen = (0..restarts.len())
        .min_by(|&a, &b| restarts[a].holdout.total_cmp(&restarts[b].holdout))
        .ok_or_else(|| anyhow!("no restart"))?;
    let holdouts: Vec<f64> = restarts.iter().map(|r| r.holdout).collect();
    let holdout_spread = spread(&holdouts);
    let best_x = tuned.restarts[chosen]
        .best()
        .map(|t| t.x.clone())
        .unwrap_or_default();
    let untuned_train = tuned.restarts[0]
        .trials
        .iter()
        .find(|t| t.index == 0)
        .map_or(f64::NAN, |t| t.eval.cost);
    let rapier_costs = match &rapier {
        Some((p, seeds)) => Some([score(p, &zero, seeds)?, score(p, &best_x, seeds)?]),
        None => None,
    };
    let report = AnyTune {
        scene: base.scene.name.clone(),
        robot: robot_name.clone(),
        controller: req.controller.clone(),
        engine: req.engine.name().to_owned(),
        command: req.command.clone(),
        seeds: [req.seeds.start, req.seeds.end],
        holdout: [req.holdout.start, req.holdout.end],
        objective,
        search: req.search,
        knobs: names.clone(),
        untuned: flown.clone(),
        chosen,
        holdout_spread,
        converged: match tuned.restarts.as_slice() {
            [one] => one.stop == crate::tune_search::StopReason::Converged,
            _ => holdout_spread <= req.agree,
        },
        agree: req.agree,
        train: [untuned_train, restarts[chosen].train],
        holdout_cost: [score(&base, &zero, &req.holdout)?, restarts[chosen].holdout],
        rapier: rapier_costs,
        rapier_seeds: rapier.as_ref().map(|(_, r)| [r.start, r.end]),
        restarts,
    };
    let gains = candidate(&robot_name, &flown, &knobs, &best_x);
    let toml_text = format!(
        "# Gains of robot `{}` for `{}`, tuned by `{}`: training cost {:.6} (untuned {:.6}), \
         held-out {:.6} (untuned {:.6}).\n{}",
        robot_name,
        req.controller,
        req.command,
        report.train[1],
        report.train[0],
        report.holdout_cost[1],
        report.holdout_cost[0],
        gains.to_toml()?
    );
    output::write_atomic(&req.out.join(GAINS_FILE), toml_text.as_bytes())
        .map_err(output::output_failed)?;
    let json = serde_json::to_string_pretty(&report)?;
    output::write_atomic(&req.out.join(TUNE_JSON), json.as_bytes())
        .map_err(output::output_failed)?;
    output::write_atomic(&req.out.join(REPORT_FILE), markdown(&report).as_bytes())
        .map_err(output::output_failed)?;
    Ok(report)
}

/// `report.md`.
fn markdown(t: &AnyTune) -> String {
    let mut s = format!(
        "# Tuning: `{}` on robot `{}`, scene {} ({})\n\nMade by `{}`.\n\n",
        t.controller, t.robot, t.scene, t.engine, t.command
    );
    s += &format!(
        "Training seeds {}..{}, held-out seeds {}..{}. Cost per run: {} x tool (or base) \
         position RMS (m) + {} x orientation (or yaw) RMS (rad) + {} x saturated fraction, \
         + {} (1 + fraction missed) for a run that did not complete; averaged over the seeds. \
         Parameters: multipliers on the untuned gains by group ({}).\n\n",
        t.seeds[0],
        t.seeds[1],
        t.holdout[0],
        t.holdout[1],
        t.objective.position_weight,
        t.objective.angle_weight,
        t.objective.saturation_weight,
        t.objective.divergence_penalty,
        t.knobs.join(", ")
    );
    s += "| restart | swarm seed | stop | evaluations | training cost | held-out cost | multipliers | at the hard limit |\n|---|---|---|---|---|---|---|---|\n";
    for (i, r) in t.restarts.iter().enumerate() {
        let m: Vec<String> = t
            .knobs
            .iter()
            .map(|k| format!("{k} {:.3}", r.multipliers[k]))
            .collect();
        s += &format!(
            "| {i}{} | {} | {} | {} | {:.6} | {:.6} | {} | {} |\n",
            if i == t.chosen { " (chosen)" } else { "" },
            r.seed,
            r.stop,
            r.evaluations,
            r.train,
            r.holdout,
            m.join(", "),
            if r.binding.is_empty() {
                "-".to_owned()
            } else {
                r.binding.join(", ")
            }
        );
    }
    s += &if t.restarts.len() < 2 {
        format!(
            "\nOne restart: {} (`--restarts 2` or more compares restarts from other swarm \
             seeds on the held-out seeds).\n\n",
            if t.converged {
                "its stopping rule fired (converged)"
            } else {
                "its budget ended it first (not converged)"
            }
        )
    } else {
        format!(
            "\nRestarts' held-out spread: {:.2} %: {} (tolerance {:.1} %).\n\n",
            100.0 * t.holdout_spread,
            match (t.converged, t.restarts.iter().all(|r| r.stop == "budget")) {
                (true, true) => {
                    "converged, the restarts agreeing, though every one stopped at its budget"
                }
                (true, false) => "converged, the restarts agreeing",
                (false, _) => "not converged, the restarts disagreeing",
            },
            100.0 * t.agree
        )
    };
    s += &format!(
        "| cost | untuned | tuned |\n|---|---|---|\n| training | {:.6} | {:.6} |\n| held-out | {:.6} | {:.6} |\n",
        t.train[0], t.train[1], t.holdout_cost[0], t.holdout_cost[1]
    );
    if let (Some(r), Some(seeds)) = (t.rapier, t.rapier_seeds) {
        s += &format!(
            "| Rapier, seeds {}..{} | {:.6} | {:.6} |\n",
            seeds[0], seeds[1], r[0], r[1]
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flown() -> Flown {
        Flown {
            coordinates: ["x", "y", "z", "psi", "theta", "phi", "shoulder"]
                .map(String::from)
                .to_vec(),
            loop_bandwidth: vec![3.0, 3.0, 4.0, 15.0, 15.0, 15.0, 10.0],
            observer_bandwidth: vec![25.0; 7],
            max_acceleration: Some(vec![4.0, 4.0, 4.0, 80.0, 80.0, 80.0, 60.0]),
            damping: 1.0,
            task: None,
        }
    }

    #[test]
    fn a_group_multiplier_scales_every_coordinate_of_its_group_from_its_own_value() {
        let k = knobs("dob-flc", 1);
        assert_eq!(
            k.iter().map(|k| k.name()).collect::<Vec<_>>(),
            [
                "loop_bandwidth.position",
                "loop_bandwidth.attitude",
                "loop_bandwidth.joints",
                "damping",
                "max_acceleration.position",
                "max_acceleration.attitude",
                "max_acceleration.joints"
            ]
        );
        let x = [
            2f64.ln(),
            0.0,
            0.5f64.ln(),
            1.5f64.ln(),
            0.0,
            3f64.ln(),
            0.0,
        ];
        let g = candidate("r", &flown(), &k, &x);
        assert_eq!(g.robot.as_deref(), Some("r"));
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(g.loop_bandwidth["x"], 6.0) && close(g.loop_bandwidth["z"], 8.0));
        assert!(close(g.loop_bandwidth["phi"], 15.0));
        assert!(close(g.loop_bandwidth["shoulder"], 5.0));
        assert!(close(g.damping.unwrap(), 1.5));
        assert!(close(g.max_acceleration["psi"], 240.0));
        assert!(close(g.max_acceleration["x"], 4.0));
        assert_eq!(g.observer_bandwidth["y"], 25.0);
        assert!(g.task.is_none());
        // No joints: no joint knob; DOb-PD: no largest accelerations, DOb-Task its two.
        assert_eq!(knobs("dob-pd", 0).len(), 3);
        let t = knobs("dob-task", 2);
        assert_eq!(t.len(), 6);
        assert_eq!(t[5], Knob::TaskOrientation);
    }
}
