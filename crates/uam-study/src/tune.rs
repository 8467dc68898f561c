//! `uam tune`: the gains of one controller tuned on training runs (seeds, and with `--vary`
//! every condition of each seed) by particle swarm optimisation, the same objective and budget
//! for either controller, so that a comparison of tuned controllers is fair. This file holds
//! what is tuned and how it is scored; the search itself is [`crate::tune_search`].
//!
//! - **Parameters**: the logarithms of multipliers on the scene's gains — DOb-FLC: `k_e`,
//!   `k_de`, `k_u` of each of the eight coordinates (24); DOb-PD: `kp`, `kd` (16), starting
//!   from the PD matched to the FLC at the origin unless the scene sets `[controller.pd]`;
//!   DOb-Task: `kp`, `kd` of the six coordinates its law and attitude loops read (12: not
//!   theta1's and theta2's, which the task-space law replaces).
//! - **Objective** ([`Objective`]): per run, a weighted sum of the six task-space RMS errors
//!   plus penalties for saturation, divergence and a dropped payload; averaged over the
//!   training runs.
//! - **Records** ([`TrialTable`]): `tune.csv`, one row per evaluation with its cost, its
//!   parts, its gains and the cost of every training run; read back ([`TrialTable::read`]) so
//!   that the same command on the same folder resumes without evaluating anything twice
//!   ([`EvalCache`], keyed by the gains' exact values).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, anyhow};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use uam_control::config::GainFamily;
use uam_control::config::{FuzzyGains, PdGains};
use uam_control::{ControllerConfig, ControllerKind};
use uam_model::record::COORDINATES;
use uam_sim::run_types::StopKind;

use crate::batch::{StopCheck, run_quiet};
use crate::row_digest::{self, DIGEST_COLUMN};
use crate::sweep::SeedRange;
use crate::tune_search::SearchOptions;
use crate::vary::Vary;
use uam_run::gains::Gains;
use uam_run::scene::EngineKind;
use uam_run::simulate::Prepared;
use uam_run::summary::RunSummary;

/// The cost of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// Weight of each task-space position RMS (1/m): 100 makes 1 cm cost 1.
    pub position_weight: f64,
    /// Weight of each task-space angle RMS (1/rad): 100 makes 0.01 rad cost 1.
    pub angle_weight: f64,
    /// Weight of the fraction of control periods with an active actuator limit.
    pub saturation_weight: f64,
    /// Added for a diverged run, plus as much again times the fraction of the run it missed.
    pub divergence_penalty: f64,
    /// Added when the payload was not held (dropped, or never lifted).
    pub drop_penalty: f64,
}

impl Default for Objective {
    fn default() -> Self {
        Self {
            position_weight: 100.0,
            angle_weight: 100.0,
            saturation_weight: 10.0,
            divergence_penalty: 100.0,
            drop_penalty: 10.0,
        }
    }
}

/// One run's cost and its parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunCost {
    /// The total.
    pub cost: f64,
    /// The weighted task-space RMS part.
    pub tracking: f64,
    /// Fraction of control periods saturated.
    pub saturated: f64,
    /// Whether the run diverged (or failed).
    pub diverged: bool,
    /// Whether the payload was not held.
    pub dropped: bool,
}

impl Objective {
    /// The cost of a finished run.
    pub fn run_cost(&self, s: &RunSummary) -> RunCost {
        let mut tracking = 0.0;
        for (i, v) in s.task_rms_error.values.iter().enumerate() {
            let w = if i < 3 {
                self.position_weight
            } else {
                self.angle_weight
            };
            // A NaN error (a run that ended in its first period) counts as a large one.
            tracking += w * if v.is_finite() { *v } else { 1.0 };
        }
        let saturated = s.saturated_steps as f64 / s.steps.max(1) as f64;
        let diverged = s.stop.kind != StopKind::Completed;
        let dropped = s.payload.as_ref().is_some_and(|p| !p.held);
        let missed = 1.0 - (s.sim_time_s / s.duration_s).clamp(0.0, 1.0);
        let mut cost = tracking + self.saturation_weight * saturated;
        if diverged {
            cost += self.divergence_penalty * (1.0 + missed);
        }
        if dropped {
            cost += self.drop_penalty;
        }
        RunCost {
            cost,
            tracking,
            saturated,
            diverged,
            dropped,
        }
    }
}

