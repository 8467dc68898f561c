//! Output files and folders that a planted link cannot redirect.
//!
//! A command owns its output folder from the moment it locks it ([`crate::output::lock_folder`]):
//! the folder is opened once and registered here with its directory handle, and every file and
//! subfolder the command then creates under it is reached from that handle one name at a time
//! with `openat`-style calls that never follow a link (`O_NOFOLLOW`, `O_EXCL` for new files,
//! `renameat` within one folder handle). A link or a file that is not a regular file (a FIFO, a
//! device, a folder) where an output goes is refused, naming it, instead of being written
//! through: `ln -s ../victim DIR/.uam.lock`, a planted `DIR/rows -> /elsewhere` or a `tune.csv`
//! that is a link all end in an error, never in a write outside the folder.
//!
//! The output folder itself (`--out DIR`) is the user's choice and may be reached through
//! links of theirs; below it, nothing is followed. Paths outside every owned folder (a single
//! output file such as `fuzzy-surface --out FILE`) are opened with their last name not
//! followed: the folder they sit in is the user's.
//!
//! Every function takes the same paths the callers already build (`out.join("rows")...`): the
//! owned folder a path lies under is found by its absolute, lexically normalised spelling.

use std::ffi::OsString;
use std::fs::File;
use std::io;
use std::os::fd::{AsFd, OwnedFd};
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex};

use rustix::fs::{AtFlags, CWD, FileType, Mode, OFlags};

/// The owned folders of this process: (absolute lexical path, directory handle).
static OWNED: Mutex<Vec<(PathBuf, Arc<OwnedFd>)>> = Mutex::new(Vec::new());

/// The permissions of a new file (before the umask).
const FILE_MODE: u32 = 0o644;
/// The permissions of a new folder (before the umask).
const DIR_MODE: u32 = 0o755;

/// A path made absolute with `.` and `..` taken lexically (no link resolved).
fn lexical(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// The error for an entry of the wrong kind where an output goes.
fn refused(path: &Path, what: &str) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!(
            "{} is {what}: refusing to write an output through it (remove it or choose another output folder)",
            path.display()
        ),
    )
}

/// What an entry of type `t` is, in words for a refusal, when it is not what `expect` asks
/// for; `None` when it is.
fn mismatch(t: FileType, expect: Expect) -> Option<&'static str> {
    match (t, expect) {
        (FileType::RegularFile, Expect::File) | (FileType::Directory, Expect::Folder) => None,
        (FileType::RegularFile, Expect::Folder) => Some("a file"),
        (FileType::Symlink, _) => Some("a link"),
        (FileType::Directory, _) => Some("a folder"),
        (FileType::Fifo, _) => Some("a FIFO"),
        (FileType::Socket, _) => Some("a socket"),
        (FileType::CharacterDevice | FileType::BlockDevice, _) => Some("a device"),
        _ => Some("not a regular file"),
    }
}

/// The type of the entry `name` of `dir` (a link's own), `None` when there is none.
fn entry_type(dir: impl AsFd, name: &std::ffi::OsStr) -> io::Result<Option<FileType>> {
    match rustix::fs::statat(dir, name, AtFlags::SYMLINK_NOFOLLOW) {
        Ok(s) => Ok(Some(FileType::from_raw_mode(s.st_mode))),
        Err(e) if e == rustix::io::Errno::NOENT => Ok(None),
        Err(e) => Err(io::Error::from(e)),
    }
}

/// The deepest owned folder `abs` lies in, and the names below it.
fn owner_of(abs: &Path) -> Option<(Arc<OwnedFd>, Vec<OsString>)> {
    let owned = OWNED.lock().unwrap_or_else(|e| e.into_inner());
    owned
        .iter()
        .filter(|(root, _)| abs.starts_with(root))
        .max_by_key(|(root, _)| root.components().count())
        .map(|(root, fd)| {
            let rest = abs
                .strip_prefix(root)
                .map(|r| r.iter().map(|c| c.to_os_string()).collect())
                .unwrap_or_default();
            (fd.clone(), rest)
        })
}

