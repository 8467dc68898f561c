//! `uam study --vary` (verdicts per operating condition): a study over one value of a key is
//! the plain study, statistic for statistic; over several values each condition is the plain
//! study of its own runs, with its p-values adjusted by Holm over every value and metric, and
//! `DIR/<key>.png` drawn. Short runs of the paper scene on the analytic engine.

mod common;

use serde_json::Value;

use common::{fresh, ok_json, read_json, uam};

fn study(out: &str, seeds: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "study",
        "scenes/paper.toml",
        "--seeds",
        seeds,
        "--out",
        out,
        "--engine",
        "analytic",
        "--duration",
        "2",
        "--resamples",
        "300",
    ];
    args.extend(extra);
    ok_json(&uam(&args))
}

#[test]
fn a_study_over_one_value_is_the_plain_study() {
    let plain = fresh("cond-plain");
    let one = fresh("cond-one");
    study(plain.to_str().unwrap(), "6", &[]);
    // The scene's own wind speed: the same runs, under run ids with a variant.
    let v = study(one.to_str().unwrap(), "6", &["--vary", "wind.mean_speed=3"]);
    assert_eq!(v["conditions"].as_array().unwrap().len(), 1);
    assert_eq!(v["conditions"][0]["values"]["wind.mean_speed"], 3.0);
    let p: Value = read_json(&plain.join("study.json"));
    let c: Value = read_json(&one.join("study.json"));
    assert_eq!(c["conditions"]["conditions"][0]["study"], p["study"]);
    assert_eq!(c["conditions"]["keys"][0], "wind.mean_speed");
    // The same verdict lines, under the condition's heading.
    let plain_md = std::fs::read_to_string(plain.join("report.md")).unwrap();
    let one_md = std::fs::read_to_string(one.join("report.md")).unwrap();
    let verdicts = |md: &str| -> Vec<String> {
        md.lines()
            .filter(|l| l.starts_with("- `"))
            .map(String::from)
            .collect()
    };
    assert!(!verdicts(&plain_md).is_empty());
    assert_eq!(verdicts(&plain_md), verdicts(&one_md));
    assert!(one_md.contains("## wind.mean_speed = 3\n"));
    assert!(one.join("wind.mean_speed.png").is_file());
}

#[test]
fn each_condition_is_its_own_study_with_holm_over_all_values_and_metrics() {
    let d = fresh("cond-two");
    let out = d.to_str().unwrap();
    let v = study(out, "6", &["--vary", "payload.mass=0.1,0.2"]);
    let c: Value = read_json(&d.join("study.json"));
    let conds = c["conditions"]["conditions"].as_array().unwrap();
    assert_eq!(conds.len(), 2);
    assert_eq!(v["conditions"].as_array().unwrap().len(), 2);
    // Every p-value of every condition, and Holm's adjustment of them all by its definition:
    // the k-th smallest of m times (m - k + 1), then the running maximum, capped at 1.
    let mut all: Vec<(f64, f64)> = Vec::new();
    for cond in conds {
        for m in cond["study"]["metrics"].as_array().unwrap() {
            if let Some(p) = m["wilcoxon"]["p_value"].as_f64() {
                all.push((p, m["p_holm"].as_f64().unwrap()));
            } else {
                assert!(m["p_holm"].is_null());
            }
        }
    }
    assert_eq!(c["conditions"]["holm_tests"], all.len());
    assert!(
        all.len() > 20,
        "both conditions' metrics are tested together"
    );
    let m = all.len() as f64;
    let mut sorted = all.clone();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    // (Ties keep the order of the file, as the adjustment's stable sort does.)
    let mut running: f64 = 0.0;
    for (k, (p, holm)) in sorted.iter().enumerate() {
        running = running.max(((m - k as f64) * p).min(1.0));
        assert!(
            (holm - running).abs() < 1e-12,
            "p {p}: Holm {holm}, expected {running}"
        );
    }
    // Each condition alone is the plain study of its own seeds (p_holm aside).
    let alone = fresh("cond-alone");
    let mass = fresh("cond-alone-scene");
    std::fs::create_dir_all(&mass).unwrap();
    let text = std::fs::read_to_string(common::root().join("scenes/paper.toml"))
        .unwrap()
        .replace("mass = 0.15", "mass = 0.2");
    let scene = mass.join("paper.toml");
    std::fs::write(&scene, text).unwrap();
    let robot = common::root().join("robot/aerial_manipulator.urdf");
    ok_json(&uam(&[
        "study",
        scene.to_str().unwrap(),
        "--seeds",
        "6",
        "--out",
        alone.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "2",
        "--resamples",
        "300",
        "--robot",
        robot.to_str().unwrap(),
    ]));
    let a: Value = read_json(&alone.join("study.json"));
    let strip = |s: &Value| -> Value {
        let mut s = s.clone();
        for m in s["metrics"].as_array_mut().unwrap() {
            m["p_holm"] = Value::Null;
        }
        s
    };
    assert_eq!(strip(&conds[1]["study"]), strip(&a["study"]));
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    assert!(
        report.contains("## payload.mass = 0.1\n") && report.contains("## payload.mass = 0.2\n")
    );
    assert!(report.contains("Holm p"));
    assert!(d.join("payload.mass.png").is_file());
}