/// The gains being tuned, as log-multipliers on base gains: those of the coordinates the kind
/// reads ([`ControllerKind::gain_coordinates`]); the others keep the scene's values.
#[derive(Debug, Clone, PartialEq)]
pub struct GainSpace {
    /// Whose gains.
    pub kind: ControllerKind,
    /// Every gain of the family, 8 per group, as the scene gives them (FLC: k_e, k_de, k_u;
    /// PD: kp, kd): the tuned parameters' base values, and what a gains file holds for the
    /// coordinates not tuned.
    pub full: Vec<f64>,
    /// The tuned coordinates (indices into `q`), in order.
    pub coordinates: Vec<usize>,
}

impl GainSpace {
    /// The space around `c`'s gains for `kind`.
    pub fn new(kind: ControllerKind, c: &ControllerConfig) -> Self {
        let full = match kind.family() {
            GainFamily::Fuzzy => [c.fuzzy.k_e, c.fuzzy.k_de, c.fuzzy.k_u].concat(),
            GainFamily::Pd => {
                let pd = c.pd_gains();
                [pd.kp, pd.kd].concat()
            }
        };
        Self {
            kind,
            full,
            coordinates: kind.gain_coordinates().to_vec(),
        }
    }

    /// Parameters.
    pub fn dim(&self) -> usize {
        self.full.len() / 8 * self.coordinates.len()
    }

    /// Where parameter `k` (in the order of [`GainSpace::names`]) sits in [`GainSpace::full`].
    fn slot(&self, k: usize) -> usize {
        let n = self.coordinates.len();
        8 * (k / n) + self.coordinates[k % n]
    }

    /// The tuned parameters' base gains, in the order of [`GainSpace::names`].
    pub fn base(&self) -> Vec<f64> {
        (0..self.dim()).map(|k| self.full[self.slot(k)]).collect()
    }

    /// The parameters' names (`k_e.x`, ..., `kd.theta2`).
    pub fn names(&self) -> Vec<String> {
        let groups: &[&str] = match self.kind.family() {
            GainFamily::Fuzzy => &["k_e", "k_de", "k_u"],
            GainFamily::Pd => &["kp", "kd"],
        };
        groups
            .iter()
            .flat_map(|g| {
                self.coordinates
                    .iter()
                    .map(move |&c| format!("{g}.{}", COORDINATES[c]))
            })
            .collect()
    }

    /// The tuned gains' values at `x` (in the order of [`GainSpace::names`]).
    pub fn values(&self, x: &[f64]) -> Vec<f64> {
        (0..self.dim())
            .zip(x)
            .map(|(k, v)| self.full[self.slot(k)] * v.exp())
            .collect()
    }

    /// The gains at `x`, as a gains file's table (the coordinates not tuned at the scene's
    /// values).
    pub fn gains(&self, x: &[f64]) -> Gains {
        let mut v = self.full.clone();
        for (k, value) in self.values(x).into_iter().enumerate() {
            v[self.slot(k)] = value;
        }
        let eight = |k: usize| -> [f64; 8] { std::array::from_fn(|i| v[8 * k + i]) };
        match self.kind.family() {
            GainFamily::Fuzzy => Gains {
                fuzzy: Some(FuzzyGains {
                    k_e: eight(0),
                    k_de: eight(1),
                    k_u: eight(2),
                }),
                pd: None,
            },
            GainFamily::Pd => Gains {
                fuzzy: None,
                pd: Some(PdGains {
                    kp: eight(0),
                    kd: eight(1),
                }),
            },
        }
    }
}

/// The gains' mean cost over a set of runs (seeds, and conditions with `--vary`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Mean cost.
    pub cost: f64,
    /// Mean weighted tracking part.
    pub tracking: f64,
    /// Mean saturated fraction.
    pub saturated: f64,
    /// Runs that diverged.
    pub diverged: usize,
    /// Runs that did not hold the payload.
    pub dropped: usize,
    /// Cost per run, in the order of the set.
    pub per_run: Vec<f64>,
}

/// Why an evaluation did not finish.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalStop {
    /// A signal arrived.
    Interrupted(String),
    /// A run could not be built (bad input).
    Failed(String),
}

