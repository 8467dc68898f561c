//! `tune.json`, typed: what a tuning ran (its spec, command, scene, controller, engine, seeds
//! and conditions), whether it is complete, and, once the search has run, its result
//! ([`TuneResult`]: the gains, every restart, the agreement of the restarts, the reports on
//! held-out seeds and on Rapier). [`TuneReport::to_json`] writes it with its keys sorted at
//! every level, as the file has always had them.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Serialize;

use crate::sweep::SeedRange;
use crate::tune::{Evaluation, Objective, TuneSpec};
use crate::tune_search::{SearchOptions, Side, StopReason};

/// One condition of a tuning: its name (`v0`, ...; empty without `--vary`) and values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneCondition {
    /// `v<i>`, zero-padded, or empty without `--vary`.
    pub condition: String,
    /// The varied keys' values.
    pub values: BTreeMap<String, f64>,
}

/// `tune.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneReport {
    /// The format tag (`uam-tune/...`).
    pub format: String,
    /// What identifies the tuning (a folder of another is refused).
    pub spec: TuneSpec,
    /// The command line (or call).
    pub command: Vec<String>,
    /// The scene file as given.
    pub scene_file: PathBuf,
    /// The tuned controller's name.
    pub controller: String,
    /// The search's engine.
    pub engine: String,
    /// The training seeds.
    pub training_seeds: SeedRange,
    /// The conditions (one, unnamed, without `--vary`).
    pub conditions: Vec<TuneCondition>,
    /// Whether the search and its reports finished.
    pub complete: bool,
    /// The reports' state: `not run`, `interrupted` or `done`.
    pub report: String,
    /// The result, once the search has run.
    #[serde(flatten)]
    pub result: Option<TuneResult>,
}

impl TuneReport {
    /// The file's text: pretty JSON, keys sorted at every level.
    pub fn to_json(&self) -> anyhow::Result<String> {
        // Through a `serde_json::Value`, whose maps are sorted: the order of the file before
        // it was typed.
        Ok(serde_json::to_string_pretty(&serde_json::to_value(self)?)?)
    }
}

/// A tuning's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneResult {
    /// The cost of one run.
    pub objective: Objective,
    /// The search's settings.
    pub search: SearchOptions,
    /// Wall time of the search (s).
    pub search_wall_s: f64,
    /// The tuned gains' names.
    pub parameters: Vec<String>,
    /// The untuned gains.
    pub base_gains: Vec<f64>,
    /// The chosen gains.
    pub tuned_gains: Vec<f64>,
    /// The restart of the chosen gains.
    pub chosen_restart: usize,
    /// Evaluations of the search, every restart's.
    pub evaluations: usize,
    /// The chosen gains' evaluation (within their restart).
    pub best_evaluation: usize,
    /// Whether the tuning converged (`None` when interrupted).
    pub converged: Option<bool>,
    /// The comparison of the restarts (`None` when interrupted).
    pub agreement: Option<AgreementReport>,
    /// Every restart.
    pub restarts: Vec<RestartReport>,
    /// On the training runs: the untuned gains and the chosen ones.
    pub train: TrainResult,
    /// On the held-out seeds (`None` when not run).
    pub holdout: Option<SeedsResult>,
    /// On Rapier (`None` when not run).
    pub rapier: Option<SeedsResult>,
}

/// The untuned and the chosen gains on the training runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainResult {
    /// The untuned gains (`None` if their evaluation did not run).
    pub default: Option<Evaluation>,
    /// The chosen gains.
    pub tuned: Evaluation,
}

/// The untuned and the chosen gains on a report's seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedsResult {
    /// The seeds.
    pub seeds: SeedRange,
    /// Both evaluations.
    pub result: DefaultTuned,
}

/// An evaluation of the untuned and of the chosen gains.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DefaultTuned {
    /// The untuned gains.
    pub default: Evaluation,
    /// The chosen gains.
    pub tuned: Evaluation,
}

/// The comparison of the restarts on the held-out runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgreementReport {
    /// Each restart's best gains' held-out cost (empty without the held-out report).
    pub holdout_costs: Vec<f64>,
    /// Each restart's best training cost.
    pub train_costs: Vec<f64>,
    /// (max - min) / min of the held-out costs.
    pub spread_holdout: Option<f64>,
    /// (max - min) / min of the training costs.
    pub spread_train: f64,
    /// The spread within which the restarts agree (0.02 is 2 %).
    pub tolerance: f64,
    /// Whether the tuning converged.
    pub converged: bool,
    /// Why (or why not), in words.
    pub why: String,
    /// The restart chosen (the lowest held-out cost).
    pub chosen_restart: usize,
}

/// One restart of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RestartReport {
    /// Its number, from 0.
    pub restart: usize,
    /// Its swarm's seed.
    pub seed: u64,
    /// Why it stopped.
    pub stop: StopReason,
    /// The generation at which it stopped.
    pub stop_generation: usize,
    /// Generations evaluated whole.
    pub generations: usize,
    /// Its evaluations.
    pub evaluations: usize,
    /// Its best evaluation's index.
    pub best_evaluation: Option<usize>,
    /// Its best gains on the training runs.
    pub train: Option<Evaluation>,
    /// Its best gains on the held-out runs.
    pub holdout: Option<Evaluation>,
    /// The best cost after each whole generation.
    pub best_by_generation: Vec<f64>,
    /// The bounds widened, in order.
    pub widened: Vec<WideningReport>,
    /// The bounds on which its best point sits at its end.
    pub binding: Vec<BindingReport>,
    /// Its best gains.
    pub tuned_gains: Option<Vec<f64>>,
}

/// A bound widened during a restart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WideningReport {
    /// The gain's name.
    pub parameter: String,
    /// Which side.
    pub side: Side,
    /// After which generation.
    pub generation: usize,
    /// The factor before.
    pub from: f64,
    /// The factor after.
    pub to: f64,
}

/// A bound on which a restart's best point sits at its end.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BindingReport {
    /// The gain's name.
    pub parameter: String,
    /// Which side.
    pub side: Side,
    /// The bound's factor.
    pub factor: f64,
    /// Whether it is the hard limit.
    pub at_hard_limit: bool,
}
