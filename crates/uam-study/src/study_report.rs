//! `study.json`, typed: what a study ran (the scene, the seeds, the engine, the gains files)
//! and its statistics, of one paired study ([`Study`]) or of one at each varied condition
//! ([`ConditionStudy`]). [`StudyReport::to_json`] writes it with its keys sorted at every
//! level, as the file has always had them.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use uam_run::scene::EngineKind;

use crate::conditions::ConditionStudy;
use crate::study::{Study, Verdict};
use crate::sweep::SeedRange;
use crate::vary::Vary;

/// A gains file of one controller's runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GainsFile {
    /// The file as given.
    pub file: PathBuf,
    /// `sha256:` and the hex SHA-256 of its bytes.
    pub hash: String,
}

/// `study.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyReport {
    /// The scene file as given.
    pub scene_file: PathBuf,
    /// The scene's hash (`sha256:...`).
    pub scene_hash: String,
    /// The seeds.
    pub seeds: SeedRange,
    /// The engine of the runs (`None` without a run).
    pub engine: Option<EngineKind>,
    /// Each controller's gains file, by controller name (`None`: the scene's gains).
    pub gains: BTreeMap<String, Option<GainsFile>>,
    /// The varied keys (`study --vary` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vary: Option<Vec<Vary>>,
    /// The statistics at each condition (`study --vary` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conditions: Option<ConditionStudy>,
    /// The statistics (without `--vary`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<Study>,
}

impl StudyReport {
    /// The file's text: pretty JSON, keys sorted at every level.
    pub fn to_json(&self) -> anyhow::Result<String> {
        // Through a `serde_json::Value`, whose maps are sorted: the order of the file before
        // it was typed.
        Ok(serde_json::to_string_pretty(&serde_json::to_value(self)?)?)
    }
}

/// The verdicts of a study counted by kind (the keys of [`Verdict::key`]) and the metrics
/// found equivalent (`equivalent`), as `uam study` prints them.
pub fn verdict_counts(s: &Study) -> serde_json::Map<String, serde_json::Value> {
    let mut c = serde_json::Map::new();
    for v in Verdict::ALL {
        c.insert(v.key().into(), serde_json::json!(s.count(v)));
    }
    c.insert(
        "equivalent".into(),
        serde_json::json!(s.metrics.iter().filter(|m| m.equivalent).count()),
    );
    c
}