/// Runs `gains` on every scene of `set` (one per training run; in parallel on the current
/// pool).
pub fn evaluate(
    gains: &Gains,
    set: &[Prepared],
    objective: &Objective,
    stop: StopCheck<'_>,
) -> Result<Evaluation, EvalStop> {
    let costs: Vec<Result<RunCost, EvalStop>> = set
        .par_iter()
        .with_max_len(1)
        .map(|p| {
            // Once stopped, the runs not yet started are not built at all.
            if let Some(why) = stop() {
                return Err(EvalStop::Interrupted(why));
            }
            let mut p = p.clone();
            gains
                .apply(&mut p.controller)
                .map_err(|e| EvalStop::Failed(format!("{e:#}")))?;
            let out = run_quiet(&p, stop).map_err(|e| EvalStop::Failed(format!("{e:#}")))?;
            if out.stop.kind == StopKind::Interrupted {
                return Err(EvalStop::Interrupted(out.stop.reason));
            }
            Ok(objective.run_cost(&RunSummary::new(&p, &out)))
        })
        .collect();
    let costs: Vec<RunCost> = costs.into_iter().collect::<Result<_, _>>()?;
    let n = costs.len().max(1) as f64;
    Ok(Evaluation {
        cost: costs.iter().map(|c| c.cost).sum::<f64>() / n,
        tracking: costs.iter().map(|c| c.tracking).sum::<f64>() / n,
        saturated: costs.iter().map(|c| c.saturated).sum::<f64>() / n,
        diverged: costs.iter().filter(|c| c.diverged).count(),
        dropped: costs.iter().filter(|c| c.dropped).count(),
        per_run: costs.iter().map(|c| c.cost).collect(),
    })
}

/// One evaluation of the search (a row of `tune.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The restart (from 0) whose search asked for it.
    pub restart: usize,
    /// Its number within the restart, from 0 (0 is the untuned gains).
    pub index: usize,
    /// The swarm's generation (0: the first).
    pub generation: usize,
    /// The log-multipliers.
    pub x: Vec<f64>,
    /// The result.
    pub eval: Evaluation,
}

