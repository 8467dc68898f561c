//! A scene turned into a run: robot, trajectory, plant, controller, sensors and wind built from
//! the scene file into an [`Episode`], then the staged loop of `uam_sim::runner`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, anyhow};
use uam_control::{ControllerConfig, ControllerKind, DobController};
use uam_estimate::{InitialState, new_estimator};
use uam_model::math::rotation_zyx;
use uam_model::onboard::OnboardSensors;
use uam_model::record::SceneLayout;
use uam_model::robot::PackagePath;
use uam_model::sensors::Sensors;
use uam_model::wind::Wind;
use uam_model::{RobotModel, Vector8};
use uam_sim::environment::{layout, payload_target};
use uam_sim::episode::{Episode, EpisodeParts};
use uam_sim::robot_world::FingerMode;
use uam_sim::run_types::{ForceSetup, RunConfig, RunObserver, RunOutput};
use uam_sim::runner::run;
use uam_sim::sensing::{Onboard, Sensing};
use uam_sim::{ActuatedPlant, ActuatorModel, AnalyticEngine, Plant, RapierPlant, RapierSetup};

use crate::randomization::Randomization;
use crate::scene::{EngineKind, FieldError, Scene, SceneError, SensingKind};

/// Command-line overrides of a scene.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// Controller type.
    pub controller: Option<ControllerKind>,
    /// Seed.
    pub seed: Option<u64>,
    /// Duration (s).
    pub duration: Option<f64>,
    /// Engine.
    pub engine: Option<EngineKind>,
    /// `--package-path`: folders where the robot's `package://NAME/...` meshes are searched
    /// first, before `ROS_PACKAGE_PATH`, the robot data file's `package_paths` and the URDF's
    /// folder ([`uam_model::robot::resolve_mesh`]), for the robot that `--robot` or the
    /// scene's `robot` names (the default robot has no meshes).
    pub package_paths: Vec<PathBuf>,
}

/// Where the robot of a run comes from.
#[derive(Debug, Clone, Copy)]
pub enum RobotChoice<'a> {
    /// This URDF (its robot data file beside it), whatever the scene says.
    File(&'a Path),
    /// The scene's `robot`, else [`default_robot`] (the CLI's rule).
    Scene,
    /// The scene's `robot`, else this robot (a URDF and robot data file read already, with the
    /// label the summary gives it): the Python package's bundled robot.
    SceneOr {
        /// The URDF's text.
        urdf: &'a str,
        /// The robot data file's text.
        data: &'a str,
        /// What the summary calls it.
        label: &'a str,
    },
}

/// A scene ready to run.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The scene after overrides.
    pub scene: Scene,
    /// The scene file as given.
    pub scene_path: PathBuf,
    /// The starting coordinates ([`Scene::start`]: `initial.q`, else the reference at t = 0),
    /// checked against the robot.
    pub q0: Vector8,
    /// `sha256:<hex>` of the scene file's bytes (a replay checks it).
    pub scene_hash: String,
    /// The robot, shared by everything a run builds.
    pub robot: Arc<RobotModel>,
    /// Path of the robot's URDF.
    pub robot_path: PathBuf,
    /// The controller settings (kind after override).
    pub controller: ControllerConfig,
    /// The static layout for records.
    pub layout: SceneLayout,
}

impl Prepared {
    /// This run with `seed` for its random processes, as [`Overrides::seed`] gives it (nothing
    /// else that a preparation computes depends on the seed): how a sweep, a tuning and the
    /// Python package run one prepared scene over many seeds.
    pub fn with_seed(&self, seed: u64) -> Prepared {
        let mut p = self.clone();
        p.scene.seed = seed;
        p
    }
}

/// The robot of a run that names none: [`crate::DEFAULT_ROBOT`] when the working directory has
/// it (the repository's root, whose `robot/` may be edited), else the robot compiled in
/// ([`RobotModel::bundled`], called [`uam_model::BUNDLED_LABEL`]), so that an installed `uam`
/// runs anywhere. With the path (or label) the summary names.
pub fn default_robot() -> anyhow::Result<(RobotModel, PathBuf)> {
    let path = PathBuf::from(crate::DEFAULT_ROBOT);
    if path.exists() {
        let r = RobotModel::load(&path).with_context(|| format!("robot {}", path.display()))?;
        return Ok((r, path));
    }
    let r = RobotModel::bundled().with_context(|| format!("robot {}", uam_model::BUNDLED_LABEL))?;
    Ok((r, PathBuf::from(uam_model::BUNDLED_LABEL)))
}

