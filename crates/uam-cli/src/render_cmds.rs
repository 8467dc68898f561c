//! `uam render`: a scene (simulated now, or replayed from a saved run) as an off-screen video.
//!
//! The run is sampled at the video rate as it is simulated (or read), so memory depends on the
//! video's length, not the run's. SIGINT / SIGTERM stop it at the next control period or video
//! frame: the unfinished MP4 is removed (PNG frames written stay) and the exit is 130.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use serde_json::{Value, json};
use uam_model::record::Frame;
use uam_render::{Overlay, RenderConfig, RenderError, VideoSampler, VideoSink, render_sampled};
use uam_run::simulate::{prepare, simulate};
use uam_run::summary::RunSummary;
use uam_run::timeseries;
use uam_sim::run_types::{RunObserver, StopKind, StopRequest};

use crate::Failure;
use crate::args::{CameraArg, ControllerArg, OverrideArgs};
use crate::progress::Progress;
use crate::signals;

fn size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT (e.g. 1280x720)"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("`{s}` is not WIDTHxHEIGHT (e.g. 1280x720)"))
    };
    Ok((p(w)?, p(h)?))
}

/// The most video frames one render makes (an hour at 30 fps), checked before any work, for a
/// fresh run and for `--from-run` alike.
const MAX_VIDEO_FRAMES: f64 = 108_000.0;

/// Refuses a video of more than [`MAX_VIDEO_FRAMES`] frames: `duration` s at `fps`.
fn check_video_frames(duration: f64, fps: f64) -> Result<(), Failure> {
    let video_frames = duration * fps;
    if video_frames > MAX_VIDEO_FRAMES {
        return Err(Failure::Usage(anyhow!(
            "the video would have {video_frames:.3e} frames ({duration} s at {fps} fps), more than {MAX_VIDEO_FRAMES}: shorten --duration or lower --fps"
        )));
    }
    Ok(())
}

/// `uam render`.
#[derive(Debug, clap::Args)]
pub(crate) struct RenderArgs {
    /// Scene file (TOML): what to simulate, or the layout of a replayed run.
    scene: PathBuf,
    /// MP4 file to write (H.264).
    #[arg(long, value_name = "FILE.mp4", required_unless_present = "frames")]
    out: Option<PathBuf>,
    /// Write numbered PNG frames into this folder instead of a video.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    frames: Option<PathBuf>,
    /// Replay the run saved in this folder (its timeseries.csv) instead of simulating.
    #[arg(long, value_name = "DIR")]
    from_run: Option<PathBuf>,
    /// Replay a run that did not complete (interrupted, diverged) as far as it went.
    #[arg(long, requires = "from_run")]
    allow_incomplete: bool,
    /// Frames per second.
    #[arg(long, default_value_t = 30.0, value_parser = crate::args::finite)]
    fps: f64,
    /// Video size.
    #[arg(long, default_value = "1280x720", value_parser = size, allow_hyphen_values = true)]
    size: (u32, u32),
    /// Camera.
    #[arg(long, value_enum, default_value = "chase")]
    camera: CameraArg,
    /// Multisampling: 1 or 4 (4 is slow on CPU adapters).
    #[arg(long, default_value_t = 1)]
    msaa: u32,
    /// Controller (default: the scene's).
    #[arg(long, value_enum)]
    controller: Option<ControllerArg>,
    #[command(flatten)]
    picks: OverrideArgs,
}

/// Where the video goes: PNG frames into a folder, or an MP4 written under a temporary name
/// and renamed when complete.
enum Target {
    Frames(PathBuf),
    Mp4 { tmp: PathBuf, out: PathBuf },
}

impl Target {
    /// Checks `--out` / `--frames` before any work and makes the folders.
    fn new(a: &RenderArgs) -> Result<Self, Failure> {
        match (&a.out, &a.frames) {
            (_, Some(dir)) => {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("--frames: cannot create {}", dir.display()))?;
                Ok(Target::Frames(dir.clone()))
            }
            (Some(f), None) => {
                if let Some(parent) = f.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(parent)
                        .with_context(|| format!("--out: cannot create {}", parent.display()))?;
                }
                if f.is_dir() {
                    return Err(Failure::Usage(anyhow!(
                        "--out {}: is a folder, not a video file",
                        f.display()
                    )));
                }
                let name = f
                    .file_name()
                    .map(|n| n.to_string_lossy().to_string())
                    .unwrap_or_default();
                let tmp = f.with_file_name(format!(".{name}.{}.tmp.mp4", std::process::id()));
                Ok(Target::Mp4 {
                    tmp,
                    out: f.clone(),
                })
            }
            (None, None) => Err(Failure::Usage(anyhow!(
                "give --out FILE.mp4 or --frames DIR"
            ))),
        }
    }

    fn sink(&self) -> VideoSink {
        match self {
            Target::Frames(dir) => VideoSink::Frames(dir.clone()),
            Target::Mp4 { tmp, .. } => VideoSink::Mp4(tmp.clone()),
        }
    }

    /// Removes the unfinished MP4, if any.
    fn discard(&self) {
        if let Target::Mp4 { tmp, .. } = self {
            let _ = std::fs::remove_file(tmp);
        }
    }

    /// What an interrupted render leaves.
    fn left(&self, frames: u64) -> String {
        match self {
            Target::Frames(dir) => format!("{frames} frames written to {}", dir.display()),
            Target::Mp4 { out, .. } => format!("no video written ({} not created)", out.display()),
        }
    }
}