/// Opens the folder named `name` inside `dir` without following a link, creating it when
/// `create` and it is missing. `shown` is the full path, for errors.
fn open_subdir(dir: &OwnedFd, name: &OsString, create: bool, shown: &Path) -> io::Result<OwnedFd> {
    if create {
        match rustix::fs::mkdirat(dir, name.as_os_str(), Mode::from_raw_mode(DIR_MODE)) {
            Ok(()) => {}
            Err(e) if e == rustix::io::Errno::EXIST => {}
            Err(e) => return Err(io::Error::from(e)),
        }
    }
    let flags = OFlags::RDONLY | OFlags::DIRECTORY | OFlags::NOFOLLOW | OFlags::CLOEXEC;
    match rustix::fs::openat(dir, name.as_os_str(), flags, Mode::empty()) {
        Ok(fd) => Ok(fd),
        Err(e) if e == rustix::io::Errno::LOOP || e == rustix::io::Errno::NOTDIR => {
            let what = entry_type(dir, name.as_os_str())
                .ok()
                .flatten()
                .and_then(|t| mismatch(t, Expect::Folder))
                .unwrap_or("not a folder");
            Err(refused(shown, what))
        }
        Err(e) => Err(io::Error::from(e)),
    }
}

/// The folder `path` names, opened (and created, with its parents, when `create`): below an
/// owned folder one name at a time without following links; elsewhere as the system resolves
/// it.
fn open_dir(path: &Path, create: bool) -> io::Result<OwnedFd> {
    let abs = lexical(path);
    match owner_of(&abs) {
        Some((root, rest)) => {
            let mut at = root;
            let mut shown = abs.clone();
            for _ in &rest {
                shown.pop();
            }
            for name in &rest {
                shown.push(name);
                at = Arc::new(open_subdir(&at, name, create, &shown)?);
            }
            Arc::try_unwrap(at).or_else(|shared| shared.try_clone())
        }
        None => {
            let path = if path.as_os_str().is_empty() {
                Path::new(".")
            } else {
                path
            };
            if create {
                std::fs::create_dir_all(path)?;
            }
            let flags = OFlags::RDONLY | OFlags::DIRECTORY | OFlags::CLOEXEC;
            Ok(rustix::fs::openat(CWD, path, flags, Mode::empty())?)
        }
    }
}

/// The folder a file path lies in, opened (created when `create`), and the file's name.
fn open_parent(path: &Path, create: bool) -> io::Result<(OwnedFd, OsString)> {
    let name = path
        .file_name()
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} names no file", path.display()),
            )
        })?
        .to_os_string();
    let parent = path.parent().unwrap_or(Path::new("."));
    Ok((open_dir(parent, create)?, name))
}

/// Fails, naming `path`, when the entry `name` of `dir` exists and is not a regular file.
fn check_regular_at(dir: &OwnedFd, name: &OsString, path: &Path) -> io::Result<()> {
    match entry_type(dir, name.as_os_str())?.and_then(|t| mismatch(t, Expect::File)) {
        Some(what) => Err(refused(path, what)),
        None => Ok(()),
    }
}

/// Opens `name` in `dir` with `flags` (never following a link, never blocking on a FIFO) and
/// checks it is a regular file.
fn open_file_at(dir: &OwnedFd, name: &OsString, flags: OFlags, path: &Path) -> io::Result<File> {
    // What is there now, for a clear refusal (the flags below still guard against a swap).
    check_regular_at(dir, name, path)?;
    let flags = flags | OFlags::NOFOLLOW | OFlags::CLOEXEC | OFlags::NONBLOCK;
    let fd = match rustix::fs::openat(dir, name.as_os_str(), flags, Mode::from_raw_mode(FILE_MODE))
    {
        Ok(fd) => fd,
        Err(e) if e == rustix::io::Errno::LOOP => return Err(refused(path, "a link")),
        Err(e) if e == rustix::io::Errno::NXIO => return Err(refused(path, "a FIFO")),
        Err(e) if e == rustix::io::Errno::EXIST => {
            check_regular_at(dir, name, path)?;
            return Err(io::Error::from(e));
        }
        Err(e) if e == rustix::io::Errno::ISDIR => return Err(refused(path, "a folder")),
        Err(e) => return Err(io::Error::from(e)),
    };
    let t = FileType::from_raw_mode(rustix::fs::fstat(&fd)?.st_mode);
    if let Some(what) = mismatch(t, Expect::File) {
        return Err(refused(path, what));
    }
    // Back to blocking writes (O_NONBLOCK only kept the open from waiting on a FIFO).
    rustix::fs::fcntl_setfl(&fd, rustix::fs::fcntl_getfl(&fd)? - OFlags::NONBLOCK)?;
    Ok(File::from(fd))
}

