//! Figures of many runs, drawn from `runs.csv`'s rows with the helpers of [`uam_run::plot`]:
//! `study.png` (Tukey box plots per metric, the controllers side by side), `relative.png` (each
//! metric's difference relative to the baseline with its interval and the equivalence margin)
//! and the robustness plot of
//! a one-key sweep (`<key>.png`: success rate and task-space RMS against the varied value, one
//! line per controller), and the per-condition plot of `uam study --vary` (`<key>.png`: the main
//! metrics' relative difference with its interval against the varied value). The metrics drawn
//! are the registry's ([`uam_run::metric`]) and the controllers the study's, each in its colour
//! ([`uam_run::plot::controller_color`]); neither is named here.

use std::path::Path;

use plotters::prelude::*;
use uam_control::ControllerKind;
use uam_sim::run_types::StopKind;

use crate::run_table::{Metric, RunRow};
use crate::stats::quantile_sorted;
use crate::study::Lineup;
use uam_run::plot::{PALETTE, controller_color as color, draw_png, perr};

/// Whether a run counts as a success: completed, and the payload held if there is one.
pub fn success(r: &RunRow) -> bool {
    r.stop == StopKind::Completed && r.get(Metric::Held).is_none_or(|h| h != 0.0)
}

/// The norm of the task-space position RMS (m).
fn position_rms(r: &RunRow) -> Option<f64> {
    let v: Option<Vec<f64>> = (0..3).map(|i| r.get(Metric::TaskRms(i))).collect();
    v.map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
}

/// The norm of the task-space orientation RMS (rad).
fn angle_rms(r: &RunRow) -> Option<f64> {
    let v: Option<Vec<f64>> = (3..6).map(|i| r.get(Metric::TaskRms(i))).collect();
    v.map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
}

/// Tukey's box of a sample: quartiles (NumPy's linear interpolation), whiskers to the most
/// extreme values within 1.5 IQR of the box, the values beyond as outliers.
struct TukeyBox {
    q1: f64,
    median: f64,
    q3: f64,
    low: f64,
    high: f64,
    outliers: Vec<f64>,
}

impl TukeyBox {
    fn new(values: &[f64]) -> Option<Self> {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let first = *v.first()?;
        let (q1, median, q3) = (
            quantile_sorted(&v, 0.25),
            quantile_sorted(&v, 0.5),
            quantile_sorted(&v, 0.75),
        );
        let (lo_fence, hi_fence) = (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1));
        let inside = |x: &&f64| **x >= lo_fence && **x <= hi_fence;
        Some(Self {
            q1,
            median,
            q3,
            low: v.iter().find(inside).copied().unwrap_or(first),
            high: v.iter().rev().find(inside).copied().unwrap_or(first),
            outliers: v.iter().filter(|x| !inside(x)).copied().collect(),
        })
    }
}

