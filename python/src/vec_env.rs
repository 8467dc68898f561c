//! `uam._uam.GraspBatch`: `num_envs` copies of the grasp task (`grasp.rs`) stepped together
//! with the interpreter released, on the calling thread and a rayon pool's helpers
//! (`vec_step.rs`), into numpy arrays allocated once. The
//! Gymnasium side (spaces, seeding, autoreset) is `uam/vector.py`'s `VecEnv`, and
//! `AerialGraspEnv` is a batch of one.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_run::scene::{EngineKind, SensingKind};
use uam_run::simulate::Prepared;

use crate::convert::{integer, opt_count, real, shown, text_or, usize_or};
use crate::errors::OrValueError;
use crate::grasp::{ActionMode, GraspCopy, OBSERVATION_LEN, Outcome, STOP_KINDS, Task};
use crate::randomization::Randomization;
use crate::scene::scene_arg;
use crate::thread_bound::ThreadBound;
use crate::vec_step::{Shared, Slot};

/// The arrays a step writes (allocated once; a step overwrites them).
struct Buffers {
    observations: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f64>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    time: Py<PyArray1<f64>>,
    position_error: Py<PyArray1<f64>>,
    attitude_error: Py<PyArray1<f64>>,
    saturated: Py<PyArray1<bool>>,
    held: Py<PyArray1<bool>>,
    dropped: Py<PyArray1<bool>>,
    stop: Py<PyArray1<i8>>,
    reset: Py<PyArray1<bool>>,
    seed: Py<PyArray1<u64>>,
    /// The last observations of the copies that ended in an autoresetting step.
    terminal: Py<PyArray2<f32>>,
    /// `(num_envs, len)`: each copy's randomized values of its current episode.
    randomized: Py<PyArray2<f64>>,
}

/// Heap bytes of one copy beyond its structs and its estimator's history, by engine: its
/// episode (the Rapier world with its multibody and colliders, or the analytic plant's
/// workspace), sensing and controller, and its clone of the prepared scene. Measured as the
/// process's resident memory per copy over batches of 300 to 1,000 copies of
/// `scenes/hover.toml` and `paper.toml`, made, reset and stepped 1,500 periods, each batch in
/// a fresh process (docs/python.md: at most 128 kB on Rapier, 19 kB analytic), the largest
/// per engine at least doubled.
const RAPIER_HEAP_BYTES: u64 = 256 << 10;
const ANALYTIC_HEAP_BYTES: u64 = 64 << 10;

/// The estimated memory of one copy of `p`'s task with `randomized` randomized values
/// (bytes): its heap ([`RAPIER_HEAP_BYTES`], [`ANALYTIC_HEAP_BYTES`]), with onboard sensing
/// the estimator's delayed-fusion history at its most
/// ([`uam_estimate::delayed::History::memory_bound`]: its horizon of IMU samples, one per
/// control period), its slot and outcome, and its rows of the numpy arrays.
pub(crate) fn copy_bytes(p: &Prepared, randomized: usize) -> u64 {
    let heap = match p.scene.engine {
        EngineKind::Rapier => RAPIER_HEAP_BYTES,
        EngineKind::Analytic => ANALYTIC_HEAP_BYTES,
    };
    let history = match p.scene.sensing {
        SensingKind::Paper => 0,
        SensingKind::Onboard => uam_estimate::delayed::History::memory_bound(
            p.scene.estimator_config().horizon,
            p.scene.control_dt(),
        ),
    };
    let f64s = std::mem::size_of::<f64>();
    let structs =
        std::mem::size_of::<Mutex<Slot>>() + std::mem::size_of::<Outcome>() + 1 + randomized * f64s;
    // Observations and terminal observations (f32), rewards, time, the two errors (f64),
    // six flags, the stop code, the seed, the randomized values.
    let arrays = 2 * OBSERVATION_LEN * 4 + 4 * f64s + 6 + 1 + 8 + randomized * f64s;
    heap.saturating_add(history)
        .saturating_add((structs + arrays) as u64)
}

