//! Developer tasks for the uam workspace, one module per subcommand. No dependencies: every
//! task shells out to cargo.

pub mod ci;
pub mod headless;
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

/// The cargo that runs us (or `cargo`), in the environment of a plain `cargo` in a shell:
/// without the package variables that `cargo run` set for xtask (`CARGO_MANIFEST_DIR`,
/// `CARGO_PKG_NAME`, ...). A build script that watches one of them (ring's does) would
/// otherwise rebuild, with everything above it (Rerun's SDK, uam-record, uam-cli), each time
/// the workspace is built alternately by `cargo xtask` and by `cargo` itself.
pub fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(workspace_root());
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy();
        if k.starts_with("CARGO_PKG_") || k.starts_with("CARGO_MANIFEST_") {
            c.env_remove(k.as_ref());
        }
    }
    c
}

/// Runs a command, echoing it, and fails with its exit status.
pub fn run(mut c: Command) -> Result<(), String> {
    // The program and its arguments, without the variables `cargo()` removes.
    let shown = std::iter::once(c.get_program())
        .chain(c.get_args())
        .map(|a| format!("{a:?}"))
        .collect::<Vec<_>>()
        .join(" ");
    eprintln!("+ {shown}");
    let status = c
        .status()
        .map_err(|e| format!("cannot start {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed with {status}"))
    }
}
