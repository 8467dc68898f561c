//! `uam.AnySim`: a scene of any robot (a URDF and its robot data file) stepped one control
//! period at a time from Python, with your command (`step`: one thrust per rotor, one effort
//! per joint) or the built-in controller's (`step_controller`): the loop of `uam run SCENE
//! --robot URDF` ([`uam_sim::aerial_run::AerialEpisode`]), its sizes and names the robot's.

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_control::any_robot::AnyRobotController;
use uam_model::interface::{
    AerialCommand, AerialController, AerialReference, AerialReferenceSource,
};
use uam_model::record::AerialFrame;
use uam_model::robot::PackagePath;
use uam_run::any_run::AnyPrepared;
use uam_sim::aerial_engine::AerialEngine;
use uam_sim::aerial_run::{AerialEpisode, AerialObserver};

use crate::any_run::load;
use crate::convert::{array, opt_f64, opt_path, opt_text, opt_u64, path, path_list, values};
use crate::errors::OrValueError;
use crate::thread_bound::ThreadBound;

/// Two numpy arrays (thrusts and efforts).
type Pair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Nothing watched: a stepped episode keeps no frames.
struct Quiet;

impl AerialObserver for Quiet {
    fn frame(&mut self, _frame: &AerialFrame<'_>) {}
}

/// What the next step acts on: the period's measurement and reference, copied out of the
/// episode (the buffers reused from period to period).
#[derive(Debug, Default)]
struct Opened {
    time: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    q_ref: Vec<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
}

/// One episode in progress.
struct Live {
    engine: Box<dyn AerialEngine>,
    reference: Box<dyn AerialReferenceSource>,
    controller: AnyRobotController,
    episode: AerialEpisode,
    /// The last period opened: the open one while `open`, else the reference of a finished
    /// episode's observation.
    period: Opened,
    /// Whether `period` is open (false once the episode is over).
    open: bool,
    /// The command of the last step, before the clamp (N; N m or N).
    last_thrusts: Vec<f64>,
    last_efforts: Vec<f64>,
    /// Whether the last period saturated: the allocation left part of its wrench unmet, or
    /// the command was clamped to a limit.
    last_saturated: bool,
}

impl Live {
    /// The episode of `p` at its start, its first period open.
    fn start(p: &AnyPrepared) -> anyhow::Result<Self> {
        let controller = p.controller()?;
        let engine = p.engine()?;
        let reference = p.reference(controller.home());
        let nv = p.robot.model.nv();
        let mut live = Self {
            episode: AerialEpisode::new(engine.as_ref(), nv, &p.run_config()),
            engine,
            reference,
            controller,
            period: Opened::default(),
            open: false,
            last_thrusts: vec![0.0; p.robot.rotors.len()],
            last_efforts: vec![0.0; nv - 6],
            last_saturated: false,
        };
        live.open();
        anyhow::ensure!(
            live.open,
            "the scene has no first control period (duration {} s at a {} s period)",
            p.scene.duration,
            p.scene.control_dt()
        );
        Ok(live)
    }

    /// Opens the next period (nothing once the episode is over).
    fn open(&mut self) {
        let Some(s) = self.episode.sense(self.reference.as_mut()) else {
            self.open = false;
            return;
        };
        let o = &mut self.period;
        o.time = s.time;
        for (to, from) in [
            (&mut o.q, s.q),
            (&mut o.qd, s.qd),
            (&mut o.q_ref, s.reference.q),
            (&mut o.qd_ref, s.reference.qd),
            (&mut o.qdd_ref, s.reference.qdd),
        ] {
            to.clear();
            to.extend_from_slice(from);
        }
        self.open = true;
    }

    /// Closes the open period with `thrusts` and `efforts`, opens the next.
    fn act(&mut self, thrusts: &[f64], efforts: &[f64], saturated: bool) {
        let command = AerialCommand {
            thrusts,
            efforts,
            saturated,
        };
        self.episode.act(self.engine.as_mut(), &command, &mut Quiet);
        self.last_saturated = saturated;
        self.open();
    }

