//! Output folders and files: a folder is made before anything is opened in it, files that a
//! previous run left and this run would not rewrite are removed, and finished files (summary,
//! plots, tables) appear under their name only once complete (written to a temporary name in
//! the same folder, then renamed), so a reader never sees half a file. Every file and folder
//! is created through [`crate::nofollow`]: below a locked output folder nothing is reached
//! through a link, and a link or a non-regular file where an output goes is refused.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::nofollow::{self, Expect, OwnedFolder, check_outputs};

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
    "rotor_speeds.png",
    crate::estimate_plots::ESTIMATE_FILE,
    // A run of any robot's figures (`crate::any_plots`; its joints are `joints.png` too).
    "base.png",
    "actuators.png",
    "tool.png",
];

/// Checks, creating nothing, that a run could write its files into `dir`: `dir` is a folder
/// or does not exist yet (nor a file in the way of its parents), and no run file's name is
/// taken by a folder there.
pub fn check_run_dir(dir: &Path) -> anyhow::Result<()> {
    let mut at = Some(dir);
    while let Some(d) = at {
        if let Ok(m) = std::fs::metadata(d) {
            if !m.is_dir() {
                anyhow::bail!(
                    "cannot create the output folder {}: {} is a file",
                    dir.display(),
                    d.display()
                );
            }
            break;
        }
        at = d.parent();
    }
    for name in RUN_FILES {
        let path = dir.join(name);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            anyhow::bail!(
                "{} is a folder: cannot write the run's {name} there",
                path.display()
            );
        }
    }
    let mut outputs: Vec<_> = RUN_FILES
        .iter()
        .map(|name| (dir.join(name), Expect::File))
        .collect();
    outputs.push((dir.join(LOCK_FILE), Expect::File));
    check_outputs(&outputs)
}

/// Creates `dir` (and its parents) and removes the run files a previous run left there, so the
/// folder holds only this run's files. Fails, naming the path, when one cannot be removed (a
/// folder of that name, say).
pub fn prepare_run_dir(dir: &Path) -> anyhow::Result<()> {
    check_run_dir(dir)?;
    nofollow::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    for name in RUN_FILES {
        let path = dir.join(name);
        if std::fs::symlink_metadata(&path).is_ok() {
            nofollow::remove_file(&path).with_context(|| {
                format!("cannot remove {} left by a previous run", path.display())
            })?;
        }
    }
    Ok(())
}

/// The temporary name beside `path` that [`write_atomic`] and [`AtomicFile`] write to: a
/// hidden file in the same folder, named after the final one and this process.
pub fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// A file streamed under a temporary name ([`temporary_name`]) and renamed to its final name by
/// [`AtomicFile::commit`]: until then nothing appears under the final name, and a file dropped
/// uncommitted (an error, an interrupt) is removed.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    /// Creates the temporary file for `path`.
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        let tmp = temporary_name(path);
        // A temporary file of this name is a dead writer's (this process's id, reused): it is
        // removed, never written through (a link there is removed as a link).
        let file = nofollow::create_new(&tmp)
            .or_else(|e| {
                if e.kind() == std::io::ErrorKind::AlreadyExists {
                    nofollow::remove_file(&tmp)?;
                    nofollow::create_new(&tmp)
                } else {
                    Err(e)
                }
            })
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            file: Some(std::io::BufWriter::new(file)),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary path being written.
    pub fn temporary(&self) -> &Path {
        &self.tmp
    }

    /// Flushes, syncs and renames the file to its final name.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let result = (|| -> std::io::Result<()> {
            if let Some(w) = self.file.take() {
                w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
            }
            nofollow::rename_in_place(&self.tmp, &self.path)
        })();
        if result.is_err() {
            let _ = nofollow::remove_file(&self.tmp);
        }
        result.with_context(|| format!("cannot write {}", self.path.display()))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(std::io::Error::other("file already committed")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = nofollow::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, synced, renamed
/// ([`AtomicFile`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    f.commit()
}

