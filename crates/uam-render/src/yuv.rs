//! RGBA8 (sRGB) to I420 (planar 4:2:0 YUV), BT.709 limited range, in fixed point.
//!
//! Y is per pixel; U and V are from the average of each 2 x 2 block. The coefficients are the
//! BT.709 matrix scaled to 16..235 (luma) and 16..240 (chroma) in 16-bit fixed point, rounded
//! so that greys have exactly neutral chroma. The encoder signals BT.709 limited range in its
//! VUI, so players decode the colours back as rendered.

/// An I420 image: full-resolution Y plane, half-resolution U and V planes, rows packed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct I420 {
    /// Width (pixels, even).
    pub width: usize,
    /// Height (pixels, even).
    pub height: usize,
    /// Luma, `width * height` bytes.
    pub y: Vec<u8>,
    /// Cb, `width/2 * height/2` bytes.
    pub u: Vec<u8>,
    /// Cr, `width/2 * height/2` bytes.
    pub v: Vec<u8>,
}

// Y = 16 + (YR R + YG G + YB B) / 2^16, etc. (R, G, B in 0..=255).
const YR: i32 = 11966;
const YG: i32 = 40254;
const YB: i32 = 4064;
const UR: i32 = -6596;
const UG: i32 = -22188;
const UB: i32 = 28784;
const VR: i32 = 28784;
const VG: i32 = -26145;
const VB: i32 = -2639;

impl I420 {
    /// A black image of `width` x `height` (both even).
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            y: vec![16; width * height],
            u: vec![128; width / 2 * (height / 2)],
            v: vec![128; width / 2 * (height / 2)],
        }
    }

    /// Fills the planes from `rgba` (`width * height * 4` bytes, rows packed, alpha ignored).
    ///
    /// # Panics
    /// If `rgba` is shorter than `width * height * 4` bytes (callers check the size).
    pub fn convert_from_rgba(&mut self, rgba: &[u8]) {
        let w = self.width;
        let cw = w / 2;
        assert!(rgba.len() >= w * self.height * 4, "RGBA buffer too small");
        // Luma: one tight loop per row (the compiler vectorizes it).
        let (pixels, _) = rgba.as_chunks::<4>();
        for (y, p) in self.y.iter_mut().zip(pixels) {
            *y = luma(i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
        }
        // Chroma: from the sum of each 2 x 2 block.
        let pairs = rgba.chunks_exact(w * 8).take(self.height / 2);
        for ((rows, u_row), v_row) in pairs
            .zip(self.u.chunks_exact_mut(cw))
            .zip(self.v.chunks_exact_mut(cw))
        {
            let (top, bottom) = rows.split_at(w * 4);
            let blocks = top.as_chunks::<8>().0.iter().zip(bottom.as_chunks::<8>().0);
            for ((a, b), (u, v)) in blocks.zip(u_row.iter_mut().zip(v_row.iter_mut())) {
                let sum = |c: usize| {
                    i32::from(a[c]) + i32::from(a[c + 4]) + i32::from(b[c]) + i32::from(b[c + 4])
                };
                let (r, g, b) = (sum(0), sum(1), sum(2));
                // Sums of four pixels: divide by 4 * 2^16.
                *u = (128 + ((UR * r + UG * g + UB * b + (1 << 17)) >> 18)) as u8;
                *v = (128 + ((VR * r + VG * g + VB * b + (1 << 17)) >> 18)) as u8;
            }
        }
    }
}

#[inline]
fn luma(r: i32, g: i32, b: i32) -> u8 {
    (16 + ((YR * r + YG * g + YB * b + (1 << 15)) >> 16)) as u8
}

impl openh264::formats::YUVSource for I420 {
    fn dimensions(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    fn strides(&self) -> (usize, usize, usize) {
        (self.width, self.width / 2, self.width / 2)
    }

    fn y(&self) -> &[u8] {
        &self.y
    }

    fn u(&self) -> &[u8] {
        &self.u
    }

    fn v(&self) -> &[u8] {
        &self.v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(rgb: [u8; 3]) -> I420 {
        let mut img = I420::new(4, 2);
        let rgba: Vec<u8> = (0..8).flat_map(|_| [rgb[0], rgb[1], rgb[2], 255]).collect();
        img.convert_from_rgba(&rgba);
        img
    }

    #[test]
    fn greys_are_neutral_and_span_limited_range() {
        for (g, y) in [(0u8, 16u8), (255, 235), (128, 126)] {
            let img = solid([g, g, g]);
            assert!(img.y.iter().all(|&v| v == y), "grey {g}: {:?}", img.y);
            assert!(img.u.iter().chain(&img.v).all(|&c| c == 128));
        }
    }

    #[test]
    fn primaries_match_bt709() {
        // BT.709 limited range: red (63, 102, 240), green (173, 42, 26), blue (32, 240, 118).
        for (rgb, yuv) in [
            ([255, 0, 0], [63, 102, 240]),
            ([0, 255, 0], [173, 42, 26]),
            ([0, 0, 255], [32, 240, 118]),
        ] {
            let img = solid(rgb);
            let got = [img.y[0], img.u[0], img.v[0]];
            for c in 0..3 {
                assert!((i32::from(got[c]) - yuv[c]).abs() <= 1, "{rgb:?}: {got:?}");
            }
        }
    }
}
