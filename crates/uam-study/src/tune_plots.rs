//! `convergence.png` of a tuning: per restart, every evaluation's cost (points) and the best so
//! far (a line) against the evaluation's number within the restart, on a log scale up to 1.5
//! times the untuned cost, with a mark where a bound was widened and the restart's stopping
//! reason in the legend.

use std::path::Path;

use plotters::prelude::*;

use crate::tune_search::Restart;
use uam_run::plot::{OTHER, PALETTE, draw_png, perr};

fn color(i: usize) -> RGBColor {
    if i == 0 {
        PALETTE[0]
    } else if i == 1 {
        OTHER
    } else {
        PALETTE[(i - 1) % PALETTE.len()]
    }
}

/// Draws the restarts' convergence into `path`.
pub fn tune_convergence(
    path: &Path,
    title: &str,
    particles: usize,
    restarts: &[Restart],
) -> anyhow::Result<()> {
    let log = |c: f64| (c.is_finite() && c > 0.0).then(|| c.log10());
    let all: Vec<f64> = restarts
        .iter()
        .flat_map(|r| r.trials.iter().filter_map(|t| log(t.eval.cost)))
        .collect();
    let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
    // The top: 1.5 times the untuned cost (every restart's first evaluation), so that a few
    // diverged or dropped evaluations do not flatten the curves; costs above are not drawn.
    let untuned = restarts
        .iter()
        .flat_map(|r| r.trials.iter().filter(|t| t.index == 0))
        .filter_map(|t| log(t.eval.cost * 1.5))
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = all
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .min(if untuned.is_finite() {
            untuned
        } else {
            f64::INFINITY
        });
    let (lo, hi) = if lo.is_finite() {
        let pad = ((hi - lo) * 0.05).max(0.01);
        (lo - pad, hi + pad)
    } else {
        (-1.0, 1.0)
    };
    let n = restarts
        .iter()
        .flat_map(|r| r.trials.iter().map(|t| t.index + 1))
        .max()
        .unwrap_or(2)
        .max(2) as f64;
    draw_png(path, 1000, 600, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..n, lo..hi)
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc("evaluation (within the restart)")
            .y_desc("cost (mean over the training runs, log scale)")
            .y_labels(10)
            .y_label_formatter(&|v| format!("{:.3}", 10f64.powf(*v)))
            .label_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(perr)?;
        for (i, r) in restarts.iter().enumerate() {
            let c = color(i);
            let mut trials: Vec<_> = r.trials.iter().collect();
            trials.sort_by_key(|t| t.index);
            let pts: Vec<(f64, f64)> = trials
                .iter()
                .filter_map(|t| Some((t.index as f64, log(t.eval.cost)?)))
                .collect();
            let mut best = f64::INFINITY;
            let line: Vec<(f64, f64)> = pts
                .iter()
                .map(|(x, y)| {
                    best = best.min(*y);
                    (*x, best)
                })
                .collect();
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| p.1 <= hi)
                        .map(|p| Circle::new(*p, 2, c.mix(0.35).filled())),
                )
                .map_err(perr)?;
            let label = format!(
                "restart {} (seed {}): {} at generation {}{}",
                r.restart,
                r.seed,
                r.stop.name(),
                r.stop_generation(),
                if r.widened.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", {} bound{} widened (x)",
                        r.widened.len(),
                        if r.widened.len() == 1 { "" } else { "s" }
                    )
                }
            );
            chart
                .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
                .map_err(perr)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
            // Widenings: a cross on the best line after the generation that widened.
            let marks: Vec<(f64, f64)> = r
                .widened
                .iter()
                .filter_map(|w| {
                    let e = ((w.generation + 1) * particles) as f64 - 1.0;
                    line.iter().rev().find(|(x, _)| *x <= e).copied()
                })
                .collect();
            chart
                .draw_series(marks.iter().map(|p| Cross::new(*p, 6, c.stroke_width(2))))
                .map_err(perr)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(perr)?;
        Ok(())
    })
}
