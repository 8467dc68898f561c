//! `uam sweep-merge`: the shards of one sweep into one folder that looks as if the sweep had
//! run unsharded (the same `runs.csv`, `rows/`, `sweep.json` without a shard). Shards of
//! different sweeps, shards that disagree on a run, and shards that leave runs uncovered are
//! refused, naming what differs or what is missing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::run_table::{self, RUNS_FILE, RunRow};
use crate::sweep::{FORMAT, MANIFEST_FILE, Manifest, Progress, ROWS_DIR};
use crate::sweep_error::SweepError;
use uam_run::output::write_atomic;

/// What a merge produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// `sweep.json` of the merged folder.
    pub manifest: Manifest,
    /// The rows, in run-id order.
    pub rows: Vec<RunRow>,
}

/// Merges `shards` into `out`; `command` goes into `sweep.json`.
pub fn merge(out: &Path, shards: &[PathBuf], command: Vec<String>) -> anyhow::Result<Merged> {
    let mut manifests = Vec::new();
    for d in shards {
        let m = Manifest::read(d)?.ok_or_else(|| SweepError::BadFile {
            path: d.join(MANIFEST_FILE),
            why: "missing: not a sweep folder".into(),
        })?;
        manifests.push(m);
    }
    let first = manifests
        .first()
        .ok_or_else(|| anyhow::anyhow!("no shard folder given"))?;
    let spec = first.spec.clone();
    for (m, d) in manifests.iter().zip(shards).skip(1) {
        if let Some((field, found, wanted)) = spec.difference(&m.spec) {
            return Err(SweepError::DifferentSweep {
                dir: d.clone(),
                field,
                found: wanted,
                wanted: format!("{found} in {}", shards[0].display()),
            }
            .into());
        }
    }
    let keys = spec.keys();
    let plan = spec.plan();
    let mut rows: BTreeMap<String, (RunRow, PathBuf)> = BTreeMap::new();
    for (m, d) in manifests.iter().zip(shards) {
        let owned: std::collections::HashSet<&str> =
            m.runs.iter().map(|r| r.run_id.as_str()).collect();
        for r in run_table::read_table(&d.join(RUNS_FILE), &keys)? {
            if !owned.contains(r.run_id.as_str()) {
                return Err(SweepError::BadFile {
                    path: d.join(RUNS_FILE),
                    why: format!("run {} is not one of this shard's runs", r.run_id),
                }
                .into());
            }
            if let Some((other, od)) = rows.get(&r.run_id) {
                if other.without_timing() != r.without_timing() {
                    return Err(SweepError::BadFile {
                        path: d.join(RUNS_FILE),
                        why: format!("run {} differs from its row in {}", r.run_id, od.display()),
                    }
                    .into());
                }
                continue;
            }
            rows.insert(r.run_id.clone(), (r, d.clone()));
        }
    }
    let missing: Vec<&str> = plan
        .iter()
        .filter(|r| !rows.contains_key(&r.run_id))
        .map(|r| r.run_id.as_str())
        .collect();
    if !missing.is_empty() {
        let count = manifests.iter().find_map(|m| m.shard.map(|s| s.count));
        let mut detail = Vec::new();
        if let Some(n) = count {
            let given: Vec<usize> = manifests
                .iter()
                .filter_map(|m| m.shard.map(|s| s.index))
                .collect();
            let absent: Vec<String> = (0..n)
                .filter(|k| !given.contains(k))
                .map(|k| format!("{k}/{n}"))
                .collect();
            if !absent.is_empty() {
                detail.push(format!("shards {} not given", absent.join(", ")));
            }
        }
        let shown: Vec<&str> = missing.iter().take(5).copied().collect();
        detail.push(format!(
            "runs {}{}",
            shown.join(", "),
            if missing.len() > shown.len() {
                format!(" and {} more", missing.len() - shown.len())
            } else {
                String::new()
            }
        ));
        return Err(SweepError::Incomplete {
            missing: missing.len(),
            total: plan.len(),
            detail: detail.join("; "),
        }
        .into());
    }
    crate::sweep::check_sweep_outputs(out)?;
    // The merged folder: claimed for this command's life, then new or the same whole sweep.
    let _lock = uam_run::output::lock_folder(out, &command.join(" "))?;
    if let Some(m) = Manifest::read(out)? {
        m.check_same(out, &spec, None)?;
    }
    uam_run::nofollow::create_dir_all(&out.join(ROWS_DIR))
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.join(ROWS_DIR).display()))?;
    let rows: Vec<RunRow> = rows.into_values().map(|(r, _)| r).collect();
    for r in &rows {
        write_atomic(
            &out.join(ROWS_DIR).join(format!("{}.csv", r.run_id)),
            run_table::table_text(&keys, [r]).as_bytes(),
        )?;
    }
    write_atomic(
        &out.join(RUNS_FILE),
        run_table::table_text(&keys, &rows).as_bytes(),
    )?;
    let manifest = Manifest {
        format: FORMAT.into(),
        command,
        scene_file: first.scene_file.clone(),
        spec,
        shard: None,
        sweep_runs: plan.len(),
        progress: Progress {
            finished: rows.len(),
            total: plan.len(),
        },
        runs: plan,
    };
    manifest.write(out)?;
    Ok(Merged { manifest, rows })
}