/// Loads the scene and its robot, checks the scene against the robot
/// ([`Scene::check_against_robot`], errors naming the scene's file, line and field) and applies
/// the overrides. `robot_arg` overrides the scene's robot.
pub fn prepare(
    scene_path: &Path,
    robot_arg: Option<&Path>,
    o: &Overrides,
) -> anyhow::Result<Prepared> {
    prepare_with(
        scene_path,
        robot_arg.map_or(RobotChoice::Scene, RobotChoice::File),
        o,
    )
}

/// [`prepare`] with the robot chosen by `robot`.
pub fn prepare_with(
    scene_path: &Path,
    robot: RobotChoice<'_>,
    o: &Overrides,
) -> anyhow::Result<Prepared> {
    let text = Scene::read_text(scene_path)?;
    prepare_text(&text, scene_path, robot, o)
}

/// [`prepare_with`] of a scene's text held in memory, as if read from `scene_path` (which
/// names it in messages and from which a relative `robot` is found): every check of a run
/// before anything is written, such as a sweep's variant before its folder exists.
pub fn prepare_text(
    text: &str,
    scene_path: &Path,
    robot: RobotChoice<'_>,
    o: &Overrides,
) -> anyhow::Result<Prepared> {
    let mut scene = Scene::parse(text, scene_path)?;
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
        // The sensors' latencies and the contact task's times must fit the run as it will
        // be.
        scene
            .validate_sensing()
            .and_then(|()| scene.validate_force())
            .map_err(|e| e.at(text, scene_path))?;
    }
    if let Some(e) = o.engine {
        scene.engine = e;
    }
    let scene_robot = scene
        .robot
        .as_ref()
        .map(|p| scene_path.parent().unwrap_or(Path::new(".")).join(p));
    let packages = PackagePath::from_env(&o.package_paths);
    let load = |path: PathBuf| -> anyhow::Result<(RobotModel, PathBuf)> {
        let r = RobotModel::load_with(&path, &packages)
            .with_context(|| format!("robot {}", path.display()))?;
        Ok((r, path))
    };
    let (robot, robot_path) = match (robot, scene_robot) {
        (RobotChoice::File(p), _) => load(p.to_path_buf())?,
        (_, Some(p)) => load(p)?,
        (RobotChoice::Scene, None) => default_robot()?,
        (RobotChoice::SceneOr { urdf, data, label }, None) => (
            RobotModel::from_strs(urdf, data).with_context(|| format!("robot {label}"))?,
            PathBuf::from(label),
        ),
    };
    if scene.engine == EngineKind::Rapier {
        // A collision mesh without a hull with volume, refused before the run's folder opens.
        uam_sim::robot_world::check_collision_meshes(&robot)
            .with_context(|| format!("robot {}", robot_path.display()))?;
    }
    let at = |e: FieldError| e.at(text, scene_path);
    let q0 = scene.start(&robot).map_err(at)?;
    scene.check_against_robot(&robot, &q0).map_err(at)?;
    let mut controller = scene.controller.clone();
    if let Some(k) = o.controller {
        controller.kind = k;
    }
    let layout = layout(&scene.stands, scene.payload.as_ref());
    let p = Prepared {
        q0,
        scene_path: scene_path.to_path_buf(),
        scene_hash: scene_hash(text.as_bytes()),
        scene,
        robot: Arc::new(robot),
        robot_path,
        controller,
        layout,
    };
    // The [randomize] table's ends against the robot, as the scene's own values were.
    Randomization::of_scene(&p.scene)
        .and_then(|r| r.check_against_robot(&p).map_err(|e| e.field_error()))
        .map_err(at)?;
    p.size()
        .check(&p.scene, scene_path, text, o.duration.is_some())?;
    Ok(p)
}

