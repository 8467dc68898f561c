//! `uam compare`: both controllers on the same scene and seed, a table (Markdown and JSON) and
//! overlaid plots.

use serde_json::{Value, json};
use uam_control::config::COORDINATES;

use crate::summary::TASK;

/// One row of the table: a metric of both runs.
fn row(name: &str, a: &Value, b: &Value) -> (String, Value, Value) {
    (name.to_string(), a.clone(), b.clone())
}

/// Builds the comparison from two summaries (`flc` first).
pub fn table(flc: &Value, pd: &Value) -> (Value, String) {
    let mut rows = Vec::new();
    for c in COORDINATES {
        rows.push(row(
            &format!("rms_error.{c}"),
            &flc["rms_error"][c],
            &pd["rms_error"][c],
        ));
    }
    for c in TASK {
        rows.push(row(
            &format!("task_rms_error.{c}"),
            &flc["task_rms_error"][c],
            &pd["task_rms_error"][c],
        ));
    }
    for k in [
        "max_rotor_thrust_n",
        "min_rotor_thrust_n",
        "max_abs_tau1_nm",
        "max_abs_tau2_nm",
        "saturated_steps",
        "real_time_factor",
        "diverged",
    ] {
        rows.push(row(k, &flc[k], &pd[k]));
    }
    for k in ["held", "lift_off_s", "max_slip_mm", "placement_error_mm"] {
        rows.push(row(
            &format!("payload.{k}"),
            &flc["payload"][k],
            &pd["payload"][k],
        ));
    }
    let fmt = |v: &Value| match v {
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e4) {
                format!("{x:.3e}")
            } else {
                format!("{x:.4}")
            }
        }
        Value::Null => "-".into(),
        other => other.to_string(),
    };
    let better = |name: &str, a: &Value, b: &Value| -> &'static str {
        match (a.as_f64(), b.as_f64()) {
            (Some(x), Some(y)) if name.contains("error") || name.contains("slip") => {
                if x < y {
                    "dob-flc"
                } else if y < x {
                    "dob-pd"
                } else {
                    "tie"
                }
            }
            _ => "",
        }
    };
    let mut md = String::from("| metric | dob-flc | dob-pd | lower |\n|---|---|---|---|\n");
    let mut json_rows = Vec::new();
    for (name, a, b) in &rows {
        md.push_str(&format!(
            "| {name} | {} | {} | {} |\n",
            fmt(a),
            fmt(b),
            better(name, a, b)
        ));
        json_rows.push(json!({"metric": name, "dob-flc": a, "dob-pd": b}));
    }
    let wins = rows
        .iter()
        .filter(|(n, a, b)| better(n, a, b) == "dob-flc")
        .count();
    let losses = rows
        .iter()
        .filter(|(n, a, b)| better(n, a, b) == "dob-pd")
        .count();
    md.push_str(&format!(
        "\nLower error in {wins} metrics for dob-flc, in {losses} for dob-pd.\n"
    ));
    (
        json!({"rows": json_rows, "flc_lower": wins, "pd_lower": losses}),
        md,
    )
}
