//! `uam run`, `uam compare`, `uam validate-dynamics`.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use serde_json::{Value, json};
use uam_control::ControllerKind;
use uam_model::record::Frame;
use uam_run::any_run::{AnyOverrides, AnyPrepared, prepare_any, run_any_into};
use uam_run::model_query::{EngineRobot, load_engine_robot};
use uam_run::plots::{Run, draw_all};
use uam_run::run_folder::{self, Finished, FolderError, FolderObserver, PLOT_POINTS};
use uam_run::scene::any_robot::is_any_robot_scene;
use uam_run::simulate::{Prepared, prepare};
use uam_run::summary::RunSummary;
use uam_run::{compare, output, timeseries};
use uam_sim::config::PhysicsConfig;
use uam_sim::run_types::{Stop, StopKind, StopRequest};
use uam_sim::validation::{ACCELERATION_TOLERANCE, MASS_MATRIX_TOLERANCE, validate};
use uam_sim::validation_any::validate_robot;

use crate::Failure;
use crate::args::{ControllerArg, OverrideArgs, RobotArg};
use crate::progress::Progress;
use crate::recording::{AnyRecording, Recording, Target};
use crate::signals;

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
    /// Gains file applied on top of the scene's: for the paper robot a `[controller]` table,
    /// as `uam tune` writes; for any other robot its bandwidths keyed by coordinate group or
    /// name (`[loop_bandwidth]`, `[observer_bandwidth]`, `damping`, `robot`; docs/control.md).
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
}

/// Applies `--gains` to a prepared scene.
fn with_gains(mut p: Prepared, gains: &Option<PathBuf>) -> anyhow::Result<Prepared> {
    if let Some(path) = gains {
        uam_run::gains::apply_file(&mut p.controller, path)?;
    }
    Ok(p)
}

/// `uam run`.
#[derive(Debug, clap::Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Controller (default: the scene's).
    #[arg(long, value_enum)]
    controller: Option<ControllerArg>,
    /// Save a Rerun recording (timeline `sim_time`, sequence `step`; feature `rerun`).
    #[arg(long, value_name = "FILE.rrd")]
    rerun: Option<PathBuf>,
    /// Stream to a running Rerun viewer (default URL rerun+http://127.0.0.1:9876/proxy;
    /// feature `rerun`).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "", conflicts_with = "rerun")]
    rerun_connect: Option<String>,
    /// The robot data file of `--robot` (rotors, gravity; default: the URDF's path with
    /// `.toml`); given, or where the robot is not the paper's, the run flies the robot by the
    /// generic model (a scene of any robot: `[[body_waypoints]]`, docs/scenes.md).
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<PathBuf>,
}

/// `uam compare`.
#[derive(Debug, clap::Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// The controllers run, comma-separated, in the order of the table's columns.
    #[arg(long, value_name = "A,B,...", default_value = "dob-flc,dob-pd", value_parser = crate::study_cmds::controllers)]
    controllers: crate::study_cmds::Controllers,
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
    /// The robot data file of `--robot` (rotors, gripper, gravity; default: the URDF's path with
    /// `.toml`); given, or where the robot is not the paper's, the generic multibody model is
    /// checked against the engine.
    #[arg(long, value_name = "FILE", requires = "robot")]
    data: Option<PathBuf>,
    #[command(flatten)]
    robot: RobotArg,
}

/// What the CLI adds to a run written into its folder: a live Rerun recording if asked for,
/// progress on stderr, and a stop on a signal.
struct Extras<'a> {
    target: Option<Target>,
    p: &'a Prepared,
    recorder: Option<Recording>,
    progress: Progress,
    record_error: Option<String>,
}

