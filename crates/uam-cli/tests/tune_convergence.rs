//! `uam tune` converges and shows it: `tune.json` says why each restart stopped and whether the
//! restarts agree on held-out seeds; an interrupted or killed tuning resumed into its folder
//! equals an uninterrupted one; a tuning over one `--vary` condition equals the plain tuning;
//! a folder of another tuning is refused, and a larger budget continues a tuning. Short runs on the analytic engine.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use common::{error_line, fresh, ok_json, read_json, uam, uam_command};

/// A tuning of a few seconds: `restarts` restarts of at most `budget` evaluations (4
/// particles) on one training seed of 20 s of the paper scene.
fn tuning(out: &Path, budget: &str, restarts: &str) -> Vec<String> {
    [
        "tune",
        "scenes/paper.toml",
        "--controller",
        "dob-pd",
        "--engine",
        "analytic",
        "--duration",
        "20",
        "--budget",
        budget,
        "--particles",
        "4",
        "--restarts",
        restarts,
        "--seeds",
        "1000..1001",
        "--holdout",
        "2000..2002",
        "--no-rapier",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

/// The tuning of the interruption tests: 2 restarts of at most 60 evaluations.
fn args(out: &Path) -> Vec<String> {
    tuning(out, "60", "2")
}

fn run(a: &[String]) -> std::process::Output {
    uam(&a.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The gains file without its comment header (which names the command and so the folder).
fn gains_body(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("gains.toml"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Spawns `uam a`, waits until its stderr shows `needle`, then sends `sig`; its exit code.
fn interrupt_at(a: &[String], needle: &str, sig: &str) -> Option<i32> {
    let mut child: Child = uam_command(&a.iter().map(String::as_str).collect::<Vec<_>>())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("uam starts");
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for l in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    let start = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_millis(100)) {
            Ok(l) if l.contains(needle) => break,
            Ok(_) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                assert!(child.try_wait().unwrap().is_none(), "uam ended early");
            }
            Err(e) => panic!("stderr closed before `{needle}`: {e}"),
        }
        assert!(start.elapsed() < Duration::from_secs(120), "no `{needle}`");
    }
    let ok = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .expect("kill runs")
        .success();
    assert!(ok);
    child.wait().unwrap().code()
}

#[test]
fn a_resumed_tuning_equals_an_uninterrupted_one() {
    let whole = fresh("tune-whole");
    ok_json(&run(&args(&whole)));
    let reference: Value = read_json(&whole.join("tune.json"));
    for (sig, code) in [("INT", Some(130)), ("KILL", None)] {
        let dir = fresh(&format!("tune-resumed-{sig}"));
        let a = args(&dir);
        let got = interrupt_at(&a, "restart 0: generation 2,", sig);
        assert_eq!(got, code, "SIG{sig}");
        let rows = std::fs::read_to_string(dir.join("tune.csv")).unwrap();
        assert!(
            rows.lines().count() > 8,
            "SIG{sig}: the evaluations done are kept"
        );
        if sig == "INT" {
            let t: Value = read_json(&dir.join("tune.json"));
            assert_eq!(t["complete"], false);
            assert_eq!(t["report"], "not run");
            assert_eq!(t["restarts"][0]["stop"], "interrupted");
        }
        let o = run(&a);
        let v = ok_json(&o);
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("evaluations read back from tune.csv"),
            "SIG{sig}"
        );
        assert_eq!(
            std::fs::read_to_string(dir.join("tune.csv")).unwrap(),
            std::fs::read_to_string(whole.join("tune.csv")).unwrap(),
            "SIG{sig}: tune.csv"
        );
        assert_eq!(gains_body(&dir), gains_body(&whole), "SIG{sig}: gains.toml");
        let t: Value = read_json(&dir.join("tune.json"));
        for k in ["restarts", "train", "holdout", "agreement", "tuned_gains"] {
            assert_eq!(t[k], reference[k], "SIG{sig}: tune.json {k}");
        }
        assert_eq!(v["evaluations"], reference["evaluations"]);
    }
}

#[test]
fn tune_json_says_why_each_restart_stopped_and_whether_the_restarts_agree() {
    let dir = fresh("tune-stops");
    let mut a = args(&dir);
    // A loose rule (any improvement below 50 % over one generation counts as none) stops
    // each restart early; the strict default would need more than this budget.
    a.extend(["--tol", "0.5", "--patience", "1", "--agree", "50%"].map(String::from));
    let v = ok_json(&run(&a));
    let t: Value = read_json(&dir.join("tune.json"));
    let restarts = t["restarts"].as_array().unwrap();
    assert_eq!(restarts.len(), 2);
    for r in restarts {
        assert_eq!(r["stop"], "converged", "{r}");
        assert_eq!(r["stop_generation"], 1, "{r}");
        assert_eq!(r["evaluations"], 8, "{r}");
        assert!(r["holdout"]["cost"].as_f64().is_some());
    }
    assert_eq!(restarts[1]["seed"], 2);
    let g = &t["agreement"];
    assert!(g["spread_holdout"].as_f64().unwrap() <= 0.5);
    assert_eq!(g["converged"], true);
    assert_eq!(v["converged"], true);
    let chosen = g["chosen_restart"].as_u64().unwrap() as usize;
    let ho: Vec<f64> = g["holdout_costs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    assert!(
        ho.iter().all(|c| ho[chosen] <= *c),
        "the lowest held-out cost is chosen"
    );
    assert_eq!(t["tuned_gains"], restarts[chosen]["tuned_gains"]);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("| 0 | 1 | converged | 1 |"), "{report}");
    assert!(report.contains("**Converged**"), "{report}");
    assert!(dir.join("convergence.png").is_file());
    // The strict default stops by its budget here, and says so.
    let strict = fresh("tune-budget");
    ok_json(&run(&tuning(&strict, "12", "1")));
    let t: Value = read_json(&strict.join("tune.json"));
    assert_eq!(t["restarts"][0]["stop"], "budget");
    assert_eq!(t["restarts"][0]["stop_generation"], 2);
}

#[test]
fn a_tuning_over_one_condition_equals_the_plain_tuning() {
    let plain = fresh("tune-plain");
    let one = fresh("tune-one-condition");
    ok_json(&run(&tuning(&plain, "16", "1")));
    let mut b = tuning(&one, "16", "1");
    // The scene's own wind speed.
    b.extend(["--vary", "wind.mean_speed=3"].map(String::from));
    ok_json(&run(&b));
    // The rows without their digest, which seals each row to its own tuning (the two specs
    // differ by their `--vary`).
    let rows = |d: &Path| -> Vec<String> {
        std::fs::read_to_string(d.join("tune.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.rsplit_once(',').unwrap().0.to_string())
            .collect()
    };
    assert_eq!(rows(&one), rows(&plain));
    assert_eq!(gains_body(&one), gains_body(&plain));
    let (p, o): (Value, Value) = (
        read_json(&plain.join("tune.json")),
        read_json(&one.join("tune.json")),
    );
    assert_eq!(o["train"], p["train"]);
    assert_eq!(o["holdout"], p["holdout"]);
    assert_eq!(
        o["conditions"][0]["values"]["wind.mean_speed"].as_f64(),
        Some(3.0)
    );
    let header = std::fs::read_to_string(one.join("tune.csv")).unwrap();
    assert!(
        header
            .lines()
            .next()
            .unwrap()
            .ends_with(",cost_s1000-v0,digest")
    );
    assert!(one.join("scenes/train-v0.toml").is_file());
}

#[test]
fn a_folder_of_another_tuning_is_refused_and_a_larger_budget_goes_on() {
    let dir = fresh("tune-other");
    let a = tuning(&dir, "8", "1");
    ok_json(&run(&a));
    let mut b = a.clone();
    b.extend(["--seed", "7"].map(String::from));
    let o = run(&b);
    assert_eq!(o.status.code(), Some(2));
    let line = error_line(&o);
    assert!(
        line.contains("holds a different tuning (search differs"),
        "{line}"
    );
    // A larger budget goes on from the evaluations done and ends where a tuning with that
    // budget from the start ends; a lower one is refused.
    let o = run(&tuning(&dir, "16", "1"));
    ok_json(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("8 evaluations read back"));
    let whole = fresh("tune-other-whole");
    ok_json(&run(&tuning(&whole, "16", "1")));
    assert_eq!(
        std::fs::read_to_string(dir.join("tune.csv")).unwrap(),
        std::fs::read_to_string(whole.join("tune.csv")).unwrap()
    );
    let lower = run(&tuning(&dir, "8", "1"));
    assert_eq!(lower.status.code(), Some(2));
    assert!(error_line(&lower).contains("may raise its budget, not lower it"));
}