/// `num_envs` copies of a scene's grasp task, stepped together in Rust. It belongs to the
/// thread that made it: a call from another thread is a `RuntimeError` (`thread_bound.rs`).
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct GraspBatch {
    batch: ThreadBound<Batch>,
}

/// What a `GraspBatch` steps.
struct Batch {
    task: Task,
    /// The copies with their inputs and outputs of a step (`vec_step.rs`).
    shared: Arc<Shared>,
    /// What each copy's last step or reset gave.
    outcomes: Vec<Outcome>,
    /// Whether each copy was reset (not stepped) in the last call.
    was_reset: Vec<bool>,
    /// Threads a step runs on: the caller's and `threads - 1` of the pool.
    threads: usize,
    /// The helper threads (`None`: the caller's thread alone).
    pool: Option<rayon::ThreadPool>,
    /// Whether helpers were started for a step and may still be waiting awake for the next
    /// one (cleared by the first helper to stop waiting; a step then starts `threads - 1`
    /// helpers again, which queue behind any still awake: this only saves spawns).
    awake: Arc<AtomicBool>,
    buffers: Buffers,
    /// The randomized keys recorded, `(name, width)` each, in the columns' order.
    randomized_names: Vec<(&'static str, usize)>,
}

impl Batch {
    /// Writes the inputs into the slots, steps every copy ([`Shared::step`]) with the
    /// interpreter released, then copies the outputs into the numpy arrays. Returns how many
    /// copies were reset and how many ended (terminated or truncated).
    fn run(
        &mut self,
        py: Python<'_>,
        actions: &[f64],
        reset: &[bool],
        seeds: &[u64],
        autoreset: bool,
    ) -> PyResult<(usize, usize)> {
        let shared = &self.shared;
        for i in 0..shared.len() {
            let mut slot = shared.slot(i);
            slot.action.copy_from_slice(&actions[6 * i..6 * i + 6]);
            slot.reset = reset[i];
            slot.seed = seeds[i];
        }
        let (task, pool, awake) = (self.task, self.pool.as_ref(), &self.awake);
        py.detach(|| shared.step(pool, awake, task, autoreset));
        let mut error = None;
        let (mut resets, mut ended) = (0, 0);
        {
            let obs_array = self.buffers.observations.bind(py);
            let mut obs = obs_array.readwrite();
            let observations = obs.as_slice_mut().or_value_error()?;
            let terminal_array = self.buffers.terminal.bind(py);
            let mut term = terminal_array.readwrite();
            let terminal = term.as_slice_mut().or_value_error()?;
            for i in 0..shared.len() {
                let mut slot = shared.slot(i);
                let row = OBSERVATION_LEN * i..OBSERVATION_LEN * (i + 1);
                observations[row.clone()].copy_from_slice(&slot.observation);
                if slot.ended_here {
                    terminal[row].copy_from_slice(&slot.terminal);
                }
                self.outcomes[i] = slot.outcome;
                self.was_reset[i] = slot.was_reset;
                resets += usize::from(slot.was_reset);
                ended += usize::from(slot.outcome.terminated || slot.outcome.truncated);
                if error.is_none() {
                    error = slot.error.take();
                }
            }
        }
        if let Some(e) = error {
            return Err(PyRuntimeError::new_err(e));
        }
        self.scatter(py)?;
        Ok((resets, ended))
    }