/// A folder of this process's own, registered while the value lives: paths below it are
/// created through its handle without following links.
#[derive(Debug)]
pub struct OwnedFolder {
    path: PathBuf,
    fd: Arc<OwnedFd>,
}

impl OwnedFolder {
    /// Creates `dir` (with its parents) if missing, opens it and registers it as owned. Below an
    /// already owned folder (a controller's run folder inside a comparison's), `dir` is reached
    /// without following links.
    pub fn claim(dir: &Path) -> io::Result<Self> {
        let fd = Arc::new(open_dir(dir, true)?);
        let path = lexical(dir);
        OWNED
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push((path.clone(), fd.clone()));
        Ok(Self { path, fd })
    }

    /// The folder's handle.
    pub fn handle(&self) -> &OwnedFd {
        &self.fd
    }

    /// Opens (creating it if missing, never truncating) the file `name` directly inside the
    /// folder, for reading and writing, refusing a link or a non-regular file.
    pub fn open_rw(&self, name: &str) -> io::Result<File> {
        let shown = self.path.join(name);
        open_file_at(
            &self.fd,
            &OsString::from(name),
            OFlags::RDWR | OFlags::CREATE,
            &shown,
        )
    }
}

impl Drop for OwnedFolder {
    fn drop(&mut self) {
        let mut owned = OWNED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = owned
            .iter()
            .rposition(|(p, fd)| *p == self.path && Arc::ptr_eq(fd, &self.fd))
        {
            owned.remove(i);
        }
    }
}

/// Creates the folder `path` and its missing parents; below an owned folder, a link or a file
/// where a folder goes is refused, naming it.
pub fn create_dir_all(path: &Path) -> io::Result<()> {
    open_dir(path, true).map(drop)
}

/// Creates the file `path`, which must not exist yet (`O_EXCL`: a link planted there is not
/// followed but refused), for writing. Its folder must exist.
pub fn create_new(path: &Path) -> io::Result<File> {
    let (dir, name) = open_parent(path, false)?;
    open_file_at(
        &dir,
        &name,
        OFlags::WRONLY | OFlags::CREATE | OFlags::EXCL,
        path,
    )
}

/// Creates or truncates the file `path` for writing; a link or a non-regular file there is
/// refused, naming it. Its folder must exist.
pub fn create(path: &Path) -> io::Result<File> {
    let (dir, name) = open_parent(path, false)?;
    open_file_at(
        &dir,
        &name,
        OFlags::WRONLY | OFlags::CREATE | OFlags::TRUNC,
        path,
    )
}

/// Opens the file `path` for appending, creating it if missing (never truncating); a link or a
/// non-regular file there is refused, naming it.
pub fn open_append(path: &Path) -> io::Result<File> {
    let (dir, name) = open_parent(path, false)?;
    open_file_at(
        &dir,
        &name,
        OFlags::WRONLY | OFlags::CREATE | OFlags::APPEND,
        path,
    )
}

/// Renames the file `from` to `to`, both in one folder, through that folder's handle: a link
/// at `to` is refused rather than replaced, and nothing between the check and the rename can
/// redirect it (`renameat` replaces a name, it never writes through one).
pub fn rename_in_place(from: &Path, to: &Path) -> io::Result<()> {
    let (dir, to_name) = open_parent(to, false)?;
    let from_name = from
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    check_regular_at(&dir, &to_name, to)?;
    rustix::fs::renameat(
        &dir,
        from_name.as_os_str(),
        dir.as_fd(),
        to_name.as_os_str(),
    )?;
    Ok(())
}

