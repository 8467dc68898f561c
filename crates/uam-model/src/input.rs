//! Reading an input file: a scene, a URDF and its robot data file, a gains file, a saved run.
//!
//! The one reader of every file the tools take as input, so the rule has one home: only a
//! regular file is read (`/dev/zero` would be read until memory runs out, a FIFO blocks, a
//! folder cannot be read), stated before it is opened, and a file read whole holds at most
//! [`MAX_INPUT_BYTES`] (the bundled URDF and the shipped scenes are a few kB). A file read as a
//! stream, row by row in bounded memory ([`open`], a saved run's `timeseries.csv`), has no
//! size limit.

use std::fs::{File, Metadata};
use std::io::Read;
use std::path::Path;

/// The largest input file read whole (bytes): 16 MiB.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// What is wrong with an input file, its path aside (the caller's error names it).
#[derive(Debug, thiserror::Error)]
pub enum InputProblem {
    /// The file cannot be opened or read (missing, no permission).
    #[error("cannot read: {0}")]
    Io(std::io::Error),
    /// The path names something other than a regular file.
    #[error("is a {kind}, not a regular file")]
    NotRegular {
        /// `folder`, `FIFO`, `character device`, `block device`, `socket` or `special file`.
        kind: &'static str,
    },
    /// The file is larger than its limit ([`MAX_INPUT_BYTES`], or a mesh's
    /// [`crate::robot::MAX_MESH_BYTES`]).
    #[error("is {size} bytes, more than the {} MiB an input file may hold", limit >> 20)]
    TooLarge {
        /// Its size (bytes), at least `limit + 1`.
        size: u64,
        /// The limit (bytes).
        limit: u64,
    },
    /// A text file is not UTF-8.
    #[error("is not UTF-8 text")]
    NotUtf8,
}

/// What kind of thing `m` describes, if not a regular file.
fn not_regular(m: &Metadata) -> Option<&'static str> {
    let t = m.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("FIFO");
        }
        if t.is_char_device() {
            return Some("character device");
        }
        if t.is_block_device() {
            return Some("block device");
        }
        if t.is_socket() {
            return Some("socket");
        }
    }
    Some("special file")
}

/// Opens `path` if it is a regular file (checked before opening, so a FIFO never blocks, and
/// again on the open file); for files read as a stream, whatever their size.
pub fn open(path: &Path) -> Result<File, InputProblem> {
    let regular = |m: &Metadata| match not_regular(m) {
        Some(kind) => Err(InputProblem::NotRegular { kind }),
        None => Ok(()),
    };
    regular(&std::fs::metadata(path).map_err(InputProblem::Io)?)?;
    let f = File::open(path).map_err(InputProblem::Io)?;
    regular(&f.metadata().map_err(InputProblem::Io)?)?;
    Ok(f)
}

/// The bytes of the regular file `path`, at most [`MAX_INPUT_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, InputProblem> {
    read_bytes_at_most(path, MAX_INPUT_BYTES)
}

/// The bytes of the regular file `path`, at most `limit` (a URDF mesh's
/// [`crate::robot::MAX_MESH_BYTES`]; every other input [`MAX_INPUT_BYTES`]).
pub fn read_bytes_at_most(path: &Path, limit: u64) -> Result<Vec<u8>, InputProblem> {
    let f = open(path)?;
    let size = f.metadata().map_err(InputProblem::Io)?.len();
    if size > limit {
        return Err(InputProblem::TooLarge { size, limit });
    }
    // A file that grows while it is read stops at the limit too.
    let mut bytes = Vec::with_capacity(size as usize);
    f.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(InputProblem::Io)?;
    if bytes.len() as u64 > limit {
        return Err(InputProblem::TooLarge {
            size: bytes.len() as u64,
            limit,
        });
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file `path`, at most [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> Result<String, InputProblem> {
    String::from_utf8(read_bytes(path)?).map_err(|_| InputProblem::NotUtf8)
}
