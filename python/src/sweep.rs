//! `uam.sweep`: seeds x controllers x varied values of a scene, run in parallel with the
//! interpreter released (the `uam sweep` of the CLI, its folder and resume included); the rows
//! come back as columns.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use uam_control::ControllerKind;
use uam_run::gains::LoadedGains;
use uam_study::batch;
use uam_study::run_table::{Metric, RunRow};
use uam_study::sweep::SeedRange;
use uam_study::sweep_exec::{SweepRequest, SweepSetup};
use uam_study::vary::Vary;

use crate::convert::{opt_f64, opt_path, opt_text, opt_usize, path, path_list, text_or, texts};
use crate::errors::{OrValueError, value_error};
use crate::robot::{BUNDLED_DATA, BUNDLED_URDF};
use crate::scene::{controller_kind, engine_kind};

/// How often the main thread looks for the pool's end and for Ctrl-C.
const WATCH: Duration = Duration::from_millis(10);

/// The robot a sweep uses when neither the call nor the scene names one and the working
/// directory has no `robot/` (the CLI's default): the bundled robot, written into the sweep
/// folder so that the folder says what it ran.
fn robot_for(scene: &Path, out: &Path, robot: Option<PathBuf>) -> anyhow::Result<Option<PathBuf>> {
    if robot.is_some() {
        return Ok(robot);
    }
    let text = uam_run::scene::Scene::read_text(scene)?;
    let parsed = uam_run::scene::Scene::parse(&text, scene)?;
    if parsed.robot.is_some() || Path::new(uam_run::DEFAULT_ROBOT).is_file() {
        return Ok(None);
    }
    let dir = out.join("robot");
    {
        use uam_run::nofollow::{Expect, check_outputs};
        check_outputs(&[(dir.clone(), Expect::Folder)])?;
    }
    uam_run::nofollow::create_dir_all(&dir)?;
    let urdf = dir.join("aerial_manipulator.urdf");
    uam_run::output::write_atomic(&urdf, BUNDLED_URDF.as_bytes())?;
    uam_run::output::write_atomic(
        &dir.join("aerial_manipulator.toml"),
        BUNDLED_DATA.as_bytes(),
    )?;
    Ok(Some(urdf))
}

fn rows_to_columns<'py>(
    py: Python<'py>,
    keys: &[String],
    rows: &[RunRow],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let strings = |f: &dyn Fn(&RunRow) -> String| -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, rows.iter().map(f))
    };
    d.set_item("run_id", strings(&|r| r.run_id.clone())?)?;
    d.set_item(
        "seed",
        numpy::PyArray1::from_vec(py, rows.iter().map(|r| r.seed).collect::<Vec<u64>>()),
    )?;
    d.set_item("controller", strings(&|r| r.controller.name().to_string())?)?;
    d.set_item("engine", strings(&|r| r.engine.name().to_string())?)?;
    for (i, k) in keys.iter().enumerate() {
        let v: Vec<f64> = rows.iter().map(|r| r.values[i]).collect();
        d.set_item(k, numpy::PyArray1::from_vec(py, v))?;
    }
    for (i, m) in Metric::all().into_iter().enumerate() {
        let v: Vec<f64> = rows
            .iter()
            .map(|r| r.metrics[i].unwrap_or(f64::NAN))
            .collect();
        d.set_item(m.name(), numpy::PyArray1::from_vec(py, v))?;
        if m == Metric::Complete {
            d.set_item("stop", strings(&|r| r.stop.name().to_string())?)?;
        }
    }
    Ok(d)
}

