//! Helpers shared by the system tests (included with `mod common;`).
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

use uam_model::record::Frame;
use uam_run::simulate::{Overrides, Prepared, prepare, simulate};
use uam_sim::run_types::{CollectFrames, RunOutput};

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs a shipped scene in memory: the prepared scene, the output and every frame.
pub fn run_scene(name: &str, o: Overrides) -> (Prepared, RunOutput, Vec<Frame>) {
    let r = root();
    let p = prepare(
        &r.join("scenes").join(name),
        Some(&r.join("robot/aerial_manipulator.urdf")),
        &o,
    )
    .expect("scene loads");
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).expect("scene runs");
    (p, out, frames.0)
}
