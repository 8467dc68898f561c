//! `uam tune`: the gains of one controller tuned on training seeds by particle swarm
//! optimisation (argmin's `ParticleSwarm`, seeded), the same objective and budget for either
//! controller, so that a comparison of tuned controllers is fair.
//!
//! - **Parameters**: the logarithms of multipliers on the scene's gains — DOb-FLC: `k_e`,
//!   `k_de`, `k_u` of each of the eight coordinates (24); DOb-PD: `kp`, `kd` (16), starting
//!   from the PD matched to the FLC at the origin unless the scene sets `[controller.pd]`.
//!   Each multiplier lies in `[1/4, 4]`; the untuned gains (all multipliers 1) are one of the
//!   first generation's particles, so the result is never worse than them on the training
//!   seeds.
//! - **Objective** ([`Objective`]): per run, a weighted sum of the six task-space RMS errors
//!   plus penalties for saturation, divergence and a dropped payload; averaged over the
//!   training seeds.
//! - **Budget**: evaluations (one evaluation runs every training seed); the swarm evaluates a
//!   generation at a time, in parallel, and `tune.csv` gets its rows in evaluation order.

use std::sync::Mutex;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use uam_control::config::{FuzzyGains, PdGains};
use uam_control::{ControllerConfig, ControllerKind};
use uam_model::record::COORDINATES;
use uam_model::rng::Rng;
use uam_sim::run_types::StopKind;

use crate::batch::{StopCheck, run_quiet};
use crate::gains::Gains;
use crate::simulate::Prepared;
use crate::summary::RunSummary;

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

/// The gains being tuned, as log-multipliers on base gains.
#[derive(Debug, Clone, PartialEq)]
pub struct GainSpace {
    /// Whose gains.
    pub kind: ControllerKind,
    /// The base gains, flat (FLC: k_e, k_de, k_u; PD: kp, kd; 8 each).
    pub base: Vec<f64>,
    /// The largest |log-multiplier| (ln 4).
    pub bound: f64,
}

/// The largest factor a gain is multiplied or divided by.
pub const MAX_FACTOR: f64 = 4.0;

impl GainSpace {
    /// The space around `c`'s gains for `kind`.
    pub fn new(kind: ControllerKind, c: &ControllerConfig) -> Self {
        let base = match kind {
            ControllerKind::DobFlc => [c.fuzzy.k_e, c.fuzzy.k_de, c.fuzzy.k_u].concat(),
            ControllerKind::DobPd => {
                let pd = c.pd_gains();
                [pd.kp, pd.kd].concat()
            }
        };
        Self {
            kind,
            base,
            bound: MAX_FACTOR.ln(),
        }
    }

    /// Parameters.
    pub fn dim(&self) -> usize {
        self.base.len()
    }

    /// The parameters' names (`k_e.x`, ..., `kd.theta2`).
    pub fn names(&self) -> Vec<String> {
        let groups: &[&str] = match self.kind {
            ControllerKind::DobFlc => &["k_e", "k_de", "k_u"],
            ControllerKind::DobPd => &["kp", "kd"],
        };
        groups
            .iter()
            .flat_map(|g| COORDINATES.iter().map(move |c| format!("{g}.{c}")))
            .collect()
    }

    /// The flat gains at `x`.
    pub fn values(&self, x: &[f64]) -> Vec<f64> {
        self.base.iter().zip(x).map(|(b, v)| b * v.exp()).collect()
    }

    /// The gains at `x`, as a gains file's table.
    pub fn gains(&self, x: &[f64]) -> Gains {
        let v = self.values(x);
        let eight = |k: usize| -> [f64; 8] { std::array::from_fn(|i| v[8 * k + i]) };
        match self.kind {
            ControllerKind::DobFlc => Gains {
                fuzzy: Some(FuzzyGains {
                    k_e: eight(0),
                    k_de: eight(1),
                    k_u: eight(2),
                }),
                pd: None,
            },
            ControllerKind::DobPd => Gains {
                fuzzy: None,
                pd: Some(PdGains {
                    kp: eight(0),
                    kd: eight(1),
                }),
            },
        }
    }
}

/// The gains' mean cost over a set of seeds.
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
    /// Cost per seed, in seed order.
    pub per_seed: Vec<f64>,
}

/// Why an evaluation did not finish.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalStop {
    /// A signal arrived.
    Interrupted(String),
    /// A run could not be built (bad input).
    Failed(String),
}

/// Runs `gains` on every scene of `set` (one per seed; in parallel on the current pool).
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
        per_seed: costs.iter().map(|c| c.cost).collect(),
    })
}

/// One evaluation of the search (a row of `tune.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Its number, from 0 (0 is the untuned gains).
    pub index: usize,
    /// The swarm's generation (0: the first).
    pub generation: usize,
    /// The log-multipliers.
    pub x: Vec<f64>,
    /// The result.
    pub eval: Evaluation,
}

/// Receives every trial in order, as it is evaluated (to stream `tune.csv`).
pub type TrialSink<'a> = &'a (dyn Fn(&Trial) -> anyhow::Result<()> + Sync);

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SearchOptions {
    /// Evaluations in all (the first generation included).
    pub budget: usize,
    /// Particles of the swarm (evaluations per generation).
    pub particles: usize,
    /// Seed of the swarm's generator.
    pub seed: u64,
}

