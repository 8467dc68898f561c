//! Why a sweep, a merge or a study cannot go on: each with the fields that say what to fix.
//! Every one is bad input (exit 2) and is raised before a run starts.

use std::path::PathBuf;

/// A sweep, merge or study refused its input.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// `--vary` is not `KEY=SPEC`, or its values are not numbers.
    #[error("--vary {arg}: {why}")]
    VarySyntax {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        why: String,
    },
    /// A varied key does not lead to a number in the scene.
    #[error("--vary {key}: {why}")]
    VaryKey {
        /// The dotted key.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// A varied value makes the scene invalid.
    #[error("--vary {key}={value}: {why}")]
    VaryValue {
        /// The dotted key.
        key: String,
        /// The value tried.
        value: f64,
        /// The scene's own error (file, line, field).
        why: String,
    },
    /// A plan (or part of one) over a size limit.
    #[error(transparent)]
    TooLarge(#[from] uam_run::limits::TooLarge),
    /// `--seeds` is not `A..B` (or a count `N`, meaning `0..N`) with `A < B`.
    #[error("--seeds {arg}: {why}")]
    Seeds {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        why: String,
    },
    /// `--shard` is not `K/N` with `0 <= K < N`.
    #[error("--shard {arg}: expected K/N with 0 <= K < N (K counts from 0)")]
    Shard {
        /// The argument as given.
        arg: String,
    },
    /// The output folder holds another sweep.
    #[error(
        "{dir} holds a different sweep ({field} differs: {found} there, {wanted} here); use another --out"
    )]
    DifferentSweep {
        /// The folder.
        dir: PathBuf,
        /// The first field that differs.
        field: String,
        /// Its value in the folder.
        found: String,
        /// Its value in this command.
        wanted: String,
    },
    /// A file of a sweep folder cannot be read as this version's format.
    #[error("{path}: {why}")]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// Shards given to a merge do not cover their sweep.
    #[error("the shards do not cover the sweep: {missing} of {total} runs missing ({detail})")]
    Incomplete {
        /// Runs without a row.
        missing: usize,
        /// Runs of the sweep.
        total: usize,
        /// Which shards or runs.
        detail: String,
    },
}
