//! `uam compare`: both controllers on the same scene and seed, a table (Markdown and JSON) and
//! overlaid plots, built from the two runs' typed [`RunSummary`]s. The rows are the metric
//! registry's ([`crate::metric`]), each read from the summaries by it; which controller is
//! better follows each metric's direction.

use serde::Serialize;

use crate::metric::{Better, Kind, Metric};
use crate::summary::RunSummary;

/// One metric of both runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The metric's name (a column of `runs.csv`: `task_rms_x_e`, `max_slip_mm`).
    pub metric: String,
    /// Its unit.
    pub unit: &'static str,
    /// DOb-FLC's value (null where the run has none).
    #[serde(rename = "dob-flc")]
    pub flc: Option<f64>,
    /// DOb-PD's value.
    #[serde(rename = "dob-pd")]
    pub pd: Option<f64>,
    /// Which direction is better (`neither`: no controller is called better).
    pub better_is: Better,
    /// Whether the metric is a timing (never counted as a win).
    pub timing: bool,
}

impl Row {
    /// Which controller is better on this metric by its direction (`tie` when equal; none for
    /// timings, metrics without a direction, or a missing value).
    pub fn better(&self) -> Option<&'static str> {
        let (a, b) = (self.flc?, self.pd?);
        let flc_better = match self.better_is {
            _ if self.timing => return None,
            Better::Neither => return None,
            Better::Lower => a < b,
            Better::Higher => a > b,
        };
        Some(if a == b {
            "tie"
        } else if flc_better {
            "dob-flc"
        } else {
            "dob-pd"
        })
    }
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Every metric of the registry.
    pub rows: Vec<Row>,
    /// Metrics where DOb-FLC is better.
    pub flc_better: usize,
    /// Metrics where DOb-PD is better.
    pub pd_better: usize,
}

/// Builds the comparison from two summaries (`flc` first).
pub fn table(flc: &RunSummary, pd: &RunSummary) -> Table {
    let rows: Vec<Row> = Metric::all()
        .into_iter()
        .map(|m| {
            let d = m.def();
            Row {
                metric: d.name.clone(),
                unit: d.unit,
                flc: d.read(flc),
                pd: d.read(pd),
                better_is: d.better,
                timing: d.kind == Kind::Timing,
            }
        })
        .collect();
    let count = |who: &str| rows.iter().filter(|r| r.better() == Some(who)).count();
    let (flc_better, pd_better) = (count("dob-flc"), count("dob-pd"));
    Table {
        rows,
        flc_better,
        pd_better,
    }
}

fn fmt(v: Option<f64>) -> String {
    match v {
        Some(x) if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e4) => format!("{x:.3e}"),
        Some(x) => format!("{x:.4}"),
        None => "-".into(),
    }
}

impl Table {
    /// The table as Markdown, with a closing count.
    pub fn markdown(&self) -> String {
        let mut md =
            String::from("| metric | unit | dob-flc | dob-pd | better |\n|---|---|---|---|---|\n");
        for r in &self.rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} | {} |\n",
                r.metric,
                r.unit,
                fmt(r.flc),
                fmt(r.pd),
                r.better().unwrap_or("")
            ));
        }
        md.push_str(&format!(
            "\nBetter in {} metrics for dob-flc, in {} for dob-pd (by each metric's direction: lower errors, slip and saturation; higher completion, holding and placing).\n",
            self.flc_better, self.pd_better
        ));
        md
    }
}