/// The lock file a command holds in its output folder for as long as it runs.
pub const LOCK_FILE: &str = ".uam.lock";

/// An output folder claimed by one command: an exclusive advisory lock (`flock`) on
/// `DIR/.uam.lock`, held until this value is dropped or the process ends in any way (a
/// `SIGKILL` included: the system releases it), so a second command writing into the same
/// folder is refused before it writes anything instead of mixing its files with the first's.
/// The lock file holds the owner's process id and command line, for the refusal's message.
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
    /// The folder's handle, through which everything below it is created.
    _owned: OwnedFolder,
}

/// Creates `dir` (and its parents) and claims it for this process; `command` describes the
/// claiming command (its words appear in a refused second command's message). Fails naming
/// the folder and the owner when another process holds it.
pub fn lock_folder(dir: &Path, command: &str) -> anyhow::Result<FolderLock> {
    let owned = OwnedFolder::claim(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let path = dir.join(LOCK_FILE);
    // Opened through the folder's handle, never through a link (a planted
    // `.uam.lock -> ../victim` is refused, not truncated, and a dangling one creates nothing).
    let mut file = owned
        .open_rw(LOCK_FILE)
        .with_context(|| format!("cannot create the lock file {}", path.display()))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let owner = std::fs::read_to_string(&path).unwrap_or_default();
            let owner = owner.trim();
            anyhow::bail!(
                "{} is in use by another uam command{}: wait for it to end or choose another output folder",
                dir.display(),
                if owner.is_empty() {
                    String::new()
                } else {
                    format!(" ({owner})")
                }
            );
        }
        Err(std::fs::TryLockError::Error(e)) => {
            return Err(anyhow::anyhow!("cannot lock {}: {e}", path.display()));
        }
    }
    // Who holds it, for a refused second command (best effort: the lock is what counts).
    let _ = file.set_len(0).and_then(|_| {
        let line: String = format!("pid {}: {command}", std::process::id())
            .chars()
            .take(300)
            .collect();
        writeln!(file, "{line}")
    });
    Ok(FolderLock {
        _file: file,
        _owned: owned,
    })
}

/// A path as the file system will resolve it: made absolute, `.` and `..` taken lexically,
/// and the links of its longest existing part resolved (the rest need not exist yet).
fn resolved(path: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut lexical = std::path::PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                lexical.pop();
            }
            Component::CurDir => {}
            other => lexical.push(other),
        }
    }
    let mut existing = lexical.as_path();
    let mut rest = Vec::new();
    loop {
        if let Ok(real) = existing.canonicalize() {
            return rest.iter().rev().fold(real, |p, n| p.join(n));
        }
        match (existing.parent(), existing.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                existing = parent;
            }
            _ => return lexical,
        }
    }
}

/// Refuses a command whose outputs would overwrite each other or one of its inputs, or that
/// would write one through a link or into a non-regular file ([`check_outputs`]): `outputs`
/// and `inputs` are `(what, path)` pairs (`what` as the user knows it: `--rerun`, "the run's
/// timeseries.csv", "the scene"; [`crate::simulate::Prepared::input_files`] lists a run's).
/// Checked before any work starts.
pub fn check_distinct<P: AsRef<Path>, Q: AsRef<Path>>(
    outputs: &[(&str, P)],
    inputs: &[(&str, Q)],
) -> anyhow::Result<()> {
    check_outputs(
        &outputs
            .iter()
            .map(|(_, p)| (p.as_ref().to_path_buf(), Expect::File))
            .collect::<Vec<_>>(),
    )?;
    let outs: Vec<_> = outputs
        .iter()
        .map(|(w, p)| (*w, p.as_ref(), resolved(p.as_ref())))
        .collect();
    for (i, (what, given, at)) in outs.iter().enumerate() {
        if let Some((other, _, _)) = outs[..i].iter().find(|(_, _, b)| b == at) {
            anyhow::bail!(
                "{what} {} is the same file as {other}: give each output its own path",
                given.display()
            );
        }
        if let Some((input, _)) = inputs.iter().find(|(_, p)| resolved(p.as_ref()) == *at) {
            anyhow::bail!(
                "{what} {} would overwrite {input}: write it somewhere else",
                given.display()
            );
        }
    }
    Ok(())
}

