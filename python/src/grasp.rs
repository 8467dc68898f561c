//! The aerial-grasp task of `uam.gym.AerialGraspEnv` and `uam.VecEnv`, in one place so the two
//! cannot drift: an action in [-1, 1]^6 mapped onto a command ("direct" or "residual"), the
//! 37-number observation, the reward and the episode's ends (`uam/gym.py` documents them).

use std::f64::consts::PI;
use std::sync::Arc;

use uam_model::{Vector6, forward_kinematics};
use uam_run::simulate::Prepared;
use uam_sim::run_types::StopKind;

use crate::randomization::Randomization;
use crate::sim::Live;

/// Numbers in an observation: the 19 measured signals, the reference `q` (8) and `qd` (8),
/// the gripper's opening (m) and whether it is commanded closed (0/1).
pub(crate) const OBSERVATION_LEN: usize = 19 + 8 + 8 + 2;

/// How an action becomes a command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ActionMode {
    /// Mapped linearly onto the actuator limits.
    Direct,
    /// `residual_scale` x half of each input's range, added to the built-in controller's.
    Residual,
}

impl ActionMode {
    /// `direct` or `residual`.
    pub(crate) fn parse(name: &str) -> Result<Self, String> {
        match name {
            "direct" => Ok(Self::Direct),
            "residual" => Ok(Self::Residual),
            _ => Err(format!("action `{name}`: expected `direct` or `residual`")),
        }
    }
}

/// The task's settings (the environment's keyword arguments).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Task {
    pub(crate) mode: ActionMode,
    /// Residual actions: the fraction of half of each input's range that 1 means.
    pub(crate) residual_scale: f64,
    /// Reward per metre of end-effector position error.
    pub(crate) position_weight: f64,
    /// Reward per radian of end-effector attitude error.
    pub(crate) attitude_weight: f64,
    /// Reward lost in a step with an input at its limit.
    pub(crate) saturation_penalty: f64,
    /// Reward of a step with the payload held.
    pub(crate) hold_bonus: f64,
}

/// What one step gave (`info` of the environments).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Outcome {
    pub(crate) reward: f64,
    pub(crate) terminated: bool,
    pub(crate) truncated: bool,
    /// Simulated time of the new observation (s).
    pub(crate) time: f64,
    /// End-effector position error (m, ground truth).
    pub(crate) position_error: f64,
    /// End-effector attitude error (rad, ZYX Euler differences wrapped, ground truth).
    pub(crate) attitude_error: f64,
    pub(crate) saturated: bool,
    pub(crate) held: bool,
    pub(crate) dropped: bool,
    /// `stop_code` of the episode's end (-1 while running).
    pub(crate) stop: i8,
}

/// Names of the stop codes 0, 1, 2, 3 (`-1`: running).
pub(crate) const STOP_KINDS: [&str; 4] = ["completed", "diverged", "interrupted", "error"];

/// The code of an episode's end in [`STOP_KINDS`], -1 while running.
fn stop_code(kind: Option<StopKind>) -> i8 {
    match kind {
        None => -1,
        Some(StopKind::Completed) => 0,
        Some(StopKind::Diverged) => 1,
        Some(StopKind::Interrupted) => 2,
        Some(StopKind::Error) => 3,
    }
}

/// An angle wrapped into [-pi, pi) (as Python's `(a + pi) % (2 pi) - pi`).
fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// One copy of the task: a scene's episode with the task's memory (whether the payload was
/// ever held).
pub(crate) struct GraspCopy {
    prepared: Arc<Prepared>,
    /// The ranges drawn at each reset (`randomization.rs`), if any.
    randomization: Option<Arc<Randomization>>,
    /// The current episode's draws (in the order of `Randomization::names`).
    draws: Vec<f64>,
    /// The prepared scene with the seed of the current episode.
    current: Prepared,
    live: Live,
    was_held: bool,
    low: Vector6,
    high: Vector6,
}

impl GraspCopy {
    /// A copy at the start of `prepared` with its own seed.
    pub(crate) fn new(
        prepared: Arc<Prepared>,
        randomization: Option<Arc<Randomization>>,
    ) -> anyhow::Result<Self> {
        let current = (*prepared).clone();
        let live = Live::start(&current)?;
        let limits = current.robot.input_limits();
        let low = Vector6::from_fn(|i, _| limits[i].0);
        let high = Vector6::from_fn(|i, _| limits[i].1);
        let draws = vec![0.0; randomization.as_ref().map_or(0, |r| r.len())];
        Ok(Self {
            prepared,
            randomization,
            draws,
            current,
            live,
            was_held: false,
            low,
            high,
        })
    }