/// Box plots (Tukey's) of every non-boolean, non-timing metric of completed runs, the lineup's
/// controllers side by side, in a grid.
pub fn study_boxes(
    path: &Path,
    title: &str,
    rows: &[RunRow],
    lineup: &Lineup,
) -> anyhow::Result<()> {
    let metrics: Vec<Metric> = Metric::all()
        .into_iter()
        .filter(|m| !m.is_boolean() && !m.is_timing())
        .filter(|m| rows.iter().any(|r| r.get(*m).is_some()))
        .collect();
    let cols = 4;
    let grid_rows = metrics.len().div_ceil(cols).max(1);
    let (w, h) = (380 * cols as u32, 90 + 280 * grid_rows as u32);
    let kinds = &lineup.controllers;
    let last = kinds.len().max(1) - 1;
    draw_png(path, w, h, |root| {
        let root = root.titled(title, ("sans-serif", 24)).map_err(perr)?;
        let areas = root.split_evenly((grid_rows, cols));
        for (m, area) in metrics.iter().zip(areas.iter()) {
            let values = |k: ControllerKind| -> Vec<f64> {
                rows.iter()
                    .filter(|r| r.controller == k && r.stop == StopKind::Completed)
                    .filter_map(|r| r.get(*m))
                    .collect()
            };
            let sets: Vec<Vec<f64>> = kinds.iter().map(|k| values(*k)).collect();
            let all: Vec<f64> = sets.iter().flatten().copied().collect();
            if all.is_empty() {
                continue;
            }
            let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let pad = ((hi - lo) * 0.08).max(hi.abs() * 1e-3).max(1e-12);
            let mut chart = ChartBuilder::on(area)
                .caption(m.name(), ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(26)
                .y_label_area_size(72)
                .build_cartesian_2d(-0.5..(last as f64 + 0.5), (lo - pad)..(hi + pad))
                .map_err(perr)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(kinds.len())
                .x_label_formatter(&|x| {
                    // The box left of a label's position (the first left of 0).
                    let i = (x.floor().max(0.0) as usize).min(last);
                    kinds[i].name().to_string()
                })
                .y_labels(6)
                .y_label_formatter(&|v| format!("{v:.3e}"))
                .label_style(("sans-serif", 12))
                .light_line_style(RGBColor(240, 240, 240))
                .draw()
                .map_err(perr)?;
            for (i, set) in sets.iter().enumerate() {
                let Some(b) = TukeyBox::new(set) else {
                    continue;
                };
                let c = color(kinds[i]);
                let x = i as f64;
                let (l, r) = (x - 0.22, x + 0.22);
                let line = |pts: Vec<(f64, f64)>| PathElement::new(pts, c.stroke_width(2));
                chart
                    .draw_series([
                        line(vec![(l, b.q1), (r, b.q1), (r, b.q3), (l, b.q3), (l, b.q1)]),
                        line(vec![(l, b.median), (r, b.median)]),
                        line(vec![(x, b.q3), (x, b.high)]),
                        line(vec![(x, b.q1), (x, b.low)]),
                        line(vec![(x - 0.1, b.high), (x + 0.1, b.high)]),
                        line(vec![(x - 0.1, b.low), (x + 0.1, b.low)]),
                    ])
                    .map_err(perr)?;
                chart
                    .draw_series(
                        b.outliers
                            .iter()
                            .map(|y| Circle::new((x, *y), 3, c.stroke_width(1))),
                    )
                    .map_err(perr)?;
            }
        }
        Ok(())
    })
}

/// The robustness plot of a sweep over one key: success rate, task position RMS and task
/// orientation RMS (means over the successful runs) against the key's value, one line per
/// controller.
pub fn robustness(path: &Path, key: &str, values: &[f64], rows: &[RunRow]) -> anyhow::Result<()> {
    let controllers: Vec<ControllerKind> = ControllerKind::ALL
        .iter()
        .copied()
        .filter(|k| rows.iter().any(|r| r.controller == *k))
        .collect();
    type Measure = fn(&RunRow) -> Option<f64>;
    let panels: [(&str, Option<Measure>, f64); 3] = [
        ("success rate (completed, payload held)", None, 1.0),
        ("task position RMS (mm)", Some(position_rms), 1e3),
        ("task orientation RMS (mrad)", Some(angle_rms), 1e3),
    ];
    let (x0, x1) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = (x1 - x0).max(1e-9);
    let (x0, x1) = (x0 - 0.05 * span, x1 + 0.05 * span);
    draw_png(path, 1500, 480, |root| {
        let root = root
            .titled(&format!("robustness against {key}"), ("sans-serif", 24))
            .map_err(perr)?;
        let areas = root.split_evenly((1, 3));
        for ((title, measure, scale), area) in panels.iter().zip(areas.iter()) {
            let mut lines = Vec::new();
            for k in &controllers {
                let pts: Vec<(f64, f64)> = values
                    .iter()
                    .enumerate()
                    .filter_map(|(vi, x)| {
                        let at: Vec<&RunRow> = rows
                            .iter()
                            .filter(|r| r.controller == *k && r.values.first() == Some(&values[vi]))
                            .collect();
                        let y = match measure {
                            None => (!at.is_empty()).then(|| {
                                at.iter().filter(|r| success(r)).count() as f64 / at.len() as f64
                            }),
                            Some(f) => {
                                let v: Vec<f64> = at
                                    .iter()
                                    .filter(|r| success(r))
                                    .filter_map(|r| f(r))
                                    .collect();
                                (!v.is_empty())
                                    .then(|| v.iter().sum::<f64>() / v.len() as f64 * scale)
                            }
                        };
                        y.map(|y| (*x, y))
                    })
                    .collect();
                lines.push((*k, pts));
            }
            let ys: Vec<f64> = lines
                .iter()
                .flat_map(|(_, p)| p.iter().map(|q| q.1))
                .collect();
            let (mut lo, mut hi) = ys
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            if measure.is_none() || !lo.is_finite() {
                (lo, hi) = (0.0, 1.0);
            }
            let pad = ((hi - lo) * 0.1).max(1e-9);
            let mut chart = ChartBuilder::on(area)
                .caption(*title, ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
                .map_err(perr)?;
            chart
                .configure_mesh()
                .x_desc(key)
                .label_style(("sans-serif", 13))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(perr)?;
            for (k, pts) in lines {
                let c = color(k);
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(perr)?
                    .label(k.name())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
                chart
                    .draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled())))
                    .map_err(perr)?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(perr)?;
        }
        Ok(())
    })
}

