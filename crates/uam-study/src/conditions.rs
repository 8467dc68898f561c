//! `uam study --vary`: the paired comparison at each operating condition (each combination of
//! the varied keys' values), every one a [`Study`] of the rows with those values, with the
//! p-values adjusted by Holm's step-down over every condition and metric together (a study of
//! one condition is the plain study, number for number).

use serde::{Deserialize, Serialize};

use crate::run_table::RunRow;
use crate::study::{
    Lineup, MetricStudy, Study, StudyInterrupted, StudyOptions, Verdict, holm, study_until,
};
use uam_run::metric::Metric;

/// One operating condition and its comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// The varied keys' values, in the order of [`ConditionStudy::keys`].
    pub values: Vec<f64>,
    /// The comparison over the seeds run at these values; its `p_holm` are adjusted over
    /// every condition and metric.
    pub study: Study,
}

/// The comparison at every condition (`study.json` of `uam study --vary`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionStudy {
    /// The varied keys.
    pub keys: Vec<String>,
    /// The settings.
    pub options: StudyOptions,
    /// The controllers compared (default: DOb-FLC against DOb-PD).
    #[serde(default)]
    pub lineup: Lineup,
    /// Tests adjusted together by Holm's method (conditions x tested metrics x compared
    /// controllers).
    pub holm_tests: usize,
    /// One per combination, in the sweep's order.
    pub conditions: Vec<Condition>,
}

/// Compares the controllers of `lineup` at each of `variants` (the varied keys' values of each
/// combination) over the rows with those values, asking `stop` as [`study_until`] does.
pub fn conditions_until(
    rows: &[RunRow],
    keys: &[String],
    variants: &[Vec<f64>],
    lineup: &Lineup,
    o: &StudyOptions,
    stop: &dyn Fn() -> Option<String>,
) -> Result<ConditionStudy, StudyInterrupted> {
    let mut conditions = Vec::with_capacity(variants.len());
    for values in variants {
        let at: Vec<RunRow> = rows
            .iter()
            .filter(|r| r.values == *values)
            .cloned()
            .collect();
        conditions.push(Condition {
            values: values.clone(),
            study: study_until(&at, lineup, o, stop)?,
        });
    }
    let p: Vec<Option<f64>> = conditions
        .iter()
        .flat_map(|c| {
            c.study
                .metrics
                .iter()
                .map(|m| m.wilcoxon.map(|w| w.p_value))
        })
        .collect();
    let adjusted = holm(&p);
    let holm_tests = adjusted.iter().filter(|x| x.is_some()).count();
    let mut it = adjusted.into_iter();
    for c in &mut conditions {
        for m in &mut c.study.metrics {
            m.p_holm = it.next().flatten();
        }
    }
    Ok(ConditionStudy {
        keys: keys.to_vec(),
        options: *o,
        lineup: lineup.clone(),
        holm_tests,
        conditions,
    })
}

