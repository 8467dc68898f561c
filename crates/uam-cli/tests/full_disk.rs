//! Every long command that fills its disk exits 4 (an output failed after the work started: a
//! Slurm script retries it, unlike the 2 of bad input), names the write that failed, and keeps
//! only whole rows and whole files: `sweep`, `sweep --keep-runs`, `study`, `tune`, `render
//! --frames`, `fuzzy-surface` and `sweep-merge`. The disk is a small tmpfs, which needs root
//! (CI runs as root; elsewhere each test says it skipped).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

#[cfg(feature = "render")]
use common::uam_command;
use common::{assert_ok, fresh, read_json, tmp, uam};

/// A tmpfs of `kib` KiB mounted on a fresh folder, unmounted when dropped.
struct Disk(PathBuf);

impl Drop for Disk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
        let _ = std::fs::remove_dir(&self.0);
    }
}

/// A small disk, or `None` (the test skipped, with the reason printed) where mounting is not
/// allowed; in CI it must be.
fn small_disk(name: &str, kib: usize) -> Option<Disk> {
    let dir = tmp(name);
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
        .arg(&dir)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "cannot mount a tmpfs in CI"
        );
        eprintln!("skipped: mounting a tmpfs needs root");
        return None;
    }
    Some(Disk(dir))
}

/// Asserts exit 4 with one error line naming a full disk; the line.
fn exits_4(o: &Output) -> String {
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("error: output failed: "))
        .unwrap_or_else(|| panic!("no output failure line: {stderr}"))
        .to_string();
    assert!(line.contains("No space left on device"), "{line}");
    line
}

/// Asserts that `path` (if it exists) is a CSV of whole rows, each as wide as its header;
/// how many rows.
fn whole_rows(path: &Path) -> usize {
    let Ok(text) = std::fs::read_to_string(path) else {
        return 0;
    };
    assert!(
        text.is_empty() || text.ends_with('\n'),
        "{} ends mid-row",
        path.display()
    );
    let mut lines = text.lines();
    let width = lines.next().map_or(0, |h| h.split(',').count());
    lines
        .inspect(|l| assert_eq!(l.split(',').count(), width, "{}: {l}", path.display()))
        .count()
}

/// Asserts that no temporary file is left under `dir` (any depth).
fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let n = e.file_name().to_string_lossy().to_string();
        assert!(
            !n.contains(".tmp"),
            "temporary file {} left",
            e.path().display()
        );
        if e.file_type().unwrap().is_dir() {
            no_temporaries(&e.path());
        }
    }
}

/// Asserts that a sweep folder holds whole files only: every row file one whole row, runs.csv
/// whole rows, every kept summary JSON; the number of row files.
fn whole_sweep(dir: &Path) -> usize {
    let mut rows = 0;
    for e in std::fs::read_dir(dir.join("rows")).unwrap() {
        let path = e.unwrap().path();
        assert_eq!(whole_rows(&path), 1, "{}", path.display());
        rows += 1;
    }
    assert!(whole_rows(&dir.join("runs.csv")) <= rows);
    if let Ok(runs) = std::fs::read_dir(dir.join("runs")) {
        for e in runs {
            let summary = e.unwrap().path().join("summary.json");
            if summary.exists() {
                read_json(&summary);
            }
        }
    }
    no_temporaries(dir);
    rows
}

/// A sweep of many short hover runs on the analytic engine (a few milliseconds each), more
/// than the disk holds.
fn sweep_args<'a>(out: &'a str, seeds: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "scenes/hover.toml",
        "--out",
        out,
        "--engine",
        "analytic",
        "--duration",
        "0.05",
        "--seeds",
        seeds,
        "--jobs",
        "2",
    ];
    a.extend_from_slice(extra);
    a
}

#[test]
fn a_sweep_that_fills_its_disk_exits_4_with_whole_rows() {
    let Some(disk) = small_disk("full-sweep", 160) else {
        return;
    };
    let out = disk.0.join("sweep");
    let o = uam(&sweep_args(out.to_str().unwrap(), "0..400", &[]));
    exits_4(&o);
    let rows = whole_sweep(&out);
    assert!((1..400).contains(&rows), "{rows} rows kept");
}

#[test]
fn a_sweep_keeping_its_runs_that_fills_its_disk_exits_4_with_whole_files() {
    let Some(disk) = small_disk("full-keep-runs", 160) else {
        return;
    };
    let out = disk.0.join("sweep");
    let o = uam(&sweep_args(
        out.to_str().unwrap(),
        "0..400",
        &["--keep-runs"],
    ));
    exits_4(&o);
    whole_sweep(&out);
    assert!(out.join("runs").is_dir());
}

