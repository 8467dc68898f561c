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

/// A command whose stderr is read line by line as it runs (to wait for a phase's marker).
struct Watched {
    child: Child,
    lines: std::sync::mpsc::Receiver<String>,
    seen: Vec<String>,
}

impl Watched {
    fn spawn(args: &[&str]) -> Self {
        let mut child = uam_command(args)
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("uam starts");
        let stderr = child.stderr.take().unwrap();
        let (tx, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            use std::io::BufRead;
            for l in std::io::BufReader::new(stderr).lines() {
                let Ok(l) = l else { break };
                if tx.send(l).is_err() {
                    break;
                }
            }
        });
        Self {
            child,
            lines,
            seen: Vec::new(),
        }
    }

    /// Waits for a stderr line containing `needle`; that line.
    fn wait_for(&mut self, needle: &str) -> String {
        let start = Instant::now();
        loop {
            match self.lines.recv_timeout(Duration::from_millis(100)) {
                Ok(l) => {
                    self.seen.push(l.clone());
                    if l.contains(needle) {
                        return l;
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    assert!(
                        self.child.try_wait().unwrap().is_none(),
                        "uam ended before `{needle}`: {:?}",
                        self.seen
                    );
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    panic!("stderr closed before `{needle}`: {:?}", self.seen)
                }
            }
            assert!(
                start.elapsed() < Duration::from_secs(300),
                "no `{needle}` after 300 s: {:?}",
                self.seen
            );
        }
    }

    /// Waits for the end: the exit code, the whole stderr and how long after `since` it ended.
    fn end(mut self, since: Instant) -> (Option<i32>, String, Duration) {
        let status = self.child.wait().unwrap();
        let took = since.elapsed();
        self.seen.extend(self.lines.iter());
        (status.code(), self.seen.join("\n"), took)
    }
}

/// The names in `dir` (none may be a temporary file).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

/// A copy of the hover scene on the analytic engine (fast: long runs in a few seconds).
fn analytic_hover(dir: &Path) -> String {
    let text = std::fs::read_to_string(common::root().join("scenes/hover.toml")).unwrap();
    let path = dir.join("hover_analytic.toml");
    std::fs::write(
        &path,
        common::edit(&text, &[("engine", Some("\"analytic\""))]),
    )
    .unwrap();
    path.to_str().unwrap().to_string()
}

/// SIGINT while `render` encodes: the unfinished MP4 (a temporary name) is removed, nothing
/// appears under the final name, the exit is 130.
#[test]
fn sigint_while_render_encodes_leaves_no_video_and_exits_130() {
    let dir = tmp("render-encode");
    let out = dir.join("v.mp4");
    let mut child = spawn(&[
        "render",
        "scenes/hover.toml",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "30",
        "--msaa",
        "4",
    ]);
    // The temporary MP4 appears when encoding starts.
    let start = Instant::now();
    while !names(&dir).iter().any(|n| n.starts_with(".v.mp4.")) {
        assert!(child.try_wait().unwrap().is_none(), "uam ended early");
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no video started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    signal(&child, "INT");
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("SIGINT") && stderr.contains("no video written"),
        "{stderr}"
    );
    assert_eq!(names(&dir), Vec::<String>::new(), "nothing is left");
}

