//! PNG plots (plotters on an in-memory bitmap, encoded with `png`; text in the embedded DejaVu
//! Sans, so no system font is needed).

use std::path::Path;
use std::sync::Once;

use anyhow::Context;
use plotters::prelude::*;

static FONTS: Once = Once::new();

/// Registers the embedded font once per process.
pub fn register_fonts() {
    FONTS.call_once(|| {
        // DejaVu Sans is a valid TrueType font; registration cannot fail for it.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Writes an RGB buffer as a PNG file (atomically: complete or absent).
pub fn write_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> anyhow::Result<()> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc
            .write_header()
            .with_context(|| format!("cannot encode {}", path.display()))?;
        w.write_image_data(rgb)
            .with_context(|| format!("cannot encode {}", path.display()))?;
    }
    crate::output::write_atomic(path, &bytes)
}

/// Draws into a fresh `width x height` white canvas and saves it as PNG.
pub fn draw_png(
    path: &Path,
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    register_fonts();
    let mut buf = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        draw(&root)?;
        root.present().map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    }
    write_png(path, width, height, &buf)
}

/// Maps a plotters error into anyhow.
pub fn perr<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {e:?}")
}

/// A heat map of `z[i][j]` over `x[i]`, `y[j]` with a colour bar.
pub fn heatmap(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
) -> anyhow::Result<()> {
    let (zmin, zmax) = z
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = (zmax - zmin).max(1e-12);
    draw_png(path, 900, 760, |root| {
        let (main, bar) = root.split_horizontally(780);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 24))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(x[0]..x[x.len() - 1], y[0]..y[y.len() - 1])
            .map_err(perr)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(perr)?;
        let (dx, dy) = ((x[1] - x[0]) / 2.0, (y[1] - y[0]) / 2.0);
        chart
            .draw_series(z.iter().enumerate().flat_map(|(i, row)| {
                row.iter().enumerate().map(move |(j, v)| {
                    let c = ViridisRGB::get_color((v - zmin) / span);
                    Rectangle::new([(x[i] - dx, y[j] - dy), (x[i] + dx, y[j] + dy)], c.filled())
                })
            }))
            .map_err(perr)?;
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(57)
            .margin_right(10)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..1.0, zmin..zmax)
            .map_err(perr)?;
        cb.configure_mesh()
            .disable_x_mesh()
            .disable_x_axis()
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(perr)?;
        let n = 200;
        cb.draw_series((0..n).map(|k| {
            let (a, b) = (
                zmin + span * k as f64 / n as f64,
                zmin + span * (k + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                ViridisRGB::get_color(k as f64 / n as f64).filled(),
            )
        }))
        .map_err(perr)?;
        Ok(())
    })
}

/// One line of a panel.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(time, value)` points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed (references) or solid.
    pub dashed: bool,
}

/// One panel of a figure.
pub struct Panel {
    /// Title (the quantity and its unit).
    pub title: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Horizontal limit lines (drawn red, dotted).
    pub limits: Vec<f64>,
}

/// Colours for actual, desired and alternative series.
pub const ACTUAL: RGBColor = RGBColor(31, 119, 180);
/// Reference colour.
pub const DESIRED: RGBColor = RGBColor(60, 60, 60);
/// Second controller colour.
pub const OTHER: RGBColor = RGBColor(214, 39, 40);
/// Palette for several lines.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(214, 39, 40),
    RGBColor(140, 86, 75),
];

/// The colour of the `i`-th of several runs or controllers: the first [`ACTUAL`]'s, the
/// second [`OTHER`]'s, then the rest of the [`PALETTE`].
pub fn nth_color(i: usize) -> RGBColor {
    const ORDER: [RGBColor; 6] = [
        ACTUAL, OTHER, PALETTE[2], PALETTE[3], PALETTE[5], PALETTE[1],
    ];
    ORDER[i % ORDER.len()]
}

/// The colour of a controller in the plots of many runs: [`nth_color`] of its position in
/// `uam_control::ControllerKind::ALL`.
pub fn controller_color(k: uam_control::ControllerKind) -> RGBColor {
    nth_color(k.index())
}

/// A grid of time-series panels with vertical event lines, saved as PNG.
pub fn panels(
    path: &Path,
    title: &str,
    cols: usize,
    panels: &[Panel],
    events: &[(f64, String)],
) -> anyhow::Result<()> {
    let rows = panels.len().div_ceil(cols);
    let (w, h) = (560 * cols as u32, 110 + 300 * rows as u32);
    draw_png(path, w, h, |root| {
        let root = root.titled(title, ("sans-serif", 26)).map_err(perr)?;
        let areas = root.split_evenly((rows, cols));
        for (p, area) in panels.iter().zip(areas.iter()) {
            let mut t_max: f64 = 1e-9;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for s in &p.series {
                for &(t, v) in &s.points {
                    if v.is_finite() {
                        lo = lo.min(v);
                        hi = hi.max(v);
                    }
                    t_max = t_max.max(t);
                }
            }
            for &l in &p.limits {
                lo = lo.min(l);
                hi = hi.max(l);
            }
            if !lo.is_finite() {
                (lo, hi) = (-1.0, 1.0);
            }
            // Values near f64's end (a diverging run) leave no room to pad.
            let span = hi - lo;
            let pad = if span.is_finite() {
                (span * 0.08).max(1e-6)
            } else {
                0.0
            };
            let mut chart = ChartBuilder::on(area)
                .caption(&p.title, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(32)
                .y_label_area_size(62)
                .build_cartesian_2d(0.0..t_max, (lo - pad)..(hi + pad))
                .map_err(perr)?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .label_style(("sans-serif", 13))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(perr)?;
            for (t, _) in events {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(*t, lo - pad), (*t, hi + pad)],
                        4,
                        4,
                        RGBColor(170, 170, 170).into(),
                    ))
                    .map_err(perr)?;
            }
            for &l in &p.limits {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(0.0, l), (t_max, l)],
                        6,
                        4,
                        RED.stroke_width(2),
                    ))
                    .map_err(perr)?;
            }
            for s in &p.series {
                let style = s.color.stroke_width(2);
                let legend_color = s.color;
                // Values that are not finite (a diverging run's last rows) are left out.
                let points: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(t, v)| t.is_finite() && v.is_finite())
                    .collect();
                if s.dashed {
                    chart
                        .draw_series(DashedLineSeries::new(points, 7, 5, style))
                        .map_err(perr)?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], legend_color)
                        });
                } else {
                    chart
                        .draw_series(LineSeries::new(points, style))
                        .map_err(perr)?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], legend_color)
                        });
                }
            }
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
