//! The conditions of a tuning (`uam tune --vary`): every combination of the varied values,
//! their names (`-v<i>`), and their scene texts, each checked as `uam sweep` checks them.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use uam_run::scene::EngineKind;
use uam_run::simulate::{Overrides, RobotChoice, prepare_text};

use crate::sweep_error::SweepError;
use crate::sweep_exec::variant_text;
use crate::tune_report::TuneCondition;
use crate::vary::{Vary, combinations};

/// The conditions of a tuning: every combination of the `--vary` values (one, empty, without).
pub struct Conditions {
    /// The varied keys and their values.
    pub vary: Vec<Vary>,
    /// Each combination's values, in the keys' order.
    pub values: Vec<Vec<f64>>,
}

impl Conditions {
    /// Every combination of `vary`'s values.
    pub fn new(vary: &[Vary]) -> Self {
        let values = combinations(vary)
            .into_iter()
            .map(|c| c.iter().zip(vary).map(|(i, v)| v.values[*i]).collect())
            .collect();
        Self {
            vary: vary.to_vec(),
            values,
        }
    }

    /// The combinations' count (one without `--vary`).
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether there is no combination (never: one without `--vary`).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// `-v<i>`, zero-padded, or nothing without `--vary`.
    pub fn suffix(&self, i: usize) -> String {
        if self.vary.is_empty() {
            String::new()
        } else {
            let w = (self.len().max(2) - 1).ilog10() as usize + 1;
            format!("-v{i:0w$}")
        }
    }

    /// The keys and values of combination `i`.
    pub fn pairs(&self, i: usize) -> Vec<(&str, f64)> {
        self.vary
            .iter()
            .zip(&self.values[i])
            .map(|(v, x)| (v.key.as_str(), *x))
            .collect()
    }

    /// `key=value, ...` of combination `i`.
    pub fn describe(&self, i: usize) -> String {
        self.pairs(i)
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `tune.json`'s `conditions`: each combination's name and values.
    pub fn entries(&self) -> Vec<TuneCondition> {
        (0..self.len())
            .map(|i| TuneCondition {
                condition: self.suffix(i).trim_start_matches('-').to_string(),
                values: self
                    .pairs(i)
                    .iter()
                    .map(|(k, v)| (k.to_string(), *v))
                    .collect(),
            })
            .collect()
    }

    /// Checks every varied value alone, then every combination, on `engine` (as `uam sweep`
    /// does, so an error names the key and value): every check of a run (the scene's,
    /// against the robot `robot` or the scene's, with the `duration` override, and for each
    /// combination its first control period with `controller`), before anything is
    /// written; returns the combinations' scene texts.
    pub fn texts(
        &self,
        base: &str,
        scene: &Path,
        engine: EngineKind,
        run: &RunOptions<'_>,
    ) -> anyhow::Result<Vec<String>> {
        let robot = run.robot.map_or(RobotChoice::Scene, RobotChoice::File);
        let overrides = Overrides {
            controller: Some(run.controller),
            seed: None,
            duration: run.duration,
            engine: None,
            package_paths: run.package_paths.to_vec(),
        };
        let check = |t: &str| prepare_text(t, scene, robot, &overrides);
        for v in &self.vary {
            for x in &v.values {
                let t = variant_text(base, scene, Some(engine), &[(&v.key, *x)])?;
                check(&t).map_err(|e| SweepError::VaryValue {
                    key: v.key.clone(),
                    value: *x,
                    why: format!("{e:#}"),
                })?;
            }
        }
        (0..self.len())
            .map(|i| {
                let t = variant_text(base, scene, Some(engine), &self.pairs(i))?;
                let what = |e: anyhow::Error| anyhow!("--vary {}: {e:#}", self.describe(i));
                let p = check(&t).map_err(what)?;
                crate::batch::check_runs(&p).map_err(what)?;
                Ok(t)
            })
            .collect()
    }
}

/// What a tuning's runs are given besides their scene text: the robot (`--robot`, else the
/// scene's), the duration (`--duration`) and the controller tuned.
pub struct RunOptions<'a> {
    /// `--robot`.
    pub robot: Option<&'a Path>,
    /// `--package-path`.
    pub package_paths: &'a [PathBuf],
    /// `--duration` (s).
    pub duration: Option<f64>,
    /// The controller tuned.
    pub controller: uam_control::ControllerKind,
}
