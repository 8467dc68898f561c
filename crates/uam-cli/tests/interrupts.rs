//! An interrupted run keeps what it computed: SIGINT or SIGTERM stops the loop at the next
//! control period, the CSV ends on a whole row, `summary.json` says `complete: false` with the
//! signal, the process exits 130; and a very long run holds its memory steady (nothing is kept
//! per frame).

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use common::{read_json, tmp, uam_command};

fn spawn(args: &[&str]) -> Child {
    uam_command(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("uam starts")
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .expect("kill runs")
        .success();
    assert!(ok, "kill -{sig} failed");
}

/// Waits until the run has written at least `rows` CSV rows (so it is inside its loop).
fn wait_for_rows(csv: &Path, rows: usize, child: &mut Child) {
    let start = Instant::now();
    loop {
        if let Ok(t) = std::fs::read_to_string(csv)
            && t.lines().count() > rows
        {
            return;
        }
        assert!(child.try_wait().unwrap().is_none(), "uam ended early");
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no rows after 120 s"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn resident_kib(pid: u32, key: &str) -> u64 {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    s.lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{key} in /proc/{pid}/status"))
}

fn check_interrupted(dir: &Path, child: Child, sig: &str) -> Value {
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains(sig), "{stderr}");
    let s: Value = read_json(&dir.join("summary.json"));
    assert_eq!(s["complete"], false);
    assert_eq!(s["stop"]["kind"], "interrupted");
    assert!(s["stop"]["reason"].as_str().unwrap().contains(sig));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert!(csv.ends_with('\n'), "the CSV ends on a whole row");
    let mut lines = csv.lines();
    let width = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for (i, l) in lines.enumerate() {
        assert_eq!(l.split(',').count(), width, "row {} of the CSV", i + 2);
        rows += 1;
    }
    assert_eq!(s["frames"].as_u64().unwrap() as usize, rows);
    let t = s["stop"]["time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < s["duration_s"].as_f64().unwrap(), "{t}");
    // Every listed file exists and no temporary file is left.
    for f in s["files"].as_array().unwrap() {
        assert!(dir.join(f.as_str().unwrap()).is_file(), "{f}");
    }
    for e in std::fs::read_dir(dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!n.ends_with(".tmp"), "temporary file {n} left");
    }
    s
}

#[test]
fn sigint_stops_the_paper_run_with_every_output_written_and_exit_130() {
    let dir = tmp("sigint");
    let out = dir.to_str().unwrap();
    let mut child = spawn(&["run", "scenes/paper.toml", "--out", out]);
    wait_for_rows(&dir.join("timeseries.csv"), 50, &mut child);
    signal(&child, "INT");
    let s = check_interrupted(&dir, child, "SIGINT");
    // The plots of what was computed are there too.
    assert!(dir.join("quadrotor.png").is_file());
    assert!(s["files"].as_array().unwrap().len() >= 7, "{}", s["files"]);
}

#[test]
fn sigterm_stops_a_comparison_with_the_first_run_kept() {
    let dir = tmp("sigterm");
    let out = dir.to_str().unwrap();
    let mut child = spawn(&[
        "compare",
        "scenes/hover.toml",
        "--out",
        out,
        "--duration",
        "600",
    ]);
    wait_for_rows(&dir.join("dob-flc/timeseries.csv"), 50, &mut child);
    signal(&child, "TERM");
    check_interrupted(&dir.join("dob-flc"), child, "SIGTERM");
    assert!(!dir.join("dob-pd").exists(), "the second run never started");
}

/// A 1e5 s run: if frames were kept, memory would grow by about 60 MB per simulated 1000 s.
#[test]
fn a_very_long_run_stays_under_200_mb_resident() {
    let dir = tmp("memory");
    let out = dir.to_str().unwrap();
    let mut child = spawn(&[
        "run",
        "scenes/hover.toml",
        "--out",
        out,
        "--duration",
        "1e5",
    ]);
    wait_for_rows(&dir.join("timeseries.csv"), 100, &mut child);
    std::thread::sleep(Duration::from_secs(4));
    let peak = resident_kib(child.id(), "VmHWM:");
    signal(&child, "INT");
    let s = check_interrupted(&dir, child, "SIGINT");
    eprintln!(
        "peak resident {} MB after {} s simulated",
        peak / 1024,
        s["sim_time_s"]
    );
    assert!(peak < 200 * 1024, "peak resident {peak} KiB");
}
