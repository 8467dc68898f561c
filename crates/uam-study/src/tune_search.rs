//! The search of `uam tune`: argmin's particle swarm (`ParticleSwarm`, SPSO-2011 weights,
//! seeded), run until a stopping rule says it has converged, with bounds that widen when the
//! best point sits on one, from several swarm seeds (restarts).
//!
//! - **First generation**: the untuned gains (every log-multiplier 0), then particles within a
//!   factor e^0.5 = 1.65 (velocities within 0.25), drawn from the project's generator; so no
//!   restart ends above the untuned cost on its training runs.
//! - **Stopping rule**: after each generation, the best cost so far `b_g`; the restart has
//!   converged at generation `g` when `b_{g-K} - b_g <= tol x |b_{g-K}|` (no relative
//!   improvement above `tol` over the last `K = patience` generations, counted from the last
//!   widening). `budget` evaluations (the first generation included) cap it.
//! - **Bounds**: each multiplier starts in `[1/initial_factor, initial_factor]`. When the best
//!   point so far sits on a bound after a generation (the swarm clamps to the bounds, so it
//!   sits exactly there), that side is widened by a factor 2 (ln 2 on the log scale), up to
//!   `max_factor`, and the swarm goes on from its last generation, with the best point so far
//!   in place of its worst particle (argmin keeps a particle's velocity and memory private, so
//!   the new segment starts them afresh). What still binds at `max_factor` is reported.
//! - **Restarts**: restart `r` runs the same search from swarm seed `seed + r`.
//!
//! Every evaluation goes through the caller's evaluator (which may answer from a cache) and is
//! handed to a sink as it ends, so a search interrupted mid-generation keeps every evaluation
//! that finished.

use std::sync::Mutex;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use uam_model::rng::Rng;

use crate::tune::{EvalStop, Evaluation, Trial};

/// The initial bound of a multiplier (a gain is multiplied or divided by at most this).
pub const INITIAL_FACTOR: f64 = 4.0;
/// The default hard limit of a widened bound.
pub const MAX_FACTOR: f64 = 64.0;

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchOptions {
    /// Evaluations per restart at most (the first generation included).
    pub budget: usize,
    /// Particles of the swarm (evaluations per generation).
    pub particles: usize,
    /// Seed of the first restart's swarm (restart `r` uses `seed + r`).
    pub seed: u64,
    /// Restarts (independent searches from different swarm seeds).
    pub restarts: usize,
    /// Relative improvement of the best cost below which generations count as no progress.
    pub tol: f64,
    /// Generations without progress after which a restart has converged.
    pub patience: usize,
    /// The initial bound of each multiplier.
    pub initial_factor: f64,
    /// The hard limit to which a bound that binds is widened.
    pub max_factor: f64,
}

impl SearchOptions {
    /// The generations a restart's budget allows (the first included).
    pub fn generations(&self) -> usize {
        self.budget / self.particles.max(2)
    }
}

/// Why a restart stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StopReason {
    /// The stopping rule fired.
    Converged,
    /// The budget was spent first.
    Budget,
    /// A signal arrived.
    Interrupted,
}

impl StopReason {
    /// The name in `tune.json`.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Converged => "converged",
            StopReason::Budget => "budget",
            StopReason::Interrupted => "interrupted",
        }
    }
}

/// A side of a multiplier's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The smallest multiplier, `1/factor`.
    Lower,
    /// The largest multiplier, `factor`.
    Upper,
}

/// A bound widened during a restart.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Widening {
    /// After which generation.
    pub generation: usize,
    /// The parameter's index.
    pub parameter: usize,
    /// Which side.
    pub side: Side,
    /// The factor before (the multiplier's bound is `factor` or `1/factor`).
    pub from: f64,
    /// The factor after.
    pub to: f64,
}

/// A bound on which a restart's best point sits at its end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Binding {
    /// The parameter's index.
    pub parameter: usize,
    /// Which side.
    pub side: Side,
    /// The bound's factor.
    pub factor: f64,
    /// Whether it is the hard limit (so it was not widened further).
    pub at_hard_limit: bool,
}

