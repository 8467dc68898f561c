//! H.264 video in an MP4 file: RGBA frames -> I420 -> openh264 -> muxide.
//!
//! The encoder runs at constant quantizer (openh264's rate control off: QP 26, adaptive
//! quantization on), with frame skipping and background detection off (with them on,
//! openh264 leaves ghosting dots on static backgrounds; and without skipping its rate control
//! cannot hold a bit rate anyway), low complexity, one thread (the renderer has the other
//! core), one IDR frame every two seconds and a BT.709 limited-range VUI matching
//! [`crate::yuv`]. The MP4 is fast-start (`moov` before `mdat`), one video track, constant
//! frame rate. Build with Debian's `nasm` installed: openh264's assembly makes encoding
//! about 2.5x faster (without it, the C fallback is used).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use muxide::api::{Muxer, MuxerBuilder, VideoCodec};
use openh264::OpenH264API;
use openh264::encoder::{
    Complexity, Encoder, EncoderConfig, FrameRate, FrameType, IntraFramePeriod, RateControlMode,
    VuiConfig,
};

use crate::config::{validate_fps, validate_size};
use crate::error::RenderError;
use crate::yuv::I420;

/// Seconds between IDR frames (seek points).
const KEYFRAME_SECONDS: f64 = 2.0;

/// What [`VideoWriter::finish`] reports.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoStats {
    /// The file written.
    pub path: PathBuf,
    /// Frames written.
    pub frames: u64,
    /// Video length (s).
    pub duration_s: f64,
    /// Encoded H.264 bytes (samples only, without the MP4 boxes).
    pub encoded_bytes: u64,
    /// Time converting RGBA to I420.
    pub convert: Duration,
    /// Time in the H.264 encoder.
    pub encode: Duration,
    /// Time muxing and writing the file.
    pub mux: Duration,
}

/// Writes RGBA frames into an H.264 MP4 file.
pub struct VideoWriter {
    path: PathBuf,
    width: u32,
    height: u32,
    fps: f64,
    encoder: Encoder,
    muxer: Muxer<BufWriter<File>>,
    yuv: I420,
    bitstream: Vec<u8>,
    stats: VideoStats,
}

impl std::fmt::Debug for VideoWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VideoWriter")
            .field("path", &self.path)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("fps", &self.fps)
            .field("frames", &self.stats.frames)
            .finish_non_exhaustive()
    }
}

impl VideoWriter {
    /// Creates `path` for a `width` x `height` (even, 16 to 4096 pixels) video at `fps`
    /// frames/s (1 to 240).
    pub fn create(
        path: impl AsRef<Path>,
        width: u32,
        height: u32,
        fps: f64,
    ) -> Result<Self, RenderError> {
        let path = path.as_ref().to_path_buf();
        validate_size(width, height)?;
        validate_fps(fps)?;
        let config = EncoderConfig::new()
            .max_frame_rate(FrameRate::from_hz(fps as f32))
            .rate_control_mode(RateControlMode::Off)
            .complexity(Complexity::Low)
            .num_threads(1)
            .skip_frames(false)
            .background_detection(false)
            .intra_frame_period(IntraFramePeriod::from_num_frames(
                (fps * KEYFRAME_SECONDS).round().max(1.0) as u32,
            ))
            .vui(VuiConfig::bt709());
        let encoder = Encoder::with_api_config(OpenH264API::from_source(), config)
            .map_err(|e| RenderError::Encode(e.to_string()))?;
        // A regular file left there is replaced; anything else (a link, a FIFO) is refused, and
        // the new file is created with O_EXCL, so a link planted meanwhile is not followed.
        let io = |source| RenderError::Io {
            path: path.clone(),
            source,
        };
        if let Ok(m) = std::fs::symlink_metadata(&path) {
            if !m.file_type().is_file() {
                return Err(io(std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "not a regular file (a link, a folder or a device): refusing to write through it",
                )));
            }
            std::fs::remove_file(&path).map_err(io)?;
        }
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(io)?;
        let muxer = MuxerBuilder::new(BufWriter::with_capacity(1 << 20, file))
            .video(VideoCodec::H264, width, height, fps)
            .with_fast_start(true)
            .build()
            .map_err(|e| RenderError::Mux {
                path: path.clone(),
                detail: e.to_string(),
            })?;
        Ok(Self {
            stats: VideoStats {
                path: path.clone(),
                frames: 0,
                duration_s: 0.0,
                encoded_bytes: 0,
                convert: Duration::ZERO,
                encode: Duration::ZERO,
                mux: Duration::ZERO,
            },
            path,
            width,
            height,
            fps,
            encoder,
            muxer,
            yuv: I420::new(width as usize, height as usize),
            bitstream: Vec::new(),
        })
    }

    /// Appends one frame: `rgba` is `width * height * 4` bytes, sRGB, rows top to bottom.
    pub fn push_rgba(&mut self, rgba: &[u8]) -> Result<(), RenderError> {
        let expected = self.width as usize * self.height as usize * 4;
        if rgba.len() != expected {
            return Err(RenderError::InvalidInput {
                what: "rgba frame",
                detail: format!(
                    "{} bytes for {}x{} RGBA; expected {expected}",
                    rgba.len(),
                    self.width,
                    self.height
                ),
            });
        }
        let t0 = Instant::now();
        self.yuv.convert_from_rgba(rgba);
        let t1 = Instant::now();
        let keyframe = {
            let encoded = self
                .encoder
                .encode(&self.yuv)
                .map_err(|e| RenderError::Encode(e.to_string()))?;
            self.bitstream.clear();
            encoded.write_vec(&mut self.bitstream);
            encoded.frame_type() == FrameType::IDR
        };
        let t2 = Instant::now();
        if self.bitstream.is_empty() {
            return Err(RenderError::Encode(format!(
                "frame {} produced no bitstream",
                self.stats.frames
            )));
        }
        let pts = self.stats.frames as f64 / self.fps;
        self.muxer
            .write_video(pts, &self.bitstream, keyframe)
            .map_err(|e| RenderError::Mux {
                path: self.path.clone(),
                detail: e.to_string(),
            })?;
        let t3 = Instant::now();
        self.stats.frames += 1;
        self.stats.encoded_bytes += self.bitstream.len() as u64;
        self.stats.convert += t1 - t0;
        self.stats.encode += t2 - t1;
        self.stats.mux += t3 - t2;
        Ok(())
    }

    /// Frames pushed so far.
    pub fn frames(&self) -> u64 {
        self.stats.frames
    }

    /// Writes the MP4 index and closes the file. A video without frames is an error.
    pub fn finish(mut self) -> Result<VideoStats, RenderError> {
        if self.stats.frames == 0 {
            return Err(RenderError::InvalidInput {
                what: "video",
                detail: format!("no frames were pushed to {}", self.path.display()),
            });
        }
        let t0 = Instant::now();
        let mux_err = |path: &Path, e: &dyn std::fmt::Display| RenderError::Mux {
            path: path.to_path_buf(),
            detail: e.to_string(),
        };
        self.muxer
            .finish_in_place()
            .map_err(|e| mux_err(&self.path, &e))?;
        let writer = self.muxer.into_writer();
        writer
            .into_inner()
            .map_err(|e| RenderError::Io {
                path: self.path.clone(),
                source: e.into_error(),
            })?
            .sync_all()
            .map_err(|source| RenderError::Io {
                path: self.path.clone(),
                source,
            })?;
        self.stats.mux += t0.elapsed();
        self.stats.duration_s = self.stats.frames as f64 / self.fps;
        Ok(self.stats)
    }
}
