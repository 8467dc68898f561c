//! `uam compare`: both controllers on the same scene and seed, a table (Markdown and JSON) and
//! overlaid plots, built from the two runs' typed [`RunSummary`]s.

use serde::Serialize;

use crate::summary::RunSummary;

/// One metric of both runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Dotted name (`rms_error.z`, `payload.max_slip_mm`).
    pub metric: String,
    /// DOb-FLC's value (null where the run has none).
    #[serde(rename = "dob-flc")]
    pub flc: Option<f64>,
    /// DOb-PD's value.
    #[serde(rename = "dob-pd")]
    pub pd: Option<f64>,
    /// Whether lower is better (errors, slip): only these count as wins.
    pub lower_is_better: bool,
}

impl Row {
    /// Which controller has the lower value, for metrics where lower is better.
    pub fn lower(&self) -> Option<&'static str> {
        match (self.lower_is_better, self.flc, self.pd) {
            (true, Some(a), Some(b)) if a < b => Some("dob-flc"),
            (true, Some(a), Some(b)) if b < a => Some("dob-pd"),
            (true, Some(_), Some(_)) => Some("tie"),
            _ => None,
        }
    }
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Every metric.
    pub rows: Vec<Row>,
    /// Metrics where DOb-FLC is lower.
    pub flc_lower: usize,
    /// Metrics where DOb-PD is lower.
    pub pd_lower: usize,
}

/// Builds the comparison from two summaries (`flc` first).
pub fn table(flc: &RunSummary, pd: &RunSummary) -> Table {
    let mut rows = Vec::new();
    let mut add = |metric: String, f: &dyn Fn(&RunSummary) -> Option<f64>, lower: bool| {
        rows.push(Row {
            metric,
            flc: f(flc),
            pd: f(pd),
            lower_is_better: lower,
        })
    };
    for (i, (c, _)) in flc.rms_error.iter().enumerate() {
        add(
            format!("rms_error.{c}"),
            &move |s| Some(s.rms_error.values[i]).filter(|v| v.is_finite()),
            true,
        );
    }
    for (i, (c, _)) in flc.task_rms_error.iter().enumerate() {
        add(
            format!("task_rms_error.{c}"),
            &move |s| Some(s.task_rms_error.values[i]).filter(|v| v.is_finite()),
            true,
        );
    }
    add(
        "max_rotor_thrust_n".into(),
        &|s| s.max_rotor_thrust_n,
        false,
    );
    add(
        "min_rotor_thrust_n".into(),
        &|s| s.min_rotor_thrust_n,
        false,
    );
    add(
        "max_abs_tau1_nm".into(),
        &|s| Some(s.max_abs_tau1_nm),
        false,
    );
    add(
        "max_abs_tau2_nm".into(),
        &|s| Some(s.max_abs_tau2_nm),
        false,
    );
    add(
        "saturated_steps".into(),
        &|s| Some(s.saturated_steps as f64),
        false,
    );
    add("real_time_factor".into(), &|s| s.real_time_factor, false);
    add(
        "complete".into(),
        &|s| Some(if s.complete { 1.0 } else { 0.0 }),
        false,
    );
    add(
        "payload.held".into(),
        &|s| s.payload.map(|p| if p.held { 1.0 } else { 0.0 }),
        false,
    );
    add(
        "payload.lift_off_s".into(),
        &|s| s.payload.and_then(|p| p.lift_off_s),
        false,
    );
    add(
        "payload.max_slip_mm".into(),
        &|s| s.payload.and_then(|p| p.max_slip_mm),
        true,
    );
    add(
        "payload.placement_error_mm".into(),
        &|s| s.payload.and_then(|p| p.placement_error_mm),
        true,
    );
    let count = |who: &str| rows.iter().filter(|r| r.lower() == Some(who)).count();
    let (flc_lower, pd_lower) = (count("dob-flc"), count("dob-pd"));
    Table {
        rows,
        flc_lower,
        pd_lower,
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
        let mut md = String::from("| metric | dob-flc | dob-pd | lower |\n|---|---|---|---|\n");
        for r in &self.rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                r.metric,
                fmt(r.flc),
                fmt(r.pd),
                r.lower().unwrap_or("")
            ));
        }
        md.push_str(&format!(
            "\nLower error in {} metrics for dob-flc, in {} for dob-pd.\n",
            self.flc_lower, self.pd_lower
        ));
        md
    }
}
