//! A sweep's plan: what identifies it ([`SweepSpec`]), its runs with their stable ids
//! ([`PlannedRun`]), the deterministic slices of `--shard K/N`, and `sweep.json`
//! ([`Manifest`]), which lets the same command on the same folder resume, refuses a folder of
//! another sweep, and lets `uam sweep-merge` check that shards belong together and cover the
//! sweep.

use std::path::{Path, PathBuf};

use anyhow::Context;
use serde::{Deserialize, Serialize};
use uam_control::ControllerKind;

use crate::sweep_error::SweepError;
use crate::vary::{Vary, combinations};
use uam_run::scene::EngineKind;

/// The file's name in a sweep folder.
pub const MANIFEST_FILE: &str = "sweep.json";
/// The folder of per-run rows in a sweep folder (one `<run_id>.csv` each).
pub const ROWS_DIR: &str = "rows";
/// The folder of the scene variants a sweep runs.
pub const SCENES_DIR: &str = "scenes";
/// The folder of per-run summaries (`--keep-runs`).
pub const RUNS_DIR: &str = "runs";

/// Checks, before a sweep (or a merge) claims `out`, that none of the files and folders it
/// writes there is a link or of the wrong kind ([`uam_run::nofollow::check_outputs`]).
pub fn check_sweep_outputs(out: &Path) -> anyhow::Result<()> {
    use uam_run::nofollow::Expect;
    uam_run::nofollow::check_outputs(&[
        (out.join(SCENES_DIR), Expect::Folder),
        (out.join(ROWS_DIR), Expect::Folder),
        (out.join(RUNS_DIR), Expect::Folder),
        (out.join(MANIFEST_FILE), Expect::File),
        (out.join(crate::run_table::RUNS_FILE), Expect::File),
        (out.join(uam_run::output::LOCK_FILE), Expect::File),
    ])
}
/// The format tag of `sweep.json`: 2 since each row file carries a digest
/// ([`crate::row_digest`]); a folder of format 1 is refused (start it afresh).
pub const FORMAT: &str = "uam-sweep/2";

/// A half-open range of seeds `start..end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedRange {
    /// First seed.
    pub start: u64,
    /// One past the last seed.
    pub end: u64,
}

impl SeedRange {
    /// Parses `A..B` (half-open, `A < B`) or a count `N` (`0..N`).
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        let bad = |why: &str| SweepError::Seeds {
            arg: arg.to_string(),
            why: why.to_string(),
        };
        let whole = |s: &str| {
            s.trim()
                .parse::<u64>()
                .map_err(|_| bad(&format!("`{}` is not a whole number", s.trim())))
        };
        let (start, end) = match arg.split_once("..") {
            Some((a, b)) => (whole(a)?, whole(b)?),
            None => (0, whole(arg)?),
        };
        if start >= end {
            return Err(bad("the range is empty (A..B runs A, A+1, ..., B-1)"));
        }
        Ok(Self { start, end })
    }

    /// The seeds.
    pub fn seeds(&self) -> std::ops::Range<u64> {
        self.start..self.end
    }

    /// How many.
    pub fn len(&self) -> u64 {
        self.end - self.start
    }

    /// Never true (a parsed range is not empty).
    pub fn is_empty(&self) -> bool {
        self.end <= self.start
    }
}

impl std::fmt::Display for SeedRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

/// The `K`-th of `N` slices of a sweep (`K` from 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// This slice, from 0.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(arg: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::Shard {
            arg: arg.to_string(),
        };
        let (k, n) = arg.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Whether the run at position `i` of the plan belongs to this slice (round robin, so
    /// every slice gets a share of each controller and variant).
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The gains files applied to each controller of a sweep (their hashes; `null`: the scene's
/// gains), under the controller's name, part of a sweep's identity.
pub type GainsHashes = std::collections::BTreeMap<ControllerKind, Option<String>>;

/// Everything that decides a sweep's runs and their results: two commands with equal specs
/// are the same sweep (shards included); the scene is identified by its hash, not its path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// `sha256:` and the hex SHA-256 of the scene file's bytes.
    pub scene_hash: String,
    /// The seeds.
    pub seeds: SeedRange,
    /// The controllers, in run order.
    pub controllers: Vec<ControllerKind>,
    /// `--engine`, if given.
    pub engine: Option<EngineKind>,
    /// `--duration` (s), if given.
    pub duration: Option<f64>,
    /// `--robot`, if given.
    pub robot: Option<PathBuf>,
    /// The varied keys and their values.
    pub vary: Vec<Vary>,
    /// The gains files applied.
    pub gains: GainsHashes,
}

/// One run of the plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannedRun {
    /// Stable id: `s<seed>-<controller>` and `-v<variant>` with `--vary`, zero-padded so
    /// that their order as text is the plan's order.
    pub run_id: String,
    /// The seed.
    pub seed: u64,
    /// The controller.
    pub controller: ControllerKind,
    /// Index of the scene variant (the combination of varied values).
    pub variant: usize,
    /// The varied values, in the order of [`SweepSpec::vary`].
    pub values: Vec<f64>,
}

