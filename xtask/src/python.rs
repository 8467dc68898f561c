//! `cargo xtask python`: the Python package's tests. A virtual environment `.venv` in the
//! workspace (made if missing), the package installed into it from `python/` (maturin builds
//! it on the workspace's release profile, so the crates `cargo build --release` built are
//! reused), then pytest on `python/tests`, checked against `target/release/uam`.

use std::process::Command;

use crate::{cargo, run, workspace_root};

/// The interpreter that makes the environment (`PYTHON`, else `python3`).
fn python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

/// The subcommand.
pub fn main() -> Result<(), String> {
    let root = workspace_root();
    let venv = root.join(".venv");
    let py = venv.join("bin").join("python");
    if !py.is_file() {
        let mut c = Command::new(python());
        c.args(["-m", "venv"]).arg(&venv).current_dir(&root);
        run(c).map_err(|e| {
            format!(
                "{e}: a Python >= 3.9 with venv is needed (Debian: apt-get install python3-venv)"
            )
        })?;
    }
    // The binary the tests compare against, built as `cargo test --release --workspace` builds
    // it (after that, a no-op): `-p uam-cli` alone would resolve other features and rebuild
    // much of the workspace.
    let mut build = cargo();
    build.args(["test", "--release", "--workspace", "--no-run"]);
    run(build)?;
    let pip = |args: &[&str]| {
        let mut c = Command::new(&py);
        c.args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
        ])
        .args(args)
        .current_dir(&root);
        c
    };
    // The package with its test extra (pytest, gymnasium, pandas, mypy, and pin, crocoddyl,
    // example-robot-data for `uam robot`'s references: python/pyproject.toml)
    // and its examples' (cmaes, scipy, matplotlib: the trained residual's `--quick` check runs
    // here rather than being skipped), then the package alone again: pip keeps an installed
    // version it thinks current, and this tree's may have changed under the same version
    // number (the second build is cargo's no-op).
    run(pip(&["./python[test,examples]"]))?;
    run(pip(&["--force-reinstall", "--no-deps", "./python"]))?;
    let mut pytest = Command::new(&py);
    pytest
        .args(["-m", "pytest", "-q", "python/tests"])
        .env("UAM_BIN", root.join("target/release/uam"))
        .current_dir(&root);
    run(pytest)
}
