//! A run of any robot ([`AerialRobot`]: a URDF and its robot data file that are not the paper's
//! closed-form robot) from a scene of any robot ([`AnyScene`]), written into its folder as the
//! paper's runs are ([`crate::run_folder`]): the folder locked, `timeseries.csv` streamed
//! (whole rows, the paper's number format), `summary.json` written atomically whatever the end.
//!
//! The CSV's columns are named by the model: `t`, then for each coordinate (its name from
//! [`uam_model::multibody::Coordinates`]) its value, `<name>_ref` and `<name>_dot`, then
//! `thrust_<i>` per rotor (from 0) and `effort_<coordinate>` per joint coordinate: 1 + 3 nv + n
//! + m columns.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, anyhow};
use serde::{Deserialize, Serialize};
use uam_control::any_robot::{AnyRobotConfig, AnyRobotController};
use uam_model::aerial_robot::AerialRobot;
use uam_sim::aerial_engine::{AerialEngine, AnalyticAerial, RapierAerial};
use uam_sim::aerial_run::{
    AerialFrame, AerialObserver, AerialRunConfig, AerialRunOutput, run_aerial,
};
use uam_sim::run_types::{Stop, StopRequest};

use crate::output;
use crate::run_folder::{FolderError, FolderObserver};
use crate::scene::EngineKind;
use crate::scene::any_robot::{AnyControllerConfig, AnyScene};
use crate::summary::SUMMARY_FILE;
use crate::timeseries::{self, TIMESERIES_FILE};

/// A scene of any robot ready to run.
#[derive(Debug, Clone)]
pub struct AnyPrepared {
    /// The scene after overrides.
    pub scene: AnyScene,
    /// The scene file as given.
    pub scene_path: PathBuf,
    /// The robot.
    pub robot: Arc<AerialRobot>,
    /// Its URDF.
    pub robot_path: PathBuf,
    /// Its robot data file.
    pub data_path: PathBuf,
    /// The start (dim nv): the base at [`AnyScene::start`], level, at rest, the arm at its home.
    pub q0: Vec<f64>,
}

impl AnyPrepared {
    /// The files the run reads (that its outputs must not overwrite).
    pub fn input_files(&self) -> Vec<(&'static str, PathBuf)> {
        vec![
            ("the scene", self.scene_path.clone()),
            ("the robot's URDF", self.robot_path.clone()),
            ("the robot data file", self.data_path.clone()),
        ]
    }

    /// Checks, before the run, that its outputs in `dir` (`timeseries.csv`, `summary.json`)
    /// overwrite none of its inputs ([`Self::input_files`]) and that `dir` can be a run's
    /// folder ([`output::check_run_dir`]).
    pub fn check_outputs(&self, dir: &Path) -> anyhow::Result<()> {
        let outputs: Vec<(String, PathBuf)> = [TIMESERIES_FILE, SUMMARY_FILE]
            .iter()
            .map(|f| (format!("the run's {f}"), dir.join(f)))
            .collect();
        let outputs: Vec<(&str, &PathBuf)> = outputs.iter().map(|(w, f)| (w.as_str(), f)).collect();
        output::check_distinct(&outputs, &self.input_files())?;
        output::check_run_dir(dir)
    }

    /// The controller at the start.
    fn controller(&self) -> anyhow::Result<AnyRobotController> {
        match self.scene.controller {
            AnyControllerConfig::DobPd => AnyRobotController::new(
                &self.robot,
                &self.q0,
                &AnyRobotConfig::default(),
                self.scene.control_dt(),
            )
            .with_context(|| format!("the controller of robot `{}`", self.robot.model.name())),
        }
    }
}