impl FolderObserver for Extras<'_> {
    fn begin(&mut self, dir: &Path) -> anyhow::Result<()> {
        self.recorder = self
            .target
            .take()
            .map(|target| Recording::create(target, self.p, dir))
            .transpose()?;
        Ok(())
    }

    fn frame(&mut self, step: u64, frame: &Frame) {
        if let Some(r) = &mut self.recorder
            && let Err(e) = r.frame(step, frame)
        {
            self.record_error.get_or_insert(e);
            self.recorder = None;
        }
    }

    fn event(&mut self, event: &uam_model::record::Event) {
        if let Some(r) = &mut self.recorder
            && let Err(e) = r.event(event)
        {
            self.record_error.get_or_insert(e);
            self.recorder = None;
        }
    }

    fn progress(&mut self, time: f64, duration: f64) {
        self.progress.update(time, duration);
    }

    fn poll(&mut self) -> Option<StopRequest> {
        signals::received().map(|s| StopRequest::Interrupt(format!("interrupted by {s}")))
    }

    fn run_ended(&mut self) {
        self.progress.end();
    }

    fn finish(&mut self) -> Option<String> {
        if let Some(rec) = self.recorder.take()
            && let Err(e) = rec.finish()
        {
            self.record_error.get_or_insert(e);
        }
        self.record_error.take()
    }
}

/// Runs `p` with its outputs in `dir` (`uam_run::run_folder::run_into`), with the robot's
/// warnings, progress under `label`, the recording `record` and a stop on a signal.
fn run_into(
    p: &Prepared,
    dir: &Path,
    label: &str,
    record: Option<Target>,
    plots: bool,
) -> Result<Finished, Failure> {
    warn_robot(p);
    // A scene's name is the user's text: printed with its control characters escaped.
    let label = &crate::printable(label);
    let mut extras = Extras {
        target: record,
        p,
        recorder: None,
        progress: Progress::new(label, p.size()),
        record_error: None,
    };
    let finished =
        run_folder::run_into(p, dir, &command_line(), &mut extras, plots).map_err(|e| match e {
            FolderError::Usage(e) => Failure::Usage(e),
            FolderError::Output(m) => Failure::Output(m),
        })?;
    if let Some(e) = &finished.summary.estimation
        && e.valid_from_s.is_none()
    {
        eprintln!(
            "warning: {label}: the onboard estimate ({}) never became valid in {} control periods (summary.json: estimation.valid_from_s is null)",
            e.estimator, e.periods
        );
    }
    if let Some(f) = &finished.summary.force
        && f.last_contact_s.is_none()
    {
        eprintln!(
            "warning: {label}: the force task's tool never touched the surface (summary.json: force.last_contact_s is null): its force figures score no contact"
        );
    }
    Ok(finished)
}

/// This process's command line, for the lock file of its output folder.
pub(crate) fn command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}

/// Refuses outputs of a run into `dir` (and the extra outputs `also`) that would overwrite
/// each other or the run's inputs (the scene, the robot files, the gains file).
pub(crate) fn check_outputs(
    p: &Prepared,
    dir: &Path,
    gains: Option<&Path>,
    also: &[(&str, &Path)],
) -> anyhow::Result<()> {
    let mut outputs: Vec<(String, PathBuf)> = output::RUN_FILES
        .iter()
        .map(|f| (format!("the run's {f}"), dir.join(f)))
        .collect();
    outputs.extend(also.iter().map(|(w, f)| (w.to_string(), f.to_path_buf())));
    let outputs: Vec<(&str, &PathBuf)> = outputs.iter().map(|(w, f)| (w.as_str(), f)).collect();
    let mut inputs = p.input_files();
    if let Some(g) = gains {
        inputs.push(("the gains file", g.to_path_buf()));
    }
    output::check_distinct(&outputs, &inputs)
}

/// Prints the robot's load warnings on stderr, one line each.
pub(crate) fn warn_robot(p: &Prepared) {
    for w in &p.robot.warnings {
        eprintln!(
            "warning: {}",
            crate::printable(&format!("{}: {w}", p.robot_path.display()))
        );
    }
}

/// The exit a run's stop maps to; `Ok` only for a completed run.
fn ended(name: &str, stop: &Stop, dir: &Path) -> Result<(), Failure> {
    let what = format!(
        "{name}: {} at t = {:.3} s (outputs written to {})",
        stop.reason,
        stop.time_s,
        dir.display()
    );
    match stop.kind {
        StopKind::Completed => Ok(()),
        StopKind::Diverged => Err(Failure::Diverged(what)),
        StopKind::Interrupted => Err(Failure::Interrupted(what)),
        StopKind::Error => Err(Failure::Usage(anyhow::anyhow!("run stopped: {what}"))),
    }
}

