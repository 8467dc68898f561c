//! `uam study`: a paired comparison of controllers over many seeds (the same seed gives every
//! controller the same sensor noise and gust sequence), each against one baseline (by default
//! DOb-FLC against DOb-PD). Per metric of `runs.csv` and per compared controller: each
//! controller's mean, standard deviation and bootstrap interval of the mean, the paired
//! difference (controller - baseline) with its interval, the controller's win rate, the
//! Wilcoxon signed-rank p-value (with Holm's adjustment over the metrics and controllers
//! alongside) and a verdict at `alpha` that reads the metric's direction from the registry
//! ([`uam_run::metric`]): "DOb-FLC better" or "worse", or "lower" / "higher" for a metric without
//! a better direction. The controllers are [`ControllerKind`]s, never named here.
//!
//! Pairs: `complete`, `held` and `placed` over every seed where both controllers have a value;
//! the other metrics over the seeds where both runs completed (a diverged run's errors cover
//! part of the run only), so `n` can differ between metrics.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use uam_control::ControllerKind;
use uam_sim::run_types::StopKind;

use crate::run_table::RunRow;
use crate::stats::bootstrap::ratio_interval_until;
use crate::stats::bootstrap::{Interval, mean_interval_until};
use crate::stats::tost::{Equivalence, paired_tost};
use crate::stats::wilcoxon::{SignedRank, signed_rank};
use crate::stats::{mean, std_dev};
use uam_run::metric::{Better, Metric};

/// The study's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StudyOptions {
    /// Bootstrap resamples per interval.
    pub resamples: usize,
    /// Confidence level of the intervals (0.95).
    pub level: f64,
    /// Significance level of the verdicts (0.05).
    pub alpha: f64,
    /// Seed of the bootstrap's generator.
    pub bootstrap_seed: u64,
    /// Equivalence margin, relative to the baseline's mean: 0.02 is 2 %.
    #[serde(default = "default_margin")]
    pub margin: f64,
}

fn default_margin() -> f64 {
    0.02
}

impl Default for StudyOptions {
    fn default() -> Self {
        Self {
            resamples: 10_000,
            level: 0.95,
            alpha: 0.05,
            bootstrap_seed: 1,
            margin: default_margin(),
        }
    }
}

/// The paired difference relative to the baseline: `mean(controller - baseline) /
/// mean(baseline)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Relative {
    /// The ratio (-0.041 is "4.1 % lower than the baseline").
    pub estimate: f64,
    /// Its percentile-bootstrap interval over paired resamples (none below two pairs).
    pub ci: Option<Interval>,
}

/// One controller's values of a metric (over the pairs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Described {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Bootstrap interval of the mean (none below two pairs).
    pub ci: Option<Interval>,
}

/// What the test says of a controller against the baseline on one metric, by the metric's
/// direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// The controller's values are better (lower where lower is better, higher where higher is;
    /// p < alpha).
    Better,
    /// The controller's values are worse (p < alpha).
    Worse,
    /// The controller's values are lower, on a metric with no better direction (p < alpha).
    Lower,
    /// The controller's values are higher, on a metric with no better direction (p < alpha).
    Higher,
    /// No significant difference (or no nonzero difference at all).
    NoDifference,
}

impl Verdict {
    /// Every verdict, in the order of the reports' counts.
    pub const ALL: [Verdict; 5] = [
        Verdict::Better,
        Verdict::Worse,
        Verdict::Lower,
        Verdict::Higher,
        Verdict::NoDifference,
    ];

    /// The verdict of a significant difference: the controller `lower` (or higher) than the
    /// baseline on a metric where `better` is better.
    pub fn of(lower: bool, better: Better) -> Self {
        match (better, lower) {
            (Better::Lower, true) | (Better::Higher, false) => Verdict::Better,
            (Better::Lower, false) | (Better::Higher, true) => Verdict::Worse,
            (Better::Neither, true) => Verdict::Lower,
            (Better::Neither, false) => Verdict::Higher,
        }
    }

    /// The words of the report about `who` (`DOb-FLC better`, `no difference`).
    pub fn words(self, who: ControllerKind) -> String {
        match self {
            Verdict::NoDifference => "no difference".into(),
            v => format!("{} {}", who.label(), v.key()),
        }
    }

