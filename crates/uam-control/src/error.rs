//! The control crate's one error type.

/// Errors of configuration, trajectories and controller construction.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A configuration value is invalid.
    #[error("invalid controller setting `{field}`: {detail}")]
    InvalidConfig {
        /// Dotted path of the field (e.g. `observer.bandwidth[3]`).
        field: String,
        /// What is wrong.
        detail: String,
    },
    /// A waypoint has no inverse-kinematics solution within the joint limits, or is malformed.
    #[error("waypoint {index} (t = {time} s) is unreachable: {detail}")]
    UnreachableWaypoint {
        /// Index in the waypoint list.
        index: usize,
        /// Its time (s).
        time: f64,
        /// Why.
        detail: String,
    },
    /// The waypoint list itself is invalid.
    #[error("invalid trajectory: {detail}")]
    InvalidTrajectory {
        /// What is wrong.
        detail: String,
    },
    /// The trajectory passes through a pose the inverse kinematics cannot follow smoothly.
    #[error("trajectory at t = {time} s: {detail}")]
    SingularTrajectory {
        /// Time (s).
        time: f64,
        /// Why.
        detail: String,
    },
    /// A task-space path segment has a bad number (`field` is e.g. `segment[2].max_speed`).
    #[error("invalid path `{field}`: {detail}")]
    InvalidPath {
        /// Dotted path of the field (e.g. `segment[2].radius`).
        field: String,
        /// What is wrong.
        detail: String,
    },
    /// A task-space path jumps where segment `segment` joins the one before it.
    #[error("path segment {segment} does not start where segment {} ends: its {quantity} jumps by {gap:e}", segment - 1)]
    PathDiscontinuity {
        /// Index of the later segment.
        segment: usize,
        /// What jumps, with its unit.
        quantity: String,
        /// Size of the jump (in that unit).
        gap: f64,
    },
    /// A tool path leaves the set the robot can follow (no IK solution within the joint
    /// limits, or the arm's singularity) or does not start where the waypoints end.
    #[error("path segment {segment}, {time:.3} s into the path: {detail}")]
    UnreachablePath {
        /// Time since the path's start (s).
        time: f64,
        /// The segment flown then.
        segment: usize,
        /// Why.
        detail: String,
    },
    /// A check before the run was stopped by its caller (a signal).
    #[error("{what} was stopped: {why}")]
    CheckStopped {
        /// The check.
        what: String,
        /// Why its caller stopped it.
        why: String,
    },
    /// An error of the model.
    #[error(transparent)]
    Model(#[from] uam_model::ModelError),
}
