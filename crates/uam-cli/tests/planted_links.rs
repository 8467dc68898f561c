//! Outputs that a planted link cannot redirect: every file and folder a command creates in its
//! output folder is reached without following links, and a link (or a FIFO) where an output
//! goes is refused with exit 2 before any work starts, naming it, with the link's target left
//! as it was: the lock file (a link to a file, a dangling one), a run's files, `compare`'s
//! controller folders, a sweep's `scenes/` and `rows/`, `tune.csv` and the `--rerun` file.

mod common;

use std::os::unix::fs::symlink;
use std::path::Path;

use common::{error_line, tmp, uam};

/// Plants `link -> target`.
fn plant(target: &Path, link: &Path) {
    if let Some(p) = link.parent() {
        std::fs::create_dir_all(p).unwrap();
    }
    symlink(target, link).unwrap();
}

/// Runs `args` and checks: exit 2, the error line names `named`, says it is a link, and the
/// victim file still holds "keep" (and nothing else appeared in the victim's folder).
fn refused(args: &[&str], named: &str, victim_dir: &Path) {
    let o = uam(args);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {line}");
    assert!(
        line.contains(named) && (line.contains("is a link") || line.contains("is a FIFO")),
        "{args:?}: {line}"
    );
    assert!(!line.contains("panicked"), "{line}");
    assert_eq!(
        std::fs::read_to_string(victim_dir.join("victim")).unwrap(),
        "keep",
        "{args:?} wrote through the link"
    );
    let mut names: Vec<_> = std::fs::read_dir(victim_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert_eq!(names, ["victim"], "{args:?} created files through the link");
}

/// A folder holding one file `victim` ("keep"), outside every output folder.
fn victim(name: &str) -> std::path::PathBuf {
    let d = tmp(name);
    std::fs::write(d.join("victim"), "keep").unwrap();
    d
}

#[test]
fn a_planted_lock_file_link_is_refused_and_its_target_kept() {
    let v = victim("lock-victim");
    let out = tmp("lock-out");
    plant(&v.join("victim"), &out.join(".uam.lock"));
    let o = out.to_str().unwrap();
    refused(
        &["run", "scenes/hover.toml", "--duration", "0.05", "--out", o],
        ".uam.lock",
        &v,
    );
    // A dangling link creates nothing where it points.
    let out2 = tmp("lock-dangling");
    plant(&v.join("ghost"), &out2.join(".uam.lock"));
    let o2 = out2.to_str().unwrap();
    refused(
        &[
            "run",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--out",
            o2,
        ],
        ".uam.lock",
        &v,
    );
    // The same for a sweep and a tuning (each takes the lock).
    refused(
        &[
            "sweep",
            "scenes/hover.toml",
            "--seeds",
            "0..1",
            "--duration",
            "0.05",
            "--engine",
            "analytic",
            "--out",
            o,
        ],
        ".uam.lock",
        &v,
    );
}

#[test]
fn a_run_file_that_is_a_link_is_refused_before_the_run() {
    let v = victim("run-victim");
    for name in ["summary.json", "timeseries.csv", "quadrotor.png"] {
        let out = tmp(&format!("run-{name}"));
        plant(&v.join("victim"), &out.join(name));
        refused(
            &[
                "run",
                "scenes/hover.toml",
                "--duration",
                "0.05",
                "--out",
                out.to_str().unwrap(),
            ],
            name,
            &v,
        );
    }
}

#[test]
fn a_comparisons_controller_folder_that_is_a_link_is_refused() {
    let v = victim("compare-victim");
    let out = tmp("compare-out");
    // The second controller's folder: refused before the first controller runs.
    plant(&v, &out.join("dob-pd"));
    refused(
        &[
            "compare",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--out",
            out.to_str().unwrap(),
        ],
        "dob-pd",
        &v,
    );
    assert!(
        !out.join("dob-flc").exists(),
        "the first controller ran before the refusal"
    );
}

#[test]
fn a_sweeps_scenes_or_rows_folder_that_is_a_link_is_refused() {
    let v = victim("sweep-victim");
    for name in ["scenes", "rows", "runs.csv"] {
        let out = tmp(&format!("sweep-{name}"));
        let target = if name.ends_with(".csv") {
            v.join("victim")
        } else {
            v.clone()
        };
        plant(&target, &out.join(name));
        refused(
            &[
                "sweep",
                "scenes/hover.toml",
                "--seeds",
                "0..1",
                "--duration",
                "0.05",
                "--engine",
                "analytic",
                "--vary",
                "wind.mean_speed=0,1",
                "--out",
                out.to_str().unwrap(),
            ],
            name,
            &v,
        );
    }
}

#[test]
fn a_tune_csv_that_is_a_link_is_refused() {
    let v = victim("tune-victim");
    let out = tmp("tune-out");
    plant(&v.join("victim"), &out.join("tune.csv"));
    refused(
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--engine",
            "analytic",
            "--duration",
            "0.05",
            "--budget",
            "4",
            "--particles",
            "2",
            "--no-rapier",
            "--out",
            out.to_str().unwrap(),
        ],
        "tune.csv",
        &v,
    );
}

#[test]
fn a_rerun_file_that_is_a_link_is_refused() {
    if !String::from_utf8_lossy(&uam(&["--version"]).stdout).contains("rerun") {
        eprintln!("skipped: this uam is built without the rerun feature");
        return;
    }
    let v = victim("rerun-victim");
    let out = tmp("rerun-out");
    let rrd = out.join("run.rrd");
    plant(&v.join("victim"), &rrd);
    refused(
        &[
            "run",
            "scenes/hover.toml",
            "--duration",
            "0.05",
            "--out",
            out.join("run").to_str().unwrap(),
            "--rerun",
            rrd.to_str().unwrap(),
        ],
        "run.rrd",
        &v,
    );
}

#[test]
fn a_fifo_where_a_run_file_goes_is_refused_without_blocking() {
    let out = tmp("fifo-out");
    let fifo = out.join("summary.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--duration",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    assert!(line.contains("summary.json is a FIFO"), "{line}");
}

#[test]
fn the_output_folder_itself_may_be_the_users_own_link() {
    let real = tmp("user-real");
    let parent = tmp("user-link");
    let out = parent.join("out");
    symlink(&real, &out).unwrap();
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--duration",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", error_line(&o));
    assert!(real.join("summary.json").is_file());
}