fn digits(n: u64) -> usize {
    n.max(1).ilog10() as usize + 1
}

impl SweepSpec {
    /// The varied keys (the columns after `engine` in `runs.csv`).
    pub fn keys(&self) -> Vec<String> {
        self.vary.iter().map(|v| v.key.clone()).collect()
    }

    /// The combinations of varied values, one per scene variant.
    pub fn variants(&self) -> Vec<Vec<f64>> {
        combinations(&self.vary)
            .into_iter()
            .map(|c| {
                c.iter()
                    .zip(&self.vary)
                    .map(|(i, v)| v.values[*i])
                    .collect()
            })
            .collect()
    }

    /// Every run, in run-id order: seeds, then controllers, then variants.
    pub fn plan(&self) -> Vec<PlannedRun> {
        let variants = self.variants();
        let sw = digits(self.seeds.end - 1);
        let vw = digits(variants.len() as u64 - 1);
        let mut runs = Vec::new();
        for seed in self.seeds.seeds() {
            for c in &self.controllers {
                for (vi, values) in variants.iter().enumerate() {
                    let mut run_id = format!("s{seed:0sw$}-{}", c.name());
                    if !self.vary.is_empty() {
                        run_id.push_str(&format!("-v{vi:0vw$}"));
                    }
                    runs.push(PlannedRun {
                        run_id,
                        seed,
                        controller: *c,
                        variant: vi,
                        values: values.clone(),
                    });
                }
            }
        }
        runs
    }

    /// The seal of this sweep's rows ([`crate::row_digest::seal`] of the spec): a row file
    /// opens only under the seal of the sweep that wrote it.
    pub fn seal(&self) -> String {
        crate::row_digest::seal(self)
    }

    /// The runs of `shard` (all without one).
    pub fn slice(&self, shard: Option<Shard>) -> Vec<PlannedRun> {
        self.plan()
            .into_iter()
            .enumerate()
            .filter(|(i, _)| shard.is_none_or(|s| s.owns(*i)))
            .map(|(_, r)| r)
            .collect()
    }

    /// The first field in which `other` differs, with both values as text.
    pub fn difference(&self, other: &SweepSpec) -> Option<(String, String, String)> {
        first_difference(self, other)
    }
}

/// How far a sweep folder got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Progress {
    /// Runs of this folder's slice with a row.
    pub finished: usize,
    /// Runs of this folder's slice.
    pub total: usize,
}

/// `sweep.json`: the command, the scene, the spec, this folder's slice and its runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The command line that made (or last resumed) the folder.
    pub command: Vec<String>,
    /// The scene file as given.
    pub scene_file: PathBuf,
    /// What identifies the sweep.
    pub spec: SweepSpec,
    /// The slice this folder holds (`None`: the whole sweep).
    pub shard: Option<Shard>,
    /// Runs of the whole sweep.
    pub sweep_runs: usize,
    /// How far this folder got.
    pub progress: Progress,
    /// The runs of this folder's slice.
    pub runs: Vec<PlannedRun>,
}

