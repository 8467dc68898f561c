//! `uam run`, `uam compare`, `uam validate-dynamics`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::Context;
use serde_json::{Value, json};
use uam_cli::plots::{Run, draw_all};
use uam_cli::simulate::{Prepared, prepare, simulate};
use uam_cli::summary::summary;
use uam_cli::{compare, timeseries};
use uam_control::ControllerKind;
use uam_model::record::Frame;
use uam_record::{RecordOptions, RecordSink, Recorder};
use uam_sim::config::PhysicsConfig;
use uam_sim::runner::{RunObserver, RunOutput};
use uam_sim::validation::{ACCELERATION_TOLERANCE, MASS_MATRIX_TOLERANCE, validate};

use crate::Failure;
use crate::args::{OverrideArgs, RobotArg, controller_kind};

/// Options shared by `run` and `compare`.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct SceneArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Output folder (created).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[command(flatten)]
    picks: OverrideArgs,
}

/// `uam run`.
#[derive(Debug, clap::Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Controller (default: the scene's).
    #[arg(long, value_parser = controller_kind)]
    controller: Option<ControllerKind>,
    /// Save a Rerun recording (timeline `sim_time`, sequence `step`).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// Stream to a running Rerun viewer (default URL rerun+http://127.0.0.1:9876/proxy).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "", conflicts_with = "rerun")]
    rerun_connect: Option<String>,
}

/// `uam compare`.
#[derive(Debug, clap::Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    scene: SceneArgs,
}

/// `uam validate-dynamics`.
#[derive(Debug, clap::Args)]
pub(crate) struct ValidateArgs {
    /// Random states compared.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    samples: u32,
    /// Seed of the random states.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    robot: RobotArg,
}

/// Progress on a terminal, and a live Rerun recording if asked for.
struct Progress {
    enabled: bool,
    label: String,
    last: usize,
    recorder: Option<Recorder>,
    record_error: Option<String>,
}

impl RunObserver for Progress {
    fn frame(&mut self, step: u64, frame: &Frame) {
        if let Some(r) = &mut self.recorder
            && let Err(e) = r.log_frame(step, frame)
        {
            self.record_error.get_or_insert(e.to_string());
            self.recorder = None;
        }
    }

    fn event(&mut self, event: &uam_model::record::Event) {
        if let Some(r) = &mut self.recorder
            && let Err(e) = r.log_event(event)
        {
            self.record_error.get_or_insert(e.to_string());
            self.recorder = None;
        }
    }

    fn progress(&mut self, time: f64, duration: f64) {
        if !self.enabled {
            return;
        }
        let pct = ((time / duration) * 100.0) as usize;
        if pct != self.last {
            self.last = pct;
            let bar = "#".repeat(pct / 4) + &" ".repeat(25 - pct / 4);
            eprint!("\r{} [{bar}] {pct:3}% t = {time:6.2} s", self.label);
        }
    }
}

fn progress(label: &str) -> Progress {
    Progress {
        enabled: std::io::stderr().is_terminal(),
        label: label.to_string(),
        last: usize::MAX,
        recorder: None,
        record_error: None,
    }
}

fn end_progress(p: &Progress) {
    if p.enabled {
        eprintln!();
    }
}

/// Writes a run's outputs into `dir` (time series and summary first, so they survive a failing
/// plot), returns the summary.
fn write_outputs(dir: &Path, p: &Prepared, out: &RunOutput, plots: bool) -> anyhow::Result<Value> {
    std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    timeseries::write(&dir.join("timeseries.csv"), &out.frames)?;
    let mut s = summary(p, out);
    std::fs::write(dir.join("summary.json"), serde_json::to_string_pretty(&s)?)
        .with_context(|| format!("cannot write {}", dir.display()))?;
    if plots && !out.frames.is_empty() {
        let title = format!(
            "{} ({}, {})",
            p.scene.name,
            p.controller.kind.name(),
            p.scene.engine.name()
        );
        let files = draw_all(
            dir,
            &[Run {
                label: p.controller.kind.name(),
                frames: &out.frames,
            }],
            &out.events,
            &p.robot,
            &title,
        )?;
        s["plots"] = json!(files);
    }
    Ok(s)
}

pub(crate) fn run(a: &RunArgs) -> Result<Value, Failure> {
    let s = &a.scene;
    let p = prepare(
        &s.scene,
        s.picks.robot.as_deref(),
        &s.picks.overrides(a.controller),
    )?;
    let mut pr = progress(&p.scene.name);
    let sink = match (&a.rerun, &a.rerun_connect) {
        (Some(f), _) => Some(RecordSink::File(f.clone())),
        (None, Some(url)) => Some(RecordSink::Connect((!url.is_empty()).then(|| url.clone()))),
        (None, None) => None,
    };
    if let Some(sink) = sink {
        let what = sink.describe();
        let options = RecordOptions {
            transform_rate_hz: p.scene.outputs.transform_rate,
            scalar_rate_hz: p.scene.outputs.log_rate,
            recording_name: Some(format!("{} ({})", p.scene.name, p.controller.kind.name())),
            ..RecordOptions::default()
        };
        let rec = Recorder::create(sink, &p.robot, &p.layout, options)
            .with_context(|| format!("--rerun {what}"))?;
        pr.recorder = Some(rec);
    }
    let out = simulate(&p, &mut pr)?;
    end_progress(&pr);
    let summary = write_outputs(&s.out, &p, &out, p.scene.outputs.plots)?;
    if let Some(rec) = pr.recorder.take()
        && let Err(e) = rec.finish()
    {
        pr.record_error.get_or_insert(e.to_string());
    }
    if let Some(e) = pr.record_error {
        return Err(Failure::Usage(anyhow::anyhow!(
            "recording failed (other outputs written to {}): {e}",
            s.out.display()
        )));
    }
    match &out.diverged {
        Some(reason) => Err(Failure::Diverged(format!(
            "{}: {reason} (outputs written to {})",
            p.scene.name,
            s.out.display()
        ))),
        None => Ok(brief(&summary)),
    }
}