/// The log-multipliers' box.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Lower bounds (log; negative).
    pub lower: Vec<f64>,
    /// Upper bounds (log; positive).
    pub upper: Vec<f64>,
}

/// One restart's search.
#[derive(Debug, Clone, PartialEq)]
pub struct Restart {
    /// Its number, from 0.
    pub restart: usize,
    /// Its swarm's seed.
    pub seed: u64,
    /// Its trials, in evaluation order (a search interrupted mid-generation has gaps).
    pub trials: Vec<Trial>,
    /// Why it stopped.
    pub stop: StopReason,
    /// Generations evaluated whole.
    pub generations: usize,
    /// The best cost after each whole generation.
    pub best_by_generation: Vec<f64>,
    /// The bounds at its end.
    pub bounds: Bounds,
    /// The bounds widened, in order.
    pub widened: Vec<Widening>,
    /// The bounds on which its best point sits at its end.
    pub binding: Vec<Binding>,
}

impl Restart {
    /// Its best trial (the first of the lowest cost).
    pub fn best(&self) -> Option<&Trial> {
        self.trials
            .iter()
            .min_by(|a, b| a.eval.cost.total_cmp(&b.eval.cost))
    }

    /// The generation at which it stopped (the last whole one; 0 if none was whole).
    pub fn stop_generation(&self) -> usize {
        self.generations.saturating_sub(1)
    }
}

/// The search's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    /// Every restart begun, in order (the last one interrupted if a signal came).
    pub restarts: Vec<Restart>,
    /// The signal's description, if one stopped the search.
    pub interrupted: Option<String>,
    /// Why the search failed (bad input, an output that could not be written), if it did.
    pub failed: Option<String>,
}

impl Tuned {
    /// Every trial of every restart.
    pub fn trials(&self) -> Vec<&Trial> {
        self.restarts.iter().flat_map(|r| r.trials.iter()).collect()
    }
}

/// Evaluates one point (log-multipliers).
pub type Evaluator<'a> = &'a (dyn Fn(&[f64]) -> Result<Evaluation, EvalStop> + Sync);

/// Receives every trial as it is evaluated (to stream `tune.csv`).
pub type TrialSink<'a> = &'a (dyn Fn(&Trial) -> anyhow::Result<()> + Sync);

/// Why a segment of the swarm ended before its iterations.
#[derive(Debug, Clone, PartialEq)]
enum Halt {
    Converged,
    Widen,
    Stopped(EvalStop),
}

/// A restart's state while its swarm runs.
struct State {
    trials: Vec<Trial>,
    next_index: usize,
    generations: usize,
    best_by_generation: Vec<f64>,
    bounds: Bounds,
    widened: Vec<Widening>,
    /// The generation count from which the patience counts: 1 (the first generation's best
    /// is the first reference), then the count at the last widening.
    since: usize,
    halt: Option<Halt>,
}

impl State {
    fn best(&self) -> Option<&Trial> {
        self.trials
            .iter()
            .min_by(|a, b| a.eval.cost.total_cmp(&b.eval.cost))
    }

    /// After a whole generation: widens a bound the best point sits on, else checks the
    /// stopping rule.
    fn after_generation(&mut self, o: &SearchOptions) -> Option<Halt> {
        let (best_x, best_cost) = match self.best() {
            Some(t) => (t.x.clone(), t.eval.cost),
            None => return None,
        };
        self.best_by_generation.push(best_cost);
        let g = self.generations - 1;
        let hard = o.max_factor.ln();
        let step = std::f64::consts::LN_2;
        let mut widened = false;
        for (i, v) in best_x.iter().enumerate() {
            for side in [Side::Lower, Side::Upper] {
                let bound = match side {
                    Side::Lower => &mut self.bounds.lower[i],
                    Side::Upper => &mut self.bounds.upper[i],
                };
                let at = match side {
                    Side::Lower => *v <= *bound,
                    Side::Upper => *v >= *bound,
                };
                let from = bound.abs();
                if at && from < hard {
                    let to = (from + step).min(hard);
                    *bound = if side == Side::Lower { -to } else { to };
                    self.widened.push(Widening {
                        generation: g,
                        parameter: i,
                        side,
                        from: from.exp(),
                        to: to.exp(),
                    });
                    widened = true;
                }
            }
        }
        if widened {
            self.since = self.generations;
            return Some(Halt::Widen);
        }
        let k = o.patience;
        if self.generations >= self.since + k {
            let old = self.best_by_generation[self.generations - 1 - k];
            if old - best_cost <= o.tol * old.abs() {
                return Some(Halt::Converged);
            }
        }
        None
    }

