//! `summary.json`: the schema is documented in `docs/outputs.md`.

use serde::Serialize;
use serde_json::{Map, Value, json};
use uam_control::config::COORDINATES;
use uam_sim::runner::RunOutput;

use crate::simulate::Prepared;

/// Names of the task-space coordinates.
pub const TASK: [&str; 6] = ["x_e", "y_e", "z_e", "psi_e", "theta_e", "phi_e"];

fn keyed(names: &[&str], values: &[f64]) -> Value {
    Value::Object(
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect::<Map<_, _>>(),
    )
}

/// Payload section.
#[derive(Debug, Serialize)]
struct PayloadSummary {
    held: bool,
    lift_off_s: Option<f64>,
    max_slip_mm: Option<f64>,
    placement_error_mm: Option<f64>,
    placed_s: Option<f64>,
    max_contact_force_n: Option<f64>,
    mean_contact_force_n: Option<f64>,
}

/// Builds the summary of a (possibly partial) run.
pub fn summary(p: &Prepared, out: &RunOutput) -> Value {
    let st = &out.stats;
    let rtf = if out.wall_time > 0.0 {
        out.sim_time / out.wall_time
    } else {
        f64::INFINITY
    };
    let pl = &out.payload;
    let payload = pl.present.then_some(PayloadSummary {
        held: pl.held,
        lift_off_s: pl.lift_off_s,
        max_slip_mm: pl.max_slip_mm,
        placement_error_mm: pl.placement_error_mm,
        placed_s: pl.placed_s,
        max_contact_force_n: pl.max_contact_force_n,
        mean_contact_force_n: pl.mean_contact_force_n,
    });
    let finite = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({
        "scene": p.scene.name,
        "controller": p.controller.kind.name(),
        "seed": p.scene.seed,
        "engine": p.scene.engine.name(),
        "robot": p.robot_path,
        "sim_time_s": out.sim_time,
        "duration_s": p.scene.duration,
        "steps": out.steps,
        "wall_time_s": out.wall_time,
        "real_time_factor": finite(rtf),
        "rms_error": keyed(&COORDINATES, &st.rms()),
        "max_abs_error": keyed(&COORDINATES, &st.max_abs),
        "task_rms_error": keyed(&TASK, &st.task_rms()),
        "max_rotor_thrust_n": finite(st.max_thrust),
        "min_rotor_thrust_n": finite(st.min_thrust),
        "max_abs_tau1_nm": st.max_tau1,
        "max_abs_tau2_nm": st.max_tau2,
        "saturated_steps": st.saturated_steps,
        "payload": payload,
        "diverged": out.diverged.is_some(),
        "divergence_reason": out.diverged,
        "events": out.events.iter().map(|e| json!({"time": e.time, "kind": e.kind.name(), "detail": e.detail})).collect::<Vec<_>>(),
    })
}
