//! `uam render`: a scene (simulated now, or replayed from a saved run) as an off-screen video.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use serde_json::{Value, json};
use uam_cli::simulate::{prepare, simulate};
use uam_cli::timeseries;
use uam_control::ControllerKind;
use uam_render::{CameraMode, Overlay, RenderConfig, VideoSink, render_video};

use crate::Failure;
use crate::args::{OverrideArgs, controller_kind};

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

fn camera(s: &str) -> Result<CameraMode, String> {
    s.parse::<CameraMode>()
        .map_err(|_| format!("unknown camera `{s}` (expected chase, fixed or side)"))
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
    /// Frames per second.
    #[arg(long, default_value_t = 30.0, value_parser = crate::args::finite)]
    fps: f64,
    /// Video size.
    #[arg(long, default_value = "1280x720", value_parser = size)]
    size: (u32, u32),
    /// Camera.
    #[arg(long, default_value = "chase", value_parser = camera)]
    camera: CameraMode,
    /// Multisampling: 1 or 4 (4 is slow on CPU adapters).
    #[arg(long, default_value_t = 1)]
    msaa: u32,
    /// Controller (default: the scene's).
    #[arg(long, value_parser = controller_kind)]
    controller: Option<ControllerKind>,
    #[command(flatten)]
    picks: OverrideArgs,
}

pub(crate) fn render(a: &RenderArgs) -> Result<Value, Failure> {
    let p = prepare(
        &a.scene,
        a.picks.robot.as_deref(),
        &a.picks.overrides(a.controller),
    )?;
    let (frames, label) = match &a.from_run {
        Some(dir) => {
            let frames = timeseries::read(&dir.join("timeseries.csv"))
                .with_context(|| format!("--from-run {}", dir.display()))?;
            let label = std::fs::read_to_string(dir.join("summary.json"))
                .ok()
                .and_then(|t| serde_json::from_str::<Value>(&t).ok())
                .and_then(|v| v["controller"].as_str().map(String::from))
                .unwrap_or_else(|| p.controller.kind.name().to_string());
            (frames, label)
        }
        None => {
            let out = simulate(&p, &mut uam_sim::runner::NoObserver)?;
            if let Some(reason) = &out.diverged {
                eprintln!("warning: the run diverged ({reason}); rendering what was simulated");
            }
            (out.frames, p.controller.kind.name().to_string())
        }
    };
    if frames.is_empty() {
        return Err(Failure::Usage(anyhow!(
            "nothing to render: the run has no frames"
        )));
    }
    let config = RenderConfig {
        width: a.size.0,
        height: a.size.1,
        fps: a.fps,
        camera: a.camera,
        msaa: a.msaa,
        ..RenderConfig::default()
    };
    let sink = match (&a.out, &a.frames) {
        (_, Some(dir)) => {
            std::fs::create_dir_all(dir).with_context(|| format!("--frames {}", dir.display()))?;
            VideoSink::Frames(dir.clone())
        }
        (Some(f), None) => VideoSink::Mp4(f.clone()),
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
    })
    .map_err(|e| anyhow!("{e}"))?;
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
