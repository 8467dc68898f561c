//! Output folders and files: a folder is made before anything is opened in it, files that a
//! previous run left and this run would not rewrite are removed, and finished files (summary,
//! plots, tables) appear under their name only once complete (written to a temporary name in
//! the same folder, then renamed), so a reader never sees half a file.

use std::io::Write;
use std::path::Path;

use anyhow::Context;

/// The files `uam run` may write into its folder.
pub const RUN_FILES: &[&str] = &[
    crate::summary::SUMMARY_FILE,
    crate::timeseries::TIMESERIES_FILE,
    "quadrotor.png",
    "joints.png",
    "efforts.png",
    "task_space.png",
    "errors.png",
    "disturbance.png",
    "payload.png",
];

/// Creates `dir` (and its parents) and removes the run files a previous run left there, so the
/// folder holds only this run's files. Fails, naming the path, when one cannot be removed (a
/// folder of that name, say).
pub fn prepare_run_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    for name in RUN_FILES {
        let path = dir.join(name);
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.is_dir() => {
                anyhow::bail!(
                    "{} is a folder: cannot write the run's {name} there",
                    path.display()
                )
            }
            Ok(_) => std::fs::remove_file(&path).with_context(|| {
                format!("cannot remove {} left by a previous run", path.display())
            })?,
            Err(_) => {}
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, synced, renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow::anyhow!("cannot write {}: {e}", path.display()));
    }
    Ok(())
}