    /// The key of the verdict's count in the commands' JSON (`better`, `no_difference`).
    pub fn key(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Worse => "worse",
            Verdict::Lower => "lower",
            Verdict::Higher => "higher",
            Verdict::NoDifference => "no_difference",
        }
    }
}

/// One metric's comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStudy {
    /// The column of `runs.csv`.
    pub metric: String,
    /// Its unit (the registry's).
    #[serde(default)]
    pub unit: String,
    /// Which direction is better (the registry's).
    pub better_is: Better,
    /// The controller compared with the baseline.
    #[serde(default = "first_of_pair")]
    pub controller: ControllerKind,
    /// The baseline.
    #[serde(default = "baseline_of_pair")]
    pub baseline: ControllerKind,
    /// Seeds paired.
    pub pairs: usize,
    /// The two controllers' values over the pairs, under their names (`dob-flc`, `dob-pd`).
    #[serde(flatten)]
    pub described: BTreeMap<ControllerKind, Option<Described>>,
    /// The paired difference controller - baseline.
    pub difference: Option<Described>,
    /// Share of pairs where the controller is better (lower on a metric with no better
    /// direction; ties count half). Its key in `study.json` is the two-controller study's
    /// `flc_win_rate`, whichever controller is compared.
    #[serde(rename = "flc_win_rate")]
    pub win_rate: Option<f64>,
    /// The signed-rank test of the differences (none without a nonzero difference).
    pub wilcoxon: Option<SignedRank>,
    /// The p-value after Holm's step-down adjustment over every tested metric (of every
    /// compared controller).
    pub p_holm: Option<f64>,
    /// At `alpha`, on the unadjusted p-value, by the metric's direction.
    pub verdict: Verdict,
    /// The difference relative to the baseline's mean (none when that mean is 0).
    pub relative: Option<Relative>,
    /// The TOST of the differences with the margin `options.margin x |mean(baseline)|` (none
    /// below two pairs or when that mean is 0).
    pub equivalence: Option<Equivalence>,
    /// Equivalent within the margin at `alpha` (TOST p < alpha).
    pub equivalent: bool,
}

fn first_of_pair() -> ControllerKind {
    ControllerKind::PAPER_PAIR[0]
}

fn baseline_of_pair() -> ControllerKind {
    ControllerKind::PAPER_PAIR[1]
}

fn paper_pair() -> Vec<ControllerKind> {
    ControllerKind::PAPER_PAIR.to_vec()
}

/// Runs that did not complete, per controller (under its name in `study.json`).
pub type Counts = BTreeMap<ControllerKind, usize>;

/// The controllers a study compares: each of `controllers` but the baseline against the
/// baseline.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Lineup {
    /// Every controller, in the order of the reports (the baseline among them).
    pub controllers: Vec<ControllerKind>,
    /// The one every other is compared against.
    pub baseline: ControllerKind,
}

