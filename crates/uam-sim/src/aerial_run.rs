//! The run loop of any aerial robot: [`run_aerial`] flies an [`AerialEngine`] with any
//! [`AerialController`], one control period at a time, staged:
//! poll -> sense -> reference -> control -> record -> act -> check. Its state is an
//! [`AerialEpisode`]: [`AerialEpisode::sense`] opens a period (sense, reference),
//! [`AerialEpisode::act`] closes it with a command (record, act, check); a caller that steps
//! it itself (Python's `uam.AnySim`) gets exactly `run_aerial`'s periods.
//!
//! - sense: the engine's true `(q, q_dot)` plus the scene's `[noise]` on every value, as the
//!   paper's sensing does ([`uam_model::sensors::NoiseStream`], the stream its `Sensors`
//!   draw from: the same `N(mean, std)` on each signal, from the scene's seed);
//! - reference: the coordinate reference from its [`AerialReferenceSource`]: the body
//!   waypoints ([`BodyReference`]: position and yaw by minimum jerk, rest to rest, level, the
//!   arm held at its home) or a tool trajectory through the numerical inverse kinematics
//!   (`uam_control::any_robot::ToolTrajectory`); a sample it cannot give ends the run
//!   ([`StopKind::Error`], the reason its error);
//! - record: every `log_every` periods an [`AerialFrame`] to the observer (the true state, the
//!   reference, the inputs); the per-coordinate errors of every period into running sums, and
//!   the period's true state and reference to [`AerialObserver::period`];
//! - act: the engine holds the commands and the wind's force ([`AerialRunConfig::wind`]:
//!   Eq. 35-37 of [`uam_model::wind`] from the true altitude, pitch and roll at the period's
//!   start, at the base origin) over the period; the gust advances by the period;
//! - check: a non-finite state, a tilt beyond the limits, the base below its lowest altitude or
//!   too far from its reference ends the run as diverged ([`StopKind::Diverged`]).
//!
//! Nothing in a run grows with its duration: frames leave through the observer.

use nalgebra::Vector3;
use uam_model::interface::{
    AerialCommand, AerialController, AerialReference, AerialReferenceSource, ReferenceError,
};
use uam_model::math::{min_jerk, wrap_angle};
use uam_model::sensors::{NoiseConfig, NoiseStream};
use uam_model::wind::Wind;

use crate::aerial_engine::AerialEngine;
use crate::run_types::{DivergenceLimits, Stop, StopKind, StopRequest};

/// A body waypoint: where the base's origin is and where it heads at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyWaypoint {
    /// Time (s).
    pub time: f64,
    /// Position of the base origin (m, world).
    pub position: Vector3<f64>,
    /// Yaw `psi` (rad).
    pub yaw: f64,
}

/// What to run.
#[derive(Debug, Clone)]
pub struct AerialRunConfig {
    /// Simulated duration (s).
    pub duration: f64,
    /// Control period (s).
    pub control_dt: f64,
    /// Measurement noise on every coordinate and rate.
    pub noise: NoiseConfig,
    /// Seed of the noise.
    pub seed: u64,
    /// When the run counts as diverged.
    pub limits: DivergenceLimits,
    /// Control periods per recorded frame.
    pub log_every: usize,
    /// The wind on the base, where the scene has one (at its start; seeded): its force at the
    /// base origin from the true altitude and attitude at each period's start, held over the
    /// period, the gust advanced a period after it (as the paper robot's episode does).
    pub wind: Option<Wind>,
}

pub use uam_model::record::AerialFrame;

