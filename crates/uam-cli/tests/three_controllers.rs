//! A comparison takes any number of controllers: with the test-only third kind `dob-pd-slow`
//! (feature `test-controllers` of uam-control, on in these tests), `uam study` compares each
//! controller against the baseline and `uam compare` tabulates all three, with no change to
//! either command's code. The two-controller comparison inside the three-way one is the plain
//! two-way one, number for number (only Holm's adjustment, over more tests, differs). Short runs
//! of the paper scene on the analytic engine.

mod common;

use serde_json::Value;

use common::{edited_scene, fresh, ok_json, read_json, tmp, uam};

const SLOW: &str = "dob-pd-slow";

fn study(out: &std::path::Path, extra: &[&str]) -> Value {
    let mut args = vec![
        "study",
        "scenes/paper.toml",
        "--seeds",
        "4",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "1",
        "--resamples",
        "200",
    ];
    args.extend_from_slice(extra);
    ok_json(&uam(&args))
}

/// `m` without the fields that depend on how many tests Holm adjusted over.
fn without_holm(m: &Value) -> Value {
    let mut m = m.clone();
    m.as_object_mut().unwrap().remove("p_holm");
    m
}

#[test]
fn a_three_way_study_compares_each_controller_with_the_baseline() {
    let (three, two) = (fresh("study-three"), fresh("study-two"));
    let v = study(&three, &["--controllers", "dob-flc,dob-pd-slow,dob-pd"]);
    assert_eq!(v["seeds"], 4);
    assert_eq!(v["incomplete"][SLOW], 0);
    study(&two, &[]);
    let runs = std::fs::read_to_string(three.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 3 * 4);
    assert_eq!(
        runs.lines().filter(|l| l.contains(",dob-pd-slow,")).count(),
        4
    );

    let s3 = read_json(&three.join("study.json"));
    let s2 = read_json(&two.join("study.json"));
    assert_eq!(s3["study"]["lineup"]["baseline"], "dob-pd");
    assert_eq!(s3["gains"][SLOW], Value::Null);
    let m3 = s3["study"]["metrics"].as_array().unwrap();
    let m2 = s2["study"]["metrics"].as_array().unwrap();
    let of = |who: &str| -> Vec<&Value> { m3.iter().filter(|m| m["controller"] == who).collect() };
    let (flc, slow) = (of("dob-flc"), of(SLOW));
    assert_eq!(flc.len(), m2.len());
    assert_eq!(slow.len(), m2.len());
    assert_eq!(
        flc.len() + slow.len(),
        m3.len(),
        "the baseline is not compared with itself"
    );
    for (a, b) in flc.iter().zip(m2) {
        assert_eq!(without_holm(a), without_holm(b), "{}", b["metric"]);
    }
    // Holm over twice the tests: no adjusted p below the two-way one.
    for (a, b) in flc.iter().zip(m2) {
        if let (Some(x), Some(y)) = (a["p_holm"].as_f64(), b["p_holm"].as_f64()) {
            assert!(x >= y, "{}: {x} < {y}", b["metric"]);
        }
    }
    // The baseline's values are the same rows in both comparisons.
    for (a, b) in flc.iter().zip(&slow) {
        assert_eq!(a["metric"], b["metric"]);
        if a["pairs"] == b["pairs"] {
            assert_eq!(a["dob-pd"], b["dob-pd"], "{}", a["metric"]);
        }
        assert!(b[SLOW].is_object() || b[SLOW].is_null());
    }
    let report = std::fs::read_to_string(three.join("report.md")).unwrap();
    assert!(report.contains("## DOb-FLC against DOb-PD"), "{report}");
    assert!(report.contains("## DOb-PD-slow against DOb-PD"), "{report}");
    assert!(report.contains("| metric | n | dob-pd-slow | dob-pd |"));
    assert!(report.contains("DOb-PD-slow better in "));
    for f in ["study.png", "relative.png"] {
        assert!(three.join(f).is_file(), "{f}");
    }

    // A baseline that is not compared, or named twice, is refused before any run.
    let bad = fresh("study-bad");
    for (extra, says) in [
        (
            ["--controllers", "dob-flc,dob-pd", "--baseline", SLOW],
            "--baseline",
        ),
        (
            ["--controllers", "dob-flc,dob-flc", "--baseline", "dob-flc"],
            "twice",
        ),
    ] {
        let mut args = vec!["study", "scenes/paper.toml", "--seeds", "4", "--out"];
        args.push(bad.to_str().unwrap());
        args.extend_from_slice(&extra);
        let o = uam(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(says),
            "{extra:?}"
        );
        assert!(!bad.join("runs.csv").exists());
    }
}

#[test]
fn compare_tabulates_three_controllers_with_their_own_runs() {
    let dir = tmp("compare-three");
    let scene = dir.join("paper_analytic.toml");
    std::fs::write(
        &scene,
        edited_scene("scenes/paper.toml", &[("engine", Some("\"analytic\""))]),
    )
    .unwrap();
    let (three, two) = (dir.join("three"), dir.join("two"));
    let run = |out: &std::path::Path, extra: &[&str]| -> Value {
        let mut args = vec![
            "compare",
            scene.to_str().unwrap(),
            "--duration",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        ok_json(&uam(&args))
    };
    let v = run(&three, &["--controllers", "dob-flc,dob-pd,dob-pd-slow"]);
    run(&two, &[]);
    let j = read_json(&three.join("comparison.json"));
    let rows = j["table"]["rows"].as_array().unwrap();
    // Each column is its own run's summary, read by the registry.
    let slow = read_json(&three.join("dob-pd-slow/summary.json"));
    assert_eq!(j[SLOW], slow);
    let rms = rows.iter().find(|r| r["metric"] == "rms_x").unwrap();
    assert_eq!(rms[SLOW], slow["rms_error"]["x"]);
    // Every directed row names one controller or a tie; the counts add up to those rows.
    let counts: u64 = ["flc_better", "pd_better", "pd_slow_better"]
        .iter()
        .map(|k| v[k].as_u64().unwrap())
        .sum();
    let md = std::fs::read_to_string(three.join("comparison.md")).unwrap();
    assert!(md.contains("| metric | unit | dob-flc | dob-pd | dob-pd-slow | better |"));
    let won = md
        .lines()
        .filter(|l| {
            ["dob-flc |", "dob-pd |", "dob-pd-slow |"]
                .iter()
                .any(|w| l.ends_with(w))
        })
        .count() as u64;
    assert_eq!(counts, won);
    // The first two runs are the two-way comparison's, sample for sample.
    for k in ["dob-flc", "dob-pd"] {
        let csv = |d: &std::path::Path| std::fs::read(d.join(k).join("timeseries.csv")).unwrap();
        assert!(csv(&three) == csv(&two), "{k}");
    }
    assert!(three.join("quadrotor.png").is_file());
}