    /// The built-in controller's command for the open period (it advances the controller's
    /// own filters: once per period): thrusts, efforts, and whether the allocation saturated.
    fn controller_command(&mut self) -> (Vec<f64>, Vec<f64>, bool) {
        debug_assert!(self.open, "an open period (checked by the caller)");
        let o = &self.period;
        let reference = AerialReference {
            q: &o.q_ref,
            qd: &o.qd_ref,
            qdd: &o.qdd_ref,
        };
        // The trait's step, as the loop of any robot calls it (the controller's own `step`
        // returns its allocation report).
        let c = AerialController::step(&mut self.controller, &o.q, &o.qd, &reference);
        (c.thrusts.to_vec(), c.efforts.to_vec(), c.saturated)
    }
}

/// A simulator of a scene of any robot, stepped from Python. It belongs to the thread that
/// made it (`thread_bound.rs`).
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct AnySim {
    state: ThreadBound<State>,
}

struct State {
    /// The scene as prepared (its own seed).
    prepared: AnyPrepared,
    /// The seed of the current episode.
    seed: u64,
    live: Live,
}

impl State {
    /// The robot's rotors and joints.
    fn sizes(&self) -> (usize, usize) {
        let robot = &self.prepared.robot;
        (robot.rotors.len(), robot.model.nv() - 6)
    }

    fn check_running(&self) -> PyResult<()> {
        if !self.live.open {
            let why = self
                .live
                .episode
                .stopped()
                .map(|s| s.reason)
                .unwrap_or_default();
            return Err(PyRuntimeError::new_err(format!(
                "the episode is over ({why}); call reset()"
            )));
        }
        Ok(())
    }

    /// The open period's measurement and reference, and the true state, by name (numpy
    /// arrays of the model's order); once the episode is over, the final true state (as the
    /// measurement too: no period opens to measure it) against the last period's reference.
    fn observation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let (q, qd) = self.live.episode.state();
        let o = &self.live.period;
        // Once over, the final truth stands in for the measurement.
        let (time, qm, qdm) = if self.live.open {
            (o.time, o.q.as_slice(), o.qd.as_slice())
        } else {
            (self.live.episode.time(), q, qd)
        };
        d.set_item("time", time)?;
        for (name, v) in [
            ("q", qm),
            ("qd", qdm),
            ("q_ref", &o.q_ref),
            ("qd_ref", &o.qd_ref),
            ("qdd_ref", &o.qdd_ref),
        ] {
            d.set_item(name, array(py, v))?;
        }
        d.set_item("q_true", array(py, q))?;
        d.set_item("qd_true", array(py, qd))?;
        Ok(d)
    }

    /// `thrusts` and `efforts` clamped to the rotors' thrust ranges and the joints' URDF
    /// effort limits; whether a value was clamped.
    fn clamp(&self, thrusts: &mut [f64], efforts: &mut [f64]) -> bool {
        let robot = &self.prepared.robot;
        let mut clamped = false;
        for (f, r) in thrusts.iter_mut().zip(robot.rotors.rotors()) {
            let c = f.clamp(r.thrust_min, r.thrust_max);
            clamped |= c != *f;
            *f = c;
        }
        let limits = &robot.model.limits()[6..];
        for (e, l) in efforts.iter_mut().zip(limits) {
            if let Some(l) = l.filter(|l| l.effort > 0.0) {
                let c = e.clamp(-l.effort, l.effort);
                clamped |= c != *e;
                *e = c;
            }
        }
        clamped
    }
}

