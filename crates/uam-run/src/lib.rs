//! Scenes and runs: scene files, building, checking and running a scene, its outputs (the typed
//! summary, the streamed time series, plots), comparisons, and many runs (sweeps, merges, paired
//! studies, tuning). It ties model, control and engine together, without a renderer or Rerun,
//! so that both the `uam` binary and the Python package stand on it.

pub mod batch;
pub mod compare;
pub mod conditions;
pub mod estimate_plots;
pub mod gains;
pub mod limits;
pub mod merge;
pub mod metric;
pub mod output;
pub mod plot;
pub mod plots;
pub mod queries;
pub mod run_table;
pub mod scene;
pub mod simulate;
pub mod stats;
pub mod study;
pub mod study_plots;
pub mod summary;
pub mod sweep;
pub mod sweep_error;
pub mod sweep_exec;
pub mod timeseries;
pub mod tune;
pub mod tune_plots;
pub mod tune_search;
pub mod vary;

/// The robot used when neither `--robot` nor the scene names one (relative to the working
/// directory).
pub const DEFAULT_ROBOT: &str = "robot/aerial_manipulator.urdf";