pub(crate) fn run(a: &RunArgs) -> Result<Value, Failure> {
    // Before the checks, so that a signal stops a long one (the tool path's) at once.
    signals::install()?;
    let s = &a.scene;
    let record = Target::from_flags(a.rerun.as_deref(), a.rerun_connect.as_deref())?;
    if let Some(p) = any_robot(a)? {
        return run_any(a, &p, record);
    }
    let p = with_gains(
        prepare(
            &s.scene,
            s.picks.robot.as_deref(),
            &s.picks.overrides(a.controller.map(|c| c.0)),
        )?,
        &s.gains,
    )?;
    let also: Vec<(&str, &Path)> = a.rerun.iter().map(|f| ("--rerun", f.as_path())).collect();
    check_outputs(&p, &s.out, s.gains.as_deref(), &also)?;
    let f = run_into(&p, &s.out, &p.scene.name, record, p.scene.outputs.plots)?;
    ended(&p.scene.name, &f.out.stop, &s.out)?;
    Ok(brief(&f.summary))
}

fn brief(s: &RunSummary) -> Value {
    json!({
        "scene": s.scene, "controller": s.controller, "engine": s.engine,
        "complete": s.complete, "stop": s.stop,
        "sim_time_s": s.sim_time_s, "real_time_factor": s.real_time_factor,
        "task_rms_error": s.task_rms_error, "payload": s.payload,
        "saturated_steps": s.saturated_steps,
    })
}