fn brief(s: &Value) -> Value {
    json!({
        "scene": s["scene"], "controller": s["controller"], "engine": s["engine"],
        "sim_time_s": s["sim_time_s"], "real_time_factor": s["real_time_factor"],
        "task_rms_error": s["task_rms_error"], "payload": s["payload"],
        "saturated_steps": s["saturated_steps"], "diverged": s["diverged"],
    })
}

pub(crate) fn compare(a: &CompareArgs) -> Result<Value, Failure> {
    let s = &a.scene;
    let mut runs: Vec<(Prepared, RunOutput)> = Vec::new();
    for kind in [ControllerKind::DobFlc, ControllerKind::DobPd] {
        let p = prepare(
            &s.scene,
            s.picks.robot.as_deref(),
            &s.picks.overrides(Some(kind)),
        )?;
        let mut pr = progress(&format!("{} {}", p.scene.name, kind.name()));
        let out = simulate(&p, &mut pr)?;
        end_progress(&pr);
        write_outputs(&s.out.join(kind.name()), &p, &out, false)?;
        runs.push((p, out));
    }
    let (flc, pd) = (
        summary(&runs[0].0, &runs[0].1),
        summary(&runs[1].0, &runs[1].1),
    );
    let (table, md) = compare::table(&flc, &pd);
    let header = format!(
        "# {}: dob-flc vs dob-pd\n\nScene `{}`, seed {}, engine {}. Both share the observer, allocation and limits; the PD gains equal the FLC's small-signal slope at the origin.\n\n",
        runs[0].0.scene.name,
        s.scene.display(),
        runs[0].0.scene.seed,
        runs[0].0.scene.engine.name()
    );
    std::fs::create_dir_all(&s.out).with_context(|| format!("--out {}", s.out.display()))?;
    std::fs::write(s.out.join("comparison.md"), header + &md)
        .context("cannot write comparison.md")?;
    let result = json!({"dob-flc": flc, "dob-pd": pd, "table": table});
    std::fs::write(
        s.out.join("comparison.json"),
        serde_json::to_string_pretty(&result).map_err(anyhow::Error::from)?,
    )
    .context("cannot write comparison.json")?;
    let frames: [&[Frame]; 2] = [&runs[0].1.frames, &runs[1].1.frames];
    if frames.iter().all(|f| !f.is_empty()) {
        draw_all(
            &s.out,
            &[
                Run {
                    label: "dob-flc",
                    frames: frames[0],
                },
                Run {
                    label: "dob-pd",
                    frames: frames[1],
                },
            ],
            &runs[0].1.events,
            &runs[0].0.robot,
            &format!("{}: dob-flc vs dob-pd", runs[0].0.scene.name),
        )?;
    }
    let diverged: Vec<String> = runs
        .iter()
        .filter_map(|(p, o)| {
            o.diverged
                .as_ref()
                .map(|r| format!("{}: {r}", p.controller.kind.name()))
        })
        .collect();
    if !diverged.is_empty() {
        return Err(Failure::Diverged(format!(
            "{} (outputs written to {})",
            diverged.join("; "),
            s.out.display()
        )));
    }
    Ok(json!({"flc_lower": table["flc_lower"], "pd_lower": table["pd_lower"], "out": s.out}))
}

pub(crate) fn validate_dynamics(a: &ValidateArgs) -> Result<Option<Value>, Failure> {
    let robot = a.robot.load()?;
    let r = validate(
        &robot,
        a.samples as usize,
        a.seed,
        &PhysicsConfig::default(),
    )
    .map_err(anyhow::Error::from)?;
    let v = json!({
        "samples": r.samples,
        "mass_matrix_max_rel_error": r.mass_matrix_max_rel_error,
        "mass_matrix_tolerance": MASS_MATRIX_TOLERANCE,
        "acceleration_max_rel_error": r.acceleration_max_rel_error,
        "acceleration_max_abs_error": r.acceleration_max_abs_error,
        "acceleration_tolerance": ACCELERATION_TOLERANCE,
        "trajectory": {
            "duration_s": r.trajectory.duration,
            "engine_dt_s": r.trajectory.engine_dt,
            "max_position_error_m": r.trajectory.max_position_error_m,
            "max_angle_error_rad": r.trajectory.max_angle_error_rad,
            "distance_travelled_m": r.trajectory.distance_travelled_m,
        },
        "passed": r.passed(),
    });
    if a.json {
        println!(
            "{}",
            serde_json::to_string(&v).map_err(anyhow::Error::from)?
        );
    } else {
        println!(
            "mass matrix: max relative error {:.3e} (tolerance {:.0e})\naccelerations: max relative error {:.3e} (tolerance {:.0e}), max absolute {:.3e}\n1 s open loop: bodies {:.3e} m and {:.3e} rad apart after {:.3} m of flight (engine dt {} s)\n{}",
            r.mass_matrix_max_rel_error,
            MASS_MATRIX_TOLERANCE,
            r.acceleration_max_rel_error,
            ACCELERATION_TOLERANCE,
            r.acceleration_max_abs_error,
            r.trajectory.max_position_error_m,
            r.trajectory.max_angle_error_rad,
            r.trajectory.distance_travelled_m,
            r.trajectory.engine_dt,
            if r.passed() { "PASS" } else { "FAIL" }
        );
    }
    if r.passed() {
        Ok(None)
    } else {
        Err(Failure::Tolerance(
            "validate-dynamics: a tolerance failed".into(),
        ))
    }
}