/// The key of an evaluation in the cache: the exact bits of the gains (the values a row of
/// `tune.csv` holds, which read back to the same bits).
pub fn gains_key(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Evaluations by their gains: those read back from `tune.csv` and those of this process, so
/// that a resumed search (or a restart that asks for a point again) runs nothing twice.
#[derive(Debug, Default)]
pub struct EvalCache {
    map: Mutex<HashMap<Vec<u64>, Evaluation>>,
}

impl EvalCache {
    /// The evaluation of the gains with `key`, if known.
    pub fn get(&self, key: &[u64]) -> Option<Evaluation> {
        self.map
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(key)
            .cloned()
    }

    /// Records an evaluation.
    pub fn insert(&self, key: Vec<u64>, eval: Evaluation) {
        self.map
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, eval);
    }

    /// Distinct gains known.
    pub fn len(&self) -> usize {
        self.map.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Whether nothing is known.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A row of `tune.csv` read back.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredTrial {
    /// The restart.
    pub restart: usize,
    /// Its number within the restart.
    pub index: usize,
    /// The generation.
    pub generation: usize,
    /// The gains (flat, as [`GainSpace::values`]).
    pub gains: Vec<f64>,
    /// The result.
    pub eval: Evaluation,
    /// Its line in `tune.csv` (from 1, the header's).
    pub line: usize,
}

/// The columns of `tune.csv`: `restart, eval, generation, cost, tracking, saturated, diverged,
/// dropped`, each gain's value (`k_e.x` ... or `kp.x` ...), then the cost of each training run
/// (`cost_<run>`, the run named `s<seed>` or `s<seed>-v<condition>`), and last the row's
/// `digest` ([`crate::row_digest`], under the tuning's seal [`TuneSpec::seal`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TrialTable {
    /// The header's names.
    pub columns: Vec<String>,
    gains: usize,
    runs: usize,
    seal: String,
}

const TRIAL_FIXED: [&str; 8] = [
    "restart",
    "eval",
    "generation",
    "cost",
    "tracking",
    "saturated",
    "diverged",
    "dropped",
];

impl TrialTable {
    /// The table of `space`'s gains over the training runs named `runs`, its rows sealed by
    /// `seal` (the tuning's, [`TuneSpec::seal`]).
    pub fn new(space: &GainSpace, runs: &[String], seal: &str) -> Self {
        let mut columns: Vec<String> = TRIAL_FIXED.map(String::from).to_vec();
        columns.extend(space.names());
        columns.extend(runs.iter().map(|r| format!("cost_{r}")));
        columns.push(DIGEST_COLUMN.to_string());
        Self {
            columns,
            gains: space.dim(),
            runs: runs.len(),
            seal: seal.to_string(),
        }
    }

    /// The header line (no newline).
    pub fn header(&self) -> String {
        self.columns.join(",")
    }

    /// A trial's line (no newline); numbers in shortest round-trip form.
    pub fn line(&self, space: &GainSpace, t: &Trial) -> String {
        let mut cells = vec![
            t.restart.to_string(),
            t.index.to_string(),
            t.generation.to_string(),
            format!("{}", t.eval.cost),
            format!("{}", t.eval.tracking),
            format!("{}", t.eval.saturated),
            t.eval.diverged.to_string(),
            t.eval.dropped.to_string(),
        ];
        cells.extend(space.values(&t.x).iter().map(|v| format!("{v}")));
        cells.extend(t.eval.per_run.iter().map(|v| format!("{v}")));
        row_digest::sealed(&self.seal, &cells.join(","))
    }

    /// The whole file: the header, then `trials` in order (restart, then evaluation).
    pub fn text(&self, space: &GainSpace, trials: &[&Trial]) -> String {
        let mut sorted: Vec<&&Trial> = trials.iter().collect();
        sorted.sort_by_key(|t| (t.restart, t.index));
        let mut out = self.header();
        out.push('\n');
        for t in sorted {
            out.push_str(&self.line(space, t));
            out.push('\n');
        }
        out
    }

    /// Reads `path` back (none if it does not exist), with the length in bytes of its whole
    /// lines. A header other than this table's is refused, naming both; a last line cut short
    /// (a crash while it was written) is not a row, and the length leaves it out; a row whose
    /// digest does not match its cells (edited, or another tuning's), a number that is not
    /// finite, a cost that is negative or not the mean of its runs' costs, a count above the
    /// runs and a second row of the same evaluation are refused with their line.
    pub fn read(&self, path: &Path) -> anyhow::Result<(Vec<StoredTrial>, u64)> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((Vec::new(), 0)),
            Err(e) => return Err(anyhow!("cannot read {}: {e}", path.display())),
        };
        if text.is_empty() {
            return Ok((Vec::new(), 0));
        }
        let mut lines = text.split_inclusive('\n');
        let first = lines.next().unwrap_or("");
        if !first.ends_with('\n') {
            return Ok((Vec::new(), 0)); // a header cut short: nothing was evaluated yet
        }
        let header = first.trim_end();
        if header.split(',').next_back() != Some(DIGEST_COLUMN)
            && header.starts_with("restart,eval,generation,cost,")
        {
            return Err(anyhow!(
                "{}: rows without a {DIGEST_COLUMN} column, written by an earlier uam version: they cannot be checked; start the tuning afresh with another --out",
                path.display()
            ));
        }
        if header != self.header() {
            return Err(anyhow!(
                "{}: its columns are `{header}`, this tuning's are `{}`: a tuning of other gains or training runs; use another --out",
                path.display(),
                self.header()
            ));
        }
        let width = self.columns.len();
        let mut out = Vec::new();
        let mut whole_len = first.len() as u64;
        for (i, raw) in lines.enumerate() {
            let line_no = i + 2;
            if !raw.ends_with('\n') {
                break; // the last line, cut short: not a row
            }
            whole_len += raw.len() as u64;
            let bad = |why: String| anyhow!("{}:{line_no}: {why}", path.display());
            let all: Vec<&str> = raw.trim_end().split(',').collect();
            if all.len() != width {
                return Err(bad(format!("{} cells, expected {width}", all.len())));
            }
            let sealed = row_digest::open(&self.seal, raw.trim_end()).map_err(|why| {
                bad(format!(
                    "{why}; it cannot be trusted: remove the line, or start afresh with another --out"
                ))
            })?;
            let cells: Vec<&str> = sealed.split(',').collect();
            let whole = |k: usize| -> anyhow::Result<usize> {
                cells[k].parse().map_err(|_| {
                    bad(format!(
                        "`{}` = `{}` is not a whole number",
                        self.columns[k], cells[k]
                    ))
                })
            };
            let number = |k: usize| -> anyhow::Result<f64> {
                cells[k]
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite())
                    .ok_or_else(|| {
                        bad(format!(
                            "`{}` = `{}` is not a finite number",
                            self.columns[k], cells[k]
                        ))
                    })
            };
            let g0 = TRIAL_FIXED.len();
            let r0 = g0 + self.gains;
            let t = StoredTrial {
                restart: whole(0)?,
                index: whole(1)?,
                generation: whole(2)?,
                gains: (g0..r0).map(number).collect::<anyhow::Result<_>>()?,
                eval: Evaluation {
                    cost: number(3)?,
                    tracking: number(4)?,
                    saturated: number(5)?,
                    diverged: whole(6)?,
                    dropped: whole(7)?,
                    per_run: (r0..r0 + self.runs)
                        .map(number)
                        .collect::<anyhow::Result<_>>()?,
                },
                line: line_no,
            };
            // What an evaluation is: costs of at least 0, their mean (summed in the same
            // order, so to the bit), counts of the runs.
            let e = &t.eval;
            let mean = e.per_run.iter().sum::<f64>() / e.per_run.len().max(1) as f64;
            if e.cost < 0.0 || e.per_run.iter().any(|c| *c < 0.0) || e.tracking < 0.0 {
                return Err(bad("a negative cost: not written by a tuning".into()));
            }
            if e.cost.to_bits() != mean.to_bits() {
                return Err(bad(format!(
                    "cost {} is not the mean {mean} of its runs' costs",
                    e.cost
                )));
            }
            if e.diverged > self.runs || e.dropped > self.runs {
                return Err(bad(format!(
                    "more diverged or dropped runs than the {} training runs",
                    self.runs
                )));
            }
            if let Some(o) = out
                .iter()
                .find(|o: &&StoredTrial| (o.restart, o.index) == (t.restart, t.index))
            {
                return Err(bad(format!(
                    "restart {} evaluation {} again (line {} has it)",
                    t.restart, t.index, o.line
                )));
            }
            out.push(t);
        }
        Ok((out, whole_len))
    }
}