/// `relative.png`: per metric with a relative difference, each compared controller's mean
/// difference relative to the baseline's mean (per cent, a dot) with its bootstrap interval (a
/// bar), in the controller's colour, against the equivalence margin (dashed,
/// `study.options.margin` either side of zero). Metrics whose interval lies inside the dashes
/// are equivalent in size; left of zero the controller is lower.
pub fn study_relative(path: &Path, title: &str, study: &crate::study::Study) -> anyhow::Result<()> {
    let candidates = study.lineup.candidates();
    let k = candidates.len().max(1);
    // The metrics in the order of the first controller's entries.
    let mut names: Vec<&str> = Vec::new();
    for m in &study.metrics {
        if m.relative.is_some_and(|r| r.estimate.is_finite()) && !names.contains(&m.metric.as_str())
        {
            names.push(m.metric.as_str());
        }
    }
    // (row, controller, estimate %, interval %)
    type Shown = (usize, ControllerKind, f64, Option<(f64, f64)>);
    let shown: Vec<Shown> = study
        .metrics
        .iter()
        .filter_map(|m| {
            let r = m.relative?;
            let row = names.iter().position(|n| *n == m.metric)?;
            Some((
                row,
                m.controller,
                100.0 * r.estimate,
                r.ci.map(|c| (100.0 * c.lo, 100.0 * c.hi)),
            ))
        })
        .filter(|(_, _, e, _)| e.is_finite())
        .collect();
    let margin = 100.0 * study.options.margin;
    let mut lo = -margin;
    let mut hi = margin;
    for (_, _, e, ci) in &shown {
        let (a, b) = ci.unwrap_or((*e, *e));
        lo = lo.min(a).min(*e);
        hi = hi.max(b).max(*e);
    }
    let pad = (hi - lo) * 0.05;
    let n = names.len().max(1);
    let (w, h) = (900, 120 + 26 * (n * k) as u32);
    let base = study.lineup.baseline.label();
    let x_desc = match candidates.as_slice() {
        [one] => format!(
            "{c} - {base}, % of {base}'s mean (left: {c} lower)",
            c = one.label()
        ),
        _ => format!("controller - {base}, % of {base}'s mean (left: lower)"),
    };
    draw_png(path, w, h, |root| {
        let root = root.titled(title, ("sans-serif", 22)).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(170)
            .build_cartesian_2d((lo - pad)..(hi + pad), -0.5..(n as f64 - 0.5))
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(x_desc.as_str())
            .y_labels(n)
            .y_label_formatter(&|y| {
                let i = y.round();
                if (y - i).abs() > 1e-6 || i < 0.0 {
                    return String::new();
                }
                names
                    .get(n - 1 - i as usize)
                    .map_or(String::new(), |name| name.to_string())
            })
            .label_style(("sans-serif", 13))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .map_err(perr)?;
        let top = n as f64 - 0.5;
        chart
            .draw_series([PathElement::new(
                vec![(0.0, -0.5), (0.0, top)],
                BLACK.stroke_width(1),
            )])
            .map_err(perr)?;
        for x in [-margin, margin] {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x, -0.5), (x, top)],
                    6,
                    4,
                    RED.stroke_width(2),
                ))
                .map_err(perr)?;
        }
        for (row, c, e, ci) in &shown {
            // The controllers of one metric side by side within its row (centred for one).
            let j = candidates.iter().position(|x| x == c).unwrap_or(0);
            let offset = if k > 1 {
                0.6 * (0.5 - (j as f64 + 0.5) / k as f64)
            } else {
                0.0
            };
            let y = (n - 1 - row) as f64 + offset;
            let colour = color(*c);
            if let Some((a, b)) = ci {
                chart
                    .draw_series([PathElement::new(
                        vec![(*a, y), (*b, y)],
                        colour.stroke_width(3),
                    )])
                    .map_err(perr)?;
            }
            let dot = chart
                .draw_series([Circle::new((*e, y), 4, colour.filled())])
                .map_err(perr)?;
            // A legend names the colours where there are several.
            if k > 1 && *row == 0 {
                dot.label(c.name()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3))
                });
            }
        }
        if k > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(perr)?;
        }
        Ok(())
    })
}

