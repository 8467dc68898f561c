//! `uam.run_any`: a run of any robot (a URDF and its robot data file) from a scene of any
//! robot, exactly `uam run SCENE --robot URDF [--data FILE] --out DIR`'s run
//! ([`uam_run::any_run`]): the folder written as the CLI writes it, then its `timeseries.csv`
//! read back by the model's column names.

use std::path::Path;

use anyhow::Context;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_model::aerial_robot::AerialRobot;
use uam_model::robot::PackagePath;
use uam_run::any_run::{AnyOverrides, AnyPrepared, prepare_any, run_any_into};
use uam_run::run_folder::{FolderError, FolderObserver};
use uam_run::timeseries::{self, TIMESERIES_FILE};
use uam_sim::run_types::StopRequest;

use crate::convert::{opt_f64, opt_path, opt_text, opt_u64, path, path_list};
use crate::errors::{OrValueError, value_error};
use crate::scene::engine_kind;
use crate::signals::SignalCheck;

/// Ctrl-C while the run runs (the interpreter asked at most every 50 ms).
struct Signals(SignalCheck);

impl FolderObserver for Signals {
    fn poll(&mut self) -> Option<StopRequest> {
        self.0
            .interrupted()
            .then(|| StopRequest::Interrupt("interrupted by KeyboardInterrupt".into()))
    }
}

/// Loads the robot and the scene with their overrides, as `uam run` does before a run of any
/// robot starts (`uam.run_any`, `uam.AnySim`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn load(
    scene: &Path,
    robot: &Path,
    data: Option<&Path>,
    packages: &PackagePath,
    seed: Option<u64>,
    duration: Option<f64>,
    engine: Option<&str>,
    controller: Option<String>,
    gains: Option<std::path::PathBuf>,
) -> anyhow::Result<AnyPrepared> {
    let engine = engine.map(engine_kind).transpose()?;
    let data_path = data.map_or_else(|| robot.with_extension("toml"), Path::to_path_buf);
    let loaded =
        AerialRobot::load_with(robot, Some(&data_path), packages).with_context(|| match data {
            Some(d) => format!("robot {} with data {}", robot.display(), d.display()),
            None => format!("robot {}", robot.display()),
        })?;
    let overrides = AnyOverrides {
        seed,
        duration,
        engine,
        controller,
        gains,
    };
    prepare_any(scene, loaded, robot, &data_path, &overrides)
}

/// Runs the scene of any robot `scene` flown by the robot `robot` (a URDF; its robot data
/// file `data`, `None`: the URDF's path with `.toml`; meshes searched in `package_paths`,
/// then `ROS_PACKAGE_PATH`) into the folder `out`, with the overrides `seed`, `duration` (s),
/// `engine`, `controller` (`dob-pd`, `dob-flc`, `dob-task`) and `gains` (a gains file of any
/// robot, `uam run --gains`'s), the interpreter released. Returns `(summary_json, columns, error)`: the
/// folder's `summary.json`, its `timeseries.csv` by column name (the model's names), and the
/// `KeyboardInterrupt` that stopped it early, if one did.
#[pyfunction]
#[pyo3(signature = (scene, robot, out, data=None, package_paths=None, seed=None, duration=None, engine=None, controller=None, gains=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_any<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    robot: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
    data: Option<&Bound<'py, PyAny>>,
    package_paths: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    duration: Option<&Bound<'py, PyAny>>,
    engine: Option<&Bound<'py, PyAny>>,
    controller: Option<&Bound<'py, PyAny>>,
    gains: Option<&Bound<'py, PyAny>>,
) -> PyResult<(String, Bound<'py, PyDict>, Option<PyErr>)> {
    let scene = path("scene", scene)?;
    let robot = path("robot", robot)?;
    let out = path("out", out)?;
    let data = opt_path("data", data)?;
    let packages = PackagePath::from_env(&path_list("package_paths", package_paths)?);
    let seed = opt_u64("seed", seed)?;
    let duration = opt_f64("duration", duration)?;
    let engine = opt_text("engine", engine)?;
    let controller = opt_text("controller", controller)?;
    let gains = opt_path("gains", gains)?;
    let p = load(
        &scene,
        &robot,
        data.as_deref(),
        &packages,
        seed,
        duration,
        engine.as_deref(),
        controller,
        gains,
    )
    .and_then(|p| p.check_outputs(&out, &[]).map(|()| p))
    .or_value_error()?;
    let mut signals = Signals(SignalCheck::new());
    let finished = py.detach(|| run_any_into(&p, &out, "python uam.run_any", &mut signals));
    let summary = finished.map_err(|e| match e {
        FolderError::Usage(e) => value_error(e),
        FolderError::Output(m) => pyo3::exceptions::PyOSError::new_err(m),
    })?;
    let json = serde_json::to_string(&summary.summary).or_value_error()?;
    // The CSV read back by the model's column names (an empty cell reads as NaN).
    let names = p.columns();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let rows =
        timeseries::read_columns(&out.join(TIMESERIES_FILE), &names, None).or_value_error()?;
    let d = PyDict::new(py);
    for (c, name) in names.iter().enumerate() {
        let values: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        d.set_item(name, numpy::PyArray1::from_vec(py, values))?;
    }
    Ok((json, d, signals.0.error.take()))
}