    /// The last whole generation's points and costs, the best point so far in place of its
    /// worst if it is not among them: the population of the swarm's next segment.
    fn population(&self) -> Vec<(Vec<f64>, f64)> {
        let last = self.generations.saturating_sub(1);
        let mut next: Vec<(Vec<f64>, f64)> = self
            .trials
            .iter()
            .filter(|t| t.generation == last)
            .map(|t| (t.x.clone(), t.eval.cost))
            .collect();
        if let Some(best) = self.best()
            && !next.iter().any(|(x, _)| *x == best.x)
            && let Some(worst) = (0..next.len()).max_by(|a, b| next[*a].1.total_cmp(&next[*b].1))
        {
            next[worst] = (best.x.clone(), best.eval.cost);
        }
        next
    }

    fn binding(&self, o: &SearchOptions) -> Vec<Binding> {
        let Some(best) = self.best() else {
            return Vec::new();
        };
        let hard = o.max_factor.ln();
        let mut out = Vec::new();
        for (i, v) in best.x.iter().enumerate() {
            for (side, bound) in [
                (Side::Lower, self.bounds.lower[i]),
                (Side::Upper, self.bounds.upper[i]),
            ] {
                let at = match side {
                    Side::Lower => *v <= bound,
                    Side::Upper => *v >= bound,
                };
                if at {
                    out.push(Binding {
                        parameter: i,
                        side,
                        factor: bound.abs().exp(),
                        at_hard_limit: bound.abs() >= hard,
                    });
                }
            }
        }
        out
    }
}

#[derive(Clone, Copy)]
struct Problem<'a> {
    restart: usize,
    options: &'a SearchOptions,
    evaluate: Evaluator<'a>,
    sink: TrialSink<'a>,
    state: &'a Mutex<State>,
}

impl Problem<'_> {
    /// Evaluates one generation in parallel and records it; an error stops the swarm (the
    /// reason is in the state's `halt`).
    fn generation(&self, xs: Vec<Vec<f64>>) -> Result<Vec<f64>, ArgminError> {
        let evals: Vec<Result<Evaluation, EvalStop>> = xs
            .par_iter()
            .with_max_len(1)
            .map(|x| (self.evaluate)(x))
            .collect();
        let mut st = self.state.lock().unwrap_or_else(|e| e.into_inner());
        let generation = st.generations;
        let first = st.next_index;
        st.next_index += xs.len();
        let mut costs = Vec::with_capacity(xs.len());
        let mut stop: Option<EvalStop> = None;
        for (k, (x, e)) in xs.into_iter().zip(evals).enumerate() {
            match e {
                Ok(eval) => {
                    let t = Trial {
                        restart: self.restart,
                        index: first + k,
                        generation,
                        x,
                        eval,
                    };
                    if let Err(err) = (self.sink)(&t) {
                        stop = Some(EvalStop::Failed(format!("{err:#}")));
                    }
                    costs.push(t.eval.cost);
                    st.trials.push(t);
                }
                // A failure outranks an interruption.
                Err(s) => {
                    if !matches!(stop, Some(EvalStop::Failed(_))) {
                        stop = Some(s);
                    }
                }
            }
        }
        if let Some(s) = stop {
            st.halt = Some(Halt::Stopped(s));
            return Err(ArgminError::msg("stopped"));
        }
        st.generations += 1;
        if let Some(h) = st.after_generation(self.options) {
            st.halt = Some(h);
            return Err(ArgminError::msg("halt"));
        }
        Ok(costs)
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.generation(vec![x.clone()])?[0])
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + argmin::core::SyncAlias,
        f64: argmin::core::SendAlias,
        Self: argmin::core::SyncAlias,
    {
        self.generation(params.iter().map(|p| p.borrow().clone()).collect())
    }
}