/// Why a [`Lineup`] cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LineupError {
    /// Fewer than two controllers.
    #[error("--controllers: a paired study needs at least two controllers, got {0}")]
    TooFew(usize),
    /// A controller named twice.
    #[error("--controllers: `{0}` is named twice")]
    Repeated(&'static str),
    /// The baseline is not among the controllers.
    #[error("--baseline {0}: not among --controllers")]
    BaselineMissing(&'static str),
}

impl Lineup {
    /// `controllers` with `baseline` (default: the last of them); at least two, none twice.
    pub fn new(
        controllers: Vec<ControllerKind>,
        baseline: Option<ControllerKind>,
    ) -> Result<Self, LineupError> {
        if controllers.len() < 2 {
            return Err(LineupError::TooFew(controllers.len()));
        }
        for (i, c) in controllers.iter().enumerate() {
            if controllers[..i].contains(c) {
                return Err(LineupError::Repeated(c.name()));
            }
        }
        let baseline = match baseline {
            Some(b) if !controllers.contains(&b) => {
                return Err(LineupError::BaselineMissing(b.name()));
            }
            Some(b) => b,
            None => *controllers.last().expect("two or more"),
        };
        Ok(Self {
            controllers,
            baseline,
        })
    }

    /// The compared controllers: every one but the baseline, in order.
    pub fn candidates(&self) -> Vec<ControllerKind> {
        self.controllers
            .iter()
            .copied()
            .filter(|c| *c != self.baseline)
            .collect()
    }
}

impl Default for Lineup {
    /// DOb-FLC against DOb-PD ([`ControllerKind::PAPER_PAIR`]).
    fn default() -> Self {
        Self {
            controllers: paper_pair(),
            baseline: baseline_of_pair(),
        }
    }
}

/// The whole comparison (`study.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// The settings.
    pub options: StudyOptions,
    /// The controllers compared (default: DOb-FLC against DOb-PD).
    #[serde(default)]
    pub lineup: Lineup,
    /// Seeds with a run of each controller.
    pub seeds: usize,
    /// Runs that did not complete (diverged or failed).
    pub incomplete: Counts,
    /// Seeds where every controller's run completed.
    pub both_complete: usize,
    /// One entry per metric and compared controller (controllers in the lineup's order, each
    /// with every metric; timing columns left out).
    pub metrics: Vec<MetricStudy>,
}

fn describe<E>(
    x: &[f64],
    o: &StudyOptions,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
) -> Result<Option<Described>, E> {
    if x.is_empty() {
        return Ok(None);
    }
    Ok(Some(Described {
        mean: mean(x),
        std: std_dev(x),
        ci: mean_interval_until(x, o.resamples, o.level, seed, stop)?,
    }))
}

/// Why [`study_until`] ended before its end: the stop check's reason.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct StudyInterrupted(pub String);

/// Holm's step-down adjustment of `p` (None entries are left out and stay None).
pub fn holm(p: &[Option<f64>]) -> Vec<Option<f64>> {
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| p[i].is_some()).collect();
    idx.sort_by(|&a, &b| p[a].unwrap_or(1.0).total_cmp(&p[b].unwrap_or(1.0)));
    let m = idx.len();
    let mut out = vec![None; p.len()];
    let mut running: f64 = 0.0;
    for (k, &i) in idx.iter().enumerate() {
        let adj = ((m - k) as f64 * p[i].unwrap_or(1.0)).min(1.0);
        running = running.max(adj);
        out[i] = Some(running);
    }
    out
}

/// Compares the controllers of `lineup` over `rows` (one run of each per seed; unpaired seeds
/// are left out, rows of other controllers ignored).
pub fn study(rows: &[RunRow], lineup: &Lineup, o: &StudyOptions) -> Study {
    match study_with::<std::convert::Infallible>(rows, lineup, o, &|| None) {
        Ok(s) => s,
        Err(never) => match never {},
    }
}

/// [`study`], asking `stop` during the bootstraps (every
/// [`crate::stats::bootstrap::CHECK_EVERY`] resamples): `Some(reason)` ends it within a
/// fraction of a second with [`StudyInterrupted`]. The numbers are [`study`]'s.
pub fn study_until(
    rows: &[RunRow],
    lineup: &Lineup,
    o: &StudyOptions,
    stop: &dyn Fn() -> Option<String>,
) -> Result<Study, StudyInterrupted> {
    study_with(rows, lineup, o, &|| stop().map(StudyInterrupted))
}

