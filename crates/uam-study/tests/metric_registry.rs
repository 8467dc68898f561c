//! The metric registry is the one home of the metrics: it drives `runs.csv`'s header (the
//! documented one, in order), every registered getter reads its own field of `summary.json`
//! (a metric added to the registry with a copied getter, or a summary field read twice, fails
//! here), and every verdict of `uam study` and `uam compare` follows the metric's direction.

use std::path::Path;

use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_run::compare;
use uam_run::metric::{Better, Kind, Metric};
use uam_run::scene::EngineKind;
use uam_run::summary::RunSummary;
use uam_sim::run_types::StopKind;
use uam_study::run_table::{RunRow, columns};
use uam_study::study::{Lineup, StudyOptions, Verdict, study};

/// `runs.csv`'s header as `docs/studies.md` documents it (no varied key).
const DOCUMENTED_HEADER: &str = "run_id,seed,controller,engine,complete,stop,held,placed,max_slip_mm,placement_error_mm,rms_x,rms_y,rms_z,rms_psi,rms_theta,rms_phi,rms_theta1,rms_theta2,task_rms_x_e,task_rms_y_e,task_rms_z_e,task_rms_psi_e,task_rms_theta_e,task_rms_phi_e,max_rotor_thrust_n,max_abs_tau1_nm,max_abs_tau2_nm,saturated_steps,tool_rms_position,tool_rms_orientation,force_rms_error_n,force_max_error_n,force_peak_n,force_contact_losses,force_slip_mm,force_contact_slip_mm,force_touchdown_peak_n,real_time_factor";

#[test]
fn the_runs_header_is_the_registry_in_order_and_the_documented_one() {
    let header = columns(&[]);
    assert_eq!(header.join(","), DOCUMENTED_HEADER);
    // After the four identifying columns, the registry's names in order, with `stop` after
    // `complete`.
    let mut names: Vec<String> = Metric::all().into_iter().map(Metric::name).collect();
    names.insert(1, "stop".into());
    assert_eq!(header[4..], names[..]);
    let docs = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/studies.md"),
    )
    .unwrap();
    let flat = docs.split_whitespace().collect::<Vec<_>>().join(" ");
    for m in Metric::all() {
        assert!(
            flat.contains(&m.name()),
            "{} is not in docs/studies.md",
            m.name()
        );
    }
    // Names are distinct and every metric has a unit.
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len());
    assert!(Metric::all().iter().all(|m| !m.def().unit.is_empty()));
}

/// A summary whose every number is distinct.
fn summary_json() -> Value {
    let named = |names: &[&str], base: f64| -> Value {
        let mut m = serde_json::Map::new();
        for (i, n) in names.iter().enumerate() {
            m.insert(n.to_string(), json!(base + 0.01 * i as f64));
        }
        Value::Object(m)
    };
    let coords = uam_model::record::COORDINATES;
    let task = uam_model::record::TASK;
    json!({
        "scene": "t", "scene_file": "t.toml", "scene_hash": "sha256:0", "controller": "dob-flc",
        "seed": 3, "engine": "analytic", "robot": "r.urdf", "complete": true,
        "stop": {"kind": "completed", "reason": "done", "time_s": 1.5},
        "sim_time_s": 1.25, "duration_s": 1.75, "steps": 11, "frames": 13, "wall_time_s": 0.5,
        "real_time_factor": 2.5,
        "rms_error": named(&coords, 3.0), "max_abs_error": named(&coords, 4.0),
        "task_rms_error": named(&task, 5.0),
        "tool_rms_error": {"position_m": 5.5, "orientation_rad": 5.75},
        "force": {"set_point_n": 2.0, "rms_error_n": 10.5, "max_error_n": 10.25,
                  "mean_n": 10.75, "peak_n": 11.5, "touchdown_peak_n": 11.625, "contact_losses": 3, "slip_mm": 11.25,
                  "contact_slip_mm": 11.75,
                  "contact_at_end": false, "last_contact_s": 12.5},
        "max_rotor_thrust_n": 6.5, "min_rotor_thrust_n": 6.25, "max_abs_tau1_nm": 7.5,
        "max_abs_tau2_nm": 7.25, "saturated_steps": 17,
        "payload": {"held": true, "lift_off_s": 8.5, "max_slip_mm": 8.25,
                    "placement_error_mm": 8.75, "placed": false, "placed_s": 9.5,
                    "max_contact_force_n": 9.25, "mean_contact_force_n": 9.75},
        "events": [], "events_dropped": 0, "files": []
    })
}