/// Mixes a restart's seed with a segment's number (a widening starts a new segment).
fn segment_seed(seed: u64, segment: u64) -> u64 {
    if segment == 0 {
        seed
    } else {
        seed ^ segment.wrapping_mul(0x9E37_79B9_7F4A_7C15)
    }
}

/// One restart: the first generation, then the swarm in segments (one per widening) until it
/// converges, spends its budget or stops.
fn run_restart(
    dim: usize,
    restart: usize,
    o: &SearchOptions,
    evaluate: Evaluator<'_>,
    sink: TrialSink<'_>,
) -> (Restart, Option<EvalStop>) {
    let seed = o.seed.wrapping_add(restart as u64);
    let p = o.particles.max(2);
    let b = o.initial_factor.ln();
    let state = Mutex::new(State {
        trials: Vec::new(),
        next_index: 0,
        generations: 0,
        best_by_generation: Vec::new(),
        bounds: Bounds {
            lower: vec![-b; dim],
            upper: vec![b; dim],
        },
        widened: Vec::new(),
        since: 1,
        halt: None,
    });
    let problem = Problem {
        restart,
        options: o,
        evaluate,
        sink,
        state: &state,
    };
    let mut rng = Rng::new(seed);
    let mut first = vec![vec![0.0; dim]];
    for _ in 1..p {
        first.push((0..dim).map(|_| rng.uniform_in(-0.5, 0.5)).collect());
    }
    let mut velocities: Vec<Vec<f64>> = (0..p)
        .map(|_| (0..dim).map(|_| rng.uniform_in(-0.25, 0.25)).collect())
        .collect();
    let lock = || state.lock().unwrap_or_else(|e| e.into_inner());
    let total = o.generations();
    let mut stop = StopReason::Budget;
    let mut failure = None;
    // The first generation, then the swarm in segments.
    let result = problem.generation(first);
    let halt = lock().halt.take();
    let mut population = match (result, halt) {
        (Ok(_), _) | (Err(_), Some(Halt::Widen)) => Some(lock().population()),
        (Err(_), Some(Halt::Converged)) => {
            stop = StopReason::Converged;
            None
        }
        (Err(_), Some(Halt::Stopped(s))) => {
            failure = Some(s);
            None
        }
        (Err(e), None) => {
            failure = Some(EvalStop::Failed(e.to_string()));
            None
        }
    };
    let mut segment = 0u64;
    while let Some(pop) = population.take() {
        let (done, bounds) = {
            let st = lock();
            (st.generations, st.bounds.clone())
        };
        if done >= total {
            stop = StopReason::Budget;
            break;
        }
        let particles: Vec<Particle<Vec<f64>, f64>> = pop
            .into_iter()
            .zip(velocities.iter().cloned())
            .map(|((x, c), v)| Particle::new(x, c, v))
            .collect();
        let solver = ParticleSwarm::new((bounds.lower, bounds.upper), p).with_rng_generator(
            Xoshiro256PlusPlus::seed_from_u64(segment_seed(seed, segment)),
        );
        let iters = (total - done) as u64;
        let result = Executor::new(problem, solver)
            .configure(|s| s.population(particles).max_iters(iters))
            .run();
        let halt = lock().halt.take();
        match (result, halt) {
            (Ok(_), _) => stop = StopReason::Budget,
            (Err(_), Some(Halt::Converged)) => stop = StopReason::Converged,
            (Err(_), Some(Halt::Widen)) => {
                // The swarm goes on within the wider bounds, with fresh velocities drawn as
                // in the first generation.
                velocities = (0..p)
                    .map(|_| (0..dim).map(|_| rng.uniform_in(-0.25, 0.25)).collect())
                    .collect();
                segment += 1;
                population = Some(lock().population());
            }
            (Err(_), Some(Halt::Stopped(s))) => failure = Some(s),
            (Err(e), None) => failure = Some(EvalStop::Failed(e.to_string())),
        }
    }
    if matches!(failure, Some(EvalStop::Interrupted(_))) {
        stop = StopReason::Interrupted;
    }
    let st = state.into_inner().unwrap_or_else(|e| e.into_inner());
    let binding = st.binding(o);
    (
        Restart {
            restart,
            seed,
            trials: st.trials,
            stop,
            generations: st.generations,
            best_by_generation: st.best_by_generation,
            bounds: st.bounds,
            widened: st.widened,
            binding,
        },
        failure,
    )
}