/// A render of a very long run keeps only the video's frames (1 per simulated second here),
/// not the 100 logged per second: if it kept every frame, memory would grow by about 60 MB
/// per simulated 1000 s. SIGTERM while it simulates stops it with exit 130 and no file.
#[test]
fn a_very_long_render_holds_its_memory_and_sigterm_while_simulating_exits_130() {
    let dir = tmp("render-memory");
    let scene = analytic_hover(&dir);
    let out = dir.join("long.mp4");
    let mut w = Watched::spawn(&[
        "render",
        &scene,
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "100000",
        "--fps",
        "1",
        "--size",
        "320x240",
    ]);
    let first = w.wait_for(" t = ");
    let rss_first = resident_kib(w.child.id(), "VmRSS:");
    let mut last = first.clone();
    for _ in 0..2 {
        last = w.wait_for(" t = ");
    }
    let peak = resident_kib(w.child.id(), "VmHWM:");
    let rss_last = resident_kib(w.child.id(), "VmRSS:");
    let sim_time = |l: &str| -> f64 {
        l.split(" t = ")
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let simulated = sim_time(&last) - sim_time(&first);
    let t = Instant::now();
    signal(&w.child, "TERM");
    let (code, stderr, _) = w.end(t);
    eprintln!(
        "render: resident {} MB -> {} MB (peak {} MB) over {simulated:.0} simulated s",
        rss_first / 1024,
        rss_last / 1024,
        peak / 1024
    );
    assert_eq!(code, Some(130), "{stderr}");
    assert!(
        stderr.contains("SIGTERM") && stderr.contains("while simulating"),
        "{stderr}"
    );
    assert_eq!(names(&dir), vec!["hover_analytic.toml".to_string()]);
    assert!(simulated > 300.0, "only {simulated} s simulated: {stderr}");
    // Kept frames would add 60 kB per simulated second; the video's frames add under 1 kB.
    let growth_kib = rss_last.saturating_sub(rss_first) as f64;
    assert!(
        growth_kib < 10.0 * simulated,
        "resident grew {growth_kib} KiB over {simulated} simulated s"
    );
    assert!(peak < 200 * 1024, "peak resident {peak} KiB");
}

/// SIGTERM while `fuzzy-surface` writes its CSV: no truncated file under the final name and no
/// temporary file, exit 130.
#[test]
fn sigterm_during_fuzzy_surface_leaves_no_truncated_csv() {
    let dir = tmp("surface");
    let out = dir.join("s.csv");
    let mut child = spawn(&[
        "fuzzy-surface",
        "--n",
        "2001",
        "--out",
        out.to_str().unwrap(),
    ]);
    let start = Instant::now();
    while !names(&dir).iter().any(|n| n.starts_with(".s.csv.")) {
        assert!(child.try_wait().unwrap().is_none(), "uam ended early");
        assert!(start.elapsed() < Duration::from_secs(300), "no CSV started");
        std::thread::sleep(Duration::from_millis(5));
    }
    signal(&child, "TERM");
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("SIGTERM"), "{stderr}");
    assert_eq!(names(&dir), Vec::<String>::new(), "nothing is left");
}

/// SIGINT during `tune`'s held-out report, after the search finished: `gains.toml` and
/// `tune.json` are written (the report marked interrupted), exit 130.
#[test]
fn sigint_during_the_tune_report_keeps_the_tuned_gains() {
    let dir = common::fresh("tune-report");
    let mut w = Watched::spawn(&[
        "tune",
        "scenes/hover.toml",
        "--controller",
        "dob-pd",
        "--engine",
        "analytic",
        "--out",
        dir.to_str().unwrap(),
        "--duration",
        "0.5",
        "--budget",
        "4",
        "--particles",
        "2",
        "--seeds",
        "1000..1001",
        "--holdout",
        "2000..12000",
        "--no-rapier",
    ]);
    w.wait_for("held-out seeds");
    std::thread::sleep(Duration::from_millis(300));
    let t = Instant::now();
    signal(&w.child, "INT");
    let (code, stderr, _) = w.end(t);
    assert_eq!(code, Some(130), "{stderr}");
    assert!(
        stderr.contains("SIGINT") && stderr.contains("during the report"),
        "{stderr}"
    );
    let gains = std::fs::read_to_string(dir.join("gains.toml")).unwrap();
    assert!(
        gains.contains("[controller]") || gains.contains("kp"),
        "{gains}"
    );
    let t: Value = read_json(&dir.join("tune.json"));
    assert_eq!(t["report"], "interrupted");
    assert_eq!(t["complete"], false);
    assert_eq!(t["evaluations"], 4);
    assert!(t["holdout"].is_null());
    assert!(t["tuned_gains"].is_array() || t["tuned_gains"].is_object());
}

/// SIGINT during `study`'s bootstrap ends it within about a second (it checks every few
/// hundred resamples); the runs stay in runs.csv and the same command resumes.
#[test]
fn sigint_during_the_study_bootstrap_ends_it_quickly_and_keeps_the_runs() {
    let dir = common::fresh("study-bootstrap");
    let out = dir.to_str().unwrap();
    let args = |resamples: &'static str| {
        vec![
            "study",
            "scenes/hover.toml",
            "--engine",
            "analytic",
            "--out",
            out,
            "--duration",
            "0.5",
            "--seeds",
            "0..40",
            "--resamples",
            resamples,
        ]
    };
    let mut w = Watched::spawn(&args("1000000"));
    w.wait_for("study: statistics of 80 runs");
    std::thread::sleep(Duration::from_millis(500));
    let t = Instant::now();
    signal(&w.child, "INT");
    let (code, stderr, took) = w.end(t);
    eprintln!(
        "the bootstrap ended {:.3} s after SIGINT",
        took.as_secs_f64()
    );
    assert_eq!(code, Some(130), "{stderr}");
    assert!(
        stderr.contains("SIGINT") && stderr.contains("resumes"),
        "{stderr}"
    );
    assert!(took < Duration::from_secs(5), "{took:?}");
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 80);
    assert!(!dir.join("study.json").exists());
    let again = common::uam(&args("200"));
    common::assert_ok(&again);
    assert!(String::from_utf8_lossy(&again.stderr).contains("80 of 80 runs already done"));
    assert!(dir.join("study.json").is_file());
}