/// `sha256:` and the hex SHA-256 of a scene file's bytes.
pub fn scene_hash(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    let d = Sha256::digest(bytes);
    let mut s = String::with_capacity(7 + 64);
    s.push_str("sha256:");
    for b in d {
        use std::fmt::Write as _;
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// The most physics steps a run may take (about a day of wall time at today's speed).
pub const MAX_PHYSICS_STEPS: f64 = 1e9;

/// The finest physics step accepted (s).
pub const MIN_PHYSICS_DT: f64 = 1e-6;

/// How big a run is, estimated before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSize {
    /// Control periods.
    pub control_periods: f64,
    /// Physics steps (Rapier steps, or one RK4 step per period on the analytic engine).
    pub physics_steps: f64,
    /// Rows of `timeseries.csv`.
    pub log_rows: f64,
}

/// Bytes of one `timeseries.csv` row, roughly (56 numbers of up to 20 characters).
pub const CSV_ROW_BYTES: f64 = 900.0;

impl RunSize {
    /// Refuses what cannot be meant: a run shorter than one control period, a physics step
    /// below [`MIN_PHYSICS_DT`], more than [`MAX_PHYSICS_STEPS`]. `text` is the scene file's
    /// text (for the line of the key at fault); `cli_duration` whether `--duration` set the
    /// duration (then the error names the option instead of the key).
    pub fn check(
        &self,
        scene: &Scene,
        path: &Path,
        text: &str,
        cli_duration: bool,
    ) -> anyhow::Result<()> {
        let at = |field: &str, message: String| -> anyhow::Error {
            if cli_duration && field == "duration" {
                anyhow!("--duration {:e}: {message}", scene.duration)
            } else {
                SceneError::at_field(text, path, field, &message).into()
            }
        };
        if scene.engine == EngineKind::Rapier && scene.physics.dt < MIN_PHYSICS_DT {
            return Err(at(
                "physics.dt",
                format!(
                    "{:e} s is below the finest step accepted, {MIN_PHYSICS_DT:e} s",
                    scene.physics.dt
                ),
            ));
        }
        if self.control_periods < 1.0 {
            return Err(at(
                "duration",
                format!(
                    "{:e} s is shorter than one control period ({} s)",
                    scene.duration,
                    scene.control_dt()
                ),
            ));
        }
        if self.physics_steps.is_nan() || self.physics_steps > MAX_PHYSICS_STEPS {
            return Err(at(
                "duration",
                format!(
                    "the run would take {:.2e} physics steps ({:e} s at a {:e} s step), more than {MAX_PHYSICS_STEPS:.0e}: shorten the duration or coarsen physics.dt / control_rate",
                    self.physics_steps,
                    scene.duration,
                    self.physics_steps_dt(scene)
                ),
            ));
        }
        Ok(())
    }

    fn physics_steps_dt(&self, scene: &Scene) -> f64 {
        match scene.engine {
            EngineKind::Rapier => scene.physics.dt,
            EngineKind::Analytic => scene.control_dt(),
        }
    }

    /// A one-line description (for progress lines).
    pub fn describe(&self) -> String {
        let bytes = self.log_rows * CSV_ROW_BYTES;
        let (v, unit) = if bytes >= 1e9 {
            (bytes / 1e9, "GB")
        } else {
            (bytes / 1e6, "MB")
        };
        format!(
            "{:.3e} physics steps, {:.3e} log rows (~{v:.1} {unit} of CSV)",
            self.physics_steps, self.log_rows
        )
    }
}

impl Prepared {
    /// The files the run reads, as `(what, path)`: the scene and the robot's URDF and data
    /// file (for [`crate::output::check_distinct`]).
    pub fn input_files(&self) -> Vec<(&'static str, PathBuf)> {
        vec![
            ("the scene", self.scene_path.clone()),
            ("the robot's URDF", self.robot_path.clone()),
            (
                "the robot's data file",
                self.robot_path.with_extension("toml"),
            ),
        ]
    }

    /// The run's size, estimated from the scene after overrides.
    pub fn size(&self) -> RunSize {
        let s = &self.scene;
        let control_periods = (s.duration / s.control_dt()).round();
        let per_period = match s.engine {
            EngineKind::Rapier => (s.control_dt() / s.physics.dt).round().max(1.0),
            EngineKind::Analytic => 1.0,
        };
        RunSize {
            control_periods,
            physics_steps: control_periods * per_period,
            log_rows: (control_periods / s.log_every() as f64).ceil(),
        }
    }
}

/// Builds the run of `p`: the episode (the engine, the reference, sensors, wind and the
/// loop's settings, with `p`'s robot) and the scene's controller apart, for [`simulate`] and
/// for a caller that drives the episode itself (the Python step API, a Python controller).
/// A scene with a `[randomize]` table has its draws for its seed applied first
/// ([`Randomization::apply`]); without one this is `build_with(p, &p.robot, |e| e)`. Errors
/// are bad input.
pub fn build(p: &Prepared) -> anyhow::Result<(Episode<'static>, DobController)> {
    let r = Randomization::of_scene(&p.scene).map_err(|e| anyhow!("{e}"))?;
    if r.is_empty() {
        return build_with(p, &p.robot, |engine| engine);
    }
    r.apply(p.clone(), &r.draw(p.scene.seed)).build()
}

/// [`build`] with another robot for the plant (the engine, the actuator dynamics, the wind's
/// areas and the episode's ground truth) than the one the controller and the reference are
/// made for (`p.robot`), and `wrap_engine` around the engine, inside the actuator dynamics:
/// what domain randomization changes ([`Randomization`]). `build(p)` is
/// `build_with(p, &p.robot, |e| e)`.
pub fn build_with(
    p: &Prepared,
    plant_robot: &Arc<RobotModel>,
    wrap_engine: impl FnOnce(Box<dyn Plant>) -> Box<dyn Plant>,
) -> anyhow::Result<(Episode<'static>, DobController)> {
    let s = &p.scene;
    let nominal = &p.robot;
    let trajectory = s.trajectory(nominal).map_err(|e| anyhow!("{e}"))?;
    let robot = plant_robot;
    let q0 = p.q0;
    let initial = s.initial.gripper;
    let engine: Box<dyn Plant> = match s.engine {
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
    let engine = wrap_engine(engine);
    // Actuator dynamics wrap either engine; `ideal` leaves the engine as it is.
    let plant: Box<dyn Plant> = if s.actuators.is_dynamic() {
        let delay = usize::try_from(s.command_delay)
            .map_err(|_| anyhow!("command_delay: {} must be >= 0", s.command_delay))?;
        let mut model = ActuatorModel::of_robot(robot, delay)?;
        if let Some(tau) = s.motor_time_constant {
            model.motors.time_constant_up = tau;
            model.motors.time_constant_down = tau;
        }
        Box::new(ActuatedPlant::new(robot, engine, model))
    } else {
        engine
    };
    let mut controller = DobController::new(nominal, &p.controller, s.control_dt())
        .map_err(|e| anyhow!("controller: {e}"))?;
    // A contact task needs contacts: checked again here for an `--engine` override.
    s.validate_force_engine()
        .map_err(|e| anyhow!("{}: {}", e.field, e.message))?;
    if let Some(task) = s.force {
        controller = controller.with_force(uam_control::force_control::Admittance::new(
            p.controller.force,
            task,
            s.control_dt(),
        ));
    }
    let sensing: Sensing = match s.sensing {
        SensingKind::Paper => Sensors::new(s.noise, robot.gravity, s.seed)
            .map_err(|e| anyhow!("noise: {e}"))?
            .into(),
        SensingKind::Onboard => onboard_sensing(s, &q0, robot.gravity)?,
    };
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
            .map(|g| (g.time, g.action))
            .collect(),
        actuator_events: s.actuator_loss.iter().map(|a| (a.time, a.scale)).collect(),
        limits: s.limits,
        payload_target: s.payload.as_ref().map(|pl| payload_target(pl, &s.stands)),
        disturbance: s.outputs.disturbance.then(|| *controller.nominal_inertia()),
        force: s.force.map(|task| ForceSetup {
            task,
            sensor: s.force_sensor.unwrap_or_default(),
            seed: s.seed,
        }),
    };
    let episode = Episode::new(
        EpisodeParts {
            robot: plant_robot.clone(),
            plant,
            reference: Box::new(trajectory),
            sensing,
            wind,
        },
        &config,
    );
    Ok((episode, controller))
}

/// The estimator's starting point: the scene's initial condition, `q0` (`initial.q`, else the
/// IK of the first waypoint), at rest (every engine starts the robot at rest), at t = 0. Its
/// errors are zero; the estimator's `initial_std` says how uncertain it is told to be.
pub fn estimator_start(q0: &Vector8) -> InitialState {
    let r = rotation_zyx(q0[3], q0[4], q0[5]);
    InitialState {
        time: 0.0,
        position: nalgebra::Vector3::new(q0[0], q0[1], q0[2]),
        velocity: nalgebra::Vector3::zeros(),
        attitude: nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(r),
        ),
        joint_positions: nalgebra::Vector2::new(q0[6], q0[7]),
    }
}

