//! `cargo xtask headless`: the CLI without its default features (`rerun`, `render`), as a
//! newcomer's quick build makes it. Its dependency tree holds neither Rerun's SDK nor wgpu; it
//! builds; `uam render`, `--rerun` and `--rerun-connect` exit 2 naming the feature to build
//! with, before any work; and the paper scene's first second gives the full binary's
//! `timeseries.csv`, byte for byte.
//!
//! The headless binary is built with `--workspace` and the test profile's dependencies, as
//! `cargo test --release --workspace` builds, so that only `uam-cli` is compiled again (`-p
//! uam-cli` alone would resolve the dependencies' features anew and rebuild many of them). It
//! is copied to `target/headless/uam`, then the default build is run again (nothing to compile)
//! so that `target/release/uam` is the full binary once more.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{cargo, run, workspace_root};

/// Crates that must not be in the headless CLI's tree.
///
/// `ekf2-sys` is PX4's EKF2 (C++ and bindgen: it needs libclang), behind the CLI's default
/// feature `px4-ekf2`.
pub const ABSENT: &[&str] = &["rerun", "wgpu", "uam-record", "uam-render", "ekf2-sys"];

/// The folder of the headless binary and of the check's outputs.
fn headless_dir() -> PathBuf {
    workspace_root().join("target").join("headless")
}

/// The subcommand.
pub fn main() -> Result<(), String> {
    let v = tree_violations()?;
    if !v.is_empty() {
        return Err(v.join("; "));
    }
    let bin = build()?;
    check_binary(&bin, &workspace_root().join("target/release/uam"))?;
    eprintln!("headless: ok ({})", bin.display());
    Ok(())
}

/// The crates of [`ABSENT`] in the headless CLI's normal dependencies, as violations (empty
/// when it has none); `cargo xtask layers` checks it too.
pub fn tree_violations() -> Result<Vec<String>, String> {
    let mut c = cargo();
    c.args([
        "tree",
        "--quiet",
        "-p",
        "uam-cli",
        "--no-default-features",
        "-e",
        "normal",
        "--prefix",
        "none",
        "--format",
        "{p}",
    ]);
    let out = output(c)?;
    if out.code != Some(0) {
        return Err(format!(
            "cargo tree -p uam-cli --no-default-features failed: {}",
            out.stderr.trim()
        ));
    }
    Ok(ABSENT
        .iter()
        .filter(|a| {
            out.stdout
                .lines()
                .any(|l| l.split_whitespace().next() == Some(**a))
        })
        .map(|a| format!("uam-cli --no-default-features depends on {a}"))
        .collect())
}

/// Builds the headless binary, copies it to `target/headless/uam` and restores the full
/// `target/release/uam`.
fn build() -> Result<PathBuf, String> {
    let test_build = |headless: bool| {
        let mut c = cargo();
        c.args(["test", "--release", "--workspace", "--no-run"]);
        if headless {
            c.arg("--no-default-features");
        }
        c
    };
    run(test_build(true))?;
    let dir = headless_dir();
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let bin = dir.join("uam");
    let built = workspace_root().join("target/release/uam");
    // A new file, never written through the hard link cargo keeps into target/release/deps.
    let _ = std::fs::remove_file(&bin);
    std::fs::copy(&built, &bin)
        .map_err(|e| format!("cannot copy {} to {}: {e}", built.display(), bin.display()))?;
    run(test_build(false))?;
    Ok(bin)
}

/// What a run of the binary gave.
struct Output {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Runs `c` to its end, whatever its exit.
fn output(mut c: Command) -> Result<Output, String> {
    let o = c.output().map_err(|e| format!("cannot start {c:?}: {e}"))?;
    Ok(Output {
        code: o.status.code(),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    })
}

/// Runs `bin` with `args` in the workspace root.
fn uam(bin: &Path, args: &[&str]) -> Result<Output, String> {
    let mut c = Command::new(bin);
    c.args(args).current_dir(workspace_root());
    output(c)
}

/// The checks of a headless binary `headless` against the full binary `full`.
pub fn check_binary(headless: &Path, full: &Path) -> Result<(), String> {
    let dir = headless_dir();
    for (bin, expected) in [
        (headless, "(without rerun, render)"),
        (full, "(rerun, render)"),
    ] {
        let v = uam(bin, &["--version"])?;
        if !v.stdout.trim_end().ends_with(expected) {
            return Err(format!(
                "{} --version: `{}`, expected `{expected}`",
                bin.display(),
                v.stdout.trim()
            ));
        }
    }
    let help = uam(headless, &["--help"])?;
    if !help
        .stdout
        .lines()
        .any(|l| l.trim_start().starts_with("render"))
    {
        return Err("the headless `uam --help` does not list `render`".into());
    }
    let refused = dir.join("refused");
    let refused_s = refused.to_string_lossy().into_owned();
    let rrd = refused.join("run.rrd").to_string_lossy().into_owned();
    let video = refused.join("paper.mp4").to_string_lossy().into_owned();
    let cases: [(&[&str], &str, &str); 3] = [
        (
            &["render", "scenes/paper.toml", "--out", &video],
            "uam render",
            "render",
        ),
        (
            &[
                "run",
                "scenes/paper.toml",
                "--out",
                &refused_s,
                "--rerun",
                &rrd,
            ],
            "--rerun",
            "rerun",
        ),
        (
            &[
                "run",
                "scenes/paper.toml",
                "--out",
                &refused_s,
                "--rerun-connect",
            ],
            "--rerun-connect",
            "rerun",
        ),
    ];
    let _ = std::fs::remove_dir_all(&refused);
    for (args, what, feature) in cases {
        let o = uam(headless, args)?;
        let expected = format!("`{what}` needs the `{feature}` feature");
        if o.code != Some(2) || !o.stderr.contains(&expected) || !o.stderr.contains("--features") {
            return Err(format!(
                "headless `uam {}`: exit {:?}, stderr `{}`; expected exit 2 and `{expected}`",
                args.join(" "),
                o.code,
                o.stderr.trim()
            ));
        }
        if refused.exists() {
            return Err(format!(
                "headless `uam {}` wrote {} before refusing",
                args.join(" "),
                refused.display()
            ));
        }
    }
    // The same second of the paper scene from both binaries.
    let mut csv = Vec::new();
    for (name, bin) in [("full", full), ("headless", headless)] {
        let out = dir.join(format!("paper-1s-{name}"));
        let _ = std::fs::remove_dir_all(&out);
        let o = uam(
            bin,
            &[
                "run",
                "scenes/paper.toml",
                "--duration",
                "1",
                "--out",
                &out.to_string_lossy(),
            ],
        )?;
        if o.code != Some(0) {
            return Err(format!(
                "{} run scenes/paper.toml --duration 1: exit {:?}: {}",
                bin.display(),
                o.code,
                o.stderr.trim()
            ));
        }
        let f = out.join("timeseries.csv");
        csv.push(std::fs::read(&f).map_err(|e| format!("cannot read {}: {e}", f.display()))?);
    }
    if csv[0].is_empty() || csv[0] != csv[1] {
        return Err(format!(
            "the paper scene's first second differs between the full and the headless binary \
             (compare {}/paper-1s-*/timeseries.csv)",
            dir.display()
        ));
    }
    Ok(())
}