impl Manifest {
    /// Reads `DIR/sweep.json` if there is one.
    pub fn read(dir: &Path) -> anyhow::Result<Option<Self>> {
        let path = dir.join(MANIFEST_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| SweepError::BadFile {
            path: path.clone(),
            why: format!("not a sweep of this uam version: {e}"),
        })?;
        if m.format != FORMAT {
            return Err(SweepError::BadFile {
                path,
                why: format!(
                    "format `{}`, expected `{FORMAT}` (a folder of an earlier uam version, whose rows carry no digest, cannot be resumed or merged: start the sweep afresh in another --out)",
                    m.format
                ),
            }
            .into());
        }
        Ok(Some(m))
    }

    /// Writes `DIR/sweep.json` atomically.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        let text = serde_json::to_string_pretty(self)?;
        uam_run::output::write_atomic(&dir.join(MANIFEST_FILE), text.as_bytes())
    }

    /// Refuses a folder whose sweep or slice is not `spec` and `shard`.
    pub fn check_same(
        &self,
        dir: &Path,
        spec: &SweepSpec,
        shard: Option<Shard>,
    ) -> Result<(), SweepError> {
        if let Some((field, found, wanted)) = self.spec.difference(spec) {
            return Err(SweepError::DifferentSweep {
                dir: dir.to_path_buf(),
                field,
                found,
                wanted,
            });
        }
        if self.shard != shard {
            let show = |s: Option<Shard>| {
                s.map_or("the whole sweep".to_string(), |s| format!("shard {s}"))
            };
            return Err(SweepError::DifferentSweep {
                dir: dir.to_path_buf(),
                field: "shard".into(),
                found: show(self.shard),
                wanted: show(shard),
            });
        }
        Ok(())
    }
}

/// The first top-level field in which two specs (a sweep's, a tuning's: what identifies the
/// work in a folder) differ, as `(field, this value, that value)` in JSON text; `None` if they
/// are equal or are not JSON objects.
pub fn first_difference<T: Serialize>(this: &T, that: &T) -> Option<(String, String, String)> {
    let a = serde_json::to_value(this).expect("specs serialize");
    let b = serde_json::to_value(that).expect("specs serialize");
    let (a, b) = (a.as_object()?, b.as_object()?);
    a.iter().find_map(|(k, v)| {
        let w = &b[k];
        (v != w).then(|| (k.clone(), v.to_string(), w.to_string()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> SweepSpec {
        SweepSpec {
            scene_hash: "sha256:x".into(),
            seeds: SeedRange::parse("8..12").unwrap(),
            controllers: vec![ControllerKind::DobFlc, ControllerKind::DobPd],
            engine: None,
            duration: None,
            robot: None,
            vary: vec![Vary::parse("a=1,2,3").unwrap()],
            gains: GainsHashes::new(),
        }
    }

    #[test]
    fn run_ids_sort_in_plan_order_and_are_unique() {
        let p = spec().plan();
        assert_eq!(p.len(), 4 * 2 * 3);
        assert_eq!(p[0].run_id, "s08-dob-flc-v0");
        assert_eq!(p[3].run_id, "s08-dob-pd-v0");
        let mut ids: Vec<&str> = p.iter().map(|r| r.run_id.as_str()).collect();
        let given = ids.clone();
        ids.sort();
        ids.dedup();
        assert_eq!(ids, given);
    }

    #[test]
    fn shards_partition_the_plan() {
        let s = spec();
        let mut all: Vec<String> = (0..5)
            .flat_map(|k| s.slice(Some(Shard { index: k, count: 5 })))
            .map(|r| r.run_id)
            .collect();
        all.sort();
        let whole: Vec<String> = s.plan().into_iter().map(|r| r.run_id).collect();
        assert_eq!(all, whole);
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
    }

    #[test]
    fn seeds_are_half_open_or_a_count() {
        assert_eq!(
            SeedRange::parse("3..5")
                .unwrap()
                .seeds()
                .collect::<Vec<_>>(),
            [3, 4]
        );
        assert_eq!(
            SeedRange::parse("2").unwrap(),
            SeedRange { start: 0, end: 2 }
        );
        assert!(SeedRange::parse("5..5").is_err());
        assert!(SeedRange::parse("a..5").is_err());
    }

    #[test]
    fn a_different_spec_names_the_field() {
        let mut b = spec();
        b.seeds.end = 13;
        let (f, _, _) = spec().difference(&b).unwrap();
        assert_eq!(f, "seeds");
        assert!(spec().difference(&spec()).is_none());
    }
}
