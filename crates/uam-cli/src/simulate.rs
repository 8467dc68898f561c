//! A scene turned into a run: robot, trajectory, plant, controller, sensors and wind built from
//! the scene file, then the staged loop of `uam_sim::runner`.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use uam_control::trajectory::{JointTrajectory, TaskTrajectory};
use uam_control::{ControllerConfig, ControllerKind, DobController};
use uam_model::interface::ReferenceSource;
use uam_model::record::SceneLayout;
use uam_model::sensors::Sensors;
use uam_model::wind::Wind;
use uam_model::{RobotModel, Vector8};
use uam_sim::environment::{layout, payload_target};
use uam_sim::robot_world::FingerMode;
use uam_sim::runner::{RunConfig, RunObserver, RunOutput, RunParts, run};
use uam_sim::{AnalyticEngine, GripperCommand, Plant, RapierPlant, RapierSetup};

use crate::scene::{EngineKind, GripperAction, Scene, SceneError};

/// Command-line overrides of a scene.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// Controller type.
    pub controller: Option<ControllerKind>,
    /// Seed.
    pub seed: Option<u64>,
    /// Duration (s).
    pub duration: Option<f64>,
}

/// A scene ready to run.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The scene after overrides.
    pub scene: Scene,
    /// The robot.
    pub robot: RobotModel,
    /// Path of the robot's URDF.
    pub robot_path: PathBuf,
    /// The controller settings (kind after override).
    pub controller: ControllerConfig,
    /// The static layout for records.
    pub layout: SceneLayout,
}

fn command(a: GripperAction) -> GripperCommand {
    match a {
        GripperAction::Open => GripperCommand::Open,
        GripperAction::Close => GripperCommand::Close,
    }
}

/// Loads the scene and its robot, checks the scene against the robot
/// ([`Scene::check_against_robot`], errors naming the scene's file, line and field) and applies
/// the overrides. `robot_arg` overrides the scene's robot.
pub fn prepare(
    scene_path: &Path,
    robot_arg: Option<&Path>,
    o: &Overrides,
) -> anyhow::Result<Prepared> {
    let text = Scene::read_text(scene_path)?;
    let mut scene = Scene::parse(&text, scene_path)?;
    if let Some(s) = o.seed {
        scene.seed = s;
    }
    if let Some(d) = o.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(anyhow!(
                "--duration {d}: must be a positive number of seconds"
            ));
        }
        scene.duration = d;
    }
    let robot_path = match (robot_arg, &scene.robot) {
        (Some(p), _) => p.to_path_buf(),
        (None, Some(p)) => scene_path.parent().unwrap_or(Path::new(".")).join(p),
        (None, None) => PathBuf::from(crate::DEFAULT_ROBOT),
    };
    let robot =
        RobotModel::load(&robot_path).with_context(|| format!("robot {}", robot_path.display()))?;
    let at = |(field, message): (String, String)| {
        SceneError::at_field(&text, scene_path, &field, &message)
    };
    let q0 = scene.start(&robot).map_err(at)?;
    scene.check_against_robot(&robot, &q0).map_err(at)?;
    let mut controller = scene.controller.clone();
    if let Some(k) = o.controller {
        controller.kind = k;
    }
    let layout = layout(&scene.stands, scene.payload.as_ref());
    Ok(Prepared {
        scene,
        robot,
        robot_path,
        controller,
        layout,
    })
}

/// Runs a prepared scene. Errors are bad input (exit 2); a divergence is reported inside the
/// output.
pub fn simulate(p: &Prepared, observer: &mut dyn RunObserver) -> anyhow::Result<RunOutput> {
    let s = &p.scene;
    let robot = &p.robot;
    let task = TaskTrajectory::new(s.waypoints.clone()).map_err(|e| anyhow!("waypoints: {e}"))?;
    let mut trajectory =
        JointTrajectory::new(robot, task).map_err(|e| anyhow!("waypoints: {e}"))?;
    let q0 = match s.initial.q {
        Some(q) => Vector8::from_column_slice(&q),
        None => {
            trajectory
                .sample(0.0)
                .map_err(|e| anyhow!("waypoints: {e}"))?
                .reference
                .q
        }
    };
    let initial = command(s.initial.gripper);
    let mut plant: Box<dyn Plant> = match s.engine {
        EngineKind::Rapier => Box::new(RapierPlant::new(RapierSetup {
            robot,
            q0,
            physics: s.physics.clone(),
            stands: &s.stands,
            payload: s.payload.as_ref(),
            gripper: s.gripper.clone(),
            gripper_command: initial,
            fingers: FingerMode::Free,
            gravity: true,
        })?),
        EngineKind::Analytic => Box::new(AnalyticEngine::new(
            robot,
            q0,
            &s.stands,
            s.payload.as_ref(),
            &s.gripper,
            initial,
        )),
    };
    let mut controller = DobController::new(robot, &p.controller, s.control_dt())
        .map_err(|e| anyhow!("controller: {e}"))?;
    let sensors =
        Sensors::new(s.noise, robot.gravity, s.seed).map_err(|e| anyhow!("noise: {e}"))?;
    let wind = match &s.wind {
        Some(w) => {
            Some(Wind::new(w.clone(), robot.wind_areas, s.seed).map_err(|e| anyhow!("{e}"))?)
        }
        None => None,
    };
    let config = RunConfig {
        duration: s.duration,
        control_dt: s.control_dt(),
        log_every: s.log_every(),
        gripper_events: s
            .gripper_events
            .iter()
            .map(|g| (g.time, command(g.action)))
            .collect(),
        actuator_events: s.actuator_loss.iter().map(|a| (a.time, a.scale)).collect(),
        limits: s.limits.to_runner(),
        payload_target: s.payload.as_ref().map(|pl| payload_target(pl, &s.stands)),
    };
    let reference: &mut dyn ReferenceSource = &mut trajectory;
    Ok(run(
        RunParts {
            robot,
            plant: plant.as_mut(),
            controller: &mut controller,
            reference,
            sensors,
            wind,
        },
        &config,
        observer,
    ))
}
