//! `runs.csv`: one row per run of a sweep, flat columns with stable names (documented in
//! `docs/studies.md`). [`RunRow`] is its schema, written and read back typed; its metric columns
//! are the registry's ([`uam_run::metric`]), in its order, read from each run's summary by it.
//!
//! Numbers are in shortest round-trip form (a row reads back bit-identical); an absent value
//! (no payload, a non-finite RMS) is an empty cell; booleans are `true` / `false`.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use uam_control::ControllerKind;
use uam_sim::run_types::StopKind;

use crate::row_digest::{self, DIGEST_COLUMN};
use crate::sweep_error::SweepError;
use uam_run::metric::Kind;
pub use uam_run::metric::Metric;
use uam_run::scene::EngineKind;
use uam_run::summary::RunSummary;

/// The file's name in a sweep folder.
pub const RUNS_FILE: &str = "runs.csv";

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// The run's id (`s<seed>-<controller>[-v<variant>]`).
    pub run_id: String,
    /// The seed of every random process.
    pub seed: u64,
    /// The controller.
    pub controller: ControllerKind,
    /// The engine.
    pub engine: EngineKind,
    /// The varied keys' values, in the order of the sweep's `--vary`.
    pub values: Vec<f64>,
    /// How the run ended (never `interrupted`: an interrupted run has no row).
    pub stop: StopKind,
    /// The metric columns, in the order of [`Metric::all`] (`None`: an empty cell).
    pub metrics: Vec<Option<f64>>,
}

impl RunRow {
    /// The row of a finished run of `controller`.
    pub fn new(run_id: &str, controller: ControllerKind, values: &[f64], s: &RunSummary) -> Self {
        let metrics = Metric::all().into_iter().map(|m| m.read(s)).collect();
        Self {
            run_id: run_id.to_string(),
            seed: s.seed,
            controller,
            engine: s.engine,
            values: values.to_vec(),
            stop: s.stop.kind,
            metrics,
        }
    }

    /// The value of metric `m`.
    pub fn get(&self, m: Metric) -> Option<f64> {
        Metric::all()
            .iter()
            .position(|x| *x == m)
            .and_then(|i| self.metrics[i])
    }

    /// The row without its timing columns (what must not depend on `--jobs` or sharding).
    pub fn without_timing(&self) -> Self {
        let mut r = self.clone();
        for (m, v) in Metric::all().into_iter().zip(r.metrics.iter_mut()) {
            if m.is_timing() {
                *v = None;
            }
        }
        r
    }

    /// The CSV line (no newline).
    pub fn to_line(&self) -> String {
        let mut cells = vec![
            self.run_id.clone(),
            self.seed.to_string(),
            self.controller.name().to_string(),
            self.engine.name().to_string(),
        ];
        cells.extend(self.values.iter().map(|v| format!("{v}")));
        for (m, v) in Metric::all().into_iter().zip(&self.metrics) {
            cells.push(match v {
                None => String::new(),
                Some(x) if m.def().kind == Kind::Boolean => (*x != 0.0).to_string(),
                Some(x) if m.def().kind == Kind::Count => format!("{}", *x as u64),
                Some(x) => format!("{x}"),
            });
            if m == Metric::Complete {
                cells.push(self.stop.name().to_string());
            }
        }
        cells.join(",")
    }

