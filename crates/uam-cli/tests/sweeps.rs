//! Sweeps are reproducible, resumable and shardable: `runs.csv` does not depend on `--jobs`;
//! shards merged give the unsharded table; an interrupted sweep run again completes with every
//! row once; a folder of another sweep, shards of different sweeps, incomplete shards and
//! unknown or invalid `--vary` keys are refused (exit 2) before a run starts. Short runs of the
//! paper scene on the analytic engine (noise, wind, payload: seeds matter).

mod common;

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{assert_ok, fresh, uam, uam_command};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// `runs.csv` without its timing column (`real_time_factor`, the last).
fn table(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"real_time_factor"));
    text.lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            cells[..cells.len() - 1].join(",")
        })
        .collect()
}

/// A short paper sweep into `out`, with extra arguments.
fn sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        "scenes/paper.toml",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "3",
        "--seeds",
        "0..3",
    ];
    args.extend_from_slice(extra);
    uam(&args)
}

#[test]
fn runs_do_not_depend_on_jobs() {
    let (a, b) = (fresh("jobs1"), fresh("jobs2"));
    assert_ok(&sweep(
        &a,
        &["--jobs", "1", "--vary", "wind.mean_speed=0,4"],
    ));
    assert_ok(&sweep(
        &b,
        &["--jobs", "2", "--vary", "wind.mean_speed=0,4"],
    ));
    let (ta, tb) = (table(&a), table(&b));
    assert_eq!(ta.len(), 1 + 3 * 2 * 2);
    assert_eq!(ta, tb);
    assert!(ta[0].starts_with("run_id,seed,controller,engine,wind.mean_speed,complete,stop,held"));
    // Seeds change the noise and gusts, so rows differ between seeds.
    let metrics = |l: &str| l.split(',').skip(5).collect::<Vec<_>>().join(",");
    assert_ne!(metrics(&ta[1]), metrics(&ta[5]));
    // One varied key: the robustness plot.
    assert!(a.join("wind.mean_speed.png").is_file());
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let whole = fresh("whole");
    assert_ok(&sweep(&whole, &["--jobs", "2"]));
    let shards: Vec<PathBuf> = (0..3).map(|k| fresh(&format!("shard{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        assert_ok(&sweep(d, &["--jobs", "1", "--shard", &format!("{k}/3")]));
    }
    let merged = fresh("merged");
    let s: Vec<&str> = shards.iter().map(|d| d.to_str().unwrap()).collect();
    let mut args = vec!["sweep-merge", "--out", merged.to_str().unwrap()];
    args.extend(&s);
    assert_ok(&uam(&args));
    assert_eq!(table(&merged), table(&whole));
    // The merged folder is the whole sweep: running it again skips every run.
    let again = sweep(&merged, &["--jobs", "1"]);
    assert_ok(&again);
    assert!(
        stderr(&again).contains("6 of 6 runs already done"),
        "{}",
        stderr(&again)
    );

    // A missing shard is named.
    let o = uam(&[
        "sweep-merge",
        "--out",
        fresh("m2").to_str().unwrap(),
        s[0],
        s[2],
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("shards 1/3 not given"),
        "{}",
        stderr(&o)
    );
    // Shards of another sweep are refused.
    let other = fresh("other");
    assert_ok(&uam(&[
        "sweep",
        "scenes/paper.toml",
        "--out",
        other.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "3",
        "--seeds",
        "0..4",
        "--shard",
        "1/3",
    ]));
    let o = uam(&[
        "sweep-merge",
        "--out",
        fresh("m3").to_str().unwrap(),
        s[0],
        other.to_str().unwrap(),
        s[2],
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("different sweep (seeds differs"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_folder_of_another_sweep_or_a_bad_key_is_refused_before_any_run() {
    let d = fresh("refuse");
    assert_ok(&sweep(&d, &["--controller", "dob-pd"]));
    let o = sweep(&d, &["--controller", "both"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds a different sweep (controllers differs"),
        "{}",
        stderr(&o)
    );
    for (arg, says) in [
        ("payload.mas=0.1,0.2", "unknown field `mas`"),
        ("payload.mass=-0.1,0.2", "payload.mass"),
        ("name=1,2", "not a number"),
        ("stands[5].top[0]=1", "index 5"),
        ("seed=1,2", "--seeds"),
    ] {
        let fresh = fresh("badkey");
        let o = sweep(&fresh, &["--vary", arg]);
        assert_eq!(o.status.code(), Some(2), "{arg}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(says), "{arg}: {e}");
        assert!(!fresh.join("sweep.json").exists(), "{arg}: nothing ran");
    }
}

#[test]
fn an_interrupted_sweep_run_again_completes_with_every_row_once() {
    let d = fresh("interrupt");
    let out = d.to_str().unwrap();
    let args = [
        "sweep",
        "scenes/paper.toml",
        "--out",
        out,
        "--engine",
        "analytic",
        "--duration",
        "12",
        "--seeds",
        "0..8",
        "--jobs",
        "2",
    ];
    let mut child = uam_command(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let rows = std::fs::read_dir(d.join("rows")).map_or(0, |r| r.count());
        if rows >= 2 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before its first rows"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no rows after 60 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let ok_kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok_kill);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the same command resumes"),
        "{}",
        stderr(&o)
    );
    let first = table(&d);
    let rows = first.len() - 1;
    assert!((2..16).contains(&rows), "{rows} rows");
    let again = uam(&args);
    assert_ok(&again);
    assert!(
        stderr(&again).contains("already done"),
        "{}",
        stderr(&again)
    );
    let t = table(&d);
    assert_eq!(t.len(), 1 + 16);
    let ids: HashSet<&str> = t[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 16, "every run once");
    // The rows written before the interruption are kept as they were.
    for row in &first[1..] {
        assert!(t.contains(row), "{row}");
    }
    for e in std::fs::read_dir(&d)
        .unwrap()
        .chain(std::fs::read_dir(d.join("rows")).unwrap())
    {
        let n = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!n.ends_with(".tmp"), "temporary file {n} left");
    }
}

#[test]
fn keep_runs_writes_one_summary_per_run_and_gains_change_the_runs() {
    let d = fresh("keep");
    assert_ok(&sweep(&d, &["--keep-runs", "--controller", "dob-pd"]));
    assert_eq!(std::fs::read_dir(d.join("runs")).unwrap().count(), 3);
    let s = std::fs::read_to_string(d.join("runs/s0-dob-pd/summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&s).unwrap();
    assert_eq!(v["controller"], "dob-pd");
    assert_eq!(v["files"], serde_json::json!(["summary.json"]));
    assert!(!d.join("runs/s0-dob-pd/timeseries.csv").exists());
    // A gains file: twice the PD gains.
    let g = fresh("gains");
    std::fs::create_dir_all(&g).unwrap();
    let file = g.join("gains.toml");
    std::fs::write(
        &file,
        "[controller.pd]\nkp = [8, 8, 18, 32, 512, 512, 288, 288]\nkd = [7, 7, 11, 14, 51, 51, 43, 43]\n",
    )
    .unwrap();
    let e = fresh("gained");
    assert_ok(&sweep(
        &e,
        &["--controller", "dob-pd", "--gains", file.to_str().unwrap()],
    ));
    assert_ne!(table(&d)[1], table(&e)[1]);
    std::fs::write(&file, "[controller.pd]\nkp = [1, 2]\n").unwrap();
    let o = sweep(&fresh("badgains"), &["--gains", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--gains"), "{}", stderr(&o));
}

/// A contact scene sweeps: each run's first-period check builds the run with a one-period
/// duration, which must not trip the contact task's times (checked against the run's real
/// duration when the scene is prepared), and the force figures reach `runs.csv`. A
/// `--duration` that ends before the task's scored window does is refused, naming the field.
#[test]
fn a_contact_scene_sweeps_and_a_duration_shorter_than_its_task_is_refused() {
    let out = fresh("sweep-push");
    let o = uam(&[
        "sweep",
        "scenes/push_frictionless.toml",
        "--out",
        out.to_str().unwrap(),
        "--seeds",
        "0..1",
        "--duration",
        "12.5",
    ]);
    assert_ok(&o);
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cell = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(cell("stop"), "completed");
    let rms: f64 = cell("force_rms_error_n").parse().unwrap();
    assert!(rms > 0.0 && rms < 0.5, "force RMS error {rms} N");
    assert_eq!(cell("force_contact_losses"), "0");
    let short = fresh("push-short");
    let o = uam(&[
        "run",
        "scenes/push.toml",
        "--out",
        short.to_str().unwrap(),
        "--duration",
        "10",
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("force.hold: [7.5, 12] s must end by the run's duration (10 s)"),
        "{}",
        stderr(&o)
    );
}