fn stop_request() -> Option<String> {
    signals::received().map(|s| format!("interrupted by {s}"))
}

/// A simulation sampled at the video rate as it runs (only the video's frames are kept), with
/// progress on stderr and the signals as stop requests.
struct Sampling {
    sampler: VideoSampler,
    progress: Progress,
    failure: Option<String>,
}

impl RunObserver for Sampling {
    fn frame(&mut self, _step: u64, frame: &Frame) {
        if self.failure.is_none()
            && let Err(e) = self.sampler.push(frame)
        {
            self.failure = Some(e.to_string());
        }
    }

    fn progress(&mut self, time: f64, duration: f64) {
        self.progress.update(time, duration);
    }

    fn poll(&mut self) -> Option<StopRequest> {
        if let Some(f) = &self.failure {
            return Some(StopRequest::Failure(f.clone()));
        }
        stop_request().map(StopRequest::Interrupt)
    }
}

pub(crate) fn render(a: &RenderArgs) -> Result<Value, Failure> {
    // Before the checks, so that a signal stops a long one (the tool path's) at once.
    signals::install()?;
    let config = RenderConfig {
        width: a.size.0,
        height: a.size.1,
        fps: a.fps,
        camera: a.camera.0,
        msaa: a.msaa,
        ..RenderConfig::default()
    };
    config
        .validate()
        .map_err(anyhow::Error::from)
        .context("render settings")?;
    let p = prepare(
        &a.scene,
        a.picks.robot.as_deref(),
        &a.picks.overrides(a.controller.map(|c| c.0)),
    )?;
    crate::run_cmds::warn_robot(&p);
    if let Some(out) = &a.out {
        // The video overwrites no input: the scene, the robot's files, the replayed run.
        let mut inputs = p.input_files();
        if let Some(d) = &a.from_run {
            inputs.push((
                "--from-run's summary.json",
                d.join(uam_run::summary::SUMMARY_FILE),
            ));
            inputs.push((
                "--from-run's timeseries.csv",
                d.join(timeseries::TIMESERIES_FILE),
            ));
        }
        uam_run::output::check_distinct(&[("--out", out)], &inputs)?;
    }
    let mut sampler = VideoSampler::new(a.fps)
        .map_err(anyhow::Error::from)
        .context("render settings")?;
    let saved = match &a.from_run {
        Some(dir) => {
            let run = RunSummary::read(dir).with_context(|| {
                format!(
                    "--from-run {}: a run folder has summary.json",
                    dir.display()
                )
            })?;
            if run.scene != p.scene.name || run.scene_hash != p.scene_hash {
                return Err(Failure::Usage(anyhow!(
                    "--from-run {}: that run is of scene `{}` ({}, {}), not of {} (`{}`, {})",
                    dir.display(),
                    run.scene,
                    run.scene_file.display(),
                    run.scene_hash,
                    a.scene.display(),
                    p.scene.name,
                    p.scene_hash
                )));
            }
            if !run.complete {
                if !a.allow_incomplete {
                    return Err(Failure::Usage(anyhow!(
                        "--from-run {}: the run did not complete ({} at t = {:.3} s: {}); add --allow-incomplete to render it as far as it went",
                        dir.display(),
                        run.stop.kind.name(),
                        run.stop.time_s,
                        run.stop.reason
                    )));
                }
                eprintln!(
                    "warning: rendering an incomplete run ({} at t = {:.3} s)",
                    run.stop.kind.name(),
                    run.stop.time_s
                );
            }
            check_video_frames(run.stop.time_s, a.fps)?;
            Some((dir, run))
        }
        None => {
            check_video_frames(p.scene.duration, a.fps)?;
            None
        }
    };
    let target = Target::new(a)?;
    let label = match saved {
        Some((dir, run)) => {
            // Read row by row into the sampler: only the video's frames are kept.
            let mut interrupted = None;
            let rows = timeseries::for_each_frame(&dir.join(timeseries::TIMESERIES_FILE), |f| {
                if let Some(why) = stop_request() {
                    interrupted = Some(why);
                    return Err(anyhow!("interrupted"));
                }
                sampler.push(&f).map_err(anyhow::Error::from)
            });
            if let Some(why) = interrupted {
                return Err(Failure::Interrupted(format!(
                    "{why} while reading --from-run {}: {}",
                    dir.display(),
                    target.left(0)
                )));
            }
            let rows = rows.with_context(|| format!("--from-run {}", dir.display()))?;
            if rows != run.frames {
                return Err(Failure::Usage(anyhow!(
                    "--from-run {}: timeseries.csv has {rows} rows, summary.json says {}",
                    dir.display(),
                    run.frames
                )));
            }
            run.controller
        }
        None => {
            // Bounded by MAX_VIDEO_FRAMES above: the sampler keeps only the video's frames.
            let mut observer = Sampling {
                sampler,
                progress: Progress::new(&format!("render {}", p.scene.name), p.size()),
                failure: None,
            };
            let out = simulate(&p, &mut observer);
            observer.progress.end();
            let out = out?;
            sampler = observer.sampler;
            match out.stop.kind {
                StopKind::Completed => {}
                StopKind::Interrupted => {
                    return Err(Failure::Interrupted(format!(
                        "{}: {} at t = {:.3} s while simulating: {}",
                        p.scene.name,
                        out.stop.reason,
                        out.stop.time_s,
                        target.left(0)
                    )));
                }
                _ => eprintln!(
                    "warning: the run stopped early ({}: {}); rendering what was simulated",
                    out.stop.kind.name(),
                    out.stop.reason
                ),
            }
            p.controller.kind.name().to_string()
        }
    };
    if sampler.logged() == 0 {
        return Err(Failure::Usage(anyhow!(
            "nothing to render: the run has no frames"
        )));
    }
    let run = sampler
        .finish()
        .map_err(anyhow::Error::from)
        .context("render")?;
    let engine = p.scene.engine.name();
    let title = p.scene.name.clone();
    let result = render_sampled(
        &p.robot,
        &p.layout,
        &run,
        &config,
        &target.sink(),
        |f| {
            Overlay::new([
                format!("{title}   t = {:6.2} s", f.time),
                format!("{label} ({engine})"),
            ])
        },
        &stop_request,
    );
    let stats = match (result, &target) {
        (Ok(stats), Target::Mp4 { tmp, out }) => {
            // Through the folder's handle: a link planted at --out meanwhile is refused, not
            // replaced or written through.
            if let Err(e) = uam_run::nofollow::rename_in_place(tmp, out) {
                target.discard();
                return Err(Failure::Output(format!(
                    "cannot write {}: {e}",
                    out.display()
                )));
            }
            uam_render::RenderStats {
                output: out.clone(),
                ..stats
            }
        }
        (Ok(stats), Target::Frames(_)) => stats,
        (Err(RenderError::Interrupted { reason, frames }), _) => {
            target.discard();
            return Err(Failure::Interrupted(format!(
                "{reason} after {frames} of {} video frames: {}",
                run.frames.len(),
                target.left(frames)
            )));
        }
        // Writing the video or a frame failed after the rendering started (a full disk):
        // exit 4, the frames written before kept whole (each PNG appears complete).
        (
            Err(e @ (RenderError::Io { .. } | RenderError::Mux { .. } | RenderError::Png { .. })),
            _,
        ) => {
            target.discard();
            return Err(Failure::Output(format!("render: {e}{}", source_text(&e))));
        }
        (Err(e), _) => {
            target.discard();
            return Err(Failure::Usage(anyhow::Error::from(e).context("render")));
        }
    };
    Ok(json!({
        "output": stats.output,
        "frames": stats.frames,
        "video_duration_s": stats.video_duration_s,
        "wall_time_s": stats.wall.as_secs_f64(),
        "frames_per_second": stats.fps(),
        "adapter": stats.adapter,
        "warnings": stats.warnings,
    }))
}

/// `: ` and the error's sources, each after the last (what `{:#}` of an `anyhow::Error` shows).
fn source_text(e: &dyn std::error::Error) -> String {
    let mut s = String::new();
    let mut at = e.source();
    while let Some(c) = at {
        s.push_str(&format!(": {c}"));
        at = c.source();
    }
    s
}
