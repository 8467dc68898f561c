//! `uam.run`: a whole run of a scene, with its built-in controller (exactly `uam run`'s run)
//! or a Python callable `controller(measurement, reference) -> u` called every period.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_model::Vector6;
use uam_model::interface::{ControlOutput, Diagnostics};
use uam_model::record::Frame;
use uam_run::simulate::{Prepared, build, simulate};
use uam_run::summary::RunSummary;
use uam_run::timeseries;
use uam_sim::episode::Observation;
use uam_sim::run_types::{RunObserver, RunOutput, StopRequest};
use uam_sim::runner::run_with;

use crate::convert::{flag_or, opt_text, vector};
use crate::errors::OrValueError;
use crate::scene::scene_arg;
use crate::signals::SignalCheck;
use crate::types::{Measurement, Reference};

/// The frames of a run as columns (in the order of `timeseries.csv`), and Ctrl-C.
struct Collect {
    columns: Option<Vec<Vec<f64>>>,
    /// Whether the rows carry the rotor speed columns (`actuators = "dynamic"`).
    rotor_speeds: bool,
    signals: SignalCheck,
}

impl Collect {
    fn new(keep: bool, rotor_speeds: bool) -> Self {
        Self {
            columns: keep.then(|| vec![Vec::new(); timeseries::columns_with(rotor_speeds).len()]),
            rotor_speeds,
            signals: SignalCheck::new(),
        }
    }
}

impl RunObserver for Collect {
    fn frame(&mut self, _step: u64, frame: &Frame) {
        if let Some(cols) = &mut self.columns {
            let mut i = 0;
            timeseries::for_each_value_with(frame, self.rotor_speeds, |v| {
                cols[i].push(v);
                i += 1;
            });
        }
    }

    fn poll(&mut self) -> Option<StopRequest> {
        self.signals
            .interrupted()
            .then(|| StopRequest::Interrupt("interrupted by KeyboardInterrupt".into()))
    }
}

/// Diagnostics of a command from outside the built-in controller: the reference attitude as
/// the desired one, no disturbance estimate, saturated when the engine's clamp changes `u`.
pub(crate) fn outside_diagnostics(p: &Prepared, o: &Observation, u: &Vector6) -> Diagnostics {
    let q = &o.reference.reference.q;
    Diagnostics {
        theta_des: q[4],
        phi_des: q[5],
        saturated: p.robot.clamp_inputs(u) != *u,
        ..Diagnostics::default()
    }
}

/// Calls the Python controller for one observation.
fn call(f: &Bound<'_, PyAny>, o: &Observation) -> PyResult<Vector6> {
    let u = f.call1((
        Measurement { m: o.measurement },
        Reference { r: o.reference },
    ))?;
    let u = vector::<6>("controller's return value", &u)?;
    Ok(Vector6::from_column_slice(&u))
}

/// A run with a Python controller, called with the interpreter held.
fn run_python(
    p: &Prepared,
    f: &Bound<'_, PyAny>,
    observer: &mut Collect,
) -> PyResult<(RunOutput, Option<PyErr>)> {
    let (episode, _builtin) = build(p).or_value_error()?;
    let mut raised = None;
    let out = run_with(episode, observer, |o| match call(f, o) {
        Ok(u) => Ok(ControlOutput {
            u,
            diagnostics: outside_diagnostics(p, o, &u),
        }),
        Err(e) => {
            // Ctrl-C arrives as a `KeyboardInterrupt` raised inside the controller (the
            // interpreter runs its signal handlers there): the run was interrupted, it did
            // not fail.
            let stop = if e.is_instance_of::<PyKeyboardInterrupt>(f.py()) {
                StopRequest::Interrupt("interrupted by KeyboardInterrupt".into())
            } else {
                StopRequest::Failure(format!(
                    "the Python controller raised at t = {:.3} s",
                    o.time
                ))
            };
            raised = Some(e);
            Err(stop)
        }
    });
    Ok((out, raised))
}

/// Runs `scene`; returns `(summary_json, columns, error)`: the summary as `summary.json` has
/// it, the time series by column name (`None` if `timeseries=False`), and the exception that
/// ended the run early (`KeyboardInterrupt`, the controller's), raised by the Python wrapper
/// with the partial result attached. A Python `controller`'s run is called `name` in the
/// summary (default `python`).
#[pyfunction]
#[pyo3(signature = (scene, controller=None, timeseries=None, name=None))]
pub(crate) fn run<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    controller: Option<Bound<'py, PyAny>>,
    timeseries: Option<&Bound<'py, PyAny>>,
    name: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, Option<Bound<'py, PyDict>>, Option<PyErr>)> {
    let timeseries = flag_or("timeseries", timeseries, true)?;
    let name = opt_text("name", name)?;
    let controller = controller.filter(|c| !c.is_none());
    if let Some(c) = &controller
        && !c.is_callable()
    {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "controller: expected a callable controller(measurement, reference), got {}",
            crate::convert::shown(c)
        )));
    }
    let scene = scene_arg("scene", scene)?.get();
    let p = &*scene.prepared;
    let mut observer = Collect::new(timeseries, p.scene.actuators.is_dynamic());
    let (out, raised) = match &controller {
        Some(f) => run_python(p, f, &mut observer)?,
        None => {
            let out = py.detach(|| simulate(p, &mut observer)).or_value_error()?;
            (out, None)
        }
    };
    let raised = raised.or(observer.signals.error.take());
    let mut summary = RunSummary::new(p, &out);
    if controller.is_some() {
        summary.controller = name.unwrap_or_else(|| "python".into());
    }
    let json = serde_json::to_string(&summary).or_value_error()?;
    let columns = match observer.columns {
        Some(cols) => {
            let d = PyDict::new(py);
            let names = timeseries::columns_with(observer.rotor_speeds);
            for (name, values) in names.into_iter().zip(cols) {
                d.set_item(name, numpy::PyArray1::from_vec(py, values))?;
            }
            Some(d)
        }
        None => None,
    };
    Ok((json, columns, raised))
}

/// The comparison table of `uam compare` over runs already made: `names[i]` is the name of the
/// run whose `summary.json` text is `summaries[i]` (a built-in controller's name or a user's
/// own). Returns `(markdown, table_json)`, the table as `comparison.md` and `comparison.json`'s
/// `table` have it.
#[pyfunction]
pub(crate) fn compare_table(
    names: Vec<String>,
    summaries: Vec<String>,
) -> PyResult<(String, String)> {
    if names.len() != summaries.len() || names.len() < 2 {
        return Err(crate::errors::value_error(anyhow::anyhow!(
            "controllers: a comparison needs two or more runs, one name each"
        )));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(crate::errors::value_error(anyhow::anyhow!(
                "controllers: `{n}` is named twice"
            )));
        }
    }
    let parsed = summaries
        .iter()
        .map(|s| serde_json::from_str::<RunSummary>(s))
        .collect::<Result<Vec<_>, _>>()
        .or_value_error()?;
    let runs: Vec<(&str, &RunSummary)> = names
        .iter()
        .map(String::as_str)
        .zip(parsed.iter())
        .collect();
    let t = uam_run::compare::table(&runs);
    let json = serde_json::to_string(&t).or_value_error()?;
    Ok((t.markdown(), json))
}
