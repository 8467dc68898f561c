//! Developer tasks for the uam workspace, one module per subcommand. No dependencies: every
//! task shells out to cargo.

pub mod ci;
pub mod layers;
pub mod python;
pub mod vendor;

use std::path::PathBuf;
use std::process::Command;

/// The workspace root (the folder above `xtask/`).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// The cargo that runs us (or `cargo`).
pub fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(workspace_root());
    c
}

/// Runs a command, echoing it, and fails with its exit status.
pub fn run(mut c: Command) -> Result<(), String> {
    eprintln!("+ {c:?}");
    let status = c.status().map_err(|e| format!("cannot start {c:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{c:?} failed with {status}"))
    }
}