pub(crate) fn compare(a: &CompareArgs) -> Result<Value, Failure> {
    signals::install()?;
    let s = &a.scene;
    let kinds = &a.controllers.0;
    if kinds.len() < 2 {
        return Err(Failure::Usage(anyhow::anyhow!(
            "--controllers: a comparison needs at least two controllers"
        )));
    }
    let mut prepared = Vec::new();
    for kind in kinds {
        prepared.push(with_gains(
            prepare(
                &s.scene,
                s.picks.robot.as_deref(),
                &s.picks.overrides(Some(*kind)),
            )?,
            &s.gains,
        )?);
    }
    // Every run's folder is checked before the first run starts.
    for p in &prepared {
        let dir = s.out.join(p.controller.kind.name());
        // The controller's folder is ours: never one reached through a link.
        uam_run::nofollow::check_outputs(&[(dir.clone(), uam_run::nofollow::Expect::Folder)])?;
        check_outputs(p, &dir, s.gains.as_deref(), &[])?;
        output::check_run_dir(&dir)?;
    }
    let _lock = output::lock_folder(&s.out, &command_line())?;
    signals::install()?;
    let mut runs: Vec<(&Prepared, Finished, PathBuf)> = Vec::new();
    for p in &prepared {
        let name = p.controller.kind.name();
        let dir = s.out.join(name);
        let f = run_into(p, &dir, &format!("{} {name}", p.scene.name), None, false)?;
        let interrupted = f.out.stop.kind == StopKind::Interrupted;
        runs.push((p, f, dir));
        if interrupted {
            break;
        }
    }
    if let Some((p, f, dir)) = runs
        .iter()
        .find(|(_, f, _)| f.out.stop.kind == StopKind::Interrupted)
    {
        ended(
            &format!("{} {}", p.scene.name, p.controller.kind.name()),
            &f.out.stop,
            dir,
        )?;
    }
    let summaries: Vec<(&str, &RunSummary)> = runs
        .iter()
        .map(|(p, f, _)| (p.controller.kind.name(), &f.summary))
        .collect();
    let first = summaries[0].1;
    let table = compare::table(&summaries);
    let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
    let versus = names.join(" vs ");
    let note = if kinds.as_slice() == ControllerKind::PAPER_PAIR {
        " Both share the observer, allocation and limits; the PD gains equal the FLC's small-signal slope at the origin."
    } else {
        ""
    };
    let header = format!(
        "# {}: {versus}\n\nScene `{}`, seed {}, engine {}.{note}\n\n",
        first.scene,
        s.scene.display(),
        first.seed,
        first.engine.name()
    );
    output::write_atomic(
        &s.out.join("comparison.md"),
        (header + &table.markdown()).as_bytes(),
    )?;
    let mut result = serde_json::Map::new();
    for (k, summary) in &summaries {
        result.insert((*k).into(), json!(summary));
    }
    result.insert("table".into(), json!(table));
    output::write_atomic(
        &s.out.join("comparison.json"),
        serde_json::to_string_pretty(&result)
            .map_err(anyhow::Error::from)?
            .as_bytes(),
    )?;
    if runs.iter().all(|(_, f, _)| f.out.frames_logged > 0) {
        let frames = runs
            .iter()
            .map(|(_, _, dir)| {
                timeseries::read_for_plots(
                    &dir.join(timeseries::TIMESERIES_FILE),
                    Some(PLOT_POINTS),
                )
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        let drawn: Vec<Run<'_>> = runs
            .iter()
            .zip(&frames)
            .map(|((p, _, _), frames)| Run {
                label: p.controller.kind.name(),
                frames,
            })
            .collect();
        draw_all(
            &s.out,
            &drawn,
            &runs[0].1.out.events,
            &runs[0].0.robot,
            &format!("{}: {versus}", first.scene),
        )?;
    }
    let failed: Vec<String> = runs
        .iter()
        .filter(|(_, f, _)| !f.out.stop.is_complete())
        .map(|(p, f, _)| {
            format!(
                "{}: {} at t = {:.3} s",
                p.controller.kind.name(),
                f.out.stop.reason,
                f.out.stop.time_s
            )
        })
        .collect();
    if !failed.is_empty() {
        return Err(Failure::Diverged(format!(
            "{} (outputs written to {})",
            failed.join("; "),
            s.out.display()
        )));
    }
    let mut brief = table.counts();
    brief.insert("out".into(), json!(s.out));
    Ok(Value::Object(brief))
}

/// `validate-dynamics`' open-loop flight as its JSON keys.
fn trajectory_json(t: &uam_sim::validation::TrajectoryDivergence) -> Value {
    json!({
        "duration_s": t.duration,
        "engine_dt_s": t.engine_dt,
        "max_position_error_m": t.max_position_error_m,
        "max_angle_error_rad": t.max_angle_error_rad,
        "distance_travelled_m": t.distance_travelled_m,
    })
}

pub(crate) fn validate_dynamics(a: &ValidateArgs) -> Result<Option<Value>, Failure> {
    let robot = match load_engine_robot(
        a.robot.robot.as_deref(),
        a.data.as_deref(),
        &a.robot.packages.path(),
    )? {
        EngineRobot::Paper(robot) => *robot,
        EngineRobot::Aerial {
            robot,
            closed_form_refused,
        } => return validate_any(a, &robot, &closed_form_refused),
    };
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
        "trajectory": trajectory_json(&r.trajectory),
        "passed": r.passed(),
    });
    if a.json {
        crate::print_stdout(&serde_json::to_string(&v).map_err(anyhow::Error::from)?);
    } else {
        crate::print_stdout(&format!(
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
        ));
    }
    if r.passed() {
        Ok(None)
    } else {
        Err(Failure::Tolerance(
            "validate-dynamics: a tolerance failed".into(),
        ))
    }
}