/// Watches a run of any robot. Every method but `frame` has a default that does nothing.
pub trait AerialObserver {
    /// A recorded frame.
    fn frame(&mut self, frame: &AerialFrame<'_>);
    /// Every control period, after the controller's step: the time (s), the true coordinates
    /// and their reference (dim nv each), for metrics of the whole run.
    fn period(&mut self, _time: f64, _q: &[f64], _q_ref: &[f64]) {}
    /// Simulated time so far (s) of `duration` (s).
    fn progress(&mut self, _time: f64, _duration: f64) {}
    /// Whether to stop, asked every control period.
    fn poll(&mut self) -> Option<StopRequest> {
        None
    }
}

/// What a run of any robot produced.
#[derive(Debug, Clone, PartialEq)]
pub struct AerialRunOutput {
    /// How it ended.
    pub stop: Stop,
    /// Control periods run.
    pub periods: u64,
    /// Frames given to the observer.
    pub frames_logged: u64,
    /// Per coordinate: the RMS of its tracking error over the periods run (m, rad, or the
    /// joint's unit; the angles' errors wrapped; roll and pitch against level).
    pub rms_error: Vec<f64>,
    /// Per coordinate: the largest |error| over the periods run.
    pub max_error: Vec<f64>,
    /// Periods in which the allocation left part of the request unmet (an actuator limit).
    pub saturated_periods: u64,
}

/// The body reference at `t`: position, velocity and acceleration (m, m/s, m/s^2) and yaw,
/// its rate and acceleration (rad, rad/s, rad/s^2), minimum jerk between `waypoints`, held
/// before the first and after the last.
pub fn body_reference(waypoints: &[BodyWaypoint], t: f64) -> ([Vector3<f64>; 3], [f64; 3]) {
    let first = &waypoints[0];
    let hold = |w: &BodyWaypoint| {
        (
            [w.position, Vector3::zeros(), Vector3::zeros()],
            [w.yaw, 0.0, 0.0],
        )
    };
    if t <= first.time {
        return hold(first);
    }
    for pair in waypoints.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if t < b.time {
            let dur = b.time - a.time;
            let (s, sd, sdd) = min_jerk((t - a.time) / dur);
            let dp = b.position - a.position;
            let dy = wrap_angle(b.yaw - a.yaw);
            return (
                [
                    a.position + dp * s,
                    dp * (sd / dur),
                    dp * (sdd / (dur * dur)),
                ],
                [a.yaw + dy * s, dy * sd / dur, dy * sdd / (dur * dur)],
            );
        }
    }
    hold(waypoints.last().expect("at least one waypoint"))
}

/// The reference of body waypoints ([`body_reference`]): the base's position and yaw, level,
/// the joints held at the arm's home, at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyReference {
    waypoints: Vec<BodyWaypoint>,
    home: Vec<f64>,
}

impl BodyReference {
    /// Along `waypoints` (in time order, at least one), the joints at `home` (one value per
    /// joint coordinate).
    pub fn new(waypoints: Vec<BodyWaypoint>, home: &[f64]) -> Self {
        assert!(!waypoints.is_empty(), "at least one body waypoint");
        Self {
            waypoints,
            home: home.to_vec(),
        }
    }
}

impl AerialReferenceSource for BodyReference {
    fn sample_into(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), ReferenceError> {
        let ([p, v, a], [yaw, yaw_d, yaw_dd]) = body_reference(&self.waypoints, t);
        q.fill(0.0);
        qd.fill(0.0);
        qdd.fill(0.0);
        for i in 0..3 {
            q[i] = p[i];
            qd[i] = v[i];
            qdd[i] = a[i];
        }
        (q[3], qd[3], qdd[3]) = (yaw, yaw_d, yaw_dd);
        q[6..].copy_from_slice(&self.home);
        Ok(())
    }
}

/// What the controller acts on in one control period of an [`AerialEpisode`]: the measured
/// state and the reference (borrowed from the episode).
#[derive(Debug, Clone, Copy)]
pub struct AerialSensed<'a> {
    /// The period's start time (s).
    pub time: f64,
    /// Measured coordinates: the true ones plus the scene's noise (dim nv).
    pub q: &'a [f64],
    /// Measured rates (dim nv).
    pub qd: &'a [f64],
    /// The coordinate reference at `time`.
    pub reference: AerialReference<'a>,
}

/// A run of any robot in progress, one control period at a time: the state of
/// [`run_aerial`]'s loop, which a caller steps itself (the Python `uam.AnySim`) with
/// [`Self::sense`], a command of its own or its controller's, and [`Self::act`]. The engine and
/// the reference are the caller's, passed to each call: the same ones, in order, every period.
#[derive(Debug, Clone)]
pub struct AerialEpisode {
    config: AerialRunConfig,
    steps: u64,
    /// Periods begun (the next period's index).
    k: u64,
    noise: NoiseStream,
    q: Vec<f64>,
    qd: Vec<f64>,
    qm: Vec<f64>,
    qdm: Vec<f64>,
    q_ref: Vec<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
    sum_sq: Vec<f64>,
    max_error: Vec<f64>,
    periods: u64,
    frames: u64,
    saturated: u64,
    wind: Option<Wind>,
    stop: Option<Stop>,
}

