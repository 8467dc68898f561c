//! Text drawn over a rendered frame (time, controller name, ...), rasterized on the CPU.
//!
//! Glyphs come from the embedded DejaVu Sans ([`dejavu::sans::regular`]) through `ab_glyph`
//! and are cached per character; a translucent dark panel behind the lines keeps them
//! readable on any background.

use std::collections::HashMap;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

/// Lines of text for the top-left corner of a frame.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Overlay {
    /// One entry per line, top to bottom (e.g. `"t = 12.34 s"`, `"dob-flc"`).
    pub lines: Vec<String>,
}

impl Overlay {
    /// An overlay of `lines`.
    pub fn new<S: Into<String>>(lines: impl IntoIterator<Item = S>) -> Self {
        Self {
            lines: lines.into_iter().map(Into::into).collect(),
        }
    }

    /// No text.
    pub fn none() -> Self {
        Self::default()
    }
}

/// A rasterized glyph: coverage bitmap and placement relative to the pen (pixels).
#[derive(Debug, Clone)]
struct Glyph {
    coverage: Vec<u8>,
    width: usize,
    height: usize,
    left: i32,
    top: i32,
    advance: f32,
}

/// Draws [`Overlay`]s onto RGBA8 images of one size.
#[derive(Debug)]
pub struct TextPainter {
    font: FontRef<'static>,
    scale: PxScale,
    cache: HashMap<char, Glyph>,
    margin: i32,
}

/// Text colour (sRGB) and panel colour/opacity.
const TEXT: [u8; 3] = [255, 255, 255];
const PANEL: [u8; 3] = [16, 18, 22];
const PANEL_ALPHA: u32 = 150;

impl TextPainter {
    /// A painter for images `height` pixels tall (text height ~1/32 of it, at least 12 px).
    ///
    /// Returns `None` only if the embedded font cannot be parsed, which does not happen with
    /// the bundled DejaVu Sans.
    pub fn new(height: u32) -> Option<Self> {
        let font = FontRef::try_from_slice(dejavu::sans::regular()).ok()?;
        let px = (height as f32 / 32.0).max(12.0);
        Some(Self {
            font,
            scale: PxScale::from(px),
            cache: HashMap::new(),
            margin: (px * 0.6) as i32,
        })
    }

    /// Draws `overlay` at the top-left of `rgba` (`width` x `height`, rows packed).
    pub fn draw(&mut self, overlay: &Overlay, rgba: &mut [u8], width: usize, height: usize) {
        if overlay.lines.is_empty() || rgba.len() < width * height * 4 {
            return;
        }
        let scaled = self.font.as_scaled(self.scale);
        let ascent = scaled.ascent();
        let line_h = scaled.height() + scaled.line_gap();
        let widths: Vec<f32> = overlay
            .lines
            .iter()
            .map(|l| l.chars().map(|c| self.glyph(c).advance).sum())
            .collect();
        let text_w = widths.iter().copied().fold(0.0f32, f32::max);
        let pad = self.margin / 2;
        let x0 = self.margin;
        let y0 = self.margin;
        let panel_w = text_w.ceil() as i32 + 2 * pad;
        let panel_h = (line_h * overlay.lines.len() as f32).ceil() as i32 + 2 * pad;
        fill_panel(rgba, width, height, x0 - pad, y0 - pad, panel_w, panel_h);
        for (k, line) in overlay.lines.iter().enumerate() {
            let baseline = y0 as f32 + ascent + k as f32 * line_h;
            let mut pen = x0 as f32;
            for c in line.chars() {
                let g = self.glyph(c).clone();
                blit(
                    rgba,
                    width,
                    height,
                    pen.round() as i32 + g.left,
                    baseline.round() as i32 + g.top,
                    &g,
                );
                pen += g.advance;
            }
        }
    }

    fn glyph(&mut self, c: char) -> &Glyph {
        let font = &self.font;
        let scale = self.scale;
        self.cache.entry(c).or_insert_with(|| {
            let scaled = font.as_scaled(scale);
            let id = font.glyph_id(c);
            let advance = scaled.h_advance(id);
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(0.0, 0.0));
            match font.outline_glyph(glyph) {
                Some(outline) => {
                    let b = outline.px_bounds();
                    let width = b.width().max(0.0) as usize;
                    let height = b.height().max(0.0) as usize;
                    let mut coverage = vec![0u8; width * height];
                    outline.draw(|x, y, a| {
                        let (x, y) = (x as usize, y as usize);
                        if x < width && y < height {
                            coverage[y * width + x] = (a.clamp(0.0, 1.0) * 255.0).round() as u8;
                        }
                    });
                    Glyph {
                        coverage,
                        width,
                        height,
                        left: b.min.x.floor() as i32,
                        top: b.min.y.floor() as i32,
                        advance,
                    }
                }
                None => Glyph {
                    coverage: Vec::new(),
                    width: 0,
                    height: 0,
                    left: 0,
                    top: 0,
                    advance,
                },
            }
        })
    }
}

fn fill_panel(rgba: &mut [u8], width: usize, height: usize, x: i32, y: i32, w: i32, h: i32) {
    let xs = x.max(0) as usize..((x + w).max(0) as usize).min(width);
    let ys = y.max(0) as usize..((y + h).max(0) as usize).min(height);
    for row in ys {
        for col in xs.clone() {
            let p = &mut rgba[(row * width + col) * 4..][..3];
            for ch in 0..3 {
                p[ch] = mix(p[ch], PANEL[ch], PANEL_ALPHA);
            }
        }
    }
}

fn blit(rgba: &mut [u8], width: usize, height: usize, x: i32, y: i32, g: &Glyph) {
    for gy in 0..g.height {
        let row = y + gy as i32;
        if row < 0 || row as usize >= height {
            continue;
        }
        for gx in 0..g.width {
            let col = x + gx as i32;
            if col < 0 || col as usize >= width {
                continue;
            }
            let a = u32::from(g.coverage[gy * g.width + gx]);
            if a == 0 {
                continue;
            }
            let p = &mut rgba[(row as usize * width + col as usize) * 4..][..3];
            for ch in 0..3 {
                p[ch] = mix(p[ch], TEXT[ch], a);
            }
        }
    }
}

/// `dst * (1 - a) + src * a` with `a` in 0..=255.
fn mix(dst: u8, src: u8, a: u32) -> u8 {
    ((u32::from(dst) * (255 - a) + u32::from(src) * a + 127) / 255) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_changes_pixels_only_in_the_top_left_corner() {
        let (w, h) = (320usize, 180usize);
        let mut img = vec![200u8; w * h * 4];
        let mut painter = TextPainter::new(h as u32).unwrap();
        painter.draw(&Overlay::new(["t = 12.34 s", "dob-flc"]), &mut img, w, h);
        let changed = |x0: usize, x1: usize, y0: usize, y1: usize| {
            (y0..y1)
                .flat_map(|y| (x0..x1).map(move |x| (x, y)))
                .filter(|&(x, y)| img[(y * w + x) * 4] != 200)
                .count()
        };
        assert!(changed(0, w / 2, 0, h / 2) > 100);
        assert_eq!(changed(w / 2, w, 0, h), 0);
        assert_eq!(changed(0, w, h / 2, h), 0);
        // White glyph pixels are brighter than the panel.
        assert!(img.chunks(4).any(|p| p[0] > 240));
    }
}
