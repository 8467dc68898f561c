//! One writer per output folder, outputs that never overwrite each other or an input, and
//! output failures that keep what was computed: a second command into a folder in use is
//! refused (exit 2) with the first's outputs intact; `--rerun DIR/timeseries.csv` is refused
//! before the run; `compare` and `tune` refuse a blocked or bad output before the first run;
//! a run whose disk fills up keeps whole CSV rows, names the first write that failed and exits
//! 4; a sweep killed by SIGKILL has its progress in `sweep.json`.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{error_line, fresh, read_json, tmp, uam, uam_command};

/// Waits until `path` exists (the first command is inside its run).
fn wait_for(path: &Path, child: &mut std::process::Child) {
    let start = Instant::now();
    while !path.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the first command ended early"
        );
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_second_command_into_a_folder_in_use_is_refused_and_the_first_keeps_its_outputs() {
    let dir = fresh("locked");
    let out = dir.to_str().unwrap();
    // Long enough to outlast the refused commands on any machine; stopped by SIGINT below.
    let mut first = uam_command(&[
        "run",
        "scenes/hover.toml",
        "--duration",
        "1e5",
        "--out",
        out,
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    wait_for(&dir.join("timeseries.csv"), &mut first);
    // Every kind of command that writes into a folder is refused while the run holds it.
    for args in [
        vec![
            "run",
            "scenes/paper.toml",
            "--duration",
            "0.05",
            "--out",
            out,
        ],
        vec![
            "sweep",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--seeds",
            "1",
            "--out",
            out,
        ],
        vec![
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--duration",
            "0.05",
            "--out",
            out,
        ],
    ] {
        let o = uam(&args);
        let line = error_line(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {line}");
        assert!(line.contains("is in use by another uam command"), "{line}");
        assert!(line.contains("pid "), "the owner is named: {line}");
    }
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run still holds the folder"
    );
    let kill = Command::new("kill")
        .args(["-INT", &first.id().to_string()])
        .status();
    assert!(kill.unwrap().success());
    let o = first.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s = read_json(&dir.join("summary.json"));
    assert_eq!(s["scene"], "hover", "the first run's summary");
    assert_eq!(s["stop"]["kind"], "interrupted");
    let rows = std::fs::read_to_string(dir.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(
        s["frames"].as_u64().unwrap() as usize,
        rows,
        "its own CSV, whole"
    );
    assert!(!dir.join("sweep.json").exists() && !dir.join("tune.csv").exists());
    // Once it ended, the folder is free again.
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--duration",
        "0.05",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", error_line(&o));
}

#[test]
fn an_output_that_would_overwrite_another_output_or_an_input_is_refused_before_the_run() {
    let dir = fresh("collide");
    let out = dir.to_str().unwrap();
    let csv = dir.join("timeseries.csv");
    for (rerun, says) in [
        (
            csv.to_str().unwrap().to_string(),
            "the same file as the run's timeseries.csv",
        ),
        (
            format!(
                "{out}/../{}/summary.json",
                dir.file_name().unwrap().to_string_lossy()
            ),
            "the same file as the run's summary.json",
        ),
        ("scenes/hover.toml".to_string(), "would overwrite the scene"),
        (
            "robot/aerial_manipulator.urdf".to_string(),
            "would overwrite the robot's URDF",
        ),
    ] {
        let o = uam(&[
            "run",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--out",
            out,
            "--rerun",
            &rerun,
        ]);
        let line = error_line(&o);
        assert_eq!(o.status.code(), Some(2), "{rerun}: {line}");
        assert!(line.contains(says), "{rerun}: {line}");
        assert!(!csv.exists(), "nothing ran");
    }
}

#[test]
fn compare_refuses_a_blocked_second_folder_before_the_first_run() {
    let dir = tmp("compare-blocked");
    std::fs::write(dir.join("dob-pd"), "a file in the way").unwrap();
    let o = uam(&[
        "compare",
        "scenes/hover.toml",
        "--duration",
        "0.05",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    assert!(line.contains("dob-pd"), "{line}");
    assert!(!dir.join("dob-flc").exists(), "the first run did not start");
}

#[test]
fn tune_refuses_a_bad_scene_before_creating_its_folder() {
    let scenes = tmp("tune-bad-scene");
    let scene = scenes.join("bad.toml");
    let text = std::fs::read_to_string(common::root().join("scenes/hover.toml")).unwrap();
    std::fs::write(&scene, format!("{text}\nrobot = \"missing/robot.urdf\"\n")).unwrap();
    let out = fresh("tune-bad-out");
    let o = uam(&[
        "tune",
        scene.to_str().unwrap(),
        "--controller",
        "dob-pd",
        "--out",
        out.to_str().unwrap(),
    ]);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    assert!(!out.exists(), "--out was created: {line}");
}

/// A tmpfs of `kib` KiB mounted at `dir` (root only); `None` where mounting is not allowed.
fn small_disk(dir: &Path, kib: usize) -> Option<Mount> {
    std::fs::create_dir_all(dir).unwrap();
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
        .arg(dir)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then(|| Mount(dir.to_path_buf()))
}

struct Mount(std::path::PathBuf);

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_keeps_whole_rows_names_the_first_failed_write_and_exits_4() {
    let disk = tmp("full-disk");
    let Some(_mount) = small_disk(&disk, 192) else {
        // CI runs as root: there the test must run.
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "cannot mount a tmpfs in CI"
        );
        eprintln!("skipped: mounting a tmpfs needs root");
        return;
    };
    let out = disk.join("run");
    // About 1000 rows of ~900 bytes: more than the disk holds.
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--duration",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let line = stderr.lines().find(|l| l.starts_with("error:")).unwrap();
    // The first failure is the CSV's, with its path and the rows kept.
    let first = line.split("; then ").next().unwrap();
    assert!(first.contains("timeseries.csv after"), "{line}");
    assert!(line.contains("No space left on device"), "{line}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(csv.ends_with('\n'), "the CSV ends on a whole row");
    let width = csv.lines().next().unwrap().split(',').count();
    let rows = csv
        .lines()
        .skip(1)
        .inspect(|l| assert_eq!(l.split(',').count(), width))
        .count();
    assert!(rows > 10, "rows were kept: {rows}");
    assert!(
        line.contains(&format!("after {rows} rows")),
        "{line}: {rows} rows on disk"
    );
    // The summary when there was room for it, and it says how the run ended.
    let summary = out.join("summary.json");
    if summary.exists() {
        let s = read_json(&summary);
        assert_eq!(s["complete"], false);
        assert_eq!(s["stop"]["kind"], "error");
        assert!(
            s["stop"]["reason"]
                .as_str()
                .unwrap()
                .contains("timeseries.csv")
        );
    } else {
        assert!(line.contains("summary.json"), "{line}");
    }
    for e in std::fs::read_dir(&out).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!n.ends_with(".tmp"), "temporary file {n} left");
    }
}

#[test]
fn a_sweep_killed_hard_has_its_progress_in_sweep_json() {
    let dir = fresh("killed-sweep");
    let mut child = uam_command(&[
        "sweep",
        "scenes/hover.toml",
        "--engine",
        "rapier",
        "--duration",
        "1",
        "--seeds",
        "0..5000",
        "--controller",
        "dob-pd",
        "--jobs",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    // Rows come in; the progress follows within about a second.
    let start = Instant::now();
    let rows = |d: &Path| std::fs::read_dir(d.join("rows")).map_or(0, |r| r.count());
    while rows(&dir) < 5 {
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended early");
        assert!(start.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(2500));
    child.kill().unwrap();
    child.wait().unwrap();
    let m = read_json(&dir.join("sweep.json"));
    let finished = m["progress"]["finished"].as_u64().unwrap();
    assert!(finished >= 5, "sweep.json says {finished} finished");
    assert!(finished as usize <= rows(&dir));
    let table = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert!(table.lines().count() > 5, "runs.csv follows the rows too");
}