    /// The outcomes into the numpy arrays.
    fn scatter(&self, py: Python<'_>) -> PyResult<()> {
        let b = &self.buffers;
        macro_rules! fill {
            ($array:expr, $f:expr) => {{
                let bound = $array.bind(py);
                let mut w = bound.readwrite();
                let s = w.as_slice_mut().or_value_error()?;
                for (slot, o) in s.iter_mut().zip(&self.outcomes) {
                    *slot = $f(o);
                }
            }};
        }
        fill!(b.rewards, |o: &Outcome| o.reward);
        fill!(b.terminated, |o: &Outcome| o.terminated);
        fill!(b.truncated, |o: &Outcome| o.truncated);
        fill!(b.time, |o: &Outcome| o.time);
        fill!(b.position_error, |o: &Outcome| o.position_error);
        fill!(b.attitude_error, |o: &Outcome| o.attitude_error);
        fill!(b.saturated, |o: &Outcome| o.saturated);
        fill!(b.held, |o: &Outcome| o.held);
        fill!(b.dropped, |o: &Outcome| o.dropped);
        fill!(b.stop, |o: &Outcome| o.stop);
        {
            let bound = b.reset.bind(py);
            let mut w = bound.readwrite();
            w.as_slice_mut()
                .or_value_error()?
                .copy_from_slice(&self.was_reset);
        }
        {
            let bound = b.seed.bind(py);
            let mut w = bound.readwrite();
            for (i, seed) in w.as_slice_mut().or_value_error()?.iter_mut().enumerate() {
                *seed = self.shared.slot(i).copy.seed();
            }
        }
        let width: usize = self.randomized_names.iter().map(|n| n.1).sum();
        if width > 0 {
            let bound = b.randomized.bind(py);
            let mut w = bound.readwrite();
            let s = w.as_slice_mut().or_value_error()?;
            for (i, row) in s.chunks_mut(width).enumerate() {
                row.copy_from_slice(self.shared.slot(i).copy.draws());
            }
        }
        Ok(())
    }

    /// `actions` as a slice: shape `(num_envs, 6)`, C order, finite.
    fn checked_actions<'a>(&self, actions: &'a PyReadonlyArray2<'_, f64>) -> PyResult<&'a [f64]> {
        let n = self.shared.len();
        let shape = actions.shape();
        if shape != [n, 6] {
            return Err(PyValueError::new_err(format!(
                "actions: shape ({}, {}), expected (num_envs, 6) = ({n}, 6)",
                shape[0], shape[1]
            )));
        }
        let a = actions.as_slice().map_err(|_| {
            PyValueError::new_err("actions: must be a C-contiguous (num_envs, 6) array")
        })?;
        if let Some(k) = a.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "actions[{}]: {:?} must be finite",
                k / 6,
                &a[6 * (k / 6)..6 * (k / 6) + 6]
            )));
        }
        Ok(a)
    }

    /// Every copy to be stepped (not reset) is still running.
    fn check_running(&self, reset: &[bool]) -> PyResult<()> {
        let shared = &self.shared;
        if let Some(i) = (0..shared.len()).find(|&i| !reset[i] && shared.slot(i).copy.is_over()) {
            return Err(PyRuntimeError::new_err(format!(
                "copy {i}: the episode is over ({}); reset it",
                shared.slot(i).copy.stop_reason()
            )));
        }
        Ok(())
    }

    fn check_len(&self, what: &str, n: usize) -> PyResult<()> {
        if n != self.shared.len() {
            return Err(PyValueError::new_err(format!(
                "{what}: {n} values, expected num_envs = {}",
                self.shared.len()
            )));
        }
        Ok(())
    }
}