impl AerialEpisode {
    /// The episode of `config` from `engine`'s state (its start), `nv` coordinates.
    pub fn new(engine: &dyn AerialEngine, nv: usize, config: &AerialRunConfig) -> Self {
        let mut e = Self {
            steps: (config.duration / config.control_dt).round() as u64,
            k: 0,
            noise: NoiseStream::new(config.noise, config.seed),
            q: vec![0.0; nv],
            qd: vec![0.0; nv],
            qm: vec![0.0; nv],
            qdm: vec![0.0; nv],
            q_ref: vec![0.0; nv],
            qd_ref: vec![0.0; nv],
            qdd_ref: vec![0.0; nv],
            sum_sq: vec![0.0; nv],
            max_error: vec![0.0; nv],
            periods: 0,
            frames: 0,
            saturated: 0,
            wind: config.wind.clone(),
            stop: None,
            config: config.clone(),
        };
        engine.state(&mut e.q, &mut e.qd);
        e
    }

    /// The time of the next period's start (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.config.control_dt
    }

    /// How the episode ended, once it has (its duration reached, or stopped).
    pub fn stopped(&self) -> Option<Stop> {
        self.stop.clone().or_else(|| {
            (self.k >= self.steps).then(|| Stop {
                kind: StopKind::Completed,
                reason: "completed".into(),
                time_s: self.steps as f64 * self.config.control_dt,
            })
        })
    }

    /// The true state at the next period's start: coordinates and rates (dim nv each).
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.qd)
    }

    /// Ends the episode at the next period's start for `request` (an interrupt, a failure);
    /// nothing once it has ended.
    pub fn request_stop(&mut self, request: StopRequest) {
        if self.stopped().is_some() {
            return;
        }
        let (kind, reason) = match request {
            StopRequest::Interrupt(r) => (StopKind::Interrupted, r),
            StopRequest::Failure(r) => (StopKind::Error, r),
        };
        self.stop.get_or_insert(Stop {
            kind,
            reason,
            time_s: self.time(),
        });
    }

    /// Opens the next period: the measurement (the true state plus noise) and the reference
    /// sampled from `reference`; `None` once the episode is over (a reference it cannot
    /// sample ends it, [`StopKind::Error`]).
    pub fn sense(&mut self, reference: &mut dyn AerialReferenceSource) -> Option<AerialSensed<'_>> {
        if self.stopped().is_some() {
            return None;
        }
        let t = self.time();
        for i in 0..self.q.len() {
            self.qm[i] = self.q[i] + self.noise.draw();
            self.qdm[i] = self.qd[i] + self.noise.draw();
        }
        if let Err(e) =
            reference.sample_into(t, &mut self.q_ref, &mut self.qd_ref, &mut self.qdd_ref)
        {
            self.stop = Some(Stop {
                kind: StopKind::Error,
                reason: format!("no reference: {}", e.source),
                time_s: t,
            });
            return None;
        }
        Some(AerialSensed {
            time: t,
            q: &self.qm,
            qd: &self.qdm,
            reference: AerialReference {
                q: &self.q_ref,
                qd: &self.qd_ref,
                qdd: &self.qdd_ref,
            },
        })
    }

    /// Closes the period [`Self::sense`] opened with `command`: records it (the errors, the
    /// observer's period and, every `log_every` periods, its frame), holds the command and
    /// the wind on `engine` over the period, and checks the new state. Call it once after each
    /// `sense` that opened a period, and never once the episode has ended.
    pub fn act(
        &mut self,
        engine: &mut dyn AerialEngine,
        command: &AerialCommand<'_>,
        observer: &mut dyn AerialObserver,
    ) {
        debug_assert!(self.stopped().is_none(), "act on an episode that has ended");
        let (t, dt) = (self.time(), self.config.control_dt);
        let (q, q_ref) = (&self.q, &self.q_ref);
        self.saturated += u64::from(command.saturated);
        for i in 0..q.len() {
            let e = if (3..6).contains(&i) {
                wrap_angle(q_ref[i] - q[i])
            } else {
                q_ref[i] - q[i]
            };
            self.sum_sq[i] += e * e;
            self.max_error[i] = self.max_error[i].max(e.abs());
        }
        self.periods += 1;
        observer.period(t, q, q_ref);
        let wind_force = self
            .wind
            .as_ref()
            .map_or_else(Vector3::zeros, |w| w.force(t, q[2], q[4], q[5]));
        if self.k.is_multiple_of(self.config.log_every.max(1) as u64) {
            observer.frame(&AerialFrame {
                time: t,
                q,
                q_ref,
                qd: &self.qd,
                thrusts: command.thrusts,
                efforts: command.efforts,
                wind: wind_force,
            });
            self.frames += 1;
        }
        observer.progress(t, self.config.duration);
        self.k += 1;
        if let Err(e) = engine.advance(command.thrusts, command.efforts, &wind_force, dt) {
            let kind = match e {
                crate::SimError::Diverged { .. } => StopKind::Diverged,
                _ => StopKind::Error,
            };
            self.stop = Some(Stop {
                kind,
                reason: e.to_string(),
                time_s: t + dt,
            });
            return;
        }
        if let Some(w) = &mut self.wind {
            w.advance(dt);
        }
        engine.state(&mut self.q, &mut self.qd);
        if let Some(reason) = diverged(&self.q, &self.qd, &self.q_ref, &self.config.limits) {
            self.stop = Some(Stop {
                kind: StopKind::Diverged,
                reason,
                time_s: t + dt,
            });
        }
    }

    /// What the episode produced so far (its stop: [`Self::stopped`], or `completed` at the
    /// periods run where it has not ended).
    pub fn output(&self) -> AerialRunOutput {
        let n = self.periods.max(1) as f64;
        AerialRunOutput {
            stop: self.stopped().unwrap_or(Stop {
                kind: StopKind::Completed,
                reason: "completed".into(),
                time_s: self.time(),
            }),
            periods: self.periods,
            frames_logged: self.frames,
            rms_error: self.sum_sq.iter().map(|s| (s / n).sqrt()).collect(),
            max_error: self.max_error.clone(),
            saturated_periods: self.saturated,
        }
    }
}

