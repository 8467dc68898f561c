//! # uam-record: Rerun recordings of a uam run
//!
//! Writes a run to a Rerun `.rrd` file or streams it to a running viewer. It reads only the
//! plain records of [`uam_model::record`] ([`Frame`](uam_model::record::Frame),
//! [`SceneLayout`](uam_model::record::SceneLayout), [`Event`](uam_model::record::Event)) and
//! the robot ([`uam_model::RobotModel`]); link poses follow from each frame's `q` and gripper
//! opening through [`uam_model::kinematics::link_poses`]. It knows nothing of any physics
//! engine, and no Rerun type appears in its API.
//!
//! ```no_run
//! use uam_record::{RecordOptions, RecordSink, Recorder};
//! # fn run(robot: &uam_model::RobotModel, layout: &uam_model::record::SceneLayout,
//! #        frames: &[uam_model::record::Frame]) -> Result<(), uam_record::RecordError> {
//! let sink = RecordSink::File("run.rrd".into());
//! let mut rec = Recorder::create(sink, robot, layout, RecordOptions::default())?;
//! for (step, frame) in frames.iter().enumerate() {
//!     rec.log_frame(step as u64, frame)?;
//! }
//! let stats = rec.finish()?;
//! println!("{} bytes", stats.file_bytes.unwrap_or(0));
//! # Ok(()) }
//! ```
//!
//! ## Timelines
//!
//! Every temporal entity is on `sim_time` (a duration, s, the simulation time of the frame) and
//! `step` (a sequence: the index given to [`Recorder::log_frame`]). Wall-clock `log_time` is
//! not recorded. Events carry the `step` of the latest frame logged before them.
//!
//! ## Entities
//!
//! World frame right-handed, z up, SI units. "tick" is the rate of [`RecordOptions`] named.
//!
//! | Entity path | Archetype | Logged | Content |
//! |---|---|---|---|
//! | `world` | ViewCoordinates | static | right-handed, z up |
//! | `world/axes` | Arrows3D | static | world x (red), y (green), z (blue), 0.5 m |
//! | `world/ground` | Boxes3D | static | 20 m square, 1 cm thick, top face at the ground height |
//! | `world/stands/<name>` | Boxes3D | static | each stand, posed, in its colour |
//! | `world/robot/<link>` | Transform3D | `transform_rate_hz` | world pose of every URDF link |
//! | `world/robot/<link>/visual_<k>` | Transform3D + Boxes3D / Cylinders3D / Capsules3D / Ellipsoids3D / Asset3D | static | the link's k-th URDF visual, posed in the link frame |
//! | `world/robot/end_effector` | TransformAxes3D | static | tool frame axes, 5 cm (its pose is a link transform) |
//! | `world/robot/thrust` | Arrows3D | `transform_rate_hz` | rotor thrusts `u[0..4]` from the hubs along body z, `thrust_scale_m_per_n` |
//! | `world/wind` | Arrows3D | `transform_rate_hz` | wind force at the body origin, `wind_scale_m_per_n` |
//! | `world/payload` | Transform3D (tick) + Boxes3D (static) | `transform_rate_hz` | payload pose and shape (scenes with a payload) |
//! | `world/ee_path/actual` | LineStrips3D | `path_rate_hz` | end-effector path so far (points 1 mm apart at least) |
//! | `world/ee_path/desired` | LineStrips3D | `path_rate_hz` | end-effector reference path so far |
//! | `plots/q/<name>` | Scalars | `scalar_rate_hz` | `q`: x, y, z (m), psi, theta, phi, theta1, theta2 (rad) |
//! | `plots/q_des/<name>` | Scalars | `scalar_rate_hz` | `q_des`, same names |
//! | `plots/task_error/<name>` | Scalars | `scalar_rate_hz` | x_e, y_e, z_e (m), psi_e, theta_e, phi_e (rad): end effector minus reference, angles wrapped to (-pi, pi] |
//! | `plots/u/<name>` | Scalars | `scalar_rate_hz` | inputs F1..F4 (N), tau1, tau2 (N m) |
//! | `plots/u_limit/<name>` | Scalars | 1 Hz and the last frame | F_max, F_min (N), tau1_max, tau1_min, tau2_max, tau2_min (N m): rotor thrust range and joint effort limits |
//! | `plots/disturbance/<name>` | Scalars | `scalar_rate_hz` | estimated disturbance per coordinate of `q` (N, N m) |
//! | `plots/contact_force` | Scalars | `scalar_rate_hz` | finger-payload normal force (N) |
//! | `plots/saturated` | Scalars | `scalar_rate_hz` | 1 when an actuator limit was active, else 0 |
//! | `world/estimate/pose` | Transform3D (tick) + TransformAxes3D (static, 15 cm) | `transform_rate_hz` | the onboard estimator's body pose (`estimate` only; the true one is `world/robot/base_link`) |
//! | `world/estimate/path` | LineStrips3D | `path_rate_hz` | estimated body position's path so far (`estimate` only) |
//! | `world/estimate/true_path` | LineStrips3D | `path_rate_hz` | true body position's path so far (`estimate` only) |
//! | `plots/estimate/<state>/error` | Scalars | `scalar_rate_hz` | truth minus estimate for x, y, z (m), vx, vy, vz (m/s), att_x, att_y, att_z (rad, `Log(R_est^T R_true)` about the body axes), gyro_bias_x..z (rad/s), accel_bias_x..z (m/s^2) (`estimate` only) |
//! | `plots/estimate/<state>/plus_3sigma`, `.../minus_3sigma` | Scalars | `scalar_rate_hz` | the error's bounds, plus and minus three standard deviations (`estimate` only) |
//! | `plots/estimate/valid` | Scalars | `scalar_rate_hz` | 1 once the estimator considers itself aligned, else 0 (`estimate` only) |
//! | `plots/estimate/readings/<column>` | Scalars | `scalar_rate_hz` | the configured onboard sensors' raw readings, one series per CSV column of each sensor's registration (`meas_imu_gyro_x`, `meas_pose_x`, `meas_gnss_vx`, `meas_mag_x`, `meas_baro_height`, ...; docs/outputs.md), the latest sample so far (`estimate` only) |
//! | `plots/rotor_speeds/<name>` | Scalars | `scalar_rate_hz` | omega1_cmd..omega4_cmd, omega1..omega4 (rad/s): commanded and actual rotor speeds, from the first frame that has them (`rotor_speeds` only) |
//! | `plots/disturbance_true/<name of q>` | Scalars | `scalar_rate_hz` | the true lumped disturbance per coordinate (N, N m) beside the estimate `plots/disturbance/...`, from the first frame that has it (`disturbance_true` only) |
//! | `plots/force/<name>` | Scalars | `scalar_rate_hz` | a contact task's true and measured normal force, set point and the wrist sensor's reading in the world frame (`wrist_fx..wrist_tz`, N and N m about the tool point), with a `force` tab (`force` only) |
//! | `events` | TextLog | at each event | `kind: detail`; kinds grasp, lift_off, release, placed (INFO), actuator_loss, saturation (WARN), diverged (ERROR) |
//!
//! Every `plots/...` entity also has a static SeriesLines with its legend name and unit. A
//! default viewer layout (3D scene, tabs of plots, the event log; `sim_time` selected) is sent
//! with the recording; a layout the user saved for the application takes precedence. The
//! entities marked `estimate`, `rotor_speeds`, `disturbance_true` or `force` (and their tabs) are
//! recorded only when [`RecordOptions`]'s field of that name is set (the CLI sets them for
//! `sensing = "onboard"`, `actuators = "dynamic"`, `[outputs] disturbance = true` and a
//! `[force]` table); without
//! them a recording holds exactly the rest.
//!
//! A run of any robot (a URDF that is not the paper's closed-form robot) is recorded by
//! [`AnyRecorder`] from `uam_model::record::AerialFrame`s, with entities sized and named by the
//! robot's model (its module docs list them).
//!
//! Rates are in Hz of simulation time and capped by the frames' own rate; the last frame is
//! always logged, so a run of `T` s at rate `r` holds `floor(T r) + 1` samples per stream.
//! Time series are buffered and sent every 1 s of simulation time, so a live viewer's plots
//! lag the 3D view by at most that.

mod any_recorder;
mod connect;
mod entities;
mod error;
mod geometry;
mod layout;
mod options;
mod recorder;
mod scalars;
mod schedule;

pub use any_recorder::AnyRecorder;
pub use entities::{
    DISTURBANCE_TRUE_GROUP, EE_PATH_ACTUAL, EE_PATH_DESIRED, ESTIMATE_GROUP, ESTIMATE_PATH,
    ESTIMATE_POSE, ESTIMATE_TRUE_PATH, EVENTS, GROUND, PAYLOAD, PLOTS, Q_NAMES, ROBOT,
    ROTOR_SPEED_GROUP, ROTOR_SPEED_NAMES, SIM_TIME, STANDS, STEP, TASK_ERROR_NAMES, THRUST,
    U_LIMIT_NAMES, U_NAMES, WIND, WORLD, WORLD_AXES, link_path, plot_path,
};
pub use error::RecordError;
pub use options::RecordOptions;
pub use recorder::{
    APPLICATION_ID, DEFAULT_CONNECT_URL, RecordSink, RecordStats, Recorder, record_run,
};