struct Search<'a> {
    space: &'a GainSpace,
    set: &'a [Prepared],
    objective: &'a Objective,
    stop: StopCheck<'a>,
    sink: TrialSink<'a>,
    trials: &'a Mutex<Vec<Trial>>,
    failure: &'a Mutex<Option<EvalStop>>,
}

impl Search<'_> {
    fn batch(&self, xs: Vec<Vec<f64>>) -> Result<Vec<f64>, ArgminError> {
        let evals: Vec<Result<Evaluation, EvalStop>> = xs
            .par_iter()
            .with_max_len(1)
            .map(|x| evaluate(&self.space.gains(x), self.set, self.objective, self.stop))
            .collect();
        let mut trials = self.trials.lock().unwrap_or_else(|e| e.into_inner());
        let generation = trials.len().div_ceil(xs.len().max(1));
        let mut costs = Vec::with_capacity(xs.len());
        for (x, e) in xs.into_iter().zip(evals) {
            match e {
                Ok(eval) => {
                    let t = Trial {
                        index: trials.len(),
                        generation,
                        x,
                        eval,
                    };
                    if let Err(err) = (self.sink)(&t) {
                        *self.failure.lock().unwrap_or_else(|e| e.into_inner()) =
                            Some(EvalStop::Failed(format!("{err:#}")));
                        return Err(ArgminError::msg("tune.csv"));
                    }
                    costs.push(t.eval.cost);
                    trials.push(t);
                }
                Err(stop) => {
                    *self.failure.lock().unwrap_or_else(|e| e.into_inner()) = Some(stop);
                    return Err(ArgminError::msg("stopped"));
                }
            }
        }
        Ok(costs)
    }
}

impl CostFunction for Search<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.batch(vec![x.clone()])?[0])
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + argmin::core::SyncAlias,
        f64: argmin::core::SendAlias,
        Self: argmin::core::SyncAlias,
    {
        self.batch(params.iter().map(|p| p.borrow().clone()).collect())
    }
}

/// The search's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// The best trial's index.
    pub best: usize,
    /// Why it stopped early, if it did.
    pub stopped: Option<EvalStop>,
}

/// Searches `space` on the training `set` (on the current rayon pool).
pub fn search(
    space: &GainSpace,
    set: &[Prepared],
    objective: &Objective,
    o: &SearchOptions,
    stop: StopCheck<'_>,
    sink: TrialSink<'_>,
) -> Tuned {
    let trials = Mutex::new(Vec::new());
    let failure = Mutex::new(None);
    let problem = Search {
        space,
        set,
        objective,
        stop,
        sink,
        trials: &trials,
        failure: &failure,
    };
    let d = space.dim();
    let p = o.particles.max(2);
    // The first generation: the untuned gains, then particles spread over multipliers within
    // a factor e^0.5 = 1.65 (velocities within 0.25), drawn from the project's generator.
    let mut rng = Rng::new(o.seed);
    let mut first = vec![vec![0.0; d]];
    for _ in 1..p {
        first.push((0..d).map(|_| rng.uniform_in(-0.5, 0.5)).collect());
    }
    let velocities: Vec<Vec<f64>> = (0..p)
        .map(|_| (0..d).map(|_| rng.uniform_in(-0.25, 0.25)).collect())
        .collect();
    let mut stopped = None;
    match problem.batch(first.clone()) {
        Ok(costs) => {
            let population: Vec<Particle<Vec<f64>, f64>> = first
                .into_iter()
                .zip(costs)
                .zip(velocities)
                .map(|((x, c), v)| Particle::new(x, c, v))
                .collect();
            let iters = (o.budget.saturating_sub(p) / p) as u64;
            if iters > 0 {
                let solver = ParticleSwarm::new((vec![-space.bound; d], vec![space.bound; d]), p)
                    .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(o.seed));
                let result = Executor::new(problem, solver)
                    .configure(|s| s.population(population).max_iters(iters))
                    .run();
                if let Err(e) = result {
                    stopped = Some(EvalStop::Failed(e.to_string()));
                }
            }
        }
        Err(e) => stopped = Some(EvalStop::Failed(e.to_string())),
    }
    if let Some(f) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        stopped = Some(f);
    }
    let trials = trials.into_inner().unwrap_or_else(|e| e.into_inner());
    let best = trials
        .iter()
        .min_by(|a, b| a.eval.cost.total_cmp(&b.eval.cost))
        .map_or(0, |t| t.index);
    Tuned {
        trials,
        best,
        stopped,
    }
}

/// `tune.csv`'s header: the trial, its cost and parts, then each gain's value.
pub fn trial_columns(space: &GainSpace) -> Vec<String> {
    let mut c: Vec<String> = [
        "eval",
        "generation",
        "cost",
        "tracking",
        "saturated",
        "diverged",
        "dropped",
    ]
    .map(String::from)
    .to_vec();
    c.extend(space.names());
    c
}

/// A trial's `tune.csv` line (no newline).
pub fn trial_line(space: &GainSpace, t: &Trial) -> String {
    let mut cells = vec![
        t.index.to_string(),
        t.generation.to_string(),
        format!("{}", t.eval.cost),
        format!("{}", t.eval.tracking),
        format!("{}", t.eval.saturated),
        t.eval.diverged.to_string(),
        t.eval.dropped.to_string(),
    ];
    cells.extend(space.values(&t.x).iter().map(|v| format!("{v}")));
    cells.join(",")
}