/// Flies `engine` with `controller` toward `reference` under `config` (see the module docs);
/// the observer gets the frames and is asked whether to stop. The engine, the controller and
/// the reference must be of the same robot, `nv` coordinates, and the engine's state at its
/// start. It is an [`AerialEpisode`] stepped to its end.
pub fn run_aerial(
    engine: &mut dyn AerialEngine,
    controller: &mut dyn AerialController,
    reference: &mut dyn AerialReferenceSource,
    nv: usize,
    config: &AerialRunConfig,
    observer: &mut dyn AerialObserver,
) -> AerialRunOutput {
    let mut episode = AerialEpisode::new(engine, nv, config);
    while episode.stopped().is_none() {
        if let Some(request) = observer.poll() {
            episode.request_stop(request);
            break;
        }
        let Some(sensed) = episode.sense(reference) else {
            break;
        };
        let command = controller.step(sensed.q, sensed.qd, &sensed.reference);
        episode.act(engine, &command, observer);
    }
    episode.output()
}

/// Why the state counts as diverged, if it does.
fn diverged(q: &[f64], qd: &[f64], q_ref: &[f64], limits: &DivergenceLimits) -> Option<String> {
    if let Some(i) = q.iter().chain(qd).position(|x| !x.is_finite()) {
        let which = if i < q.len() { "q" } else { "q_dot" };
        return Some(format!("non-finite state ({which}[{}])", i % q.len()));
    }
    let tilt = q[4].abs().max(q[5].abs());
    if tilt > limits.max_tilt {
        return Some(format!(
            "tilt {tilt:.3} rad beyond limits.max_tilt {} rad",
            limits.max_tilt
        ));
    }
    if q[2] < limits.min_altitude {
        return Some(format!(
            "altitude {:.3} m below limits.min_altitude {} m",
            q[2], limits.min_altitude
        ));
    }
    let e = Vector3::new(q_ref[0] - q[0], q_ref[1] - q[1], q_ref[2] - q[2]).norm();
    if e > limits.max_position_error {
        return Some(format!(
            "position error {e:.3} m beyond limits.max_position_error {} m",
            limits.max_position_error
        ));
    }
    None
}
