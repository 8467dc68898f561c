//! `uam.Sim`: a scene stepped one control period at a time from Python, with your command
//! (`step`), the built-in controller's (`step_controller`), or the built-in's plus a residual.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use uam_control::DobController;
use uam_model::Vector6;
use uam_model::interface::{ControlOutput, Controller};
use uam_run::simulate::{Prepared, build};
use uam_run::summary::RunSummary;
use uam_sim::GripperCommand;
use uam_sim::episode::{Episode, Observation as EpisodeObservation};
use uam_sim::run_types::NoObserver;

use crate::convert::{array, opt_u64, vector};
use crate::errors::OrValueError;
use crate::run::outside_diagnostics;
use crate::scene::scene_arg;
use crate::thread_bound::ThreadBound;
use crate::types::{Observation, Onboard, Truth};

/// One episode in progress and the controller that may close its periods: the state that
/// `Sim` and the grasp task (`grasp.rs`) step.
pub(crate) struct Live {
    pub(crate) episode: Episode<'static>,
    pub(crate) controller: DobController,
    /// The observation the next step acts on (the last one once the episode is over).
    pub(crate) observation: EpisodeObservation,
    /// The command of the last step, before the engine's clamp (N, N m).
    pub(crate) last_u: Vector6,
}

/// A simulator of a scene, stepped from Python. It belongs to the thread that made it: a call
/// from another thread is a `RuntimeError` (`thread_bound.rs`).
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct Sim {
    state: ThreadBound<SimState>,
}

/// What a `Sim` steps.
struct SimState {
    prepared: Arc<Prepared>,
    /// The prepared scene with the seed of the current episode.
    current: Prepared,
    live: Live,
}

impl Live {
    /// The episode of `p` at its start, its first period open (the scene's `[randomize]`
    /// draws for its seed applied, as `uam run` applies them).
    pub(crate) fn start(p: &Prepared) -> anyhow::Result<Self> {
        let (episode, controller) = build(p)?;
        Self::started(episode, controller)
    }

    /// `episode` with its first period open.
    pub(crate) fn started(
        mut episode: Episode<'static>,
        controller: DobController,
    ) -> anyhow::Result<Self> {
        let observation = episode
            .sense(&mut NoObserver)
            .ok_or_else(|| anyhow::anyhow!("the scene has no first control period"))?;
        Ok(Self {
            episode,
            controller,
            observation,
            last_u: Vector6::zeros(),
        })
    }

    /// Whether the gripper's last command (or the scene's initial one) is to close.
    pub(crate) fn gripper_closed(&self, p: &Prepared) -> bool {
        self.episode
            .last_gripper_command()
            .unwrap_or(p.scene.initial.gripper)
            == GripperCommand::Close
    }

    /// Closes the open period with `c`, opens the next one.
    fn advance(&mut self, c: ControlOutput) {
        self.last_u = c.u;
        self.episode.act(&c, &mut NoObserver);
        if let Some(o) = self.episode.sense(&mut NoObserver) {
            self.observation = o;
        } else if let Some(o) = self.episode.observe_now() {
            self.observation = o;
        }
    }

    /// One period holding `u` (N, N m; the engine clamps it).
    pub(crate) fn step_u(&mut self, p: &Prepared, u: Vector6) {
        let diagnostics = outside_diagnostics(p, &self.observation, &u);
        self.advance(ControlOutput { u, diagnostics });
    }

    /// One period with the built-in controller's command, plus `residual` (N, N m) if given.
    pub(crate) fn step_controller(&mut self, p: &Prepared, residual: Option<Vector6>) {
        let o = self.observation;
        let mut c = self.controller.step(&o.measurement, &o.reference.reference);
        if let Some(extra) = residual {
            c.u += extra;
            c.diagnostics.saturated = c.diagnostics.saturated || p.robot.clamp_inputs(&c.u) != c.u;
        }
        self.advance(c);
    }
}

impl SimState {
    fn observation(&self) -> Observation {
        Observation {
            o: self.live.observation,
            gripper: self.live.episode.state().gripper,
            gripper_closed: self.live.gripper_closed(&self.current),
        }
    }

    fn check_running(&self) -> PyResult<()> {
        if self.live.episode.is_over() {
            let why = self.live.episode.stop_reason().unwrap_or_default();
            return Err(PyRuntimeError::new_err(format!(
                "the episode is over ({why}); call reset()"
            )));
        }
        Ok(())
    }
}

#[pymethods]
impl Sim {
    /// A simulator of `scene`, reset to its start with the scene's seed.
    #[new]
    fn new(scene: &Bound<'_, PyAny>) -> PyResult<Self> {
        let scene = scene_arg("scene", scene)?.get();
        let current = (*scene.prepared).clone();
        let live = Live::start(&current).or_value_error()?;
        let state = SimState {
            prepared: scene.prepared.clone(),
            current,
            live,
        };
        Ok(Self {
            state: ThreadBound::new("uam.Sim", state),
        })
    }

