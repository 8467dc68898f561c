//! `cargo xtask vendor`: the tests of the patched dependencies under `vendor/` (see
//! `vendor/README.md`). Each is its own package outside the workspace, with its own lock file,
//! built in `target/vendor-tests` so that the workspace's build is left alone.

use crate::{cargo, run, workspace_root};

/// The patched crates and the test filter that covers what the patch changed.
const PATCHED: &[(&str, &str)] = &[("rapier3d-f64", "dynamics::joint::multibody_joint")];

/// The subcommand.
pub fn main() -> Result<(), String> {
    let root = workspace_root();
    for (krate, filter) in PATCHED {
        let mut test = cargo();
        test.args(["test", "--release", "--lib", "--manifest-path"])
            .arg(root.join("vendor").join(krate).join("Cargo.toml"))
            .arg(filter)
            .env("CARGO_TARGET_DIR", root.join("target").join("vendor-tests"));
        run(test)?;
    }
    Ok(())
}