/// Every number or boolean leaf of `v`, as a JSON pointer.
fn leaves(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => m
            .iter()
            .for_each(|(k, x)| leaves(x, format!("{at}/{k}"), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| leaves(x, format!("{at}/{i}"), out)),
        Value::Number(_) | Value::Bool(_) => out.push(at),
        _ => {}
    }
}

fn read_all(v: &Value) -> Vec<Option<f64>> {
    let s: RunSummary = serde_json::from_value(v.clone()).unwrap();
    Metric::all().into_iter().map(|m| m.read(&s)).collect()
}

#[test]
fn every_registered_getter_reads_its_own_field_of_the_summary() {
    let base = summary_json();
    let before = read_all(&base);
    assert!(before.iter().all(Option::is_some), "{before:?}");
    let mut paths = Vec::new();
    leaves(&base, String::new(), &mut paths);
    // For each metric, the summary fields whose change changes it.
    let mut read_by: Vec<Vec<String>> = vec![Vec::new(); before.len()];
    for p in &paths {
        let mut v = base.clone();
        let x = v.pointer_mut(p).unwrap();
        *x = match x {
            Value::Bool(b) => json!(!*b),
            Value::Number(n) if n.is_u64() => json!(n.as_u64().unwrap() + 1),
            Value::Number(n) => json!(n.as_f64().unwrap() * 2.0 + 1.0),
            _ => unreachable!(),
        };
        for (i, (a, b)) in before.iter().zip(read_all(&v)).enumerate() {
            if *a != b {
                read_by[i].push(p.clone());
            }
        }
    }
    let mut seen: Vec<&String> = Vec::new();
    for (m, fields) in Metric::all().into_iter().zip(&read_by) {
        assert_eq!(fields.len(), 1, "{} reads {fields:?}", m.name());
        assert!(
            !seen.contains(&&fields[0]),
            "{} reads {} again",
            m.name(),
            fields[0]
        );
        seen.push(&fields[0]);
    }
    // And a row of runs.csv holds exactly what the registry reads.
    let s: RunSummary = serde_json::from_value(base).unwrap();
    let row = RunRow::new("s3-dob-flc", ControllerKind::DobFlc, &[], &s);
    assert_eq!(row.metrics, before);
}

/// Paired rows over 10 seeds where DOb-FLC is better on every directed metric (`flc_better`)
/// or worse on every one, and lower (or higher) on the others.
fn rows(flc_better: bool) -> Vec<RunRow> {
    let metrics = Metric::all();
    let mut rows = Vec::new();
    for seed in 0..10u64 {
        for k in [ControllerKind::DobFlc, ControllerKind::DobPd] {
            let values = metrics
                .iter()
                .map(|m| {
                    let d = m.def();
                    // The baseline's value; DOb-FLC's differs by a seed-dependent step.
                    let (base, step) = match d.kind {
                        Kind::Boolean => (0.0, 1.0),
                        _ => (10.0, 1.0 + seed as f64 / 10.0),
                    };
                    let up = match d.better {
                        Better::Higher => flc_better,
                        Better::Lower => !flc_better,
                        Better::Neither => !flc_better,
                    };
                    let v = if k == ControllerKind::DobPd {
                        if d.kind == Kind::Boolean && !up {
                            1.0
                        } else {
                            base
                        }
                    } else if d.kind == Kind::Boolean {
                        if up { 1.0 } else { 0.0 }
                    } else if up {
                        base + step
                    } else {
                        base - step
                    };
                    Some(v)
                })
                .collect();
            rows.push(RunRow {
                run_id: format!("s{seed}-{}", k.name()),
                seed,
                controller: k,
                engine: EngineKind::Analytic,
                values: Vec::new(),
                stop: StopKind::Completed,
                metrics: values,
            });
        }
    }
    rows
}