#[pymethods]
impl GraspBatch {
    /// `num_envs` copies of `scene`'s grasp task, stepped on `threads` threads (default: one
    /// per core, at most one per copy and [`uam_run::limits::MAX_JOBS_PER_CORE`] per core; 1
    /// steps on the calling thread), with the ranges of `randomize` (`{key: (low, high)}`,
    /// `randomization.rs`) drawn at every reset. `num_envs` is refused, before anything is
    /// allocated, where the copies' estimated memory ([`copy_bytes`]) exceeds
    /// [`uam_run::limits::MAX_BATCH_BYTES`].
    #[new]
    #[pyo3(signature = (scene, num_envs, action, residual_scale, position_weight, attitude_weight, saturation_penalty, hold_bonus, threads=None, randomize=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scene: &Bound<'_, PyAny>,
        num_envs: &Bound<'_, PyAny>,
        action: &Bound<'_, PyAny>,
        residual_scale: &Bound<'_, PyAny>,
        position_weight: &Bound<'_, PyAny>,
        attitude_weight: &Bound<'_, PyAny>,
        saturation_penalty: &Bound<'_, PyAny>,
        hold_bonus: &Bound<'_, PyAny>,
        threads: Option<&Bound<'_, PyAny>>,
        randomize: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let scene = scene_arg("scene", scene)?.get();
        let num_envs = integer("num_envs", num_envs, 1, u64::MAX)?;
        let action = text_or("action", Some(action), "")?;
        let mode = ActionMode::parse(&action).map_err(PyValueError::new_err)?;
        let residual_scale = real("residual_scale", residual_scale)?;
        if !(residual_scale > 0.0 && residual_scale.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "residual_scale {residual_scale}: must be a positive number"
            )));
        }
        let mut weights = [0.0; 4];
        for ((name, v), w) in [
            ("position_weight", position_weight),
            ("attitude_weight", attitude_weight),
            ("saturation_penalty", saturation_penalty),
            ("hold_bonus", hold_bonus),
        ]
        .into_iter()
        .zip(&mut weights)
        {
            *w = real(name, v)?;
            if !w.is_finite() {
                return Err(PyValueError::new_err(format!("{name} {w}: must be finite")));
            }
        }
        let [
            position_weight,
            attitude_weight,
            saturation_penalty,
            hold_bonus,
        ] = weights;
        let requested_threads = opt_count("threads", threads, 1, usize::MAX)?;
        let randomize = match randomize.filter(|r| !r.is_none()) {
            None => None,
            Some(r) => Some(r.cast::<PyDict>().map_err(|_| {
                PyValueError::new_err(format!(
                    "randomize: expected a dict of (low, high) ranges, got {}",
                    shown(r)
                ))
            })?),
        };
        let prepared = scene.prepared.clone();
        let randomization = Some(Randomization::parse(randomize, &prepared)?)
            .filter(|r| !r.is_empty())
            .map(Arc::new);
        let width = randomization.as_ref().map_or(0, |r| r.len());
        // The size, from the counts alone: nothing of the copies is allocated before this.
        let n = uam_run::limits::batch_copies("num_envs", num_envs, copy_bytes(&prepared, width))
            .or_value_error()?;
        let n = usize::try_from(n).map_err(|_| {
            PyValueError::new_err(format!("num_envs {n}: more than this platform can count"))
        })?;
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let (threads, _) = uam_run::limits::jobs(requested_threads.unwrap_or(0), n, cores);
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads - 1)
                    .thread_name(|i| format!("uam-vecenv-{i}"))
                    .build()
                    .or_value_error()?,
            )
        } else {
            None
        };
        let randomized_names = randomization.as_ref().map_or_else(Vec::new, |r| r.names());
        let copies = py
            .detach(|| {
                (0..n)
                    .map(|_| GraspCopy::new(Arc::clone(&prepared), randomization.clone()))
                    .collect::<anyhow::Result<Vec<_>>>()
            })
            .or_value_error()?;
        let buffers = Buffers {
            observations: PyArray2::zeros(py, [n, OBSERVATION_LEN], false).unbind(),
            rewards: PyArray1::zeros(py, n, false).unbind(),
            terminated: PyArray1::zeros(py, n, false).unbind(),
            truncated: PyArray1::zeros(py, n, false).unbind(),
            time: PyArray1::zeros(py, n, false).unbind(),
            position_error: PyArray1::zeros(py, n, false).unbind(),
            attitude_error: PyArray1::zeros(py, n, false).unbind(),
            saturated: PyArray1::zeros(py, n, false).unbind(),
            held: PyArray1::zeros(py, n, false).unbind(),
            dropped: PyArray1::zeros(py, n, false).unbind(),
            stop: PyArray1::zeros(py, n, false).unbind(),
            reset: PyArray1::zeros(py, n, false).unbind(),
            seed: PyArray1::zeros(py, n, false).unbind(),
            terminal: PyArray2::zeros(py, [n, OBSERVATION_LEN], false).unbind(),
            randomized: PyArray2::zeros(py, [n, width], false).unbind(),
        };
        let task = Task {
            mode,
            residual_scale,
            position_weight,
            attitude_weight,
            saturation_penalty,
            hold_bonus,
        };
        let batch = Batch {
            task,
            threads,
            shared: Shared::new(copies, threads, task),
            awake: Arc::new(AtomicBool::new(false)),
            outcomes: vec![Outcome::default(); n],
            was_reset: vec![false; n],
            pool,
            buffers,
            randomized_names,
        };
        Ok(Self {
            batch: ThreadBound::new(
                "uam environment (AerialGraspEnv, VecEnv or sb3.VecEnv)",
                batch,
            ),
        })
    }

    /// The estimated memory of one copy of `scene`'s task with `randomized` randomized
    /// values (bytes): what `num_envs` is checked against before anything is allocated.
    #[staticmethod]
    #[pyo3(signature = (scene, randomized=None))]
    fn copy_bytes(
        scene: &Bound<'_, PyAny>,
        randomized: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<u64> {
        let scene = scene_arg("scene", scene)?.get();
        let randomized = usize_or("randomized", randomized, 0)?;
        Ok(copy_bytes(&scene.prepared, randomized))
    }

    /// Resets every copy, copy i with `seeds[i]`; the observations (and `time`, `seed`) are
    /// in the arrays afterwards.
    fn reset(&self, py: Python<'_>, seeds: PyReadonlyArray1<'_, u64>) -> PyResult<()> {
        let mut b = self.batch.get()?;
        let seeds = seeds.as_slice().or_value_error()?;
        b.check_len("seeds", seeds.len())?;
        let n = b.shared.len();
        let actions = vec![0.0; 6 * n];
        let reset = vec![true; n];
        b.run(py, &actions, &reset, seeds, false).map(|_| ())
    }

    /// One control period of every copy with `actions` (`(num_envs, 6)` float64, C order,
    /// finite; each clipped to [-1, 1]), except the copies where `reset` is true: those start
    /// a new episode with `seeds[i]` instead (their action is ignored, their reward 0).
    /// Returns `(copies reset, copies that ended)` (the counts of `was_reset` and of
    /// `terminated | truncated`).
    fn step(
        &self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, f64>,
        reset: PyReadonlyArray1<'_, bool>,
        seeds: PyReadonlyArray1<'_, u64>,
    ) -> PyResult<(usize, usize)> {
        let mut b = self.batch.get()?;
        let a = b.checked_actions(&actions)?;
        let reset = reset.as_slice().or_value_error()?;
        let seeds = seeds.as_slice().or_value_error()?;
        b.check_len("reset", reset.len())?;
        b.check_len("seeds", seeds.len())?;
        b.check_running(reset)?;
        b.run(py, a, reset, seeds, false)
    }

    /// One control period of every copy with `actions` (as `step`); a copy whose episode
    /// ends in it leaves its last observation in `terminal_observations` and starts the next
    /// episode with `seeds[i]` at once (Stable-Baselines3's convention: `was_reset` says
    /// which; the rewards, ends and errors are the step's, the observations, `time`, `seed`
    /// and `randomized` the new episode's). Returns `(copies reset, copies that ended)`, as
    /// `step`.
    fn step_autoreset(
        &self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, f64>,
        seeds: PyReadonlyArray1<'_, u64>,
    ) -> PyResult<(usize, usize)> {
        let mut b = self.batch.get()?;
        let a = b.checked_actions(&actions)?;
        let seeds = seeds.as_slice().or_value_error()?;
        b.check_len("seeds", seeds.len())?;
        let reset = vec![false; b.shared.len()];
        b.check_running(&reset)?;
        b.run(py, a, &reset, seeds, true)
    }

    /// Copies in the batch.
    #[getter]
    fn num_envs(&self) -> PyResult<usize> {
        Ok(self.batch.get()?.shared.len())
    }

    /// Threads a step runs on.
    #[getter]
    fn threads(&self) -> PyResult<usize> {
        Ok(self.batch.get()?.threads)
    }

    /// Why copy `i`'s episode ended (empty while running).
    fn stop_reason(&self, i: &Bound<'_, PyAny>) -> PyResult<String> {
        let b = self.batch.get()?;
        let n = b.shared.len();
        let i = integer("i", i, 0, n as u64 - 1)? as usize;
        Ok(b.shared.slot(i).copy.stop_reason().to_owned())
    }

    /// The names of the stop codes 0.. in `stop` (-1: running).
    #[classattr]
    #[allow(non_snake_case)]
    fn STOP_KINDS() -> Vec<&'static str> {
        STOP_KINDS.to_vec()
    }

    /// `(num_envs, 37)` float32: the observations.
    #[getter]
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Ok(self.batch.get()?.buffers.observations.bind(py).clone())
    }
    /// Rewards of the last step.
    #[getter]
    fn rewards<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.batch.get()?.buffers.rewards.bind(py).clone())
    }
    /// Which copies terminated in the last step.
    #[getter]
    fn terminated<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.terminated.bind(py).clone())
    }
    /// Which copies were truncated (reached the duration) in the last step.
    #[getter]
    fn truncated<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.truncated.bind(py).clone())
    }
    /// Simulated time of each observation (s).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.batch.get()?.buffers.time.bind(py).clone())
    }
    /// End-effector position errors (m).
    #[getter]
    fn position_error_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.batch.get()?.buffers.position_error.bind(py).clone())
    }
    /// End-effector attitude errors (rad).
    #[getter]
    fn attitude_error_rad<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.batch.get()?.buffers.attitude_error.bind(py).clone())
    }
    /// Whether an input was at its limit in the last step.
    #[getter]
    fn saturated<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.saturated.bind(py).clone())
    }
    /// Whether the gripper holds the payload.
    #[getter]
    fn held<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.held.bind(py).clone())
    }
    /// Whether the payload, once held, was dropped with the gripper closed.
    #[getter]
    fn dropped<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.dropped.bind(py).clone())
    }
    /// How each episode ended: an index into `STOP_KINDS`, -1 while running.
    #[getter]
    fn stop<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<i8>>> {
        Ok(self.batch.get()?.buffers.stop.bind(py).clone())
    }
    /// `(num_envs, len)` float64: each copy's randomized values of its current episode, in the
    /// columns of `randomized_names`.
    #[getter]
    fn randomized<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        Ok(self.batch.get()?.buffers.randomized.bind(py).clone())
    }
    /// The randomized keys, `(name, width)` each, in the order of `randomized`'s columns.
    #[getter]
    fn randomized_names(&self) -> PyResult<Vec<(&'static str, usize)>> {
        Ok(self.batch.get()?.randomized_names.clone())
    }
    /// `(num_envs, 37)` float32: the last observations of the copies that ended in the last
    /// `step_autoreset` (the rows of the others are stale).
    #[getter]
    fn terminal_observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Ok(self.batch.get()?.buffers.terminal.bind(py).clone())
    }
    /// Which copies were reset (not stepped) in the last call.
    #[getter]
    fn was_reset<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(self.batch.get()?.buffers.reset.bind(py).clone())
    }
    /// The seed of each copy's current episode.
    #[getter]
    fn seed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u64>>> {
        Ok(self.batch.get()?.buffers.seed.bind(py).clone())
    }
}