/// What was read back from a folder: the cache of evaluations and which trials have a row.
#[derive(Debug, Default)]
pub struct Resumed {
    /// Every evaluation, by its gains.
    pub cache: EvalCache,
    /// `(restart, eval)` of every row, with its gains' key and its line.
    pub rows: HashMap<(usize, usize), (Vec<u64>, usize)>,
}

impl Resumed {
    /// From the rows of `tune.csv`.
    pub fn new(stored: Vec<StoredTrial>) -> Self {
        let r = Self::default();
        let mut rows = HashMap::new();
        for s in stored {
            let key = gains_key(&s.gains);
            rows.insert((s.restart, s.index), (key.clone(), s.line));
            r.cache.insert(key, s.eval);
        }
        Self { rows, ..r }
    }

    /// Whether the search's trial `t` (gains `values`) has its row already; an error naming
    /// the line when the row there holds other gains (a row the plan does not contain).
    pub fn has(&self, t: &Trial, values: &[f64], path: &Path) -> anyhow::Result<bool> {
        match self.rows.get(&(t.restart, t.index)) {
            None => Ok(false),
            Some((key, _)) if *key == gains_key(values) => Ok(true),
            Some((_, line)) => Err(anyhow!(
                "{}:{line}: restart {} evaluation {} holds gains the search does not ask for there: a row of another tuning; start afresh with another --out",
                path.display(),
                t.restart,
                t.index
            )),
        }
    }
}

