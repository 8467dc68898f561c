//! Entity paths of a uam recording. The table in the crate docs lists them with their
//! archetypes; the constants here are the single place that spells them.

use rerun::{EntityPath, EntityPathPart};

/// Root of the 3D scene; carries the right-handed z-up view coordinates (static).
pub const WORLD: &str = "world";
/// World axes: x red, y green, z blue arrows of 0.5 m at the origin (static).
pub const WORLD_AXES: &str = "world/axes";
/// The ground: a flat box whose top face is the ground plane (static).
pub const GROUND: &str = "world/ground";
/// Parent of one entity per stand, `world/stands/<name>` (static).
pub const STANDS: &str = "world/stands";
/// Parent of one entity per URDF link, `world/robot/<link>`.
pub const ROBOT: &str = "world/robot";
/// Rotor thrust arrows (world frame, from the rotor hubs along body z).
pub const THRUST: &str = "world/robot/thrust";
/// Wind force arrow (world frame, at the body origin).
pub const WIND: &str = "world/wind";
/// The payload box; its transform is its world pose.
pub const PAYLOAD: &str = "world/payload";
/// The end effector's travelled path.
pub const EE_PATH_ACTUAL: &str = "world/ee_path/actual";
/// The end effector's reference path.
pub const EE_PATH_DESIRED: &str = "world/ee_path/desired";
/// The onboard estimator's estimated body pose (Transform3D, axes static): next to the true
/// pose, which is the `world/robot/base_link` transform.
pub const ESTIMATE_POSE: &str = "world/estimate/pose";
/// The estimated body position's travelled path.
pub const ESTIMATE_PATH: &str = "world/estimate/path";
/// The true body position's travelled path (beside [`ESTIMATE_PATH`]).
pub const ESTIMATE_TRUE_PATH: &str = "world/estimate/true_path";
/// Event log (text entries at the events' times).
pub const EVENTS: &str = "events";
/// Root of every time series.
pub const PLOTS: &str = "plots";

/// The group of the estimate's series, `plots/estimate/<state>/{error, plus_3sigma,
/// minus_3sigma}` and `plots/estimate/valid`.
pub const ESTIMATE_GROUP: &str = "estimate";
/// The group of the rotor speed series, `plots/rotor_speeds/<name>`.
pub const ROTOR_SPEED_GROUP: &str = "rotor_speeds";
/// The group of the true disturbance series, `plots/disturbance_true/<name of q>`.
pub const DISTURBANCE_TRUE_GROUP: &str = "disturbance_true";
/// The group of a contact task's force series, `plots/force/<name>`.
pub(crate) const FORCE_GROUP: &str = "force";
/// Names of the rotor speed series: commanded speeds of rotors 1..4, then the actual ones
/// (rad/s; the `timeseries.csv` columns of the same names).
pub const ROTOR_SPEED_NAMES: [&str; 8] = uam_model::record::ROTOR_SPEEDS;

/// Names of the 8 generalized coordinates, in the order of `q`.
pub const Q_NAMES: [&str; 8] = uam_model::record::COORDINATES;
/// Units of the 8 generalized coordinates (and of their estimated disturbances).
pub(crate) const Q_UNITS: [&str; 8] = uam_model::record::COORDINATE_UNITS;
/// Units of the generalized forces conjugate to `q`.
pub(crate) const FORCE_UNITS: [&str; 8] = ["N", "N", "N", "N m", "N m", "N m", "N m", "N m"];
/// Names of the task-space errors (end effector minus reference; angles wrapped).
pub const TASK_ERROR_NAMES: [&str; 6] = uam_model::record::TASK;
/// Units of the task-space errors.
pub(crate) const TASK_ERROR_UNITS: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];
/// Names of the 6 actuator inputs, in the order of `u`.
pub const U_NAMES: [&str; 6] = uam_model::record::INPUTS;
/// Units of the 6 actuator inputs.
pub(crate) const U_UNITS: [&str; 6] = ["N", "N", "N", "N", "N m", "N m"];
/// Names of the input limit series under `plots/u_limit/`.
pub const U_LIMIT_NAMES: [&str; 6] = [
    "F_max", "F_min", "tau1_max", "tau1_min", "tau2_max", "tau2_min",
];
/// Units of the input limit series.
pub(crate) const U_LIMIT_UNITS: [&str; 6] = ["N", "N", "N m", "N m", "N m", "N m"];

/// `plots/<group>/<name>` as a string.
pub fn plot_path(group: &str, name: &str) -> String {
    format!("{PLOTS}/{group}/{name}")
}

/// The entity path of URDF link `link` (`world/robot/<link>`), escaped if the name holds
/// characters that are special in entity paths.
pub fn link_path(link: &str) -> String {
    link_entity(link).to_string()
}

pub(crate) fn link_entity(link: &str) -> EntityPath {
    child(ROBOT, link)
}

/// `parent/<leaf>` with `leaf` escaped as one path part.
pub(crate) fn child(parent: &str, leaf: &str) -> EntityPath {
    EntityPath::from(parent).join(&EntityPath::new(vec![EntityPathPart::new(leaf)]))
}

/// Simulation time (a duration timeline, s).
pub const SIM_TIME: &str = "sim_time";
/// Index of the frame given to [`crate::Recorder::log_frame`] (a sequence timeline).
pub const STEP: &str = "step";
