//! `uam fuzzy`, `uam fuzzy-surface`: the normalized Mamdani FLC of Table 1.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde_json::{Value, json};
use uam_control::fuzzy;
use uam_run::output::{AtomicFile, output_failed};

use crate::Failure;
use crate::args::finite;
use crate::signals;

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

/// `uam fuzzy-surface`: the CSV is streamed under a temporary name and renamed when complete;
/// SIGINT / SIGTERM stop it between grid rows, leave neither the CSV nor the PNG (nor a
/// temporary file) and exit 130.
pub(crate) fn surface(a: &SurfaceArgs) -> Result<Value, Failure> {
    // Each output apart from the other, and neither a link nor a non-regular file.
    let mut outputs = vec![("--out", a.out.as_path())];
    outputs.extend(a.png.iter().map(|p| ("--png", p.as_path())));
    uam_run::output::check_distinct::<_, &Path>(&outputs, &[])?;
    signals::install()?;
    let interrupted = |done: usize| -> Failure {
        Failure::Interrupted(format!(
            "{} after {done} of {} grid rows: {} not written",
            signals::received().map_or_else(String::new, |s| format!("interrupted by {s}")),
            a.n,
            a.out.display()
        ))
    };
    let n = a.n as usize;
    let axis: Vec<f64> = (0..n)
        .map(|k| -1.0 + 2.0 * k as f64 / (n - 1) as f64)
        .collect();
    let mut z: Vec<Vec<f64>> = Vec::with_capacity(n);
    for &e in &axis {
        if signals::received().is_some() {
            return Err(interrupted(z.len()));
        }
        z.push(axis.iter().map(|&de| fuzzy::evaluate(e, de)).collect());
    }
    let context = || format!("--out {}", a.out.display());
    // Dropped on any early return: the temporary file is removed. A file that cannot be
    // created is a bad --out (exit 2); a write that fails after it is an output failure (a
    // full disk: exit 4).
    let mut w = AtomicFile::create(&a.out).with_context(context)?;
    let failed = |e: std::io::Error| output_failed(anyhow::Error::from(e).context(context()));
    writeln!(w, "e,de,u").map_err(failed)?;
    for (i, e) in axis.iter().enumerate() {
        if signals::received().is_some() {
            return Err(interrupted(i));
        }
        for (j, de) in axis.iter().enumerate() {
            writeln!(w, "{e},{de},{}", z[i][j]).map_err(failed)?;
        }
    }
    if let Some(png) = &a.png {
        uam_run::plot::heatmap(
            png,
            "Mamdani FLC control surface (Table 1)",
            ("e (normalized)", "de (normalized)"),
            &axis,
            &axis,
            &z,
        )
        .with_context(|| format!("--png {}", png.display()))
        .map_err(output_failed)?;
    }
    if signals::received().is_some() {
        if let Some(png) = &a.png {
            let _ = uam_run::nofollow::remove_file(png);
        }
        return Err(interrupted(n));
    }
    w.commit().with_context(context).map_err(output_failed)?;
    Ok(json!({"n": n, "csv": a.out, "png": a.png}))
}
