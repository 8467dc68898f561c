//! `report.md` of a tuning: the command, the settings, a table of the restarts, the verdict on
//! convergence, the Rapier check, the bounds that widened or bind, and the tuned gains.

use std::fmt::Write as _;

use crate::tune::{Evaluation, Trial};
use crate::tune_conditions::Conditions;
use crate::tune_driver::{Agreement, TuneRequest};
use crate::tune_search::{INITIAL_FACTOR, Restart, Side};

/// What the report says, as the tuning has it at its end.
pub(crate) struct ReportParts<'a> {
    pub(crate) a: &'a TuneRequest,
    pub(crate) command: &'a [String],
    pub(crate) scene_hash: &'a str,
    pub(crate) conditions: &'a Conditions,
    /// Wall time of the search (s).
    pub(crate) search_s: f64,
    pub(crate) evaluations: usize,
    /// Evaluations read back from `tune.csv`.
    pub(crate) read_back: usize,
    pub(crate) restarts: &'a [Restart],
    /// Each restart's best gains on the held-out runs.
    pub(crate) holdout: &'a [Option<Evaluation>],
    pub(crate) default_train: Option<&'a Evaluation>,
    pub(crate) holdout_default: Option<&'a Evaluation>,
    pub(crate) agreement: Option<&'a Agreement>,
    pub(crate) report_state: &'a str,
    pub(crate) chosen: &'a Trial,
    /// The untuned and the chosen gains on Rapier.
    pub(crate) on_rapier: Option<&'a (Evaluation, Evaluation)>,
    /// The gains' names.
    pub(crate) names: &'a [String],
    /// The hard limit of a widened bound.
    pub(crate) hard: f64,
    /// The untuned gains.
    pub(crate) base: Vec<f64>,
    /// The chosen gains.
    pub(crate) tuned: Vec<f64>,
}

/// `report.md`'s text.
pub(crate) fn markdown(p: &ReportParts<'_>) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Tuning {} on `{}`\n",
        p.a.controller.name(),
        p.a.scene.display()
    );
    let _ = writeln!(
        md,
        "`{}`\n\nScene hash {}, search on {}, training seeds {}{}, held-out seeds {}. Particle swarm of {} particles, at most {} evaluations per restart; a restart stops when its best cost improves by at most {} (relative) over {} generations. Multipliers start within x{INITIAL_FACTOR:.0}; a bound the best point sits on is widened x2, up to x{:.0}. Search wall time {:.0} s ({} evaluations, {} read back).\n",
        p.command.join(" "),
        p.scene_hash,
        p.a.engine.name(),
        p.a.seeds,
        if p.conditions.vary.is_empty() {
            String::new()
        } else {
            format!(
                " x {} conditions ({})",
                p.conditions.len(),
                (0..p.conditions.len())
                    .map(|i| p.conditions.describe(i))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        },
        p.a.holdout,
        p.a.particles,
        p.a.budget,
        p.a.tol,
        p.a.patience,
        p.hard,
        p.search_s,
        p.evaluations,
        p.read_back
    );
    let _ = writeln!(
        md,
        "| restart | swarm seed | stop | at generation | evaluations | best (evaluation) | training cost | held-out cost |\n|---|---|---|---|---|---|---|---|"
    );
    let f4 = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
    for (i, r) in p.restarts.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            r.restart,
            r.seed,
            r.stop.name(),
            r.stop_generation(),
            r.trials.len(),
            r.best().map_or("-".into(), |b| b.index.to_string()),
            f4(r.best().map(|b| b.eval.cost)),
            f4(p.holdout[i].as_ref().map(|e| e.cost)),
        );
    }
    let _ = writeln!(
        md,
        "| untuned | | | | | | {} | {} |\n",
        f4(p.default_train.map(|e| e.cost)),
        f4(p.holdout_default.map(|e| e.cost))
    );
    match p.agreement {
        Some(g) => {
            let _ = writeln!(
                md,
                "Spread of the restarts' best costs ((max - min) / min): training {:.2} %, held-out {}. **{}**: {}. Chosen: restart {} (the lowest held-out cost).\n",
                g.spread_train * 100.0,
                g.spread_holdout
                    .map_or("-".into(), |s| format!("{:.2} %", s * 100.0)),
                if g.converged {
                    "Converged"
                } else {
                    "Not converged"
                },
                g.why,
                g.chosen
            );
        }
        None => {
            let _ = writeln!(
                md,
                "Interrupted ({} report): no verdict on convergence; the best gains so far (restart {}, evaluation {}) are in gains.toml; the same command resumes.\n",
                p.report_state, p.chosen.restart, p.chosen.index
            );
        }
    }
    if let Some((d, t)) = p.on_rapier {
        let _ = writeln!(
            md,
            "On Rapier, seeds {}: untuned {:.4}, tuned {:.4}.\n",
            p.a.rapier_seeds, d.cost, t.cost
        );
    }
    let _ = writeln!(md, "## Bounds\n");
    for r in p.restarts {
        let _ = writeln!(
            md,
            "- restart {}: {}.",
            r.restart,
            bounds_text(r, p.names, p.hard)
        );
    }
    let _ = writeln!(
        md,
        "\n## Tuned gains (restart {}, evaluation {})\n\n| gain | untuned | tuned | multiplier |\n|---|---|---|---|",
        p.chosen.restart, p.chosen.index
    );
    for ((n, b), t) in p.names.iter().zip(&p.base).zip(&p.tuned) {
        let _ = writeln!(md, "| {n} | {b:.5} | {t:.5} | {:.3} |", t / b);
    }
    md
}

fn side_name(s: Side) -> &'static str {
    match s {
        Side::Lower => "lower",
        Side::Upper => "upper",
    }
}

/// A restart's bounds as text: widened ones and those that still bind.
fn bounds_text(r: &Restart, names: &[String], hard: f64) -> String {
    let mut s = String::new();
    if r.widened.is_empty() {
        s.push_str("no bound widened");
    } else {
        let w: Vec<String> = r
            .widened
            .iter()
            .map(|w| {
                format!(
                    "{} {} x{:.0} -> x{:.0} (generation {})",
                    names[w.parameter],
                    side_name(w.side),
                    w.from,
                    w.to,
                    w.generation
                )
            })
            .collect();
        let _ = write!(s, "widened: {}", w.join(", "));
    }
    if r.binding.is_empty() {
        s.push_str("; no bound binds at the end");
    } else {
        let b: Vec<String> = r
            .binding
            .iter()
            .map(|b| {
                format!(
                    "{} {} x{:.0}{}",
                    names[b.parameter],
                    side_name(b.side),
                    b.factor,
                    if b.at_hard_limit {
                        format!(" (the hard limit x{hard:.0}: widened no further)")
                    } else {
                        " (reached in the last generation; the budget or the stopping rule ended the search first)".into()
                    }
                )
            })
            .collect();
        let _ = write!(s, "; binding at the end: {}", b.join(", "));
    }
    s
}