/// Reads the scene at `scene_path` for `robot` (loaded from `robot_path` and `data_path`),
/// applies the overrides (`seed`, `duration` in s, `engine`) and checks everything a run needs
/// before it starts: the scene ([`AnyScene::parse`]), the start state and the controller.
pub fn prepare_any(
    scene_path: &Path,
    robot: AerialRobot,
    robot_path: &Path,
    data_path: &Path,
    seed: Option<u64>,
    duration: Option<f64>,
    engine: Option<EngineKind>,
) -> anyhow::Result<AnyPrepared> {
    let text = crate::scene::Scene::read_text(scene_path)?;
    let mut scene = AnyScene::parse(&text, scene_path, robot.model.name())?;
    if let Some(s) = seed {
        scene.seed = s;
    }
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(anyhow!(
                "--duration {d}: must be a positive number of seconds"
            ));
        }
        scene.duration = d;
    }
    if let Some(e) = engine {
        scene.engine = e;
    }
    let nv = robot.model.nv();
    let (position, yaw) = scene.start();
    let mut q0 = vec![0.0; nv];
    q0[..3].copy_from_slice(&position);
    q0[3] = yaw;
    let mut p = AnyPrepared {
        scene,
        scene_path: scene_path.to_path_buf(),
        robot: Arc::new(robot),
        robot_path: robot_path.to_path_buf(),
        data_path: data_path.to_path_buf(),
        q0,
    };
    // The arm's home is the controller's (built once at the base's start to read it).
    let home = p.controller()?.home().to_vec();
    p.q0[6..].copy_from_slice(&home);
    p.controller()?;
    Ok(p)
}

/// The CSV's columns for `robot` (see the module docs).
pub fn columns(robot: &AerialRobot) -> Vec<String> {
    let names = robot.model.coordinates().names();
    let mut out = vec!["t".to_string()];
    for n in names {
        out.push(n.clone());
        out.push(format!("{n}_ref"));
        out.push(format!("{n}_dot"));
    }
    out.extend((0..robot.rotors.len()).map(|i| format!("thrust_{i}")));
    out.extend(names[6..].iter().map(|n| format!("effort_{n}")));
    out
}

/// One coordinate's tracking error over the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoordinateError {
    /// RMS over every control period (m, rad, or the joint's unit).
    pub rms: f64,
    /// Largest |error|.
    pub max: f64,
}

/// `summary.json` of a run of any robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnySummary {
    /// The scene's name.
    pub scene: String,
    /// The robot's name (its URDF's).
    pub robot: String,
    /// Its URDF.
    pub robot_path: String,
    /// Its robot data file.
    pub data_path: String,
    /// `analytic` or `rapier`.
    pub engine: String,
    /// The controller (`dob-pd`).
    pub controller: String,
    /// The seed of the noise.
    pub seed: u64,
    /// Duration asked for (s).
    pub duration_s: f64,
    /// The model's coordinates, in order.
    pub coordinates: Vec<String>,
    /// Rotors.
    pub rotors: usize,
    /// How the run ended.
    pub stop: Stop,
    /// Whether it reached its duration.
    pub complete: bool,
    /// Control periods run.
    pub periods: u64,
    /// Rows of `timeseries.csv`.
    pub frames_logged: u64,
    /// Per coordinate (by name): its tracking error against the reference (roll and pitch
    /// against level).
    pub errors: BTreeMap<String, CoordinateError>,
    /// Control periods in which the rotors could not give the wrench asked for.
    pub thrust_saturated_periods: u64,
    /// Wall-clock time of the loop (s).
    pub wall_time_s: f64,
    /// Simulated over wall-clock time (null when too short to measure).
    pub real_time_factor: Option<f64>,
    /// The files written.
    pub files: Vec<String>,
}

/// A run of any robot written into its folder.
#[derive(Debug, Clone)]
pub struct AnyFinished {
    /// `summary.json` as written.
    pub summary: AnySummary,
}

/// The CSV streamed; the caller's observer asked for progress and stops.
struct Sink<'a> {
    csv: Option<timeseries::Writer>,
    row: Vec<f64>,
    extra: &'a mut dyn FolderObserver,
    failure: Option<String>,
}

impl AerialObserver for Sink<'_> {
    fn frame(&mut self, f: &AerialFrame<'_>) {
        self.row.clear();
        self.row.push(f.time);
        for i in 0..f.q.len() {
            self.row.extend([f.q[i], f.q_ref[i], f.qd[i]]);
        }
        self.row.extend_from_slice(f.thrusts);
        self.row.extend_from_slice(f.efforts);
        if let Some(csv) = &mut self.csv
            && let Err(e) = csv.write_values(&self.row)
        {
            self.failure.get_or_insert(format!("{e:#}"));
        }
    }

    fn progress(&mut self, time: f64, duration: f64) {
        self.extra.progress(time, duration);
    }

    fn poll(&mut self) -> Option<StopRequest> {
        if let Some(f) = &self.failure {
            return Some(StopRequest::Failure(f.clone()));
        }
        self.extra.poll()
    }
}