/// Everything that decides a tuning's evaluations and its search: two commands with equal
/// specs (but for a larger budget) are the same tuning, so the second resumes the first
/// (`tune.json`'s `spec`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneSpec {
    /// `sha256:` and the hex SHA-256 of the scene file's bytes.
    pub scene_hash: String,
    /// Whose gains.
    pub controller: ControllerKind,
    /// The engine of the search.
    pub engine: EngineKind,
    /// `--duration` (s), if given.
    pub duration: Option<f64>,
    /// `--robot`, if given.
    pub robot: Option<PathBuf>,
    /// The training seeds.
    pub seeds: SeedRange,
    /// The conditions (`--vary`): every combination of the values, each with every seed.
    pub vary: Vec<Vary>,
    /// The objective.
    pub objective: Objective,
    /// The search's settings.
    pub search: SearchOptions,
}

impl TuneSpec {
    /// The seal of this tuning's rows of `tune.csv` ([`crate::row_digest::seal`] of the spec
    /// without its budget, which a resumed tuning may raise).
    pub fn seal(&self) -> String {
        let mut s = self.clone();
        s.search.budget = 0;
        row_digest::seal(&s)
    }

    /// The first field in which `other` differs, with both values as text.
    pub fn difference(&self, other: &TuneSpec) -> Option<(String, String, String)> {
        crate::sweep::first_difference(self, other)
    }
}

/// The format tag of `tune.json`: 3 since each row of `tune.csv` carries a digest; a folder of
/// an earlier format is refused (start it afresh).
pub const TUNE_FORMAT: &str = "uam-tune/3";

/// The head of `tune.json`, read back to resume.
#[derive(Debug, Clone, Deserialize)]
struct TuneHead {
    format: String,
    spec: TuneSpec,
}

/// Checks that `dir` holds nothing of a tuning, or the tuning `spec` (its budget may be larger:
/// the search then goes on where the old budget stopped it); returns whether it holds one (so
/// the command resumes it). A folder of another tuning is refused naming the first field that
/// differs, a lower budget is refused, and rows without a `tune.json` of this format are
/// refused.
pub fn check_folder(dir: &Path, spec: &TuneSpec) -> anyhow::Result<bool> {
    let json = dir.join("tune.json");
    let csv = dir.join("tune.csv");
    let text = match std::fs::read_to_string(&json) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if csv.exists() {
                return Err(anyhow!(
                    "{} exists but {} does not: not a tuning folder of this uam version; use another --out",
                    csv.display(),
                    json.display()
                ));
            }
            return Ok(false);
        }
        Err(e) => return Err(anyhow!("cannot read {}: {e}", json.display())),
    };
    let head: TuneHead = serde_json::from_str(&text).map_err(|e| {
        anyhow!(
            "{}: not a tuning of this uam version ({e}); use another --out",
            json.display()
        )
    })?;
    if head.format != TUNE_FORMAT {
        return Err(anyhow!(
            "{}: format `{}`, expected `{TUNE_FORMAT}` (a tuning of an earlier uam version, whose rows carry no digest, cannot be resumed); start afresh with another --out",
            json.display(),
            head.format
        ));
    }
    // A larger budget continues the tuning (its search replays the same evaluations first);
    // every other field must be the same.
    let mut same_budget = spec.clone();
    same_budget.search.budget = head.spec.search.budget;
    if let Some((field, was, now)) = head.spec.difference(&same_budget) {
        return Err(anyhow!(
            "{} holds a different tuning ({field} differs: {was} there, {now} now); use another --out or the same options",
            dir.display()
        ));
    }
    if spec.search.budget < head.spec.search.budget {
        return Err(anyhow!(
            "{} holds a tuning with --budget {}: a resumed tuning may raise its budget, not lower it ({} now)",
            dir.display(),
            head.spec.search.budget,
            spec.search.budget
        ));
    }
    Ok(true)
}

/// A file of whole lines appended to (`tune.csv`): a line that cannot be written whole (a full
/// disk) is cut off again, so the file never ends mid-row, and nothing is appended after it (the
/// rows kept are those before the failure).
#[derive(Debug)]
pub struct LineFile {
    path: PathBuf,
    /// The file, the length of its whole lines, and whether an append failed.
    file: Mutex<(std::fs::File, u64, bool)>,
    rows: std::sync::atomic::AtomicUsize,
}

