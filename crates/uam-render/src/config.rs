//! Render settings and their validation.

use crate::camera::CameraMode;
use crate::error::RenderError;

/// Largest image side accepted (pixels); every wgpu adapter supports 4096 x 4096 textures.
pub const MAX_SIDE: u32 = 4096;

/// How long the drawn force arrows are per newton.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrowScale {
    /// Rotor-thrust arrow length per newton of thrust (m/N); 0 hides them.
    pub thrust: f64,
    /// Wind-force arrow length per newton of wind force (m/N); 0 hides it.
    pub wind: f64,
}

impl Default for ArrowScale {
    /// 0.05 m/N for thrust (a hover thrust of ~2.9 N per rotor draws ~15 cm) and 0.25 m/N for
    /// wind (forces of a few newtons stay in view).
    fn default() -> Self {
        Self {
            thrust: 0.05,
            wind: 0.25,
        }
    }
}

/// Settings of one rendering: image size, frame rate, camera and anti-aliasing.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderConfig {
    /// Image width (pixels; even, 16 to [`MAX_SIDE`]).
    pub width: u32,
    /// Image height (pixels; even, 16 to [`MAX_SIDE`]).
    pub height: u32,
    /// Video frame rate (frames/s, 1 to 240): the run is sampled at this rate.
    pub fps: f64,
    /// Which camera follows the scene.
    pub camera: CameraMode,
    /// Multisample anti-aliasing sample count: 1 (off) or 4. On a GPU 4x is nearly free; on
    /// a CPU adapter (lavapipe, llvmpipe) it costs ~2.7x the render time.
    pub msaa: u32,
    /// Lengths of the force arrows.
    pub arrows: ArrowScale,
}

impl Default for RenderConfig {
    /// 1280 x 720 at 30 fps, chase camera, no MSAA (the setting that renders and encodes a
    /// 70 s run in under 30 s on two CPU cores), default arrows.
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            fps: 30.0,
            camera: CameraMode::Chase,
            msaa: 1,
            arrows: ArrowScale::default(),
        }
    }
}

impl RenderConfig {
    /// Checks every field; the first bad one is named in the error.
    ///
    /// Sizes must be even because the video is 4:2:0 (I420) and chroma is subsampled 2 x 2.
    pub fn validate(&self) -> Result<(), RenderError> {
        validate_size(self.width, self.height)?;
        validate_fps(self.fps)?;
        if self.msaa != 1 && self.msaa != 4 {
            return Err(RenderError::InvalidConfig {
                field: "msaa",
                detail: format!("{} samples; use 1 (off) or 4", self.msaa),
            });
        }
        for (field, v) in [
            ("arrows.thrust", self.arrows.thrust),
            ("arrows.wind", self.arrows.wind),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(RenderError::InvalidConfig {
                    field,
                    detail: format!("{v} m/N; must be finite and >= 0"),
                });
            }
        }
        Ok(())
    }

    /// Width / height.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }
}

/// Checks an image size: even, 16 to [`MAX_SIDE`] pixels per side.
pub fn validate_size(width: u32, height: u32) -> Result<(), RenderError> {
    for (field, v) in [("width", width), ("height", height)] {
        if !(16..=MAX_SIDE).contains(&v) {
            return Err(RenderError::InvalidConfig {
                field,
                detail: format!("{v} px; must be 16 to {MAX_SIDE}"),
            });
        }
        if v % 2 != 0 {
            return Err(RenderError::InvalidConfig {
                field,
                detail: format!("{v} px; must be even (4:2:0 video subsamples chroma 2 x 2)"),
            });
        }
    }
    Ok(())
}

/// Checks a frame rate: finite, 1 to 240 frames/s.
pub fn validate_fps(fps: f64) -> Result<(), RenderError> {
    if !fps.is_finite() || !(1.0..=240.0).contains(&fps) {
        return Err(RenderError::InvalidConfig {
            field: "fps",
            detail: format!("{fps} frames/s; must be 1 to 240"),
        });
    }
    Ok(())
}