    /// A new episode from the scene's start with `seed` (sensor noise, wind and the
    /// randomization's draws).
    pub(crate) fn reset(&mut self, seed: u64) -> anyhow::Result<()> {
        let p = self.prepared.with_seed(seed);
        let (p, live) = match &self.randomization {
            None => {
                let live = Live::start(&p)?;
                (p, live)
            }
            Some(r) => {
                self.draws = r.draw(seed);
                r.start(p, &self.draws)?
            }
        };
        self.live = live;
        self.current = p;
        self.was_held = false;
        Ok(())
    }

    /// The current episode's randomized values (empty without randomization).
    pub(crate) fn draws(&self) -> &[f64] {
        &self.draws
    }

    /// Whether the episode has ended.
    pub(crate) fn is_over(&self) -> bool {
        self.live.episode.is_over()
    }

    /// Why the episode ended (empty while running).
    pub(crate) fn stop_reason(&self) -> &str {
        self.live.episode.stop_reason().unwrap_or_default()
    }

    /// The seed of the current episode.
    pub(crate) fn seed(&self) -> u64 {
        self.current.scene.seed
    }

    /// Simulated time (s).
    pub(crate) fn time(&self) -> f64 {
        self.live.observation.time
    }

    /// The observation the next step acts on, into `out` (`OBSERVATION_LEN` numbers).
    pub(crate) fn write_observation(&self, out: &mut [f32]) {
        let o = &self.live.observation;
        let r = &o.reference.reference;
        let values = o
            .measurement
            .signals()
            .into_iter()
            .chain(r.q.iter().copied())
            .chain(r.qd.iter().copied())
            .chain([
                self.live.episode.state().gripper,
                if self.live.gripper_closed(&self.current) {
                    1.0
                } else {
                    0.0
                },
            ]);
        for (slot, v) in out.iter_mut().zip(values) {
            *slot = v as f32;
        }
    }

    /// One control period with the action `a` (6 finite numbers; clipped to [-1, 1]).
    pub(crate) fn step(&mut self, task: &Task, a: &[f64]) -> Outcome {
        let a = Vector6::from_fn(|i, _| a[i].clamp(-1.0, 1.0));
        let mid = 0.5 * (self.low + self.high);
        let half = 0.5 * (self.high - self.low);
        let saturated = match task.mode {
            ActionMode::Direct => {
                self.live
                    .step_u(&self.current, mid + a.component_mul(&half));
                a.iter().any(|x| x.abs() >= 1.0)
            }
            ActionMode::Residual => {
                let residual = (a * task.residual_scale).component_mul(&half);
                self.live.step_controller(&self.current, Some(residual));
                let u = self.live.last_u;
                (0..6).any(|i| u[i] < self.low[i] || u[i] > self.high[i])
            }
        };
        let state = self.live.episode.state();
        let held = state.payload.is_some_and(|p| p.held);
        let closed = self.live.gripper_closed(&self.current);
        let dropped = self.was_held && closed && !held;
        self.was_held = self.was_held || held;
        let pose = forward_kinematics(&self.current.robot, &state.truth.q);
        let reference = &self.live.observation.reference;
        let position_error = (pose.position - reference.ee_position).norm();
        let attitude_error = (0..3)
            .map(|i| wrap(pose.euler_zyx[i] - reference.ee_euler[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let reward = -task.position_weight * position_error
            - task.attitude_weight * attitude_error
            - if saturated {
                task.saturation_penalty
            } else {
                0.0
            }
            + if held { task.hold_bonus } else { 0.0 };
        let kind = self.live.episode.stop_kind();
        let terminated = matches!(
            kind,
            Some(StopKind::Diverged | StopKind::Error | StopKind::Interrupted)
        ) || dropped;
        let truncated = kind == Some(StopKind::Completed) && !terminated;
        Outcome {
            reward,
            terminated,
            truncated,
            time: self.live.observation.time,
            position_error,
            attitude_error,
            saturated,
            held,
            dropped,
            stop: stop_code(kind),
        }
    }
}
