//! A whole run to a video: sample at the frame rate, render, and encode in a second thread.
//!
//! The calling thread renders frame `k + 1` while a worker thread converts and encodes frame
//! `k` (or writes it as PNG); at most three frames wait between them, and pixel buffers are
//! recycled. The run itself comes sampled at the video rate ([`VideoSampler`], fed as the run
//! goes), so memory is bounded by the video's frames, never by the run's logged ones.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use uam_model::SharedRobot;
use uam_model::record::{Frame, SceneLayout};

use crate::config::RenderConfig;
use crate::error::RenderError;
use crate::image::{frame_file_name, write_png};
use crate::overlay::Overlay;
use crate::renderer::Renderer;
use crate::timeline::{SampledRun, VideoSampler};
use crate::video::VideoWriter;

/// Frames that may wait for the encoder.
const QUEUE: usize = 3;

/// Where [`render_video`] writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VideoSink {
    /// An H.264 MP4 file.
    Mp4(PathBuf),
    /// A folder (created if missing) of `frame_00000.png`, `frame_00001.png`, ...
    Frames(PathBuf),
}

/// What [`render_video`] did and where the time went.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderStats {
    /// The MP4 file or the frames folder.
    pub output: PathBuf,
    /// Video frames written.
    pub frames: u64,
    /// Video length (s): frames / fps.
    pub video_duration_s: f64,
    /// Wall-clock time of the whole call, set-up included.
    pub wall: Duration,
    /// Adapter set-up and mesh upload.
    pub setup: Duration,
    /// Rendering (GPU work and waiting for it), summed over frames, calling thread.
    pub render: Duration,
    /// Copying pixels back from the GPU, calling thread.
    pub readback: Duration,
    /// Text overlay, calling thread.
    pub overlay: Duration,
    /// RGBA -> I420 conversion, worker thread (zero for PNG frames).
    pub convert: Duration,
    /// H.264 encoding, or PNG encoding and writing, worker thread.
    pub encode: Duration,
    /// MP4 muxing and file writing, worker thread.
    pub write: Duration,
    /// Time the calling thread waited for the worker (the encoder was the bottleneck).
    pub wait_for_encoder: Duration,
    /// The adapter, as [`Renderer::adapter_info`] gives it.
    pub adapter: String,
    /// What could not be drawn ([`Renderer::warnings`]).
    pub warnings: Vec<String>,
}

impl RenderStats {
    /// Frames per second of wall time.
    pub fn fps(&self) -> f64 {
        self.frames as f64 / self.wall.as_secs_f64().max(1e-9)
    }
}

/// What the worker thread reports.
#[derive(Default)]
struct WorkerStats {
    frames: u64,
    convert: Duration,
    encode: Duration,
    write: Duration,
}

/// Renders `frames` (a logged run, times non-decreasing) as a video at `config.fps` into
/// `sink`. Video frame `k` shows time `t0 + k / fps`, interpolated between logged frames
/// ([`crate::timeline::sample`]); `overlay` is called once per video frame, in order, with
/// that sampled frame (use it for the text and for progress).
///
/// Rendering stays on the calling thread; encoding runs on one worker thread. A run that
/// arrives frame by frame (a simulation, a file read row by row) is better sampled with a
/// [`VideoSampler`] as it goes and given to [`render_sampled`]: this function does just that.
pub fn render_video(
    robot: impl SharedRobot,
    layout: &SceneLayout,
    frames: &[Frame],
    config: &RenderConfig,
    sink: &VideoSink,
    overlay: impl FnMut(&Frame) -> Overlay,
) -> Result<RenderStats, RenderError> {
    config.validate()?;
    let mut sampler = VideoSampler::new(config.fps)?;
    for f in frames {
        sampler.push(f)?;
    }
    let run = sampler.finish()?;
    render_sampled(robot, layout, &run, config, sink, overlay, &|| None)
}

