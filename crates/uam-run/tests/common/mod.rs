//! What the scene tests share: the repository's root, a scene copied with its lines edited,
//! and a run of a scene file with its summary and logged frames.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use uam_model::record::Frame;
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_run::summary::RunSummary;
use uam_sim::run_types::CollectFrames;

/// The repository's root.
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenes/<scene>` written to the tests' temporary folder as `<name>.toml`, each line passed
/// through `edit` (which appends what the copy holds in its place: nothing drops the line,
/// several lines insert). Returns the copy's path.
pub(crate) fn scene_copy(
    scene: &str,
    name: &str,
    mut edit: impl FnMut(&str, &mut String),
) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenes").join(scene)).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        edit(line, &mut out);
    }
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.toml"));
    std::fs::write(&path, out).unwrap();
    path
}

/// Runs the scene file `path` with `overrides`: its summary and every logged frame.
pub(crate) fn run(path: &Path, overrides: &Overrides) -> (RunSummary, Vec<Frame>) {
    let p = prepare(path, None, overrides).unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    (RunSummary::new(&p, &out), frames.0)
}
