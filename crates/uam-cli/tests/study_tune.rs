//! `uam study` writes its paired comparison (study.json read back, report.md with a verdict per
//! metric, study.png) from a resumable sweep; `uam tune` never ends above the untuned gains'
//! cost, improves it on a quick problem, and writes a gains file that `run`, `compare` and
//! `sweep` accept. Short runs of the paper scene on the analytic engine.

mod common;

use std::path::Path;

use serde_json::Value;

use common::{fresh, ok_json, read_json, uam};

#[test]
fn a_study_compares_every_metric_over_paired_seeds() {
    let d = fresh("study");
    let out = d.to_str().unwrap();
    let args = [
        "study",
        "scenes/paper.toml",
        "--seeds",
        "8",
        "--out",
        out,
        "--engine",
        "analytic",
        "--duration",
        "3",
        "--resamples",
        "500",
    ];
    let v = ok_json(&uam(&args));
    assert_eq!(v["seeds"], 8);
    let s: Value = read_json(&d.join("study.json"));
    let metrics = s["study"]["metrics"].as_array().unwrap();
    let names: Vec<&str> = metrics
        .iter()
        .map(|m| m["metric"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"task_rms_x_e") && names.contains(&"complete"));
    assert!(
        !names.contains(&"real_time_factor"),
        "timing is not a metric"
    );
    let x = metrics
        .iter()
        .find(|m| m["metric"] == "task_rms_x_e")
        .unwrap();
    assert_eq!(x["pairs"], 8);
    let (mean, ci) = (&x["dob-flc"]["mean"], &x["dob-flc"]["ci"]);
    assert!(ci["lo"].as_f64().unwrap() <= mean.as_f64().unwrap());
    assert!(mean.as_f64().unwrap() <= ci["hi"].as_f64().unwrap());
    let p = x["wilcoxon"]["p_value"].as_f64().unwrap();
    assert!(p > 0.0 && p <= 1.0);
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    for m in &names {
        assert!(report.contains(&format!("- `{m}`: ")), "{m}");
    }
    assert!(
        report.contains("DOb-FLC better")
            || report.contains("DOb-FLC worse")
            || report.contains("no difference")
    );
    assert!(d.join("study.png").is_file());
    assert_eq!(
        std::fs::read_to_string(d.join("runs.csv"))
            .unwrap()
            .lines()
            .count(),
        1 + 16
    );
    // The same command again resumes: no run is repeated, the same study comes out.
    let again = uam(&args);
    ok_json(&again);
    assert!(String::from_utf8_lossy(&again.stderr).contains("16 of 16 runs already done"));
    let s2: Value = read_json(&d.join("study.json"));
    assert_eq!(s2["study"], s["study"]);
}

#[test]
fn tuning_improves_the_objective_and_its_gains_are_accepted() {
    let d = fresh("tune");
    let out = d.to_str().unwrap();
    let v = ok_json(&uam(&[
        "tune",
        "scenes/paper.toml",
        "--controller",
        "dob-pd",
        "--out",
        out,
        "--duration",
        "4",
        "--budget",
        "12",
        "--particles",
        "4",
        "--seeds",
        "1000..1001",
        "--holdout",
        "2000..2002",
        "--no-rapier",
    ]));
    let (default, tuned) = (
        v["train"]["default"].as_f64().unwrap(),
        v["train"]["tuned"].as_f64().unwrap(),
    );
    assert!(tuned < default, "tuned {tuned} vs untuned {default}");
    assert!(v["holdout"]["tuned"].as_f64().is_some());
    let csv = std::fs::read_to_string(d.join("tune.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 12, "every evaluation is a row");
    assert!(
        csv.starts_with("restart,eval,generation,cost,tracking,saturated,diverged,dropped,kp.x,")
    );
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",kd.theta2,cost_s1000,digest")
    );
    assert!(d.join("convergence.png").is_file());
    let t: Value = read_json(&d.join("tune.json"));
    assert_eq!(t["evaluations"], 12);
    assert_eq!(t["complete"], true);
    // The gains file is accepted by run and sweep, and changes the run.
    let gains = d.join("gains.toml");
    let g = gains.to_str().unwrap();
    let plain = fresh("plain");
    let with = fresh("with");
    for (dir, extra) in [(&plain, None), (&with, Some(g))] {
        let mut args = vec![
            "run",
            "scenes/paper.toml",
            "--out",
            dir.to_str().unwrap(),
            "--duration",
            "1",
            "--controller",
            "dob-pd",
        ];
        if let Some(g) = extra {
            args.extend(["--gains", g]);
        }
        ok_json(&uam(&args));
    }
    let rms = |dir: &Path| -> Value {
        let s: Value = read_json(&dir.join("summary.json"));
        s["rms_error"].clone()
    };
    assert_ne!(rms(&plain), rms(&with));
    ok_json(&uam(&[
        "sweep",
        "scenes/paper.toml",
        "--out",
        fresh("gsweep").to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "1",
        "--seeds",
        "0..1",
        "--gains",
        g,
    ]));
}
