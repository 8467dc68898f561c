//! Helpers shared by the system tests (included with `mod common;`).
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

use uam_cli::simulate::{Overrides, Prepared, prepare, simulate};
use uam_sim::runner::{NoObserver, RunOutput};

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn run_scene(name: &str, o: Overrides) -> (Prepared, RunOutput) {
    let r = root();
    let p = prepare(
        &r.join("scenes").join(name),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &o,
    )
    .expect("scene loads");
    let out = simulate(&p, &mut NoObserver).expect("scene runs");
    (p, out)
}
