//! The types of a run, in one place: what to run ([`RunConfig`], [`DivergenceLimits`]), how
//! it is watched and stopped ([`RunObserver`], [`StopRequest`]) and what it produced
//! ([`RunOutput`], [`Stop`]). The stepper ([`crate::episode::Episode`]) and the loop
//! ([`crate::runner::run`]) both use them; this module uses neither.

use serde::{Deserialize, Serialize};
use uam_model::record::{Event, Frame};

use crate::environment::PlaceTarget;
use crate::metrics::{PayloadMetrics, RunStats};
use crate::plant::GripperCommand;

/// When a run gives up (the `[limits]` table of a scene file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DivergenceLimits {
    /// Largest |roll| or |pitch| (rad).
    pub max_tilt: f64,
    /// Lowest altitude of the body origin (m).
    pub min_altitude: f64,
    /// Largest distance of the body from its reference (m).
    pub max_position_error: f64,
}

impl DivergenceLimits {
    /// Checks the ranges: `max_tilt` in (0, pi/2) rad, `min_altitude` finite and >= 0,
    /// `max_position_error` finite and > 0.
    pub fn validate(&self) -> Result<(), crate::SimError> {
        let err = |f: &str, detail: String| {
            Err(crate::SimError::InvalidConfig {
                field: format!("limits.{f}"),
                detail,
            })
        };
        if !(self.max_tilt > 0.0 && self.max_tilt < std::f64::consts::FRAC_PI_2) {
            return err(
                "max_tilt",
                format!("{} rad must be in (0, pi/2)", self.max_tilt),
            );
        }
        if !(self.min_altitude.is_finite() && self.min_altitude >= 0.0) {
            return err(
                "min_altitude",
                format!("{} m must be finite and >= 0", self.min_altitude),
            );
        }
        if !(self.max_position_error.is_finite() && self.max_position_error > 0.0) {
            return err(
                "max_position_error",
                format!("{} m must be finite and > 0", self.max_position_error),
            );
        }
        Ok(())
    }
}

impl Default for DivergenceLimits {
    fn default() -> Self {
        Self {
            max_tilt: 1.2,
            min_altitude: 0.05,
            max_position_error: 5.0,
        }
    }
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Simulated duration (s).
    pub duration: f64,
    /// Control period (s).
    pub control_dt: f64,
    /// A frame is logged every this many control periods.
    pub log_every: usize,
    /// Gripper commands `(time, command)`.
    pub gripper_events: Vec<(f64, GripperCommand)>,
    /// Actuator effectiveness changes `(time, scale)`.
    pub actuator_events: Vec<(f64, f64)>,
    /// Divergence limits.
    pub limits: DivergenceLimits,
    /// Where the payload should end, for the placement error and the `placed` outcome.
    pub payload_target: Option<PlaceTarget>,
    /// The nominal inertias `M_n` (kg, kg m^2, dim 8) of the observer whose true lumped
    /// disturbance the run measures and logs ([`crate::disturbance`]); `None` measures nothing.
    pub disturbance: Option<uam_model::Vector8>,
    /// A contact task: the wrist force sensor the controller reads and the task the force
    /// metrics score; `None` (no sensor, no metrics) otherwise.
    pub force: Option<ForceSetup>,
}

/// A contact task's run settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSetup {
    /// The task ([`crate::force_metrics`] scores it).
    pub task: uam_model::force_task::ForceTask,
    /// The wrist force sensor (valid).
    pub sensor: uam_model::onboard::ForceSensorConfig,
    /// The seed of the sensor's noise stream (the scene's seed).
    pub seed: u64,
}

impl RunConfig {
    /// Control periods of the whole run.
    pub fn steps(&self) -> usize {
        // A float beyond usize saturates; callers bound the duration before running.
        (self.duration / self.control_dt).round() as usize
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopKind {
    /// It reached the scene's duration.
    Completed,
    /// The state left the divergence limits (NaN, crash, attitude, fly-away).
    Diverged,
    /// It was asked to stop (a signal) before its end.
    Interrupted,
    /// Something other than the dynamics failed: the reference or an output.
    Error,
}

impl StopKind {
    /// The snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            StopKind::Completed => "completed",
            StopKind::Diverged => "diverged",
            StopKind::Interrupted => "interrupted",
            StopKind::Error => "error",
        }
    }
}

/// How and when a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stop {
    /// Which end.
    pub kind: StopKind,
    /// Why, in words.
    pub reason: String,
    /// Simulated time reached (s).
    pub time_s: f64,
}

impl Stop {
    /// Whether the run reached its end.
    pub fn is_complete(&self) -> bool {
        self.kind == StopKind::Completed
    }
}

/// Why an observer wants the run to stop.
#[derive(Debug, Clone, PartialEq)]
pub enum StopRequest {
    /// Interrupted from outside (a signal); the reason names it.
    Interrupt(String),
    /// An output failed (a full disk, a closed viewer).
    Failure(String),
}

/// Events kept in [`RunOutput::events`]; later ones are counted, not stored, so memory stays
/// bounded however long the run (they still reach the observer).
pub const MAX_EVENTS: usize = 10_000;

/// Everything a run produced, complete or not. Frames are not kept: the observer receives them.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Events, in time order (the first [`MAX_EVENTS`]).
    pub events: Vec<Event>,
    /// Events that happened beyond [`MAX_EVENTS`].
    pub events_dropped: usize,
    /// Control periods simulated.
    pub steps: usize,
    /// Frames given to the observer.
    pub frames_logged: usize,
    /// Simulated time reached (s).
    pub sim_time: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time: f64,
    /// How the run ended.
    pub stop: Stop,
    /// Tracking, effort and saturation statistics over every control period.
    pub stats: RunStats,
    /// Payload results.
    pub payload: PayloadMetrics,
    /// The onboard estimator's statistics; `None` with the paper's sensors.
    pub estimation: Option<crate::estimation_metrics::EstimationStats>,
    /// The observer estimate's error against the true lumped disturbance; `None` where the
    /// run does not measure it ([`RunConfig::disturbance`]).
    pub disturbance: Option<crate::disturbance::DisturbanceStats>,
    /// The contact task's figures; `None` without one ([`RunConfig::force`]).
    pub force: Option<crate::force_metrics::ForceMetrics>,
}

/// Callbacks of a run (outputs, progress, live recording, interruption).
pub trait RunObserver {
    /// Called with every logged frame.
    fn frame(&mut self, _step: u64, _frame: &Frame) {}
    /// Called with every event.
    fn event(&mut self, _event: &Event) {}
    /// Called about every simulated 0.1 s.
    fn progress(&mut self, _time: f64, _duration: f64) {}
    /// Called once every control period, before it starts: `Some` stops the run there.
    fn poll(&mut self) -> Option<StopRequest> {
        None
    }
}

/// An observer that does nothing.
pub struct NoObserver;

impl RunObserver for NoObserver {}

/// An observer that keeps every frame in memory: for tests and short runs only (a long run
/// streams its frames instead).
#[derive(Debug, Default)]
pub struct CollectFrames(pub Vec<Frame>);

impl RunObserver for CollectFrames {
    fn frame(&mut self, _step: u64, frame: &Frame) {
        self.0.push(*frame);
    }
}