fn study_with<E>(
    rows: &[RunRow],
    lineup: &Lineup,
    o: &StudyOptions,
    stop: &dyn Fn() -> Option<E>,
) -> Result<Study, E> {
    let n = lineup.controllers.len();
    let at = |c: ControllerKind| lineup.controllers.iter().position(|k| *k == c);
    // Per seed, the row of each controller (in the lineup's order).
    let mut by_seed: BTreeMap<u64, Vec<Option<&RunRow>>> = BTreeMap::new();
    for r in rows {
        if let Some(i) = at(r.controller) {
            by_seed.entry(r.seed).or_insert_with(|| vec![None; n])[i] = Some(r);
        }
    }
    let done = |r: &RunRow| r.stop == StopKind::Completed;
    let full: Vec<Vec<&RunRow>> = by_seed
        .values()
        .filter_map(|v| v.iter().copied().collect::<Option<Vec<_>>>())
        .collect();
    let base = at(lineup.baseline).expect("the baseline is in the lineup");
    let mut metrics = Vec::new();
    for cand in lineup.candidates() {
        let ci = at(cand).expect("a candidate is in the lineup");
        let pairs: Vec<(&RunRow, &RunRow)> = by_seed
            .values()
            .filter_map(|v| Some((v[ci]?, v[base]?)))
            .collect();
        for (mi, m) in Metric::all()
            .into_iter()
            .filter(|m| !m.is_timing())
            .enumerate()
        {
            metrics.push(metric_study(
                cand,
                lineup.baseline,
                &pairs,
                m,
                o,
                o.bootstrap_seed.wrapping_add(3 * mi as u64),
                stop,
            )?);
        }
    }
    let adjusted = holm(
        &metrics
            .iter()
            .map(|m| m.wilcoxon.map(|w| w.p_value))
            .collect::<Vec<_>>(),
    );
    for (m, p) in metrics.iter_mut().zip(adjusted) {
        m.p_holm = p;
    }
    let incomplete = lineup
        .controllers
        .iter()
        .map(|k| {
            let c = rows
                .iter()
                .filter(|r| r.controller == *k && !done(r))
                .count();
            (*k, c)
        })
        .collect();
    Ok(Study {
        options: *o,
        lineup: lineup.clone(),
        seeds: full.len(),
        incomplete,
        both_complete: full.iter().filter(|v| v.iter().all(|r| done(r))).count(),
        metrics,
    })
}

/// One metric of `cand` against `baseline` over `pairs` (rows of `cand`, of the baseline), the
/// bootstrap seeded from `seed`.
fn metric_study<E>(
    cand: ControllerKind,
    baseline: ControllerKind,
    pairs: &[(&RunRow, &RunRow)],
    m: Metric,
    o: &StudyOptions,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
) -> Result<MetricStudy, E> {
    let done = |r: &RunRow| r.stop == StopKind::Completed;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (f, p) in pairs {
        let both_done = done(f) && done(p);
        if !(m.is_boolean() || both_done) {
            continue;
        }
        if let (Some(x), Some(y)) = (f.get(m), p.get(m)) {
            a.push(x);
            b.push(y);
        }
    }
    let def = m.def();
    let c = paired(&a, &b, def.better, o, seed, stop)?;
    let mut described = BTreeMap::new();
    described.insert(cand, c.of_candidate);
    described.insert(baseline, c.of_baseline);
    Ok(MetricStudy {
        metric: def.name.clone(),
        unit: def.unit.to_string(),
        better_is: def.better,
        controller: cand,
        baseline,
        pairs: c.pairs,
        described,
        difference: c.difference,
        win_rate: c.win_rate,
        wilcoxon: c.wilcoxon,
        p_holm: None,
        verdict: c.verdict,
        relative: c.relative,
        equivalence: c.equivalence,
        equivalent: c.equivalent,
    })
}

/// The paired comparison of a candidate's values `a` with a baseline's `b` (one pair per
/// index) on a metric where `better` is better: what a study reports of one metric.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Paired {
    /// Pairs compared.
    pub pairs: usize,
    /// The candidate's values (none without a pair).
    pub of_candidate: Option<Described>,
    /// The baseline's values.
    pub of_baseline: Option<Described>,
    /// The paired difference candidate - baseline.
    pub difference: Option<Described>,
    /// Share of pairs where the candidate is better (lower where no direction is better; ties
    /// count half).
    pub win_rate: Option<f64>,
    /// The signed-rank test of the differences (none below two pairs or without a nonzero
    /// difference).
    pub wilcoxon: Option<SignedRank>,
    /// At `alpha`, on the unadjusted p-value, by the metric's direction.
    pub verdict: Verdict,
    /// The difference relative to the baseline's mean (none when that mean is 0).
    pub relative: Option<Relative>,
    /// The TOST of the differences with the margin `margin x |mean(baseline)|`.
    pub equivalence: Option<Equivalence>,
    /// Equivalent within the margin at `alpha`.
    pub equivalent: bool,
}