    /// Starts a new episode from the scene's start; `seed` (default: the scene's) seeds the
    /// sensor noise and the wind. Returns the first observation.
    #[pyo3(signature = (seed=None))]
    fn reset(&self, seed: Option<&Bound<'_, PyAny>>) -> PyResult<Observation> {
        let seed = opt_u64("seed", seed)?;
        let mut s = self.state.get()?;
        let p = match seed {
            Some(seed) => s.prepared.with_seed(seed),
            None => (*s.prepared).clone(),
        };
        s.live = Live::start(&p).or_value_error()?;
        s.current = p;
        Ok(s.observation())
    }

    /// Holds `u = [F1, F2, F3, F4, tau1, tau2]` (N, N m; clamped to the actuator limits by
    /// the engine) for one control period; returns the next observation.
    fn step(&self, u: &Bound<'_, PyAny>) -> PyResult<Observation> {
        let mut s = self.state.get()?;
        s.check_running()?;
        let u = Vector6::from_column_slice(&vector::<6>("u", u)?);
        let SimState { current, live, .. } = &mut *s;
        live.step_u(current, u);
        Ok(s.observation())
    }

    /// One control period with the built-in controller's command, plus `residual` (6 values,
    /// N, N m) if given; returns the next observation.
    #[pyo3(signature = (residual=None))]
    fn step_controller(&self, residual: Option<&Bound<'_, PyAny>>) -> PyResult<Observation> {
        let mut s = self.state.get()?;
        s.check_running()?;
        let extra = match residual {
            Some(r) => Some(Vector6::from_column_slice(&vector::<6>("residual", r)?)),
            None => None,
        };
        let SimState { current, live, .. } = &mut *s;
        live.step_controller(current, extra);
        Ok(s.observation())
    }

    /// The built-in controller's command for the current observation, without stepping
    /// (it advances the controller's own filters: call it once per period, then `step`).
    fn controller_command<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut s = self.state.get()?;
        s.check_running()?;
        let o = s.live.observation;
        let c = s
            .live
            .controller
            .step(&o.measurement, &o.reference.reference);
        Ok(array(py, c.u.as_slice()))
    }

    /// The current observation (what the next step acts on).
    #[getter(observation)]
    fn current_observation(&self) -> PyResult<Observation> {
        Ok(self.state.get()?.observation())
    }

    /// The engine's ground truth now (not what a controller measures).
    fn truth(&self) -> PyResult<Truth> {
        Ok(Truth {
            s: *self.state.get()?.live.episode.state(),
        })
    }

    /// With `sensing = "onboard"`: the estimator's estimate and the raw readings behind the
    /// current observation (whose measurement is the estimator's output); `None` with the
    /// paper's sensors.
    fn onboard(&self) -> PyResult<Option<Onboard>> {
        Ok(self
            .state
            .get()?
            .live
            .episode
            .onboard()
            .and_then(|o| o.frame())
            .map(|f| Onboard { f }))
    }

    /// The command of the last step, before the engine's clamp (N, N m).
    #[getter]
    fn last_u<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(array(py, self.state.get()?.live.last_u.as_slice()))
    }

    /// Whether the episode has ended (duration reached, diverged or failed).
    #[getter]
    fn done(&self) -> PyResult<bool> {
        Ok(self.state.get()?.live.episode.is_over())
    }

    /// `None` while running, else `completed`, `diverged`, `interrupted` or `error`.
    #[getter]
    fn stop_kind(&self) -> PyResult<Option<&'static str>> {
        Ok(self.state.get()?.live.episode.stop_kind().map(|k| k.name()))
    }

    /// Why the episode ended (empty while running).
    #[getter]
    fn stop_reason(&self) -> PyResult<String> {
        Ok(self
            .state
            .get()?
            .live
            .episode
            .stop_reason()
            .unwrap_or_default()
            .to_owned())
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> PyResult<f64> {
        Ok(self.state.get()?.live.episode.time())
    }

    /// Control periods done in this episode.
    #[getter]
    fn steps_done(&self) -> PyResult<usize> {
        Ok(self.state.get()?.live.episode.steps_done())
    }

    /// Control periods of a whole episode.
    #[getter]
    fn steps_total(&self) -> PyResult<usize> {
        Ok(self.state.get()?.live.episode.steps_total())
    }

    /// Control period (s).
    #[getter]
    fn control_dt(&self) -> PyResult<f64> {
        Ok(self.state.get()?.current.scene.control_dt())
    }

    /// The seed of the current episode.
    #[getter]
    fn seed(&self) -> PyResult<u64> {
        Ok(self.state.get()?.current.scene.seed)
    }

    /// `[(low, high)]` of the six inputs (N, N m).
    #[getter]
    fn input_limits(&self) -> PyResult<Vec<(f64, f64)>> {
        Ok(self.state.get()?.current.robot.input_limits().to_vec())
    }

    /// The episode so far as `summary.json` would have it (JSON text).
    fn summary_json(&self) -> PyResult<String> {
        let s = self.state.get()?;
        let summary = RunSummary::new(&s.current, &s.live.episode.output());
        serde_json::to_string(&summary).or_value_error()
    }
}
