//! `uam sweep-merge`: the shards of one sweep into one folder that looks as if the sweep had
//! run unsharded (the same `runs.csv`, `rows/`, `sweep.json` without a shard). Shards of
//! different sweeps, shards that disagree on a run, and shards that leave runs uncovered are
//! refused, naming what differs or what is missing. The rows come from each shard's `rows/`
//! (the durable record, each row sealed by its digest and checked against the plan); a shard's
//! `runs.csv` may lag it, but a row there that differs from its row file is refused.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::run_table::{self, RUNS_FILE, RunRow};
use crate::sweep::{FORMAT, MANIFEST_FILE, Manifest, Progress, ROWS_DIR};
use crate::sweep_error::SweepError;
use crate::sweep_exec::{read_planned_row, remove_temporaries};
use uam_run::output::{output_failed, write_atomic};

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
    let seal = spec.seal();
    let plan = spec.plan();
    let mut rows: BTreeMap<String, (RunRow, PathBuf)> = BTreeMap::new();
    for (m, d) in manifests.iter().zip(shards) {
        // The shard's runs are its slice of the plan, not whatever its sweep.json lists.
        if m.runs != spec.slice(m.shard) {
            return Err(SweepError::BadFile {
                path: d.join(MANIFEST_FILE),
                why: format!(
                    "its runs are not {} of its sweep: edited; this shard cannot be merged",
                    m.shard
                        .map_or("the whole plan".to_string(), |s| format!("shard {s}'s"))
                ),
            }
            .into());
        }
        // The durable rows (rows/), each sealed and checked against the plan.
        let mut own: BTreeMap<String, RunRow> = BTreeMap::new();
        for run in &m.runs {
            if let Some(r) = read_planned_row(d, &keys, &seal, run)? {
                own.insert(r.run_id.clone(), r);
            }
        }
        // runs.csv is rebuilt from rows/ and may lag it (a crash); a row there that differs
        // from its row file (an edit) or has none is refused, naming its line.
        check_table(&d.join(RUNS_FILE), &keys, &own)?;
        for (id, r) in own {
            if let Some((other, od)) = rows.get(&id) {
                if other.without_timing() != r.without_timing() {
                    return Err(SweepError::BadFile {
                        path: d.join(ROWS_DIR).join(format!("{id}.csv")),
                        why: format!("run {id} differs from its row in {}", od.display()),
                    }
                    .into());
                }
                continue;
            }
            rows.insert(id, (r, d.clone()));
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
    remove_temporaries(out)?;
    // The checks are done: a write that fails now is an output failure (exit 4), and every
    // file is written whole or not at all.
    let rows: Vec<RunRow> = rows.into_values().map(|(r, _)| r).collect();
    let written = (|| -> anyhow::Result<()> {
        uam_run::nofollow::create_dir_all(&out.join(ROWS_DIR))
            .with_context(|| format!("cannot create {}", out.join(ROWS_DIR).display()))?;
        for r in &rows {
            write_atomic(
                &out.join(ROWS_DIR).join(format!("{}.csv", r.run_id)),
                run_table::row_file_text(&keys, &seal, r).as_bytes(),
            )?;
        }
        write_atomic(
            &out.join(RUNS_FILE),
            run_table::table_text(&keys, &rows).as_bytes(),
        )
    })();
    written.map_err(output_failed)?;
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
    manifest.write(out).map_err(output_failed)?;
    Ok(Merged { manifest, rows })
}

/// Checks a shard's `runs.csv` (if it has one) against its row files `own`: every row there
/// must be its run's row file's, or the error names the line.
fn check_table(path: &Path, keys: &[String], own: &BTreeMap<String, RunRow>) -> anyhow::Result<()> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
    };
    // The header is checked by the table's reader.
    run_table::parse_table(text.lines().next().unwrap_or_default(), keys, path)?;
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.is_empty() {
            continue;
        }
        let at = PathBuf::from(format!("{}:{}", path.display(), i + 1));
        let r = RunRow::parse(line, keys.len(), &at.display().to_string())?;
        let why = match own.get(&r.run_id) {
            Some(o) if *o == r => continue,
            Some(_) => format!(
                "run {} differs from {}: the table was edited; the row files are the record (remove runs.csv to merge from them)",
                r.run_id,
                Path::new(ROWS_DIR)
                    .join(format!("{}.csv", r.run_id))
                    .display()
            ),
            None => format!(
                "run {} has no row file {}: not a row of this shard",
                r.run_id,
                Path::new(ROWS_DIR)
                    .join(format!("{}.csv", r.run_id))
                    .display()
            ),
        };
        return Err(SweepError::BadFile { path: at, why }.into());
    }
    Ok(())
}
