//! Scenes and runs: scene files, building, checking and running a scene, its outputs (the typed
//! summary, the streamed time series, plots) and comparisons. It ties model, control and engine
//! together, without a renderer or Rerun, so that the `uam` binary, the Python package and the
//! studies layer above it (`uam-study`: sweeps, merges, paired studies, tuning) stand on it;
//! it never reaches up into that layer (checked by `cargo xtask layers`).

pub mod any_plots;
pub mod any_run;
pub mod compare;
pub mod estimate_plots;
mod float_text;
pub mod gains;
pub mod limits;
pub mod metric;
pub mod model_query;
pub mod nofollow;
pub mod output;
pub mod plot;
pub mod plots;
pub mod pre_run;
pub mod queries;
pub mod randomization;
pub mod run_folder;
pub mod scene;
pub mod simulate;
pub mod summary;
pub mod timeseries;

/// The robot used when neither `--robot` nor the scene names one (relative to the working
/// directory).
pub const DEFAULT_ROBOT: &str = "robot/aerial_manipulator.urdf";