impl LineFile {
    /// Opens `path` for appending, keeping its first `whole_len` bytes (its whole lines); an
    /// empty file is begun with `header`.
    pub fn open(path: &Path, whole_len: u64, header: &str) -> anyhow::Result<Self> {
        // Never through a link, never into a FIFO (`uam_run::nofollow`).
        let file = uam_run::nofollow::open_append(path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        file.set_len(whole_len)
            .with_context(|| format!("cannot write {}", path.display()))?;
        let f = Self {
            path: path.to_path_buf(),
            file: Mutex::new((file, whole_len, false)),
            rows: Default::default(),
        };
        if whole_len == 0 {
            f.append(header)?;
            f.rows.store(0, std::sync::atomic::Ordering::Relaxed);
        }
        Ok(f)
    }

    /// Appends `line` and a newline in one write, or, failing, cuts the file back to its whole
    /// lines and returns the error (naming the file and the rows appended before).
    pub fn append(&self, line: &str) -> anyhow::Result<()> {
        use std::io::Write;
        let mut g = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let (f, len, failed) = &mut *g;
        if *failed {
            return Err(anyhow!(
                "{}: not appended after an earlier failure",
                self.path.display()
            ));
        }
        let bytes = format!("{line}\n");
        match f.write_all(bytes.as_bytes()) {
            Ok(()) => {
                *len += bytes.len() as u64;
                self.rows.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                Ok(())
            }
            Err(e) => {
                *failed = true;
                let _ = f.set_len(*len);
                Err(anyhow!(
                    "cannot write {} after {} rows appended by this command: {e}",
                    self.path.display(),
                    self.rows.load(std::sync::atomic::Ordering::Relaxed)
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> GainSpace {
        GainSpace {
            kind: ControllerKind::DobPd,
            full: (0..16).map(|i| 0.1 + 1.7 * i as f64).collect(),
            coordinates: (0..8).collect(),
        }
    }

    fn trial(restart: usize, index: usize, x: Vec<f64>) -> Trial {
        let per_run = vec![1.0 / 3.0, 2.0f64.sqrt()];
        Trial {
            restart,
            index,
            generation: index / 4,
            x,
            eval: Evaluation {
                cost: per_run.iter().sum::<f64>() / 2.0,
                tracking: 0.1 + 0.2,
                saturated: 1e-7,
                diverged: 1,
                dropped: 0,
                per_run,
            },
        }
    }

    /// `dob-task` tunes only the gains it reads (not theta1's and theta2's, which its
    /// task-space law replaces) and its gains file keeps those at the scene's values; the
    /// paper's two kinds tune every coordinate's gains, as before.
    #[test]
    fn each_kind_tunes_exactly_the_gains_it_reads() {
        let c = ControllerConfig::new(ControllerKind::DobTask);
        let pd = c.pd_gains();
        let task = GainSpace::new(ControllerKind::DobTask, &c);
        assert_eq!(task.dim(), 12);
        let names = task.names();
        assert!(
            names
                .iter()
                .all(|n| !n.contains("theta1") && !n.contains("theta2"))
        );
        assert_eq!((names[0].as_str(), names[11].as_str()), ("kp.x", "kd.phi"));
        let x: Vec<f64> = (0..12).map(|i| 0.1 * (i as f64 + 1.0)).collect();
        let g = task.gains(&x).pd.unwrap();
        for (k, c) in [0, 1, 2, 3, 4, 5].into_iter().enumerate() {
            assert!((g.kp[c] - pd.kp[c] * x[k].exp()).abs() < 1e-12);
            assert!((g.kd[c] - pd.kd[c] * x[6 + k].exp()).abs() < 1e-12);
        }
        assert_eq!(
            (g.kp[6], g.kp[7], g.kd[6], g.kd[7]),
            (pd.kp[6], pd.kp[7], pd.kd[6], pd.kd[7])
        );
        let flc = GainSpace::new(ControllerKind::DobFlc, &c);
        assert_eq!(flc.dim(), 24);
        assert_eq!(
            flc.base(),
            [c.fuzzy.k_e, c.fuzzy.k_de, c.fuzzy.k_u].concat()
        );
        let pd_space = GainSpace::new(ControllerKind::DobPd, &c);
        assert_eq!(pd_space.base(), [pd.kp, pd.kd].concat());
        assert_eq!(pd_space.names()[15], "kd.theta2");
    }

    #[test]
    fn a_row_of_tune_csv_reads_back_to_the_same_bits_and_a_line_cut_short_is_dropped() {
        let s = space();
        let table = TrialTable::new(&s, &["s1000".into(), "s1001".into()], "seal");
        let a = trial(0, 0, vec![0.0; 16]);
        let b = trial(1, 5, (0..16).map(|i| (i as f64 * 0.37).sin()).collect());
        let text = table.text(&s, &[&b, &a]);
        assert!(text.starts_with("restart,eval,generation,cost,"));
        let path = std::env::temp_dir().join(format!("uam-tune-rows-{}.csv", std::process::id()));
        let whole = text.len() as u64;
        // A crash in the middle of a third row.
        std::fs::write(&path, format!("{text}1,6,1,0.5,0.")).unwrap();
        let (rows, len) = table.read(&path).unwrap();
        assert_eq!(len, whole, "the cut line is left out");
        assert_eq!(rows.len(), 2);
        for (row, t) in rows.iter().zip([&a, &b]) {
            assert_eq!(
                (row.restart, row.index, row.generation),
                (t.restart, t.index, t.generation)
            );
            assert_eq!(row.eval, t.eval);
            assert_eq!(gains_key(&row.gains), gains_key(&s.values(&t.x)));
        }
        let other = TrialTable::new(&s, &["s1000-v0".into(), "s1000-v1".into()], "seal");
        assert!(
            other
                .read(&path)
                .unwrap_err()
                .to_string()
                .contains("use another --out")
        );
        std::fs::remove_file(&path).unwrap();
    }

    /// Each row is sealed: an edited cost, a cost of another tuning's row, a non-finite or
    /// negative number, a cost that is not its runs' mean and a second row of one evaluation
    /// are refused with their line, even when the row is sealed as if a tuning had written it.
    #[test]
    fn a_row_of_tune_csv_that_a_tuning_did_not_write_is_refused_with_its_line() {
        let s = space();
        let runs = ["s1000".to_string(), "s1001".to_string()];
        let table = TrialTable::new(&s, &runs, "seal");
        let a = trial(0, 0, vec![0.0; 16]);
        let text = table.text(&s, &[&a]);
        let path = std::env::temp_dir().join(format!("uam-tune-sealed-{}.csv", std::process::id()));
        let header = text.lines().next().unwrap();
        let line = text.lines().nth(1).unwrap();
        let cells: Vec<&str> = line.rsplit_once(',').unwrap().0.split(',').collect();
        let refused = |body: String| -> String {
            std::fs::write(&path, format!("{header}\n{body}\n")).unwrap();
            format!("{:#}", table.read(&path).unwrap_err())
        };
        let with_cost = |cost: &str| {
            let mut c = cells.clone();
            c[3] = cost;
            c.join(",")
        };
        // Edited, unsealed: the digest no longer matches.
        let edited = format!(
            "{},{}",
            with_cost("-1000"),
            line.rsplit_once(',').unwrap().1
        );
        assert!(refused(edited).contains(":2: its digest"));
        // Another tuning's seal.
        let other = TrialTable::new(&s, &runs, "other");
        assert!(
            refused(other.text(&s, &[&a]).lines().nth(1).unwrap().to_string())
                .contains("does not match")
        );
        // Sealed as if written, still not an evaluation.
        for (cost, why) in [
            ("NaN", "not a finite number"),
            ("inf", "not a finite number"),
            ("-1000", "negative cost"),
            ("0.5", "is not the mean"),
        ] {
            let e = refused(row_digest::sealed("seal", &with_cost(cost)));
            assert!(e.contains(":2: ") && e.contains(why), "{cost}: {e}");
        }
        let e = refused(format!("{line}\n{line}"));
        assert!(
            e.contains(":3: restart 0 evaluation 0 again (line 2"),
            "{e}"
        );
        // The previous format's table, without a digest column.
        let plain = header.rsplit_once(',').unwrap().0;
        std::fs::write(&path, format!("{plain}\n{}\n", cells.join(","))).unwrap();
        let e = format!("{:#}", table.read(&path).unwrap_err());
        assert!(e.contains("earlier uam version"), "{e}");
        std::fs::remove_file(&path).unwrap();
    }
}