/// Onboard sensing for scene `s` (`sensing = "onboard"`): its sensors seeded from the
/// scene's seed and the onboard estimator ([`Scene::estimator_config`]) started at
/// [`estimator_start`], after the ground pre-roll where `[estimator] pre_roll` sets one
/// ([`Onboard::pre_roll`]).
fn onboard_sensing(s: &Scene, q0: &Vector8, gravity: f64) -> anyhow::Result<Sensing> {
    let sensors = OnboardSensors::new(&s.sensors_config(), gravity, s.control_dt(), s.seed)
        .map_err(|e| anyhow!("{}", FieldError::from(e)))?;
    let config = s.estimator_config();
    // The ground pre-roll, on the control grid: the estimator starts that many periods
    // before t = 0.
    let dt = s.control_dt();
    let steps = (config.pre_roll / dt).round() as usize;
    let mut start = estimator_start(q0);
    start.time = -(steps as f64) * dt;
    let estimator = new_estimator(&config, &start, &s.sensors_config(), dt, gravity)
        .map_err(|e| anyhow!("{}", FieldError::from(e)))?;
    let mut onboard = Onboard::new(sensors, estimator);
    onboard.pre_roll(q0, steps, dt);
    Ok(Sensing::Onboard(Box::new(onboard)))
}

/// Runs a prepared scene with its controller. Errors are bad input (exit 2); a divergence is
/// reported inside the output.
pub fn simulate(p: &Prepared, observer: &mut dyn RunObserver) -> anyhow::Result<RunOutput> {
    let (episode, mut controller) = build(p)?;
    Ok(run(episode, &mut controller, observer))
}