#[test]
fn a_study_that_fills_its_disk_exits_4_with_whole_rows() {
    let Some(disk) = small_disk("full-study", 160) else {
        return;
    };
    let out = disk.0.join("study");
    let o = uam(&[
        "study",
        "scenes/hover.toml",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "0.05",
        "--seeds",
        "0..200",
        "--jobs",
        "2",
    ]);
    exits_4(&o);
    let rows = whole_sweep(&out);
    assert!((1..400).contains(&rows), "{rows} rows kept");
    assert!(!out.join("study.json").exists());
}

#[test]
fn a_tuning_that_fills_its_disk_exits_4_and_tune_csv_keeps_whole_rows() {
    let Some(disk) = small_disk("full-tune", 48) else {
        return;
    };
    let out = disk.0.join("tune");
    let o = uam(&[
        "tune",
        "scenes/hover.toml",
        "--controller",
        "dob-pd",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "0.05",
        "--seeds",
        "1",
        "--particles",
        "4",
        "--budget",
        "100000",
        "--patience",
        "10000",
        "--no-rapier",
    ]);
    let line = exits_4(&o);
    assert!(line.contains("tune.csv"), "{line}");
    let rows = whole_rows(&out.join("tune.csv"));
    assert!(rows > 4, "{rows} rows kept");
    assert!(
        line.contains(&format!("after {rows} rows appended by this command")),
        "{line}: {rows} rows on disk"
    );
    no_temporaries(&out);
}

#[test]
fn a_fuzzy_surface_that_fills_its_disk_exits_4_and_leaves_no_file() {
    let Some(disk) = small_disk("full-fuzzy", 32) else {
        return;
    };
    let out = disk.0.join("surface.csv");
    let o = uam(&[
        "fuzzy-surface",
        "--n",
        "300",
        "--out",
        out.to_str().unwrap(),
    ]);
    exits_4(&o);
    assert!(!out.exists(), "a surface cut short under its final name");
    no_temporaries(&disk.0);
}

#[test]
fn a_merge_that_fills_its_disk_exits_4_with_whole_rows() {
    let shards: Vec<PathBuf> = (0..2).map(|k| fresh(&format!("full-merge-{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let shard = format!("{k}/2");
        assert_ok(&uam(&sweep_args(
            d.to_str().unwrap(),
            "0..60",
            &["--shard", &shard],
        )));
    }
    let Some(disk) = small_disk("full-merge", 96) else {
        return;
    };
    let out = disk.0.join("merged");
    let mut args = vec!["sweep-merge", "--out", out.to_str().unwrap()];
    args.extend(shards.iter().map(|d| d.to_str().unwrap()));
    exits_4(&uam(&args));
    let rows = whole_sweep(&out);
    assert!(rows < 120, "{rows} rows");
}

#[cfg(feature = "render")]
#[test]
fn a_render_to_frames_that_fills_its_disk_exits_4_with_whole_frames() {
    let Some(disk) = small_disk("full-frames", 256) else {
        return;
    };
    let frames = disk.0.join("frames");
    let o = uam_command(&[
        "render",
        "scenes/hover.toml",
        "--frames",
        frames.to_str().unwrap(),
        "--duration",
        "2",
        "--size",
        "320x240",
    ])
    .env("XDG_RUNTIME_DIR", std::env::temp_dir())
    .output()
    .unwrap();
    exits_4(&o);
    // Every frame left is a whole PNG (it ends with its IEND chunk).
    let mut n = 0;
    for e in std::fs::read_dir(&frames).unwrap() {
        let bytes = std::fs::read(e.unwrap().path()).unwrap();
        assert!(
            bytes.ends_with(&[0xae, 0x42, 0x60, 0x82]),
            "a frame cut short"
        );
        n += 1;
    }
    assert!(n > 0, "frames were kept");
    no_temporaries(&frames);
}

#[cfg(feature = "render")]
#[test]
fn a_render_to_mp4_that_fills_its_disk_exits_4_and_leaves_no_video() {
    let Some(disk) = small_disk("full-mp4", 16) else {
        return;
    };
    let video = disk.0.join("video.mp4");
    let o = uam_command(&[
        "render",
        "scenes/hover.toml",
        "--out",
        video.to_str().unwrap(),
        "--duration",
        "3",
        "--size",
        "320x240",
    ])
    .env("XDG_RUNTIME_DIR", std::env::temp_dir())
    .output()
    .unwrap();
    exits_4(&o);
    assert!(!video.exists(), "a video cut short under its final name");
    no_temporaries(&disk.0);
}
