//! The one error type of the crate.
//!
//! Rerun's own error types stay inside this crate: they are converted to strings here, so a
//! caller (the CLI) never depends on Rerun's types.

use std::path::PathBuf;

/// Everything that can go wrong while recording a run.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A [`crate::RecordOptions`] field is out of range.
    #[error("invalid recording option `{field}`: {detail}")]
    InvalidOptions {
        /// Name of the field, as spelled in [`crate::RecordOptions`].
        field: &'static str,
        /// What is wrong with it.
        detail: String,
    },
    /// The `.rrd` file could not be created (missing folder, permissions, ...).
    #[error("cannot create Rerun recording {}", path.display())]
    Create {
        /// The file that was to be written.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The `.rrd` file was created but could not be written completely.
    #[error("cannot write Rerun recording {}: {detail}", path.display())]
    Write {
        /// The file being written.
        path: PathBuf,
        /// What failed.
        detail: String,
    },
    /// The viewer URL is not a Rerun `/proxy` URL, or the data could not be delivered to it.
    #[error("cannot stream to the Rerun viewer at {url}: {detail}")]
    Connect {
        /// The URL (`rerun+http://HOST:PORT/proxy`).
        url: String,
        /// What failed.
        detail: String,
    },
    /// A frame cannot be placed on the timelines (non-finite time, time going backwards).
    #[error("frame at step {step} (t = {time} s) cannot be recorded: {detail}")]
    InvalidFrame {
        /// Step index given with the frame.
        step: u64,
        /// The frame's time (s).
        time: f64,
        /// What is wrong with it.
        detail: String,
    },
    /// An event has a non-finite time.
    #[error("event `{kind}` at t = {time} s cannot be recorded: time is not finite")]
    InvalidEvent {
        /// The event's kind (snake_case name).
        kind: &'static str,
        /// The event's time (s).
        time: f64,
    },
    /// Any other failure inside the Rerun SDK (serialization, background threads).
    #[error("Rerun SDK error: {0}")]
    Rerun(String),
}

/// Converts any Rerun SDK error to [`RecordError::Rerun`], keeping only its message.
pub(crate) fn rerun(e: impl std::fmt::Display) -> RecordError {
    RecordError::Rerun(e.to_string())
}