/// Runs `p` with its outputs in `dir` (locked under `command_line`): `timeseries.csv`
/// streamed, then `summary.json` whatever the end. `extra` gets the progress and is asked
/// whether to stop (its frames and events are the paper robot's, so it gets none).
pub fn run_any_into(
    p: &AnyPrepared,
    dir: &Path,
    command_line: &str,
    extra: &mut dyn FolderObserver,
) -> Result<AnyFinished, FolderError> {
    let mut controller = p.controller()?;
    let physics = &p.scene.physics;
    let mut engine: Box<dyn AerialEngine> = match p.scene.engine {
        EngineKind::Analytic => Box::new(
            AnalyticAerial::new(Arc::clone(&p.robot), &p.q0, physics)
                .map_err(anyhow::Error::from)?,
        ),
        EngineKind::Rapier => Box::new(
            RapierAerial::new(&p.robot, &p.q0, physics, false).map_err(anyhow::Error::from)?,
        ),
    };
    let _lock = output::lock_folder(dir, command_line)?;
    output::prepare_run_dir(dir)?;
    let csv_path = dir.join(TIMESERIES_FILE);
    extra.begin(dir)?;
    let columns = columns(&p.robot);
    let mut sink = Sink {
        csv: Some(timeseries::Writer::create_columns(&csv_path, &columns)?),
        row: Vec::with_capacity(columns.len()),
        extra,
        failure: None,
    };
    let config = AerialRunConfig {
        duration: p.scene.duration,
        control_dt: p.scene.control_dt(),
        noise: p.scene.noise,
        seed: p.scene.seed,
        waypoints: p.scene.waypoints(),
        limits: p.scene.limits,
        log_every: p.scene.log_every(),
    };
    let nv = p.robot.model.nv();
    let start = Instant::now();
    let out: AerialRunOutput = run_aerial(engine.as_mut(), &mut controller, nv, &config, &mut sink);
    let wall = start.elapsed().as_secs_f64();
    sink.extra.run_ended();
    let mut failed: Vec<String> = sink.failure.take().into_iter().collect();
    if let Some(csv) = sink.csv.take()
        && let Err(e) = csv.finish()
    {
        let why = format!("{e:#}");
        if !failed.contains(&why) {
            failed.push(why);
        }
    }
    if let Some(e) = sink.extra.finish() {
        failed.push(format!("recording failed: {e}"));
    }
    let names = p.robot.model.coordinates().names();
    let sim_time = out.periods as f64 * config.control_dt;
    let summary = AnySummary {
        scene: p.scene.name.clone(),
        robot: p.robot.model.name().to_owned(),
        robot_path: p.robot_path.display().to_string(),
        data_path: p.data_path.display().to_string(),
        engine: p.scene.engine.name().to_owned(),
        controller: "dob-pd".into(),
        seed: p.scene.seed,
        duration_s: p.scene.duration,
        coordinates: names.to_vec(),
        rotors: p.robot.rotors.len(),
        complete: out.stop.is_complete(),
        stop: out.stop.clone(),
        periods: out.periods,
        frames_logged: out.frames_logged,
        errors: names
            .iter()
            .zip(out.rms_error.iter().zip(&out.max_error))
            .map(|(n, (&rms, &max))| (n.clone(), CoordinateError { rms, max }))
            .collect(),
        thrust_saturated_periods: out.saturated_periods,
        wall_time_s: wall,
        real_time_factor: (wall > 1e-6)
            .then(|| sim_time / wall)
            .filter(|r| r.is_finite()),
        files: vec![TIMESERIES_FILE.to_string(), SUMMARY_FILE.to_string()],
    };
    let written = serde_json::to_string_pretty(&summary)
        .map_err(anyhow::Error::from)
        .and_then(|text| output::write_atomic(&dir.join(SUMMARY_FILE), text.as_bytes()));
    if let Err(e) = &written {
        failed.push(format!("{e:#}"));
    }
    crate::run_folder::kept_outputs(&failed, written.is_ok(), dir)?;
    Ok(AnyFinished { summary })
}
