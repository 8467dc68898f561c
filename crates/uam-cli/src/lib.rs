//! The library behind the `uam` binary: scene files, running a scene, its outputs (summary,
//! time series, plots) and comparisons. The only crate that ties model, control, engine and
//! visualizers together.

pub mod compare;
pub mod output;
pub mod plot;
pub mod plots;
pub mod scene;
pub mod simulate;
pub mod summary;
pub mod timeseries;

/// The robot used when neither `--robot` nor the scene names one (relative to the working
/// directory).
pub const DEFAULT_ROBOT: &str = "robot/aerial_manipulator.urdf";
