//! `uam fuzzy`, `uam fuzzy-surface`: the normalized Mamdani FLC of Table 1.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use serde_json::{Value, json};
use uam_control::fuzzy;

use crate::args::finite;

/// `uam fuzzy`: one evaluation of the normalized FLC.
#[derive(Debug, clap::Args)]
pub(crate) struct FuzzyArgs {
    /// Normalized error (clamped to [-1, 1]).
    #[arg(long, allow_hyphen_values = true, value_parser = finite)]
    e: f64,
    /// Normalized error rate (clamped to [-1, 1]).
    #[arg(long, allow_hyphen_values = true, value_parser = finite)]
    de: f64,
}

/// `uam fuzzy-surface`: the N x N control surface as CSV (and PNG).
#[derive(Debug, clap::Args)]
pub(crate) struct SurfaceArgs {
    /// Grid points per input, at least 2.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=2001))]
    n: u32,
    /// CSV file: columns e, de, u (long format, N^2 rows).
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Also draw the surface as a heat map.
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
}

pub(crate) fn fuzzy(a: &FuzzyArgs) -> Value {
    json!({"u": fuzzy::evaluate(a.e, a.de)})
}

pub(crate) fn surface(a: &SurfaceArgs) -> anyhow::Result<Value> {
    let n = a.n as usize;
    let axis: Vec<f64> = (0..n)
        .map(|k| -1.0 + 2.0 * k as f64 / (n - 1) as f64)
        .collect();
    let z: Vec<Vec<f64>> = axis
        .iter()
        .map(|&e| axis.iter().map(|&de| fuzzy::evaluate(e, de)).collect())
        .collect();
    let file =
        std::fs::File::create(&a.out).with_context(|| format!("--out {}", a.out.display()))?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(w, "e,de,u")?;
    for (i, e) in axis.iter().enumerate() {
        for (j, de) in axis.iter().enumerate() {
            writeln!(w, "{e},{de},{}", z[i][j])?;
        }
    }
    w.flush()
        .with_context(|| format!("--out {}", a.out.display()))?;
    if let Some(png) = &a.png {
        uam_run::plot::heatmap(
            png,
            "Mamdani FLC control surface (Table 1)",
            ("e (normalized)", "de (normalized)"),
            &axis,
            &axis,
            &z,
        )
        .with_context(|| format!("--png {}", png.display()))?;
    }
    Ok(json!({"n": n, "csv": a.out, "png": a.png}))
}
