//! The errors of a scene: [`SceneError`] (a file, a line, a message: what a user reads) and
//! [`FieldError`] (a check's failure on one field, before it is located in the file).

use std::path::{Path, PathBuf};

use uam_control::ControlError;
use uam_model::ModelError;
use uam_sim::SimError;

use super::locate::locate;

/// A scene file could not be used.
#[derive(Debug, thiserror::Error)]
#[error("{path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SceneError {
    /// The file.
    pub path: PathBuf,
    /// The 1-based line, where known.
    pub line: Option<usize>,
    /// What is wrong (with the field).
    pub message: String,
}

impl SceneError {
    /// The error of field `field` (a dotted path such as `limits.max_tilt` or
    /// `waypoints[0].time`) of the scene text `text` read from `path`: the line found by
    /// [`locate`], the message starting with the field.
    pub fn at_field(text: &str, path: &Path, field: &str, message: &str) -> Self {
        Self {
            path: path.to_path_buf(),
            line: locate(text, field),
            message: if field.is_empty() {
                message.to_string()
            } else {
                format!("{field}: {message}")
            },
        }
    }
}

/// A check's failure on one field of a scene: the field as a dotted path (`limits.max_tilt`,
/// `waypoints[2]`, `initial.q[6]`; empty where no one field is at fault) and what is wrong.
/// [`SceneError::at_field`] turns it into a located error.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// The dotted field (empty: the scene as a whole).
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

impl FieldError {
    /// The failure of `field` with `message`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }

    /// This failure located in the scene text `text` read from `path`.
    pub fn at(&self, text: &str, path: &Path) -> SceneError {
        SceneError::at_field(text, path, &self.field, &self.message)
    }
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.field.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for FieldError {}

/// The settings' own structured errors name their field.
impl From<SimError> for FieldError {
    fn from(e: SimError) -> Self {
        match e {
            SimError::InvalidConfig { field, detail } => Self::new(field, detail),
            other => Self::new("", other.to_string()),
        }
    }
}

impl From<ModelError> for FieldError {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::InvalidParameter { name, detail } => Self::new(name, detail),
            other => Self::new("", other.to_string()),
        }
    }
}

impl From<uam_estimate::EstimateError> for FieldError {
    fn from(e: uam_estimate::EstimateError) -> Self {
        match e {
            uam_estimate::EstimateError::InvalidConfig { field, problem } => {
                Self::new(field, problem)
            }
            other => Self::new("estimator", other.to_string()),
        }
    }
}

impl From<ControlError> for FieldError {
    fn from(e: ControlError) -> Self {
        match e {
            ControlError::InvalidConfig { field, detail } => {
                Self::new(format!("controller.{field}"), detail)
            }
            ControlError::UnreachableWaypoint { index, .. } => {
                Self::new(format!("waypoints[{index}]"), e.to_string())
            }
            ControlError::UnreachablePath { segment, .. } => {
                Self::new(format!("path.segment[{segment}]"), e.to_string())
            }
            ControlError::CheckStopped { .. } => Self::new("path", e.to_string()),
            other => Self::new("waypoints", other.to_string()),
        }
    }
}