/// Runs a sweep into `out` (made if missing; an existing folder of the same sweep resumes)
/// and returns `(columns, error)`: the rows of every finished run by column name, in run-id
/// order, and the `KeyboardInterrupt` that stopped it early, if one did.
#[pyfunction]
#[pyo3(signature = (scene, out, seeds, controllers, jobs=None, engine=None, duration=None, vary=None, gains_flc=None, gains_pd=None, robot=None, package_paths=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
    seeds: &Bound<'py, PyAny>,
    controllers: &Bound<'py, PyAny>,
    jobs: Option<&Bound<'py, PyAny>>,
    engine: Option<&Bound<'py, PyAny>>,
    duration: Option<&Bound<'py, PyAny>>,
    vary: Option<&Bound<'py, PyAny>>,
    gains_flc: Option<&Bound<'py, PyAny>>,
    gains_pd: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    package_paths: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Option<PyErr>)> {
    let scene = path("scene", scene)?;
    let out = path("out", out)?;
    let jobs = opt_usize("jobs", jobs)?;
    let duration = opt_f64("duration", duration)?;
    let seeds = SeedRange::parse(&text_or("seeds", Some(seeds), "")?)
        .map_err(|e| anyhow::anyhow!("seeds: {e}"))
        .or_value_error()?;
    // Named after the Python wrapper's `controller` (one name or a list of names).
    let controllers = texts("controller", Some(controllers))?
        .iter()
        .map(|c| controller_kind(c))
        .collect::<anyhow::Result<Vec<_>>>()
        .or_value_error()?;
    if controllers.is_empty() {
        return Err(value_error(anyhow::anyhow!(
            "controllers: name at least one"
        )));
    }
    let engine = opt_text("engine", engine)?
        .map(|e| engine_kind(&e))
        .transpose()
        .or_value_error()?;
    let vary = texts("vary", vary)?
        .iter()
        .map(|v| Vary::parse(v).map_err(anyhow::Error::from))
        .collect::<anyhow::Result<Vec<_>>>()
        .or_value_error()?;
    let gains_flc = opt_path("gains_flc", gains_flc)?;
    let gains_pd = opt_path("gains_pd", gains_pd)?;
    let robot = opt_path("robot", robot)?;
    let package_paths = path_list("package_paths", package_paths)?;
    // `gains_flc`, `gains_pd`: the gains of the paper's pair's runs.
    let mut gains = std::collections::BTreeMap::new();
    for (kind, file) in ControllerKind::PAPER_PAIR
        .into_iter()
        .zip([gains_flc, gains_pd])
    {
        if let Some(f) = file {
            gains.insert(kind, LoadedGains::read(&f).or_value_error()?);
        }
    }
    std::fs::create_dir_all(&out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))
        .or_value_error()?;
    let robot = robot_for(&scene, &out, robot).or_value_error()?;
    let req = SweepRequest {
        scene,
        out: out.clone(),
        seeds,
        controllers,
        engine,
        duration,
        robot,
        package_paths,
        vary,
        gains,
        shard: None,
        keep_runs: false,
        command: vec!["uam.sweep (Python)".into()],
    };
    let requested = jobs.unwrap_or(0);
    let stop = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let (keys, result) = py.detach(|| {
        let mut setup = match SweepSetup::prepare(&req) {
            Ok(s) => s,
            Err(e) => return (Vec::new(), Err(e)),
        };
        // Capped to the runs and the cores as the CLI's --jobs is.
        let pool = match batch::pool(requested, setup.pending()) {
            Ok((pool, _, _)) => pool,
            Err(e) => return (Vec::new(), Err(e)),
        };
        let keys: Vec<String> = req.vary.iter().map(|v| v.key.clone()).collect();
        let check = || {
            stop.load(Ordering::Relaxed)
                .then(|| "interrupted by KeyboardInterrupt".to_string())
        };
        let result = std::thread::scope(|s| {
            let h = s.spawn(|| {
                setup
                    .execute(&req.out, &pool, &check, &|_| {})
                    .map(|_| setup.store.rows())
            });
            // The main thread watches for Ctrl-C while the pool runs.
            while !h.is_finished() {
                std::thread::sleep(WATCH);
                if raised.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    raised = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            h.join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("a sweep thread panicked")))
        });
        (keys, result)
    });
    let rows = result.or_value_error()?;
    Ok((rows_to_columns(py, &keys, &rows)?, raised))
}