#[test]
fn every_verdict_follows_the_metrics_direction() {
    let o = StudyOptions {
        resamples: 200,
        ..StudyOptions::default()
    };
    for flc_better in [true, false] {
        let s = study(&rows(flc_better), &Lineup::default(), &o);
        assert_eq!(s.metrics.len(), Metric::all().len() - 1, "timing left out");
        for m in &s.metrics {
            let def = Metric::by_name(&m.metric).unwrap().def();
            let want = match (def.better, flc_better) {
                (Better::Neither, true) => Verdict::Lower,
                (Better::Neither, false) => Verdict::Higher,
                (_, true) => Verdict::Better,
                (_, false) => Verdict::Worse,
            };
            assert_eq!(m.verdict, want, "{}", m.metric);
            assert_eq!(m.better_is, def.better);
            // A win is DOb-FLC better (lower where no direction is better).
            let win = if flc_better { 1.0 } else { 0.0 };
            assert_eq!(m.win_rate, Some(win), "{}", m.metric);
            assert!(
                m.verdict_line(o.margin)
                    .starts_with(&want.words(ControllerKind::DobFlc)),
                "{}",
                m.verdict_line(o.margin)
            );
        }
        // `held` and `placed`: the higher controller is the better one.
        for name in ["held", "placed", "complete"] {
            let m = s.metrics.iter().find(|m| m.metric == name).unwrap();
            let flc = m.of_controller().unwrap().mean;
            let pd = m.of_baseline().unwrap().mean;
            assert_eq!(flc > pd, m.verdict == Verdict::Better, "{name}");
        }
    }
}

#[test]
fn compare_calls_the_better_controller_by_the_metrics_direction() {
    let mut flc: RunSummary = serde_json::from_value(summary_json()).unwrap();
    let mut pd = flc.clone();
    // DOb-FLC: lower task error (better), higher thrust (no direction), held where DOb-PD
    // dropped (better), more saturation (worse).
    flc.task_rms_error.values[0] = 1.0;
    pd.task_rms_error.values[0] = 2.0;
    flc.max_rotor_thrust_n = Some(9.0);
    pd.max_rotor_thrust_n = Some(8.0);
    flc.payload.as_mut().unwrap().held = true;
    pd.payload.as_mut().unwrap().held = false;
    flc.saturated_steps = 20;
    pd.saturated_steps = 10;
    let t = compare::table(&[("dob-flc", &flc), ("dob-pd", &pd)]);
    let better = |name: &str| t.rows.iter().find(|r| r.metric == name).unwrap().better();
    assert_eq!(better("task_rms_x_e"), Some("dob-flc"));
    assert_eq!(better("held"), Some("dob-flc"));
    assert_eq!(better("saturated_steps"), Some("dob-pd"));
    assert_eq!(better("max_rotor_thrust_n"), None);
    assert_eq!(better("real_time_factor"), None, "a timing is no win");
    assert_eq!(better("task_rms_y_e"), Some("tie"));
    assert_eq!(
        (t.better_count("dob-flc"), t.better_count("dob-pd")),
        (2, 1)
    );
    let names: Vec<String> = t.rows.iter().map(|r| r.metric.clone()).collect();
    let registry: Vec<String> = Metric::all().into_iter().map(Metric::name).collect();
    assert_eq!(names, registry);
}