    /// Parses a line of a table with `keys` varied (`what` names it in errors).
    pub fn parse(line: &str, keys: usize, what: &str) -> anyhow::Result<Self> {
        let cells: Vec<&str> = line.split(',').collect();
        let width = 4 + keys + 1 + Metric::all().len();
        if cells.len() != width {
            return Err(anyhow!("{what}: {} cells, expected {width}", cells.len()));
        }
        let num = |s: &str| -> anyhow::Result<Option<f64>> {
            match s {
                "" => Ok(None),
                "true" => Ok(Some(1.0)),
                "false" => Ok(Some(0.0)),
                // A non-finite value is written as an empty cell: one in a file was not
                // written by a sweep.
                _ => match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    Ok(_) => Err(anyhow!("{what}: `{s}` is not a finite number")),
                    Err(_) => Err(anyhow!("{what}: `{s}` is not a number")),
                },
            }
        };
        let controller = ControllerKind::parse(cells[2])
            .ok_or_else(|| anyhow!("{what}: unknown controller `{}`", cells[2]))?;
        let engine = match cells[3] {
            "rapier" => EngineKind::Rapier,
            "analytic" => EngineKind::Analytic,
            e => return Err(anyhow!("{what}: unknown engine `{e}`")),
        };
        let mut values = Vec::with_capacity(keys);
        for c in &cells[4..4 + keys] {
            values.push(num(c)?.ok_or_else(|| anyhow!("{what}: empty varied value"))?);
        }
        let rest = &cells[4 + keys..];
        let stop = match rest[1] {
            "completed" => StopKind::Completed,
            "diverged" => StopKind::Diverged,
            "error" => StopKind::Error,
            s => {
                return Err(anyhow!(
                    "{what}: `{s}` is not a stop kind of a finished run"
                ));
            }
        };
        let mut metrics = vec![num(rest[0])?];
        for c in &rest[2..] {
            metrics.push(num(c)?);
        }
        Ok(Self {
            run_id: cells[0].to_string(),
            seed: cells[1]
                .parse()
                .map_err(|_| anyhow!("{what}: seed `{}` is not a whole number", cells[1]))?,
            controller,
            engine,
            values,
            stop,
            metrics,
        })
    }
}

/// The header's names with the varied `keys`.
pub fn columns(keys: &[String]) -> Vec<String> {
    let mut c: Vec<String> = ["run_id", "seed", "controller", "engine"]
        .map(String::from)
        .to_vec();
    c.extend(keys.iter().cloned());
    for m in Metric::all() {
        c.push(m.name());
        if m == Metric::Complete {
            c.push("stop".into());
        }
    }
    c
}

/// A table's text: the header and the rows in the order given.
pub fn table_text<'a>(keys: &[String], rows: impl IntoIterator<Item = &'a RunRow>) -> String {
    let mut s = columns(keys).join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.to_line());
        s.push('\n');
    }
    s
}

/// Reads a table written with `keys` varied (header checked), rows in file order.
pub fn read_table(path: &Path, keys: &[String]) -> anyhow::Result<Vec<RunRow>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    parse_table(&text, keys, path)
}

/// Parses a table's text (`path` for messages).
pub fn parse_table(text: &str, keys: &[String], path: &Path) -> anyhow::Result<Vec<RunRow>> {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let want = columns(keys).join(",");
    if header != want {
        return Err(SweepError::BadFile {
            path: path.to_path_buf(),
            why: format!("not a runs table of this sweep (header `{header}`, expected `{want}`)"),
        }
        .into());
    }
    lines
        .enumerate()
        .filter(|(_, l)| !l.is_empty())
        .map(|(i, l)| RunRow::parse(l, keys.len(), &format!("{}:{}", path.display(), i + 2)))
        .collect()
}

/// A row file's text (`rows/<run_id>.csv`, the durable record of one run): the table's header
/// with a last [`DIGEST_COLUMN`], and the row sealed under `seal` (the sweep's,
/// [`crate::sweep::SweepSpec::seal`]).
pub fn row_file_text(keys: &[String], seal: &str, row: &RunRow) -> String {
    format!(
        "{},{DIGEST_COLUMN}\n{}\n",
        columns(keys).join(","),
        row_digest::sealed(seal, &row.to_line())
    )
}