/// Removes the file (or link: the link itself, never its target) `path`; a missing one is not
/// an error.
pub fn remove_file(path: &Path) -> io::Result<()> {
    let (dir, name) = match open_parent(path, false) {
        Ok(v) => v,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e),
    };
    match rustix::fs::unlinkat(&dir, name.as_os_str(), AtFlags::empty()) {
        Ok(()) => Ok(()),
        Err(e) if e == rustix::io::Errno::NOENT => Ok(()),
        Err(e) => Err(io::Error::from(e)),
    }
}

/// What an output is expected to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expect {
    /// A regular file (or nothing yet).
    File,
    /// A folder (or nothing yet).
    Folder,
}

/// Checks, creating nothing and following no link, that each `(path, kind)` is absent or of
/// its kind: a link, a FIFO, a device, a file where a folder goes or a folder where a file goes
/// is refused, naming it. For the checks a command makes before its work starts.
pub fn check_outputs(outputs: &[(PathBuf, Expect)]) -> anyhow::Result<()> {
    for (path, expect) in outputs {
        // An entry that cannot be looked at (a missing parent, say) is left to the write.
        if let Ok(Some(t)) = entry_type(CWD, path.as_os_str())
            && let Some(what) = mismatch(t, *expect)
        {
            return Err(refused(path, what).into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("uam-nofollow-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn nothing_below_an_owned_folder_is_written_through_a_link() {
        let d = scratch("links");
        let victim = d.join("victim");
        std::fs::write(&victim, "keep").unwrap();
        let out = d.join("out");
        let owned = OwnedFolder::claim(&out).unwrap();
        // A planted folder link and a planted file link.
        std::os::unix::fs::symlink(&d, out.join("rows")).unwrap();
        std::os::unix::fs::symlink(&victim, out.join("tune.csv")).unwrap();
        let e = create_dir_all(&out.join("rows")).unwrap_err();
        assert!(e.to_string().contains("rows is a link"), "{e}");
        let e = create_new(&out.join("rows").join("r.json")).unwrap_err();
        assert!(e.to_string().contains("is a link"), "{e}");
        for e in [
            open_append(&out.join("tune.csv")).unwrap_err(),
            create(&out.join("tune.csv")).unwrap_err(),
            create_new(&out.join("tune.csv")).unwrap_err(),
        ] {
            assert!(e.to_string().contains("tune.csv is a link"), "{e}");
        }
        // A rename onto a link is refused, not done.
        let mut f = create_new(&out.join(".t.tmp")).unwrap();
        f.write_all(b"new").unwrap();
        let e = rename_in_place(&out.join(".t.tmp"), &out.join("tune.csv")).unwrap_err();
        assert!(e.to_string().contains("is a link"), "{e}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
        assert!(!d.join("r.json").exists());
        // A dangling link does not create its target.
        std::os::unix::fs::symlink(d.join("ghost"), out.join("ghost.csv")).unwrap();
        assert!(create(&out.join("ghost.csv")).is_err());
        assert!(!d.join("ghost").exists());
        // An owned folder's own subfolder made by us is fine, and its files are created.
        create_dir_all(&out.join("runs").join("a")).unwrap();
        create_new(&out.join("runs").join("a").join("x")).unwrap();
        assert!(out.join("runs/a/x").is_file());
        drop(owned);
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_fifo_where_an_output_goes_is_refused_without_blocking() {
        let d = scratch("fifo");
        let out = d.join("out");
        let _owned = OwnedFolder::claim(&out).unwrap();
        let st = std::process::Command::new("mkfifo")
            .arg(out.join("summary.json"))
            .status();
        if !st.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo unavailable: skipped");
            return;
        }
        let e = create(&out.join("summary.json")).unwrap_err();
        assert!(e.to_string().contains("is a FIFO"), "{e}");
        let e = check_outputs(&[(out.join("summary.json"), Expect::File)]).unwrap_err();
        assert!(e.to_string().contains("is a FIFO"), "{e}");
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn the_output_folder_itself_may_be_the_users_link() {
        let d = scratch("userlink");
        let real = d.join("real");
        std::fs::create_dir_all(&real).unwrap();
        let out = d.join("out");
        std::os::unix::fs::symlink(&real, &out).unwrap();
        let _owned = OwnedFolder::claim(&out).unwrap();
        create_new(&out.join("a.txt")).unwrap();
        assert!(real.join("a.txt").is_file());
        std::fs::remove_dir_all(&d).ok();
    }
}
