//! `uam compare`: controllers on the same scene and seed, a table (Markdown and JSON) and
//! overlaid plots, built from the runs' typed [`RunSummary`]s. The rows are the metric
//! registry's ([`crate::metric`]), each read from the summaries by it; which controller is
//! better follows each metric's direction. The runs are keyed by name: a [`ControllerKind`]'s
//! (never named here) or, from Python, the name of a user's own controller.

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use uam_control::ControllerKind;

use crate::metric::{Better, Kind, Metric};
use crate::summary::RunSummary;

/// One metric of every run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The metric's name (a column of `runs.csv`: `task_rms_x_e`, `max_slip_mm`).
    pub metric: String,
    /// Its unit.
    pub unit: &'static str,
    /// Each run's value (none where the run has none), in the order of [`Table::names`].
    pub values: Vec<Option<f64>>,
    /// Which direction is better (`neither`: no controller is called better).
    pub better_is: Better,
    /// Whether the metric is a timing (never counted as a win).
    pub timing: bool,
    /// The runs' names, as [`Table::names`].
    names: Vec<String>,
}

impl Serialize for Row {
    /// `{"metric", "unit", <name>: value for each run, "better_is", "timing"}`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(4 + self.names.len()))?;
        m.serialize_entry("metric", &self.metric)?;
        m.serialize_entry("unit", self.unit)?;
        for (n, v) in self.names.iter().zip(&self.values) {
            m.serialize_entry(n, v)?;
        }
        m.serialize_entry("better_is", &self.better_is)?;
        m.serialize_entry("timing", &self.timing)?;
        m.end()
    }
}

/// Which run is better on a metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Best {
    /// The run at this position alone has the best value.
    One(usize),
    /// Two or more share the best value.
    Tie,
}

impl Row {
    /// Which run is better on this metric by its direction (`Tie` when the best value is
    /// shared; none for timings, metrics without a direction, or a missing value).
    pub fn best(&self) -> Option<Best> {
        let sign = match self.better_is {
            _ if self.timing => return None,
            Better::Neither => return None,
            Better::Lower => 1.0,
            Better::Higher => -1.0,
        };
        let v: Vec<f64> = self
            .values
            .iter()
            .map(|v| v.map(|v| sign * v))
            .collect::<Option<_>>()?;
        let low = v.iter().copied().fold(f64::INFINITY, f64::min);
        let at: Vec<usize> = (0..v.len()).filter(|i| v[*i] == low).collect();
        match at.as_slice() {
            [one] => Some(Best::One(*one)),
            _ => Some(Best::Tie),
        }
    }

    /// [`Row::best`]'s word: the better run's name (`dob-flc`) or `tie`.
    pub fn better(&self) -> Option<&str> {
        self.best().map(|b| match b {
            Best::One(i) => self.names[i].as_str(),
            Best::Tie => "tie",
        })
    }

    /// The value of run `name`.
    pub fn value(&self, name: &str) -> Option<f64> {
        let i = self.names.iter().position(|n| n == name)?;
        self.values[i]
    }
}

/// The comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The runs' names, in the order of the columns: a [`ControllerKind`]'s name, or the name
    /// a Python user gave a controller of their own.
    pub names: Vec<String>,
    /// Every metric of the registry.
    pub rows: Vec<Row>,
}

impl Table {
    /// Metrics where run `name` alone is best.
    pub fn better_count(&self, name: &str) -> usize {
        let Some(i) = self.names.iter().position(|n| n == name) else {
            return 0;
        };
        self.rows
            .iter()
            .filter(|r| r.best() == Some(Best::One(i)))
            .count()
    }

    /// The key of run `name`'s count in the JSON: `flc_better`, `pd_better` (a kind's short
    /// name in lower case, a user's name as given, `-` as `_`).
    pub fn count_key(name: &str) -> String {
        let short =
            ControllerKind::parse(name).map_or(name.to_string(), |k| k.short().to_lowercase());
        format!("{}_better", short.replace('-', "_"))
    }

    /// Each run's count under [`Table::count_key`], in the columns' order.
    pub fn counts(&self) -> serde_json::Map<String, serde_json::Value> {
        self.names
            .iter()
            .map(|n| (Self::count_key(n), self.better_count(n).into()))
            .collect()
    }
}

impl Serialize for Table {
    /// `{"rows": [...], "flc_better": n, "pd_better": m}`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(1 + self.names.len()))?;
        m.serialize_entry("rows", &self.rows)?;
        for n in &self.names {
            m.serialize_entry(&Self::count_key(n), &self.better_count(n))?;
        }
        m.end()
    }
}

/// Builds the comparison from the runs' summaries, each under its name (in the columns'
/// order): [`ControllerKind::name`] for the built-in controllers.
pub fn table(runs: &[(&str, &RunSummary)]) -> Table {
    let names: Vec<String> = runs.iter().map(|(n, _)| n.to_string()).collect();
    let rows: Vec<Row> = Metric::all()
        .into_iter()
        .map(|m| {
            let d = m.def();
            Row {
                metric: d.name.clone(),
                unit: d.unit,
                values: runs.iter().map(|(_, s)| d.read(s)).collect(),
                better_is: d.better,
                timing: d.kind == Kind::Timing,
                names: names.clone(),
            }
        })
        .collect();
    Table { names, rows }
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
        let names = &self.names;
        let mut md = format!(
            "| metric | unit | {} | better |\n|---|---|{}---|\n",
            names.join(" | "),
            "---|".repeat(names.len())
        );
        for r in &self.rows {
            let cells: Vec<String> = r.values.iter().map(|v| fmt(*v)).collect();
            md.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                r.metric,
                r.unit,
                cells.join(" | "),
                r.better().unwrap_or("")
            ));
        }
        let counts: Vec<String> = names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let n = self.better_count(name);
                if i == 0 {
                    format!("{n} metrics for {name}")
                } else {
                    format!("in {n} for {name}")
                }
            })
            .collect();
        md.push_str(&format!(
            "\nBetter in {} (by each metric's direction: lower errors, slip and saturation; higher completion, holding and placing).\n",
            counts.join(", ")
        ));
        md
    }
}