/// Compares `a` with `b` pair by pair (see [`Paired`]); the bootstrap seeded from `seed`
/// (`seed`, `seed + 1`, `seed + 2` for the three descriptions, `seed + 2^32` for the ratio).
pub fn paired<E>(
    a: &[f64],
    b: &[f64],
    better: Better,
    o: &StudyOptions,
    seed: u64,
    stop: &dyn Fn() -> Option<E>,
) -> Result<Paired, E> {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    // A test of one pair is undefined (SciPy's p = 1 would read as "no difference").
    let w = if d.len() >= 2 { signed_rank(&d) } else { None };
    let verdict = match w {
        Some(w) if w.p_value < o.alpha && w.r_minus != w.r_plus => {
            Verdict::of(w.r_minus > w.r_plus, better)
        }
        _ => Verdict::NoDifference,
    };
    // A win: the candidate better (lower where no direction is better).
    let sign = if better == Better::Higher { -1.0 } else { 1.0 };
    let wins = d
        .iter()
        .map(|x| {
            if sign * *x < 0.0 {
                1.0
            } else if *x == 0.0 {
                0.5
            } else {
                0.0
            }
        })
        .sum::<f64>();
    // Relative to the baseline: the ratio of means and the TOST margin.
    let base = if b.is_empty() { 0.0 } else { mean(b) };
    let relative = if base != 0.0 && base.is_finite() {
        Some(Relative {
            estimate: mean(&d) / base,
            ci: ratio_interval_until(
                &d,
                b,
                o.resamples,
                o.level,
                seed.wrapping_add(1 << 32),
                stop,
            )?,
        })
    } else {
        None
    };
    let equivalence = relative.and_then(|_| paired_tost(&d, o.margin * base.abs()));
    Ok(Paired {
        pairs: d.len(),
        of_candidate: describe(a, o, seed, stop)?,
        of_baseline: describe(b, o, seed + 1, stop)?,
        difference: describe(&d, o, seed + 2, stop)?,
        win_rate: (!d.is_empty()).then(|| wins / d.len() as f64),
        wilcoxon: w,
        verdict,
        relative,
        equivalence,
        equivalent: equivalence.is_some_and(|e| e.p_value < o.alpha),
    })
}