/// An output that failed after the work started (a full disk, a folder made read-only), as
/// opposed to bad input refused before it: the wrapped error, marked so that the CLI exits 4
/// (and Python raises `OSError`) whatever context is added above it. [`output_failed`] marks an
/// error, [`is_output_failure`] finds the mark; the message is the wrapped error's.
#[derive(Debug)]
pub struct OutputFailed(anyhow::Error);

impl std::fmt::Display for OutputFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.0)
    }
}

impl std::error::Error for OutputFailed {}

/// Marks `e` as an output that failed after the work started ([`OutputFailed`]).
pub fn output_failed(e: anyhow::Error) -> anyhow::Error {
    if is_output_failure(&e) {
        e
    } else {
        anyhow::Error::new(OutputFailed(e))
    }
}

/// Whether `e` (or an error under its context) was marked by [`output_failed`].
pub fn is_output_failure(e: &anyhow::Error) -> bool {
    e.downcast_ref::<OutputFailed>().is_some()
}

/// Removes the temporary files ([`temporary_name`]: `.NAME.PID.tmp`, and the renderer's
/// `.NAME.PID.tmp.mp4`) that writers left in `dir` when they died; returns how many. Call it
/// only while holding the folder's lock ([`lock_folder`]): then no live writer owns one.
/// Links and folders of such a name are left alone.
pub fn remove_stale_temporaries(dir: &Path) -> anyhow::Result<usize> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", dir.display())),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.with_context(|| format!("cannot read {}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().to_string();
        let Some(stem) = name.strip_prefix('.').and_then(|n| {
            n.strip_suffix(".tmp")
                .or_else(|| n.strip_suffix(".tmp.mp4"))
        }) else {
            continue;
        };
        let Some((_, pid)) = stem.rsplit_once('.') else {
            continue;
        };
        if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let path = entry.path();
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
            nofollow::remove_file(&path).with_context(|| {
                format!("cannot remove {} left by a dead writer", path.display())
            })?;
            removed += 1;
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_streamed_file_appears_only_when_committed_and_leaves_nothing_when_dropped() {
        let dir = std::env::temp_dir().join(format!("uam-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("table.csv");
        let mut f = AtomicFile::create(&path).unwrap();
        writeln!(f, "a,b").unwrap();
        assert!(!path.exists() && f.temporary().exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n");
        let mut g = AtomicFile::create(&path).unwrap();
        writeln!(g, "half").unwrap();
        let tmp = g.temporary().to_path_buf();
        drop(g);
        assert!(!tmp.exists());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn an_output_failure_is_found_under_added_context_and_only_temporaries_are_removed() {
        let e = output_failed(anyhow::anyhow!("cannot write x: No space left on device"));
        let e = e.context("sweep");
        assert!(is_output_failure(&e));
        assert_eq!(
            format!("{e:#}"),
            "sweep: cannot write x: No space left on device"
        );
        assert!(!is_output_failure(&anyhow::anyhow!("bad input")));
        let dir = std::env::temp_dir().join(format!("uam-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for n in [
            ".a.csv.123.tmp",
            ".b.mp4.9.tmp.mp4",
            "keep.csv",
            ".c.tmp",
            ".d.x.tmp",
        ] {
            std::fs::write(dir.join(n), "x").unwrap();
        }
        std::fs::create_dir_all(dir.join(".e.csv.7.tmp")).unwrap();
        assert_eq!(remove_stale_temporaries(&dir).unwrap(), 2);
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        left.sort();
        assert_eq!(left, [".c.tmp", ".d.x.tmp", ".e.csv.7.tmp", "keep.csv"]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