fn p_text(p: f64) -> String {
    if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

impl Condition {
    /// `key=value, key=value`.
    pub fn label(&self, keys: &[String]) -> String {
        keys.iter()
            .zip(&self.values)
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The main metrics (the registry's headline ones) that the study compared.
pub fn main_metrics(cs: &ConditionStudy) -> Vec<String> {
    Metric::all()
        .into_iter()
        .filter(|m| m.def().main && !m.is_timing())
        .map(Metric::name)
        .filter(|n| {
            cs.conditions
                .iter()
                .any(|c| c.study.metrics.iter().any(|m| &m.metric == n))
        })
        .collect()
}

/// A main table's cell: the relative difference with its interval, and the verdict's word
/// with the Holm-adjusted p (in bold where it is below alpha).
fn cell(m: Option<&MetricStudy>, alpha: f64) -> String {
    let Some(m) = m else {
        return "-".into();
    };
    let word = match m.verdict {
        Verdict::NoDifference if m.equivalent => "equivalent",
        Verdict::NoDifference => "no difference",
        Verdict::Better => "better",
        Verdict::Worse => "worse",
        Verdict::Lower => "lower",
        Verdict::Higher => "higher",
    };
    let holm = match m.p_holm {
        Some(h) if h < alpha => format!(", **Holm p = {}**", p_text(h)),
        Some(h) => format!(", Holm p = {}", p_text(h)),
        None => String::new(),
    };
    format!("{} ({word}{holm})", m.relative_text())
}

impl ConditionStudy {
    /// `report.md`: the main metrics at each condition in one table, then each condition's
    /// verdicts, under `title`.
    pub fn markdown(&self, title: &str) -> String {
        let o = &self.options;
        let pct = (o.level * 100.0).round();
        let candidates = self.lineup.candidates();
        let b = self.lineup.baseline.label();
        let who = match candidates.as_slice() {
            [one] => one.label().to_string(),
            _ => "controller".to_string(),
        };
        let mut md = format!("{title}\n\n");
        md.push_str(&format!(
            "{} conditions ({}). Per condition the paired study of `uam study` (docs/studies.md): relative = mean({who} - {b}) / mean({b}) with its {pct} % bootstrap CI over paired resamples ({} resamples); verdict at alpha = {} on the Wilcoxon p, by each metric's direction (better: lower errors, slip and saturation, higher complete, held, placed); Holm p: adjusted over all {} tests (conditions x metrics{}), in bold below alpha; TOST margin ±{} % of {b}'s mean.\n\n",
            self.conditions.len(),
            self.keys.join(", "),
            o.resamples,
            o.alpha,
            self.holm_tests,
            if candidates.len() > 1 { " x controllers" } else { "" },
            100.0 * o.margin
        ));
        let main = main_metrics(self);
        for cand in &candidates {
            md.push_str(&format!(
                "## Main metrics: {} relative to {b}\n\n",
                cand.label()
            ));
            md.push_str(&format!(
                "| {} | seeds | {} |\n|{}\n",
                self.keys.join(" | "),
                main.iter()
                    .map(|m| format!("`{m}`"))
                    .collect::<Vec<_>>()
                    .join(" | "),
                "---|".repeat(self.keys.len() + 1 + main.len())
            ));
            for c in &self.conditions {
                let values: Vec<String> = c.values.iter().map(|v| format!("{v}")).collect();
                let cells: Vec<String> = main
                    .iter()
                    .map(|n| cell(c.study.of(*cand).find(|m| &m.metric == n), o.alpha))
                    .collect();
                md.push_str(&format!(
                    "| {} | {} | {} |\n",
                    values.join(" | "),
                    c.study.seeds,
                    cells.join(" | ")
                ));
            }
            if candidates.len() > 1 {
                md.push('\n');
            }
        }
        for c in &self.conditions {
            let s = &c.study;
            md.push_str(&format!(
                "\n## {}\n\n{} paired seeds; runs that did not complete: {} ({} complete on {} seeds). {}\n\n",
                c.label(&self.keys),
                s.seeds,
                s.incomplete_text(),
                s.every(),
                s.both_complete,
                s.tally()
            ));
            for m in &s.metrics {
                let who = if candidates.len() > 1 {
                    format!("{}: ", m.controller.name())
                } else {
                    String::new()
                };
                md.push_str(&format!(
                    "- {who}`{}`: {}\n",
                    m.metric,
                    m.verdict_line(o.margin)
                ));
            }
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_over_conditions_adjusts_every_p_value_together() {
        // Six p-values over two conditions: Holm's step-down over all six (checked by hand:
        // sorted 0.001, 0.01, 0.02, 0.03, 0.04, 0.5 times 6, 5, 4, 3, 2, 1 = 0.006, 0.05, 0.08,
        // 0.09, 0.08, 0.5, then the running maximum: 0.04 gets 0.09, as statsmodels gives).
        let p = [
            Some(0.01),
            Some(0.04),
            Some(0.5),
            Some(0.001),
            Some(0.03),
            Some(0.02),
        ];
        let h = holm(&p);
        let want = [0.05, 0.09, 0.5, 0.006, 0.09, 0.08];
        for (a, b) in h.iter().zip(want) {
            assert!((a.unwrap() - b).abs() < 1e-12, "{a:?} {b}");
        }
    }
}