fn num(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e4) {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

fn p_text(p: f64) -> String {
    if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

/// A description as a report's cell: `mean ± std [lo, hi]`.
pub(crate) fn cell(d: Option<&Described>) -> String {
    match d {
        None => "-".into(),
        Some(d) => match d.ci {
            Some(ci) => format!(
                "{} ± {} [{}, {}]",
                num(d.mean),
                num(d.std),
                num(ci.lo),
                num(ci.hi)
            ),
            None => format!("{} ± {}", num(d.mean), num(d.std)),
        },
    }
}

/// `x` as a percentage with one decimal.
fn percent(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
}

impl MetricStudy {
    /// The controller's values over the pairs (none without a pair).
    pub fn of_controller(&self) -> Option<&Described> {
        self.described.get(&self.controller)?.as_ref()
    }

    /// The baseline's values over the pairs (none without a pair).
    pub fn of_baseline(&self) -> Option<&Described> {
        self.described.get(&self.baseline)?.as_ref()
    }

    /// The verdict's words (`DOb-FLC better`; `equivalent` for no difference within the
    /// margin), as the table gives it.
    pub fn verdict_words(&self) -> String {
        if self.equivalent && self.verdict == Verdict::NoDifference {
            "equivalent".into()
        } else {
            self.verdict.words(self.controller)
        }
    }

    /// The difference relative to the baseline with its interval, in per cent: `-4.1 % [-4.6,
    /// -3.6]`.
    pub fn relative_text(&self) -> String {
        match self.relative {
            None => "-".into(),
            Some(r) => match r.ci {
                Some(ci) => format!(
                    "{} % [{}, {}]",
                    percent(r.estimate),
                    percent(ci.lo),
                    percent(ci.hi)
                ),
                None => format!("{} %", percent(r.estimate)),
            },
        }
    }

    /// The one-line verdict with its size and its equivalence at `margin` (a fraction): `DOb-FLC
    /// better by 4.1 % [3.6, 4.6] (p = ..., Holm p = ...)` (the size of the relative difference
    /// and its interval, as a positive number), `equivalent within 2 % (TOST p = ...)`, or `no
    /// conclusion (...)`.
    pub fn verdict_line(&self, margin: f64) -> String {
        let tost = self
            .equivalence
            .map(|e| format!("TOST p = {}", p_text(e.p_value)));
        match (self.verdict, self.wilcoxon) {
            (_, None) if self.pairs < 2 => format!(
                "undefined ({} pair{}: no test)",
                self.pairs,
                if self.pairs == 1 { "" } else { "s" }
            ),
            (Verdict::NoDifference, w) => {
                let p = w.map_or("no nonzero difference".to_string(), |w| {
                    format!("Wilcoxon p = {}", p_text(w.p_value))
                });
                match (self.equivalent, &tost) {
                    (true, Some(t)) => {
                        format!("equivalent within {} % ({t}; {p})", percent(margin))
                    }
                    (_, Some(t)) => format!("no conclusion ({p}; {t})"),
                    (_, None) => format!("{} ({p})", Verdict::NoDifference.words(self.controller)),
                }
            }
            (v, Some(w)) => {
                let by = match self.relative {
                    Some(r) => {
                        // The size in the test's direction: "better by 4.1 %" where the
                        // controller's ranks are lower on a lower-is-better metric (a negative
                        // ratio). Where the mean disagrees with the ranks (a skewed
                        // difference), the size comes out negative rather than in the wrong
                        // direction.
                        let lower = w.r_minus > w.r_plus;
                        let flip = if lower { -1.0 } else { 1.0 };
                        let ci = r.ci.map_or(String::new(), |ci| {
                            let (lo, hi) = if flip < 0.0 {
                                (-ci.hi, -ci.lo)
                            } else {
                                (ci.lo, ci.hi)
                            };
                            format!(" [{}, {}]", percent(lo), percent(hi))
                        });
                        format!(" by {} %{ci}", percent(flip * r.estimate))
                    }
                    None => String::new(),
                };
                let within = match (self.equivalent, &tost) {
                    (true, Some(t)) => format!(", within the {} % margin ({t})", percent(margin)),
                    _ => String::new(),
                };
                let holm = self
                    .p_holm
                    .map_or(String::new(), |h| format!(", Holm p = {}", p_text(h)));
                format!(
                    "{}{by} (p = {}{holm}){within}",
                    v.words(self.controller),
                    p_text(w.p_value)
                )
            }
            (v, None) => format!("{} (no nonzero difference)", v.words(self.controller)),
        }
    }
}

impl Study {
    /// How many metrics have verdict `v` (over every compared controller).
    pub fn count(&self, v: Verdict) -> usize {
        self.metrics.iter().filter(|m| m.verdict == v).count()
    }

    /// The entries of controller `c` against the baseline.
    pub fn of(&self, c: ControllerKind) -> impl Iterator<Item = &MetricStudy> {
        self.metrics.iter().filter(move |m| m.controller == c)
    }

    /// How many of `c`'s metrics have verdict `v`.
    pub fn count_of(&self, c: ControllerKind, v: Verdict) -> usize {
        self.of(c).filter(|m| m.verdict == v).count()
    }

    /// The closing count of controller `c`: `DOb-FLC better in 5 metrics, worse in 13, lower
    /// in 3, higher in 0 (no better direction), no difference in 2 (alpha = 0.05); equivalent
    /// within 2.0 % in 1.`
    pub fn tally_of(&self, c: ControllerKind) -> String {
        format!(
            "{} better in {} metrics, worse in {}, lower in {}, higher in {} (no better direction), no difference in {} (alpha = {}); equivalent within {} % in {}.",
            c.label(),
            self.count_of(c, Verdict::Better),
            self.count_of(c, Verdict::Worse),
            self.count_of(c, Verdict::Lower),
            self.count_of(c, Verdict::Higher),
            self.count_of(c, Verdict::NoDifference),
            self.options.alpha,
            percent(self.options.margin),
            self.of(c).filter(|m| m.equivalent).count()
        )
    }

    /// Every compared controller's closing count ([`Study::tally_of`]), one after the other.
    pub fn tally(&self) -> String {
        self.lineup
            .candidates()
            .into_iter()
            .map(|c| self.tally_of(c))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The runs that did not complete, per controller: `DOb-FLC 0, DOb-PD 1`.
    pub fn incomplete_text(&self) -> String {
        self.lineup
            .controllers
            .iter()
            .map(|k| {
                format!(
                    "{} {}",
                    k.label(),
                    self.incomplete.get(k).copied().unwrap_or(0)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// "both" for two controllers, else "all".
    pub fn every(&self) -> &'static str {
        if self.lineup.controllers.len() == 2 {
            "both"
        } else {
            "all"
        }
    }

    /// `report.md`'s table and verdicts, under `title` (a heading and what ran); with more
    /// than one compared controller, one section each.
    pub fn markdown(&self, title: &str) -> String {
        let pct = (self.options.level * 100.0).round();
        let candidates = self.lineup.candidates();
        let b = self.lineup.baseline.label();
        let who = match candidates.as_slice() {
            [one] => one.label().to_string(),
            _ => "the controller".to_string(),
        };
        let mut md = format!("{title}\n\n");
        md.push_str(&format!(
            "{} paired seeds; runs that did not complete: {} ({} complete on {} seeds). Values: mean ± std [{pct} % bootstrap CI of the mean, {} resamples]; difference = {who} - {b} per seed; win rate: share of seeds where {who} is better (lower where no direction is better; ties half); p: two-sided Wilcoxon signed-rank; Holm: adjusted over the metrics{}; verdict at alpha = {} on p, by each metric's direction (better: lower errors, slip and saturation, higher complete, held, placed; the thrust and torque maxima have no better direction: lower or higher); relative: the difference's mean over {b}'s mean, with its bootstrap CI over paired resamples; TOST: two one-sided t-tests of equivalence within ±{} % of {b}'s mean.\n\n",
            self.seeds,
            self.incomplete_text(),
            self.every(),
            self.both_complete,
            self.options.resamples,
            if candidates.len() > 1 { " and controllers" } else { "" },
            self.options.alpha,
            percent(self.options.margin)
        ));
        let several = candidates.len() > 1;
        for c in candidates {
            if several {
                md.push_str(&format!("## {} against {b}\n\n", c.label()));
            }
            md.push_str(&format!(
                "| metric | n | {} | {} | difference | relative | {} win rate | p | Holm | TOST p | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
                c.name(),
                self.lineup.baseline.name(),
                c.short()
            ));
            for m in self.of(c) {
                md.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                    m.metric,
                    m.pairs,
                    cell(m.of_controller()),
                    cell(m.of_baseline()),
                    cell(m.difference.as_ref()),
                    m.relative_text(),
                    m.win_rate.map_or("-".into(), |w| format!("{:.2}", w)),
                    m.wilcoxon.map_or("-".into(), |w| p_text(w.p_value)),
                    m.p_holm.map_or("-".into(), p_text),
                    m.equivalence.map_or("-".into(), |e| p_text(e.p_value)),
                    m.verdict_words()
                ));
            }
            md.push_str(if several {
                "\n### Verdicts\n\n"
            } else {
                "\n## Verdicts\n\n"
            });
            for m in self.of(c) {
                md.push_str(&format!(
                    "- `{}`: {}\n",
                    m.metric,
                    m.verdict_line(self.options.margin)
                ));
            }
            md.push_str(&format!("\n{}\n", self.tally_of(c)));
            if several {
                md.push('\n');
            }
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metric(verdict: Verdict, p: f64, relative: f64, ci: (f64, f64), tost_p: f64) -> MetricStudy {
        MetricStudy {
            metric: "m".into(),
            unit: "m".into(),
            better_is: Better::Lower,
            controller: ControllerKind::DobFlc,
            baseline: ControllerKind::DobPd,
            pairs: 30,
            described: BTreeMap::new(),
            difference: None,
            win_rate: None,
            wilcoxon: Some(SignedRank {
                statistic: 1.0,
                r_plus: if relative > 0.0 { 400.0 } else { 65.0 },
                r_minus: if relative > 0.0 { 65.0 } else { 400.0 },
                n: 30,
                p_value: p,
                method: crate::stats::wilcoxon::Method::Exact,
            }),
            p_holm: Some((p * 3.0).min(1.0)),
            verdict,
            relative: Some(Relative {
                estimate: relative,
                ci: Some(Interval { lo: ci.0, hi: ci.1 }),
            }),
            equivalence: Some(Equivalence {
                margin: 0.02,
                t_lower: 0.0,
                t_upper: 0.0,
                p_lower: tost_p,
                p_upper: tost_p,
                p_value: tost_p,
                df: 29.0,
            }),
            equivalent: tost_p < 0.05,
        }
    }

    #[test]
    fn a_verdict_says_how_large_the_difference_is_or_whether_it_is_within_the_margin() {
        let lower = metric(Verdict::Better, 1e-5, -0.041, (-0.046, -0.036), 0.9);
        assert_eq!(
            lower.verdict_line(0.02),
            "DOb-FLC better by 4.1 % [3.6, 4.6] (p = 1.0e-5, Holm p = 3.0e-5)"
        );
        let higher = metric(Verdict::Worse, 0.01, 0.12, (0.05, 0.2), 0.9);
        assert_eq!(
            higher.verdict_line(0.02),
            "DOb-FLC worse by 12.0 % [5.0, 20.0] (p = 0.0100, Holm p = 0.0300)"
        );
        let small = metric(Verdict::Better, 1e-9, -0.012, (-0.015, -0.009), 0.001);
        assert_eq!(
            small.verdict_line(0.02),
            "DOb-FLC better by 1.2 % [0.9, 1.5] (p = 1.0e-9, Holm p = 3.0e-9), within the 2.0 % margin (TOST p = 0.0010)"
        );
        let even = metric(Verdict::NoDifference, 0.4, 0.001, (-0.01, 0.01), 0.002);
        assert_eq!(
            even.verdict_line(0.02),
            "equivalent within 2.0 % (TOST p = 0.0020; Wilcoxon p = 0.4000)"
        );
        // Ranks and mean disagree (DOb-FLC's ranks higher, its mean 0.3 % lower): the size is
        // given in the test's direction, negative.
        let mut skewed = metric(Verdict::Worse, 0.01, 0.003, (-0.017, 0.007), 0.9);
        skewed.relative = Some(Relative {
            estimate: -0.003,
            ci: Some(Interval {
                lo: -0.017,
                hi: 0.007,
            }),
        });
        assert_eq!(
            skewed.verdict_line(0.02),
            "DOb-FLC worse by -0.3 % [-1.7, 0.7] (p = 0.0100, Holm p = 0.0300)"
        );
        let open = metric(Verdict::NoDifference, 0.4, 0.03, (-0.01, 0.07), 0.6);
        assert_eq!(
            open.verdict_line(0.02),
            "no conclusion (Wilcoxon p = 0.4000; TOST p = 0.6000)"
        );
    }

    #[test]
    fn a_lineup_needs_two_distinct_controllers_and_defaults_to_the_last_as_baseline() {
        let [f, p] = ControllerKind::PAPER_PAIR;
        assert_eq!(Lineup::new(vec![f], None), Err(LineupError::TooFew(1)));
        assert_eq!(
            Lineup::new(vec![f, f], None),
            Err(LineupError::Repeated("dob-flc"))
        );
        assert_eq!(Lineup::new(vec![f, p], None).unwrap(), Lineup::default());
        let reversed = Lineup::new(vec![f, p], Some(f)).unwrap();
        assert_eq!(reversed.candidates(), vec![p]);
    }

    #[test]
    fn holm_multiplies_by_the_remaining_count_and_stays_monotone() {
        let p = [Some(0.01), None, Some(0.04), Some(0.03)];
        let h = holm(&p);
        assert_eq!(h[1], None);
        assert!((h[0].unwrap() - 0.03).abs() < 1e-15);
        assert!((h[3].unwrap() - 0.06).abs() < 1e-15);
        assert!((h[2].unwrap() - 0.06).abs() < 1e-15);
    }
}