/// `<key>.png` of `uam study --vary`: per main metric (the registry's headline ones), `cand`'s
/// mean difference relative to the baseline's (per cent, dots) with its bootstrap interval
/// (bars) against the value of `cs.keys[key]`, the equivalence margin dashed either side of
/// zero. With several keys varied, the conditions that share the other keys' values form one
/// line each.
pub fn condition_plot(
    path: &Path,
    key: usize,
    cs: &crate::conditions::ConditionStudy,
    cand: ControllerKind,
) -> anyhow::Result<()> {
    let main = crate::conditions::main_metrics(cs);
    let name = &cs.keys[key];
    // The lines: the other keys' values, in order of first appearance.
    let mut groups: Vec<Vec<f64>> = Vec::new();
    let others = |values: &[f64]| -> Vec<f64> {
        values
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != key)
            .map(|(_, v)| *v)
            .collect()
    };
    for c in &cs.conditions {
        let o = others(&c.values);
        if !groups.contains(&o) {
            groups.push(o);
        }
    }
    let xs: Vec<f64> = cs.conditions.iter().map(|c| c.values[key]).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = (x1 - x0).max(1e-9);
    let (x0, x1) = (x0 - 0.08 * span, x1 + 0.08 * span);
    let margin = 100.0 * cs.options.margin;
    let cols = 3;
    let grid_rows = main.len().div_ceil(cols).max(1);
    let (w, h) = (1500, 90 + 330 * grid_rows as u32);
    let title = format!(
        "{c} relative to {b} against {name}: mean and {} % CI, margin ±{margin} % (below 0: {c} lower)",
        (cs.options.level * 100.0).round(),
        c = cand.label(),
        b = cs.lineup.baseline.label()
    );
    draw_png(path, w, h, |root| {
        let root = root.titled(&title, ("sans-serif", 22)).map_err(perr)?;
        let areas = root.split_evenly((grid_rows, cols));
        for (metric, area) in main.iter().zip(areas.iter()) {
            // (group, x, estimate %, interval %)
            type Point = (usize, f64, f64, Option<(f64, f64)>);
            let mut pts: Vec<Point> = Vec::new();
            for c in &cs.conditions {
                let Some(r) = c
                    .study
                    .of(cand)
                    .find(|m| &m.metric == metric)
                    .and_then(|m| m.relative)
                    .filter(|r| r.estimate.is_finite())
                else {
                    continue;
                };
                let g = groups
                    .iter()
                    .position(|o| *o == others(&c.values))
                    .unwrap_or(0);
                pts.push((
                    g,
                    c.values[key],
                    100.0 * r.estimate,
                    r.ci.map(|ci| (100.0 * ci.lo, 100.0 * ci.hi)),
                ));
            }
            let (mut lo, mut hi) = (-margin, margin);
            for (_, _, e, ci) in &pts {
                let (a, b) = ci.unwrap_or((*e, *e));
                lo = lo.min(a).min(*e);
                hi = hi.max(b).max(*e);
            }
            let pad = (hi - lo) * 0.08;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{metric} (%)"), ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
                .map_err(perr)?;
            chart
                .configure_mesh()
                .x_desc(name.as_str())
                .label_style(("sans-serif", 13))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(perr)?;
            chart
                .draw_series([PathElement::new(
                    vec![(x0, 0.0), (x1, 0.0)],
                    BLACK.stroke_width(1),
                )])
                .map_err(perr)?;
            for y in [-margin, margin] {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(x0, y), (x1, y)],
                        6,
                        4,
                        RED.stroke_width(1),
                    ))
                    .map_err(perr)?;
            }
            for (g, _) in groups.iter().enumerate() {
                let c = PALETTE[g % PALETTE.len()];
                let line: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.0 == g)
                    .map(|p| (p.1, p.2))
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, c.stroke_width(2)))
                    .map_err(perr)?;
                for (_, x, e, ci) in pts.iter().filter(|p| p.0 == g) {
                    if let Some((a, b)) = ci {
                        let tick = span * 0.012;
                        chart
                            .draw_series([
                                PathElement::new(vec![(*x, *a), (*x, *b)], c.stroke_width(2)),
                                PathElement::new(
                                    vec![(x - tick, *a), (x + tick, *a)],
                                    c.stroke_width(2),
                                ),
                                PathElement::new(
                                    vec![(x - tick, *b), (x + tick, *b)],
                                    c.stroke_width(2),
                                ),
                            ])
                            .map_err(perr)?;
                    }
                    chart
                        .draw_series([Circle::new((*x, *e), 4, c.filled())])
                        .map_err(perr)?;
                }
            }
        }
        Ok(())
    })
}