/// `uam validate-dynamics` on a robot that is not the paper's: the generic multibody model
/// against the engine's world of any robot (mass matrix and accelerations), and a 1 s open-loop
/// flight of that world against the generic analytic plant.
fn validate_any(
    a: &ValidateArgs,
    robot: &uam_model::aerial_robot::AerialRobot,
    closed_form_refused: &str,
) -> Result<Option<Value>, Failure> {
    let r = validate_robot(robot, a.samples as usize, a.seed, &PhysicsConfig::default())
        .map_err(anyhow::Error::from)?;
    let mut trajectory = trajectory_json(&r.trajectory);
    trajectory["joint_limit_reached"] = r.flight_limit.as_ref().map_or(Value::Null, |l| {
        json!({
            "coordinate": l.coordinate,
            "time_s": l.time,
        })
    });
    let v = json!({
        "robot": r.robot,
        "coordinates": r.coordinates,
        "method": "multibody",
        "closed_form_refused": closed_form_refused,
        "engine_dofs": r.engine_dofs,
        "samples": r.samples,
        "mass_matrix_max_rel_error": r.mass_matrix_max_rel_error,
        "mass_matrix_tolerance": MASS_MATRIX_TOLERANCE,
        "acceleration_max_rel_error": r.acceleration_max_rel_error,
        "acceleration_max_abs_error": r.acceleration_max_abs_error,
        "acceleration_tolerance": ACCELERATION_TOLERANCE,
        "trajectory": trajectory,
        "passed": r.passed(),
    });
    if a.json {
        crate::print_stdout(&serde_json::to_string(&v).map_err(anyhow::Error::from)?);
    } else {
        crate::print_stdout(&format!(
            "robot `{}` ({} coordinates, {} engine DoFs; the generic multibody model)\nmass matrix: max relative error {:.3e} (tolerance {:.0e})\naccelerations: max relative error {:.3e} (tolerance {:.0e}), max absolute {:.3e}\n1 s open loop against the generic analytic plant: {:.3e} m and {:.3e} rad apart after {:.3} m of flight (engine dt {} s){}\n{}",
            r.robot,
            r.coordinates.len(),
            r.engine_dofs,
            r.mass_matrix_max_rel_error,
            MASS_MATRIX_TOLERANCE,
            r.acceleration_max_rel_error,
            ACCELERATION_TOLERANCE,
            r.acceleration_max_abs_error,
            r.trajectory.max_position_error_m,
            r.trajectory.max_angle_error_rad,
            r.trajectory.distance_travelled_m,
            r.trajectory.engine_dt,
            match &r.flight_limit {
                Some(l) => format!(
                    "; the plant took `{}` past its limit at {:.3} s, where the engine stops it: \
                     from there the figures measure the limit, not the model",
                    l.coordinate, l.time
                ),
                None => String::new(),
            },
            if r.passed() { "PASS" } else { "FAIL" }
        ));
    }
    if r.passed() {
        Ok(None)
    } else {
        Err(Failure::Tolerance(
            "validate-dynamics: a tolerance failed".into(),
        ))
    }
}

/// The run of a robot that is not the paper's closed-form robot (`uam_run::any_run`), where
/// `--robot` (with `--data`) names one, or where the scene is a scene of any robot
/// (`[[body_waypoints]]` or `[tool]`; the paper's robot then flies it by the generic model too); `None`
/// for the paper's run.
fn any_robot(a: &RunArgs) -> anyhow::Result<Option<AnyPrepared>> {
    let s = &a.scene;
    let robot = s.picks.robot.as_deref();
    let text = uam_run::scene::Scene::read_text(&s.scene)?;
    let any_scene = is_any_robot_scene(&text);
    if robot.is_none() && !any_scene {
        return Ok(None);
    }
    let packages = s.picks.packages.path();
    if let (Some(urdf), false, None) = (robot, any_scene, &a.data) {
        if uam_model::RobotModel::load_with(urdf, &packages).is_ok() {
            return Ok(None);
        }
        // The paper's chain with robot data its model refuses (or a fault of the files): the
        // paper's run reports it in its own words.
        let paper_chain = uam_model::input::read_text(urdf).is_ok_and(|t| {
            uam_model::RobotModel::from_strs(&t, uam_model::robot::BUNDLED_DATA).is_ok()
        });
        if paper_chain {
            return Ok(None);
        }
    }
    let (robot, robot_path, data_path) = match load_engine_robot(
        robot,
        a.data.as_deref(),
        &packages,
    )? {
        EngineRobot::Aerial { robot, .. } => {
            let urdf = s.picks.robot.clone().expect("an aerial robot is a --robot");
            let data = a
                .data
                .clone()
                .unwrap_or_else(|| urdf.with_extension("toml"));
            (*robot, urdf, data)
        }
        EngineRobot::Paper(_) if !any_scene => return Ok(None),
        EngineRobot::Paper(_) => {
            let urdf =
                robot.map_or_else(|| PathBuf::from(uam_run::DEFAULT_ROBOT), Path::to_path_buf);
            if !urdf.exists() {
                anyhow::bail!(
                    "{}: a scene of any robot needs the robot's files: name them with --robot URDF",
                    s.scene.display()
                );
            }
            let robot = uam_model::aerial_robot::AerialRobot::load_with(&urdf, None, &packages)
                .with_context(|| format!("--robot {}", urdf.display()))?;
            let data = urdf.with_extension("toml");
            (robot, urdf, data)
        }
    };
    let p = prepare_any(
        &s.scene,
        robot,
        &robot_path,
        &data_path,
        &AnyOverrides {
            seed: s.picks.seed,
            duration: s.picks.duration,
            engine: None,
            controller: a.controller.map(|c| c.0.name().to_owned()),
            gains: s.gains.clone(),
        },
    )?;
    let also: Vec<(&str, &Path)> = a.rerun.iter().map(|f| ("--rerun", f.as_path())).collect();
    p.check_outputs(&s.out, &also)?;
    Ok(Some(p))
}