/// Reads a row file written by [`row_file_text`] under `seal`: its header, one row, and the
/// row's digest checked; an error names the file and line.
pub fn read_row_file(path: &Path, keys: &[String], seal: &str) -> anyhow::Result<RunRow> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let bad = |line: usize, why: String| -> anyhow::Error {
        SweepError::BadFile {
            path: PathBuf::from(format!("{}:{line}", path.display())),
            why,
        }
        .into()
    };
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let plain = columns(keys).join(",");
    if header == plain {
        return Err(bad(
            1,
            format!(
                "a row without a {DIGEST_COLUMN} column, written by an earlier uam version: start the sweep afresh in another --out"
            ),
        ));
    }
    if header != format!("{plain},{DIGEST_COLUMN}") {
        return Err(bad(
            1,
            format!(
                "not a row file of this sweep (header `{header}`, expected `{plain},{DIGEST_COLUMN}`)"
            ),
        ));
    }
    let rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
    let [line] = rows[..] else {
        return Err(bad(2, format!("{} rows, expected one", rows.len())));
    };
    let cells = row_digest::open(seal, line).map_err(|why| {
        bad(
            2,
            format!("{why}; remove the file and the same command runs that run again"),
        )
    })?;
    RunRow::parse(cells, keys.len(), &format!("{}:2", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row() -> RunRow {
        // Counts are written as whole numbers, so they get whole values.
        let mut metrics: Vec<Option<f64>> = Metric::all()
            .into_iter()
            .enumerate()
            .map(|(i, m)| match m.def().kind {
                Kind::Count => Some(12.0 + i as f64),
                _ => Some(0.1 + i as f64 / 3.0),
            })
            .collect();
        metrics[0] = Some(1.0);
        metrics[1] = None;
        metrics[2] = Some(0.0);
        RunRow {
            run_id: "s3-dob-pd-v1".into(),
            seed: 3,
            controller: ControllerKind::DobPd,
            engine: EngineKind::Analytic,
            values: vec![0.25],
            stop: StopKind::Completed,
            metrics,
        }
    }

    #[test]
    fn a_row_reads_back_bit_identical() {
        let r = row();
        let line = r.to_line();
        assert_eq!(line.split(',').count(), columns(&["k".into()]).len());
        assert_eq!(RunRow::parse(&line, 1, "t").unwrap(), r);
        let keys = vec!["payload.mass".to_string()];
        let text = table_text(&keys, [&r, &r]);
        assert_eq!(
            parse_table(&text, &keys, Path::new("t")).unwrap(),
            vec![r.clone(), r]
        );
        assert!(parse_table(&text, &[], Path::new("t")).is_err());
    }

    #[test]
    fn the_columns_are_the_documented_ones() {
        let c = columns(&[]);
        assert_eq!(
            c[..8],
            [
                "run_id",
                "seed",
                "controller",
                "engine",
                "complete",
                "stop",
                "held",
                "placed"
            ]
        );
        assert!(c.contains(&"rms_theta2".to_string()));
        assert!(c.contains(&"task_rms_phi_e".to_string()));
        assert_eq!(c.last().unwrap(), "real_time_factor");
        assert!(c.contains(&"tool_rms_position".to_string()));
        assert!(c.contains(&"force_slip_mm".to_string()));
        assert!(c.contains(&"force_touchdown_peak_n".to_string()));
        assert_eq!(c.len(), 4 + 1 + 1 + 4 + 8 + 6 + 4 + 2 + 7 + 1);
    }

    #[test]
    fn a_row_file_reads_back_and_an_edited_or_non_finite_row_is_refused_with_its_line() {
        let keys = vec!["payload.mass".to_string()];
        let r = row();
        let dir = std::env::temp_dir().join(format!("uam-row-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s3-dob-pd-v1.csv");
        let text = row_file_text(&keys, "seal", &r);
        std::fs::write(&path, &text).unwrap();
        assert_eq!(read_row_file(&path, &keys, "seal").unwrap(), r);
        let other = read_row_file(&path, &keys, "another sweep").unwrap_err();
        assert!(other.to_string().contains(":2: its digest"), "{other}");
        // An edited metric: the digest no longer matches.
        let cells: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
        let mut edited = cells.clone();
        edited[8] = "1000";
        std::fs::write(
            &path,
            format!("{}\n{}\n", text.lines().next().unwrap(), edited.join(",")),
        )
        .unwrap();
        let e = read_row_file(&path, &keys, "seal").unwrap_err().to_string();
        assert!(e.contains("does not match"), "{e}");
        // NaN, sealed as if the sweep had written it, is still refused.
        let mut nan = cells[..cells.len() - 1].to_vec();
        nan[8] = "NaN";
        let line = row_digest::sealed("seal", &nan.join(","));
        std::fs::write(&path, format!("{}\n{line}\n", text.lines().next().unwrap())).unwrap();
        let e = read_row_file(&path, &keys, "seal").unwrap_err().to_string();
        assert!(e.contains("not a finite number"), "{e}");
        // A row of the previous format (no digest column).
        std::fs::write(&path, table_text(&keys, [&r])).unwrap();
        let e = read_row_file(&path, &keys, "seal").unwrap_err().to_string();
        assert!(e.contains(":1: a row without a digest"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
