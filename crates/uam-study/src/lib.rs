//! The studies layer: many runs of a scene, over the scene-and-run core (`uam-run`). Scene
//! variants edited as TOML text (`vary`), a sweep's plan, ids and shards (`sweep`), its rows
//! (`run_table`, `runs.csv`, each durable row sealed by `row_digest`), running them on a rayon pool (`batch`, `sweep_exec`), merging
//! shards (`merge`), the statistics (`stats`), the paired study (`study`), the study of any robot's arms (`any_study`) and its tuning (`any_tune`), and the study at
//! each operating condition (`conditions`), tuning (`tune`, `tune_search`) and their figures
//! (`study_plots`, `tune_plots`), and the drivers of a study and a tuning as one call each
//! (`study_driver`, `tune_driver`, on `driver`) with their typed reports (`study_report`,
//! `tune_report`: `study.json`, `tune.json`). The `uam` binary and the Python package call the same
//! functions here; the core below never depends on this crate (checked by `cargo xtask layers`).

pub mod any_study;
pub mod any_tune;
pub mod batch;
pub mod conditions;
pub mod driver;
pub mod merge;
pub mod row_digest;
pub mod run_table;
pub mod stats;
pub mod study;
pub mod study_driver;
pub mod study_plots;
pub mod study_report;
pub mod sweep;
pub mod sweep_error;
pub mod sweep_exec;
pub mod tune;
pub mod tune_conditions;
pub mod tune_driver;
mod tune_markdown;
pub mod tune_plots;
pub mod tune_report;
pub mod tune_search;
pub mod vary;