/// Searches a `dim`-dimensional space of log-multipliers with `evaluate` (on the current rayon
/// pool): `o.restarts` restarts one after the other, stopping at the first interruption or
/// failure.
pub fn search(
    dim: usize,
    o: &SearchOptions,
    evaluate: Evaluator<'_>,
    sink: TrialSink<'_>,
) -> Tuned {
    let mut out = Tuned {
        restarts: Vec::new(),
        interrupted: None,
        failed: None,
    };
    for r in 0..o.restarts.max(1) {
        let (restart, failure) = run_restart(dim, r, o, evaluate, sink);
        out.restarts.push(restart);
        match failure {
            Some(EvalStop::Interrupted(why)) => {
                out.interrupted = Some(why);
                break;
            }
            Some(EvalStop::Failed(why)) => {
                out.failed = Some(why);
                break;
            }
            None => {}
        }
    }
    out
}

/// The relative spread of `costs`: `(max - min) / min` (0 for fewer than two).
pub fn spread(costs: &[f64]) -> f64 {
    if costs.len() < 2 {
        return 0.0;
    }
    let lo = costs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = costs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (hi - lo) / lo.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(cost: f64) -> Evaluation {
        Evaluation {
            cost,
            tracking: cost,
            saturated: 0.0,
            diverged: 0,
            dropped: 0,
            per_run: vec![cost],
        }
    }

    fn options() -> SearchOptions {
        SearchOptions {
            budget: 4000,
            particles: 12,
            seed: 3,
            restarts: 1,
            tol: 1e-6,
            patience: 8,
            initial_factor: INITIAL_FACTOR,
            max_factor: MAX_FACTOR,
        }
    }

    /// A bowl with its minimum (1) at `centre` (log-multipliers).
    fn bowl(centre: &'static [f64]) -> impl Fn(&[f64]) -> Result<Evaluation, EvalStop> + Sync {
        move |x: &[f64]| {
            let d: f64 = x.iter().zip(centre).map(|(a, b)| (a - b).powi(2)).sum();
            Ok(eval(1.0 + d))
        }
    }

    #[test]
    fn the_search_stops_at_a_known_minimum_and_says_it_converged() {
        let f = bowl(&[0.3, -0.2, 0.5]);
        let o = options();
        let t = search(3, &o, &f, &|_| Ok(()));
        let r = &t.restarts[0];
        assert_eq!(r.stop, StopReason::Converged, "{:?}", r.best_by_generation);
        assert!(r.trials.len() < o.budget, "stopped before the budget");
        let best = r.best().unwrap();
        assert!(best.eval.cost - 1.0 < 1e-3, "{}", best.eval.cost);
        for (x, c) in best.x.iter().zip([0.3, -0.2, 0.5]) {
            assert!((x - c).abs() < 0.05, "{:?}", best.x);
        }
        // The rule's own terms: no relative improvement above tol over the last K.
        let b = &r.best_by_generation;
        let n = b.len();
        assert!(b[n - 1 - o.patience] - b[n - 1] <= o.tol * b[n - 1 - o.patience]);
        assert_eq!(r.stop_generation() + 1, r.generations);
        assert!(r.widened.is_empty() && r.binding.is_empty());
    }

    #[test]
    fn a_budget_too_small_to_converge_says_so() {
        let f = bowl(&[0.3, -0.2, 0.5]);
        let o = SearchOptions {
            budget: 48,
            ..options()
        };
        let t = search(3, &o, &f, &|_| Ok(()));
        assert_eq!(t.restarts[0].stop, StopReason::Budget);
        assert_eq!(t.restarts[0].trials.len(), 48);
        assert_eq!(t.restarts[0].generations, 4);
    }

    #[test]
    fn a_bound_that_binds_is_widened_until_the_minimum_is_inside() {
        // The minimum at a multiplier of 10 (ln 10 = 2.30) on the first parameter: outside
        // the initial x4, inside x8 after one widening... x16 after two.
        let f = bowl(&[std::f64::consts::LN_10, 0.0]);
        let o = options();
        let t = search(2, &o, &f, &|_| Ok(()));
        let r = &t.restarts[0];
        assert_eq!(r.stop, StopReason::Converged);
        let upper: Vec<&Widening> = r
            .widened
            .iter()
            .filter(|w| w.parameter == 0 && w.side == Side::Upper)
            .collect();
        assert!(!upper.is_empty(), "{:?}", r.widened);
        assert_eq!(upper[0].from, 4.0);
        assert!((upper[0].to - 8.0).abs() < 1e-9);
        let best = r.best().unwrap();
        assert!(
            (best.x[0] - std::f64::consts::LN_10).abs() < 0.05,
            "{:?}",
            best.x
        );
        assert!(r.binding.is_empty(), "{:?}", r.binding);
        assert!(r.bounds.upper[0] > std::f64::consts::LN_10);
    }

    #[test]
    fn a_bound_at_the_hard_limit_is_reported_as_binding() {
        // The minimum far beyond the hard limit: the bound is widened to it and binds there.
        let f = bowl(&[10.0, 0.0]);
        let o = SearchOptions {
            max_factor: 16.0,
            ..options()
        };
        let t = search(2, &o, &f, &|_| Ok(()));
        let r = &t.restarts[0];
        assert_eq!(
            r.binding,
            vec![Binding {
                parameter: 0,
                side: Side::Upper,
                factor: r.bounds.upper[0].exp(),
                at_hard_limit: true
            }]
        );
        assert!((r.bounds.upper[0].exp() - 16.0).abs() < 1e-9);
        assert_eq!(r.widened.len(), 2, "x4 -> x8 -> x16");
    }

    #[test]
    fn restarts_use_their_own_seeds_and_are_reproducible() {
        let f = bowl(&[0.3, -0.2, 0.5]);
        let o = SearchOptions {
            restarts: 3,
            ..options()
        };
        let a = search(3, &o, &f, &|_| Ok(()));
        let b = search(3, &o, &f, &|_| Ok(()));
        assert_eq!(a, b);
        assert_eq!(a.restarts.len(), 3);
        assert_eq!(
            a.restarts.iter().map(|r| r.seed).collect::<Vec<_>>(),
            [3, 4, 5]
        );
        assert_ne!(a.restarts[0].trials[1].x, a.restarts[1].trials[1].x);
        // Each restart's first trial is the untuned point.
        for r in &a.restarts {
            assert!(r.trials[0].x.iter().all(|v| *v == 0.0));
        }
        let bests: Vec<f64> = a
            .restarts
            .iter()
            .map(|r| r.best().unwrap().eval.cost)
            .collect();
        assert!(spread(&bests) < 1e-3, "{bests:?}");
    }

    #[test]
    fn an_interruption_keeps_the_evaluations_that_finished() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let calls = AtomicUsize::new(0);
        let f = |x: &[f64]| {
            if calls.fetch_add(1, Ordering::SeqCst) >= 30 {
                Err(EvalStop::Interrupted("interrupted by SIGINT".into()))
            } else {
                Ok(eval(1.0 + x.iter().map(|v| v * v).sum::<f64>()))
            }
        };
        let seen = Mutex::new(0usize);
        let sink = |_: &Trial| {
            *seen.lock().unwrap() += 1;
            Ok(())
        };
        let o = SearchOptions {
            restarts: 2,
            ..options()
        };
        let t = search(2, &o, &f, &sink);
        assert_eq!(t.restarts.len(), 1, "no restart after an interruption");
        let r = &t.restarts[0];
        assert_eq!(r.stop, StopReason::Interrupted);
        assert_eq!(r.trials.len(), 30, "every finished evaluation is kept");
        assert_eq!(*seen.lock().unwrap(), 30, "and was handed to the sink");
        assert_eq!(r.generations, 2);
        assert!(t.interrupted.unwrap().contains("SIGINT"));
    }
}