#[pymethods]
impl AnySim {
    /// A simulator of the scene of any robot `scene` flown by `robot` (a URDF; its robot
    /// data file `data`, `None`: beside it with `.toml`; meshes in `package_paths`, then
    /// `ROS_PACKAGE_PATH`), with `uam.run_any`'s overrides; reset to its start.
    #[new]
    #[pyo3(signature = (scene, robot, data=None, package_paths=None, seed=None, duration=None, engine=None, controller=None, gains=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        scene: &Bound<'_, PyAny>,
        robot: &Bound<'_, PyAny>,
        data: Option<&Bound<'_, PyAny>>,
        package_paths: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        duration: Option<&Bound<'_, PyAny>>,
        engine: Option<&Bound<'_, PyAny>>,
        controller: Option<&Bound<'_, PyAny>>,
        gains: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let scene = path("scene", scene)?;
        let robot = path("robot", robot)?;
        let data = opt_path("data", data)?;
        let packages = PackagePath::from_env(&path_list("package_paths", package_paths)?);
        let prepared = load(
            &scene,
            &robot,
            data.as_deref(),
            &packages,
            opt_u64("seed", seed)?,
            opt_f64("duration", duration)?,
            opt_text("engine", engine)?.as_deref(),
            opt_text("controller", controller)?,
            opt_path("gains", gains)?,
        )
        .or_value_error()?;
        let live = Live::start(&prepared).or_value_error()?;
        let seed = prepared.scene.seed;
        Ok(Self {
            state: ThreadBound::new(
                "uam.AnySim",
                State {
                    prepared,
                    seed,
                    live,
                },
            ),
        })
    }

    /// Starts a new episode from the scene's start; `seed` (default: the scene's) seeds the
    /// noise and the wind. Returns the first observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let seed = opt_u64("seed", seed)?;
        let mut s = self.state.get()?;
        let p = match seed {
            Some(seed) => s.prepared.with_seed(seed).or_value_error()?,
            None => s.prepared.clone(),
        };
        s.live = Live::start(&p).or_value_error()?;
        s.seed = p.scene.seed;
        s.observation(py)
    }

    /// Holds `thrusts` (N, one per rotor) and `efforts` (N m, or N on a prismatic joint; one
    /// per joint) for one control period, clamped to the rotors' thrust ranges and the joints'
    /// URDF effort limits; returns the next observation.
    fn step<'py>(
        &self,
        py: Python<'py>,
        thrusts: &Bound<'py, PyAny>,
        efforts: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut s = self.state.get()?;
        s.check_running()?;
        let (n, m) = s.sizes();
        let name = s.prepared.robot.model.name().to_owned();
        let mut f = values("thrusts", thrusts)?;
        let mut e = values("efforts", efforts)?;
        for (what_arg, got, want, what) in [
            ("thrusts", f.len(), n, "rotor"),
            ("efforts", e.len(), m, "joint"),
        ] {
            if got != want {
                return Err(PyValueError::new_err(format!(
                    "{what_arg}: expected {want} values (one per {what} of robot `{name}`), got {got}"
                )));
            }
        }
        s.live.last_thrusts.clone_from(&f);
        s.live.last_efforts.clone_from(&e);
        let clamped = s.clamp(&mut f, &mut e);
        s.live.act(&f, &e, clamped);
        s.observation(py)
    }

    /// One control period with the built-in controller's command (without `residual`,
    /// exactly a period of `uam run`), plus `residual` if given (one value per rotor, then one
    /// per joint; N, N m), the sum clamped as `step` clamps; returns the next observation.
    #[pyo3(signature = (residual=None))]
    fn step_controller<'py>(
        &self,
        py: Python<'py>,
        residual: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut s = self.state.get()?;
        s.check_running()?;
        let extra = residual.map(|r| values("residual", r)).transpose()?;
        let (n, m) = s.sizes();
        if let Some(r) = &extra
            && r.len() != n + m
        {
            return Err(PyValueError::new_err(format!(
                "residual: expected {} values (one per rotor, then one per joint of robot `{}`), got {}",
                n + m,
                s.prepared.robot.model.name(),
                r.len()
            )));
        }
        let (mut f, mut e, mut saturated) = s.live.controller_command();
        if let Some(r) = extra {
            for (v, d) in f.iter_mut().chain(e.iter_mut()).zip(r) {
                *v += d;
            }
            s.live.last_thrusts.clone_from(&f);
            s.live.last_efforts.clone_from(&e);
            saturated |= s.clamp(&mut f, &mut e);
        } else {
            s.live.last_thrusts.clone_from(&f);
            s.live.last_efforts.clone_from(&e);
        }
        s.live.act(&f, &e, saturated);
        s.observation(py)
    }

    /// The current observation (what the next step acts on): `time`, the measured `q`, `qd`,
    /// the reference `q_ref`, `qd_ref`, `qdd_ref`, and the truth `q_true`, `qd_true`.
    #[getter]
    fn observation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.state.get()?.observation(py)
    }

    /// Whether the episode has ended (duration reached, diverged or failed).
    #[getter]
    fn done(&self) -> PyResult<bool> {
        Ok(!self.state.get()?.live.open)
    }

    /// `None` while running, else `completed`, `diverged`, `interrupted` or `error`.
    #[getter]
    fn stop_kind(&self) -> PyResult<Option<&'static str>> {
        Ok(self
            .state
            .get()?
            .live
            .episode
            .stopped()
            .map(|s| s.kind.name()))
    }

    /// Why the episode ended (empty while running).
    #[getter]
    fn stop_reason(&self) -> PyResult<String> {
        Ok(self
            .state
            .get()?
            .live
            .episode
            .stopped()
            .map(|s| s.reason)
            .unwrap_or_default())
    }

    /// The model's coordinates, in order (`uam robot` lists them).
    #[getter]
    fn coordinates(&self) -> PyResult<Vec<String>> {
        Ok(self
            .state
            .get()?
            .prepared
            .robot
            .model
            .coordinates()
            .names()
            .to_vec())
    }

    /// `[(low, high)]` of each rotor's thrust (N).
    #[getter]
    fn thrust_limits(&self) -> PyResult<Vec<(f64, f64)>> {
        let s = self.state.get()?;
        let r = &s.prepared.robot.rotors;
        Ok(r.thrust_min().zip(r.thrust_max()).collect())
    }

    /// `[(low, high)]` of each joint's effort (N m, or N): the URDF's `effort` limit, or
    /// infinite where the joint gives none.
    #[getter]
    fn effort_limits(&self) -> PyResult<Vec<(f64, f64)>> {
        let s = self.state.get()?;
        Ok(s.prepared.robot.model.limits()[6..]
            .iter()
            .map(|l| match l.filter(|l| l.effort > 0.0) {
                Some(l) => (-l.effort, l.effort),
                None => (f64::NEG_INFINITY, f64::INFINITY),
            })
            .collect())
    }

    /// The command of the last step (or `step_controller`'s), before the clamp: thrusts (N)
    /// and efforts.
    #[getter]
    fn last_command<'py>(&self, py: Python<'py>) -> PyResult<Pair<'py>> {
        let s = self.state.get()?;
        Ok((
            array(py, &s.live.last_thrusts),
            array(py, &s.live.last_efforts),
        ))
    }

    /// Whether the last period saturated: the built-in allocation left part of its wrench
    /// unmet, or the command was clamped to a limit (`False` before the first step).
    #[getter]
    fn saturated(&self) -> PyResult<bool> {
        Ok(self.state.get()?.live.last_saturated)
    }

    /// Simulated time (s): the open period's start.
    #[getter]
    fn time(&self) -> PyResult<f64> {
        Ok(self.state.get()?.live.episode.time())
    }

    /// Control period (s).
    #[getter]
    fn control_dt(&self) -> PyResult<f64> {
        Ok(self.state.get()?.prepared.scene.control_dt())
    }

    /// The seed of the current episode.
    #[getter]
    fn seed(&self) -> PyResult<u64> {
        Ok(self.state.get()?.seed)
    }

    /// The episode so far: `periods`, `saturated_periods`, and per coordinate by name its
    /// tracking error's `rms` and `max` (as `summary.json`'s `errors`), with `stop_kind`
    /// (`None` while running).
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.state.get()?;
        let out = s.live.episode.output();
        let d = PyDict::new(py);
        d.set_item("periods", out.periods)?;
        d.set_item("saturated_periods", out.saturated_periods)?;
        let stop = s.live.episode.stopped();
        d.set_item("stop_kind", stop.map(|s| s.kind.name()))?;
        let errors = PyDict::new(py);
        let names = s.prepared.robot.model.coordinates().names();
        for (i, n) in names.iter().enumerate() {
            let e = PyDict::new(py);
            e.set_item("rms", out.rms_error[i])?;
            e.set_item("max", out.max_error[i])?;
            errors.set_item(n, e)?;
        }
        d.set_item("errors", errors)?;
        Ok(d)
    }
}