/// A live Rerun recording if asked for, progress and a stop on a signal, for a run of any
/// robot.
struct AnyExtras<'a> {
    target: Option<Target>,
    p: &'a AnyPrepared,
    recorder: Option<AnyRecording>,
    progress: Progress,
    record_error: Option<String>,
}

impl FolderObserver for AnyExtras<'_> {
    fn begin(&mut self, dir: &Path) -> anyhow::Result<()> {
        self.recorder = self
            .target
            .take()
            .map(|target| AnyRecording::create(target, self.p, dir))
            .transpose()?;
        Ok(())
    }

    fn aerial_frame(
        &mut self,
        step: u64,
        frame: &uam_model::record::AerialFrame<'_>,
        tool: Option<&[nalgebra::Vector3<f64>; 2]>,
    ) {
        if let Some(r) = &mut self.recorder
            && let Err(e) = r.frame(step, frame, tool)
        {
            self.record_error.get_or_insert(e);
            self.recorder = None;
        }
    }

    fn progress(&mut self, time: f64, duration: f64) {
        self.progress.update(time, duration);
    }

    fn poll(&mut self) -> Option<StopRequest> {
        signals::received().map(|s| StopRequest::Interrupt(format!("interrupted by {s}")))
    }

    fn run_ended(&mut self) {
        self.progress.end();
    }

    fn finish(&mut self) -> Option<String> {
        if let Some(rec) = self.recorder.take()
            && let Err(e) = rec.finish()
        {
            self.record_error.get_or_insert(e);
        }
        self.record_error.take()
    }
}

/// `uam run` of a robot that is not the paper's (see [`any_robot`]).
fn run_any(a: &RunArgs, p: &AnyPrepared, record: Option<Target>) -> Result<Value, Failure> {
    let s = &a.scene;
    let label = crate::printable(&p.scene.name);
    let dt = p.scene.control_dt();
    let mut extras = AnyExtras {
        target: record,
        p,
        recorder: None,
        record_error: None,
        progress: Progress::new(
            &label,
            uam_run::simulate::RunSize {
                control_periods: p.scene.duration / dt,
                physics_steps: p.scene.duration / p.scene.physics.dt,
                log_rows: p.scene.duration / dt / p.scene.log_every() as f64,
            },
        ),
    };
    let f = run_any_into(p, &s.out, &command_line(), &mut extras).map_err(|e| match e {
        FolderError::Usage(e) => Failure::Usage(e),
        FolderError::Output(m) => Failure::Output(m),
    })?;
    ended(&p.scene.name, &f.summary.stop, &s.out)?;
    let m = &f.summary;
    Ok(json!({
        "scene": m.scene, "robot": m.robot, "controller": m.controller, "engine": m.engine,
        "complete": m.complete, "stop": m.stop, "real_time_factor": m.real_time_factor,
        "errors": m.errors, "tool": m.tool,
        "thrust_saturated_periods": m.thrust_saturated_periods,
    }))
}
