//! `uam render`: a scene (simulated now, or replayed from a saved run) as an off-screen video.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use serde_json::{Value, json};
use uam_render::{Overlay, RenderConfig, VideoSink, render_video};
use uam_run::simulate::{prepare, simulate};
use uam_run::summary::RunSummary;
use uam_run::timeseries;
use uam_sim::runner::{CollectFrames, StopKind};

use crate::Failure;
use crate::args::{CameraArg, ControllerArg, OverrideArgs};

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

/// The most video frames one render makes (an hour at 30 fps).
const MAX_VIDEO_FRAMES: f64 = 108_000.0;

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

pub(crate) fn render(a: &RenderArgs) -> Result<Value, Failure> {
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
    let (frames, label) = match &a.from_run {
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
            let frames = timeseries::read(&dir.join(timeseries::TIMESERIES_FILE), None)
                .with_context(|| format!("--from-run {}", dir.display()))?;
            if frames.len() != run.frames {
                return Err(Failure::Usage(anyhow!(
                    "--from-run {}: timeseries.csv has {} rows, summary.json says {}",
                    dir.display(),
                    frames.len(),
                    run.frames
                )));
            }
            (frames, run.controller)
        }
        None => {
            let video_frames = p.scene.duration * a.fps;
            if video_frames > MAX_VIDEO_FRAMES {
                return Err(Failure::Usage(anyhow!(
                    "the video would have {video_frames:.3e} frames ({} s at {} fps), more than {MAX_VIDEO_FRAMES}: shorten --duration or lower --fps",
                    p.scene.duration,
                    a.fps
                )));
            }
            // Bounded by MAX_VIDEO_FRAMES above.
            let mut collect = CollectFrames::default();
            let out = simulate(&p, &mut collect)?;
            if out.stop.kind != StopKind::Completed {
                eprintln!(
                    "warning: the run stopped early ({}: {}); rendering what was simulated",
                    out.stop.kind.name(),
                    out.stop.reason
                );
            }
            (collect.0, p.controller.kind.name().to_string())
        }
    };
    if frames.is_empty() {
        return Err(Failure::Usage(anyhow!(
            "nothing to render: the run has no frames"
        )));
    }
    // An MP4 is written under a temporary name and renamed when complete.
    let mut finished_mp4: Option<(PathBuf, PathBuf)> = None;
    let sink = match (&a.out, &a.frames) {
        (_, Some(dir)) => {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("--frames: cannot create {}", dir.display()))?;
            VideoSink::Frames(dir.clone())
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
            finished_mp4 = Some((tmp.clone(), f.clone()));
            VideoSink::Mp4(tmp)
        }
        (None, None) => {
            return Err(Failure::Usage(anyhow!(
                "give --out FILE.mp4 or --frames DIR"
            )));
        }
    };
    let engine = p.scene.engine.name();
    let title = p.scene.name.clone();
    let stats = render_video(&p.robot, &p.layout, &frames, &config, &sink, |f| {
        Overlay::new([
            format!("{title}   t = {:6.2} s", f.time),
            format!("{label} ({engine})"),
        ])
    });
    let stats = match (stats, &finished_mp4) {
        (Ok(stats), Some((tmp, out))) => {
            std::fs::rename(tmp, out).with_context(|| format!("cannot write {}", out.display()))?;
            uam_render::RenderStats {
                output: out.clone(),
                ..stats
            }
        }
        (Ok(stats), None) => stats,
        (Err(e), _) => {
            if let Some((tmp, _)) = &finished_mp4 {
                let _ = std::fs::remove_file(tmp);
            }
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