/// Renders a run sampled at `config.fps` ([`VideoSampler`] at the same rate) into `sink`, one
/// video frame per sampled frame; the fixed camera frames the run's whole path
/// ([`SampledRun::path_box`]).
///
/// `stop` is asked before every video frame: `Some(reason)` ends the render there with
/// [`RenderError::Interrupted`]; an MP4 is then left unfinished (no index: the caller removes
/// it), PNG frames already written stay.
pub fn render_sampled(
    robot: impl SharedRobot,
    layout: &SceneLayout,
    run: &SampledRun,
    config: &RenderConfig,
    sink: &VideoSink,
    mut overlay: impl FnMut(&Frame) -> Overlay,
    stop: &dyn Fn() -> Option<String>,
) -> Result<RenderStats, RenderError> {
    let start = Instant::now();
    config.validate()?;
    if run.frames.is_empty() {
        return Err(RenderError::InvalidInput {
            what: "frames",
            detail: "the run has no frames".into(),
        });
    }
    if run.fps != config.fps {
        return Err(RenderError::InvalidInput {
            what: "frames",
            detail: format!(
                "sampled at {} fps for a video at {} fps",
                run.fps, config.fps
            ),
        });
    }
    let mut renderer = Renderer::new(robot, layout, config)?;
    renderer.frame_points(run.path_box.iter().copied());

    let (width, height) = (config.width, config.height);
    let output = match sink {
        VideoSink::Mp4(p) | VideoSink::Frames(p) => p.clone(),
    };
    let mut writer = match sink {
        VideoSink::Mp4(path) => Some(VideoWriter::create(path, width, height, config.fps)?),
        VideoSink::Frames(dir) => {
            std::fs::create_dir_all(dir).map_err(|source| RenderError::Io {
                path: dir.clone(),
                source,
            })?;
            None
        }
    };
    let setup = start.elapsed();

    let count = run.frames.len() as u64;
    let abandoned = AtomicBool::new(false);
    let mut stopped: Option<String> = None;
    let (to_worker, from_main) = mpsc::sync_channel::<Vec<u8>>(QUEUE);
    let (recycle, recycled) = mpsc::channel::<Vec<u8>>();
    let mut wait_for_encoder = Duration::ZERO;

    let (render_result, worker_result) = std::thread::scope(|scope| {
        let worker = scope.spawn(|| -> Result<WorkerStats, RenderError> {
            let mut stats = WorkerStats::default();
            for rgba in from_main {
                let t = Instant::now();
                match (&mut writer, sink) {
                    (Some(w), _) => w.push_rgba(&rgba)?,
                    (None, VideoSink::Frames(dir)) => {
                        write_png(
                            dir.join(frame_file_name(stats.frames)),
                            width,
                            height,
                            &rgba,
                        )?;
                        stats.encode += t.elapsed();
                    }
                    (None, VideoSink::Mp4(_)) => {}
                }
                stats.frames += 1;
                // The main thread may have finished; a closed channel is fine.
                let _ = recycle.send(rgba);
            }
            if abandoned.load(Ordering::Relaxed) {
                // Interrupted: the file is left without its index, for the caller to remove.
                return Ok(stats);
            }
            if let Some(w) = writer.take() {
                let v = w.finish()?;
                stats.convert = v.convert;
                stats.encode = v.encode;
                stats.write = v.mux;
            }
            Ok(stats)
        });

        let render = (|| -> Result<(), RenderError> {
            for frame in &run.frames {
                if let Some(why) = stop() {
                    abandoned.store(true, Ordering::Relaxed);
                    stopped = Some(why);
                    break;
                }
                let text = overlay(frame);
                let mut buf = recycled.try_recv().unwrap_or_default();
                renderer.render_into(frame, &text, &mut buf)?;
                let t = Instant::now();
                if to_worker.send(buf).is_err() {
                    // The worker stopped; its error is reported below.
                    break;
                }
                wait_for_encoder += t.elapsed();
            }
            Ok(())
        })();
        drop(to_worker);
        let worker = worker
            .join()
            .unwrap_or_else(|_| Err(RenderError::Worker("the encoder thread panicked".into())));
        (render, worker)
    });
    render_result?;
    let worker = worker_result?;
    if let Some(reason) = stopped {
        return Err(RenderError::Interrupted {
            reason,
            frames: worker.frames,
        });
    }
    if worker.frames != count {
        return Err(RenderError::Worker(format!(
            "{} of {count} frames reached the encoder",
            worker.frames
        )));
    }

    let timings = renderer.timings();
    Ok(RenderStats {
        output,
        frames: worker.frames,
        video_duration_s: worker.frames as f64 / config.fps,
        wall: start.elapsed(),
        setup,
        render: timings.render,
        readback: timings.readback,
        overlay: timings.overlay,
        convert: worker.convert,
        encode: worker.encode,
        write: worker.write,
        wait_for_encoder,
        adapter: renderer.adapter_info(),
        warnings: renderer.warnings().to_vec(),
    })
}
