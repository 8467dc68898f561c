//! `uam.study` and `uam.tune`: the CLI's `uam study` and `uam tune`, the same library drivers
//! (`uam_study::study_driver::run_study`, `uam_study::tune_driver::run_tune`) run with the
//! interpreter released; they return the folder's `study.json` / `tune.json` as text.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_run::gains::LoadedGains;
use uam_study::batch::StopCheck;
use uam_study::driver::{DriverError, Silent};
use uam_study::study::Lineup;
use uam_study::study_driver::{StudyRequest, run_study};
use uam_study::sweep::SeedRange;
use uam_study::tune_driver::{TuneRequest, run_tune};
use uam_study::vary::Vary;

use crate::convert::{
    f64_or, flag_or, opt_f64, opt_path, opt_text, path, path_list, shown, text_or, texts, u64_or,
    usize_or,
};
use crate::errors::{OrValueError, value_error};
use crate::scene::{controller_kind, engine_kind};

/// How often the main thread looks for the work's end and for Ctrl-C.
const WATCH: Duration = Duration::from_millis(10);

/// Runs `work` with the interpreter released, its stop check set by Ctrl-C (which the main
/// thread watches for); returns its result and the `KeyboardInterrupt`, if one came.
fn detached<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(StopCheck<'_>) -> T + Send,
) -> (T, Option<PyErr>) {
    let stop = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let out = py.detach(|| {
        let check = || {
            stop.load(Ordering::Relaxed)
                .then(|| "interrupted by KeyboardInterrupt".to_string())
        };
        std::thread::scope(|s| {
            let h = s.spawn(|| work(&check));
            while !h.is_finished() {
                std::thread::sleep(WATCH);
                if raised.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    raised = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
        })
    });
    (out, raised)
}

/// A driver's end as Python sees it: the report's text, or the `KeyboardInterrupt` (with no
/// report: the folder keeps what was done and the same call resumes), or a `ValueError` (an
/// `OSError` for an output that failed after the work started).
fn ended(
    result: Result<String, DriverError>,
    raised: Option<PyErr>,
) -> PyResult<(Option<String>, Option<PyErr>)> {
    match (result, raised) {
        (Ok(text), raised) => Ok((Some(text), raised)),
        (Err(DriverError::Interrupted(_)), Some(e)) => Ok((None, Some(e))),
        (Err(DriverError::Interrupted(m)), None) => Err(value_error(anyhow::anyhow!(m))),
        (Err(DriverError::Usage(e)), _) => Err(value_error(e)),
        (Err(DriverError::Output(e)), _) => Err(pyo3::exceptions::PyOSError::new_err(format!(
            "output failed: {e:#}"
        ))),
    }
}

fn seed_range(what: &str, s: &str) -> PyResult<SeedRange> {
    SeedRange::parse(s)
        .map_err(|e| anyhow::anyhow!("{what}: {e}"))
        .or_value_error()
}

fn varied(vary: &[String]) -> PyResult<Vec<Vary>> {
    vary.iter()
        .map(|v| Vary::parse(v).map_err(anyhow::Error::from))
        .collect::<anyhow::Result<Vec<_>>>()
        .or_value_error()
}

/// `controllers` as a list of names, where given.
fn given_texts(controllers: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<String>>> {
    match controllers.filter(|c| !c.is_none()) {
        None => Ok(None),
        Some(c) => Ok(Some(texts("controllers", Some(c))?)),
    }
}

/// `gains`: a dict from a controller's name to a gains file, read.
fn gains_files(
    gains: Option<&Bound<'_, PyAny>>,
    lineup: &Lineup,
) -> PyResult<BTreeMap<uam_control::ControllerKind, LoadedGains>> {
    let mut loaded = BTreeMap::new();
    let Some(gains) = gains.filter(|g| !g.is_none()) else {
        return Ok(loaded);
    };
    let dict = gains.cast::<PyDict>().map_err(|_| {
        PyValueError::new_err(format!(
            "gains: expected a dict from a controller's name to a gains file, got {}",
            shown(gains)
        ))
    })?;
    for (name, file) in dict.iter() {
        let name = text_or("gains (a key)", Some(&name), "")?;
        let file = path(&format!("gains[{name:?}]"), &file)?;
        let k = controller_kind(&name).or_value_error()?;
        if !lineup.controllers.contains(&k) {
            return Err(value_error(anyhow::anyhow!(
                "gains: {name} is not among the controllers"
            )));
        }
        loaded.insert(k, LoadedGains::read(&file).or_value_error()?);
    }
    Ok(loaded)
}

/// Runs (or resumes) a paired study into `out` and returns `(study_json, error)`: the text of
/// `study.json`, and the `KeyboardInterrupt` that stopped it early, if one did (then the text
/// is `None`). Every argument goes through `convert.rs`'s checks (a `ValueError` naming it);
/// `None` is the CLI's default (`resamples` 10000, `bootstrap_seed` 1, `alpha` 0.05, `margin`
/// 2 %).
#[pyfunction]
#[pyo3(signature = (scene, out, seeds, controllers=None, baseline=None, gains=None, jobs=None, engine=None, duration=None, robot=None, package_paths=None, resamples=None, bootstrap_seed=None, alpha=None, margin=None, vary=None, data=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn study<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
    seeds: &Bound<'py, PyAny>,
    controllers: Option<&Bound<'py, PyAny>>,
    baseline: Option<&Bound<'py, PyAny>>,
    gains: Option<&Bound<'py, PyAny>>,
    jobs: Option<&Bound<'py, PyAny>>,
    engine: Option<&Bound<'py, PyAny>>,
    duration: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    package_paths: Option<&Bound<'py, PyAny>>,
    resamples: Option<&Bound<'py, PyAny>>,
    bootstrap_seed: Option<&Bound<'py, PyAny>>,
    alpha: Option<&Bound<'py, PyAny>>,
    margin: Option<&Bound<'py, PyAny>>,
    vary: Option<&Bound<'py, PyAny>>,
    data: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Option<String>, Option<PyErr>)> {
    let scene = path("scene", scene)?;
    let out = path("out", out)?;
    let jobs = usize_or("jobs", jobs, 0)?;
    let duration = opt_f64("duration", duration)?;
    let seeds = seed_range("seeds", &text_or("seeds", Some(seeds), "")?)?;
    let text = uam_run::scene::Scene::read_text(&scene).or_value_error()?;
    if uam_run::scene::any_robot::is_any_robot_scene(&text) {
        if opt_text("baseline", baseline)?.is_some() || !texts("vary", vary)?.is_empty() {
            return Err(value_error(anyhow::anyhow!(
                "baseline, vary: not yet in a study of a scene of any robot (its baseline is \
                 the last arm)"
            )));
        }
        let Some(robot) = opt_path("robot", robot)? else {
            return Err(value_error(anyhow::anyhow!(
                "{}: a scene of any robot needs its robot: robot=URDF",
                scene.display()
            )));
        };
        let gains = match gains.filter(|g| !g.is_none()) {
            None => Vec::new(),
            Some(g) => {
                let dict = g.cast::<PyDict>().map_err(|_| {
                    PyValueError::new_err(format!(
                        "gains: expected a dict from a controller's name to a gains file, got {}",
                        shown(g)
                    ))
                })?;
                let mut out = Vec::new();
                for (name, file) in dict.iter() {
                    let name = text_or("gains (a key)", Some(&name), "")?;
                    let file = path(&format!("gains[{name:?}]"), &file)?;
                    out.push((name, file));
                }
                out
            }
        };
        let arms = uam_study::any_study::arms(
            &texts("controllers", controllers)?,
            &path_list("data", data)?,
            &robot.with_extension("toml"),
            &gains,
        )
        .or_value_error()?;
        let req = uam_study::any_study::AnyStudyRequest {
            scene,
            urdf: robot,
            packages: uam_model::robot::PackagePath::from_env(&path_list(
                "package_paths",
                package_paths,
            )?),
            arms,
            seeds: seeds.start..seeds.end,
            duration,
            engine: opt_text("engine", engine)?
                .map(|e| engine_kind(&e))
                .transpose()
                .or_value_error()?,
            jobs,
            out,
            options: uam_study::study::StudyOptions {
                resamples: usize_or("resamples", resamples, 10_000)?,
                level: 0.95,
                alpha: f64_or("alpha", alpha, 0.05)?,
                bootstrap_seed: u64_or("bootstrap_seed", bootstrap_seed, 1)?,
                margin: f64_or("margin", margin, 2.0)? / 100.0,
            },
            command: "uam.study (Python)".into(),
        };
        let (result, raised) = detached(py, |stop| {
            uam_study::any_study::run_any_study(&req, stop, &|_, _| {})
                .and_then(|s| Ok(serde_json::to_string_pretty(&s)?))
        });
        return match (result, raised) {
            (Ok(text), raised) => Ok((Some(text), raised)),
            (Err(e), Some(raised)) if e.is::<uam_study::any_study::AnyStudyInterrupted>() => {
                Ok((None, Some(raised)))
            }
            (Err(e), _) if uam_run::output::is_output_failure(&e) => Err(
                pyo3::exceptions::PyOSError::new_err(format!("output failed: {e:#}")),
            ),
            (Err(e), _) => Err(value_error(e)),
        };
    }
    if !path_list("data", data)?.is_empty() {
        return Err(value_error(anyhow::anyhow!(
            "data: robot data files make the arms of a study of a scene of any robot \
             ([[body_waypoints]] or [tool]); {} is a scene of the paper robot",
            scene.display()
        )));
    }
    let names = match given_texts(controllers)? {
        Some(names) => names,
        None => uam_control::ControllerKind::PAPER_PAIR
            .iter()
            .map(|k| k.name().to_owned())
            .collect(),
    };
    let kinds = names
        .iter()
        .map(|c| controller_kind(c))
        .collect::<anyhow::Result<Vec<_>>>()
        .or_value_error()?;
    let baseline = opt_text("baseline", baseline)?
        .map(|b| controller_kind(&b))
        .transpose()
        .or_value_error()?;
    let lineup = Lineup::new(kinds, baseline)
        .map_err(|e| anyhow::anyhow!("controllers: {e}"))
        .or_value_error()?;
    let gains = gains_files(gains, &lineup)?;
    let req = StudyRequest {
        scene,
        out,
        engine: opt_text("engine", engine)?
            .map(|e| engine_kind(&e))
            .transpose()
            .or_value_error()?,
        duration,
        robot: opt_path("robot", robot)?,
        package_paths: path_list("package_paths", package_paths)?,
        jobs,
        seeds,
        lineup,
        gains,
        resamples: usize_or("resamples", resamples, 10_000)?,
        bootstrap_seed: u64_or("bootstrap_seed", bootstrap_seed, 1)?,
        alpha: f64_or("alpha", alpha, 0.05)?,
        margin_pct: f64_or("margin", margin, 2.0)?,
        vary: varied(&texts("vary", vary)?)?,
        command: vec!["uam.study (Python)".into()],
    };
    let (result, raised) = detached(py, |stop| {
        run_study(&req, stop, &Silent).and_then(|done| Ok(done.report.to_json()?))
    });
    ended(result, raised)
}

/// Tunes `controller`'s gains into `out` (or resumes a tuning there) and returns
/// `(tune_json, error)`: the text of `tune.json`, and the `KeyboardInterrupt` that stopped it
/// early, if one did (then the text is `None`; the best gains so far are in `gains.toml`).
/// Every argument goes through `convert.rs`'s checks (a `ValueError` naming it); `None` is
/// the CLI's default (`budget` 160, `particles` 16, `tol` 1e-3, `patience` 5, `restarts` 1,
/// `agree` 2 %, `max_factor` the CLI's, `seeds` 1000..1003, `holdout` 2000..2010,
/// `rapier_seeds` 2000..2003, `rapier` True, `engine` analytic, `seed` 1).
#[pyfunction]
#[pyo3(signature = (scene, out, controller, budget=None, particles=None, tol=None, patience=None, restarts=None, agree=None, max_factor=None, vary=None, seeds=None, holdout=None, rapier_seeds=None, rapier=None, engine=None, seed=None, duration=None, robot=None, package_paths=None, jobs=None, data=None, gains=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn tune<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    out: &Bound<'py, PyAny>,
    controller: &Bound<'py, PyAny>,
    budget: Option<&Bound<'py, PyAny>>,
    particles: Option<&Bound<'py, PyAny>>,
    tol: Option<&Bound<'py, PyAny>>,
    patience: Option<&Bound<'py, PyAny>>,
    restarts: Option<&Bound<'py, PyAny>>,
    agree: Option<&Bound<'py, PyAny>>,
    max_factor: Option<&Bound<'py, PyAny>>,
    vary: Option<&Bound<'py, PyAny>>,
    seeds: Option<&Bound<'py, PyAny>>,
    holdout: Option<&Bound<'py, PyAny>>,
    rapier_seeds: Option<&Bound<'py, PyAny>>,
    rapier: Option<&Bound<'py, PyAny>>,
    engine: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    duration: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    package_paths: Option<&Bound<'py, PyAny>>,
    jobs: Option<&Bound<'py, PyAny>>,
    data: Option<&Bound<'py, PyAny>>,
    gains: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Option<String>, Option<PyErr>)> {
    let range = |name: &str, v, default: &str| -> PyResult<SeedRange> {
        seed_range(name, &text_or(name, v, default)?)
    };
    let scene_path = path("scene", scene)?;
    let text = uam_run::scene::Scene::read_text(&scene_path).or_value_error()?;
    let data = opt_path("data", data)?;
    let gains = opt_path("gains", gains)?;
    if uam_run::scene::any_robot::is_any_robot_scene(&text) {
        // A scene of any robot: `uam tune SCENE --robot URDF`'s tuning (any_tune).
        if !texts("vary", vary)?.is_empty() {
            return Err(value_error(anyhow::anyhow!(
                "vary: not yet in a tuning of a scene of any robot (it tunes on seeds)"
            )));
        }
        let Some(urdf) = opt_path("robot", robot)? else {
            return Err(value_error(anyhow::anyhow!(
                "{}: a scene of any robot needs its robot: robot=URDF",
                scene_path.display()
            )));
        };
        let r = |name: &str, v, default: &str| -> PyResult<std::ops::Range<u64>> {
            let s = range(name, v, default)?;
            Ok(s.start..s.end)
        };
        let particles = usize_or("particles", particles, 16)?;
        let req = uam_study::any_tune::AnyTuneRequest {
            scene: scene_path,
            data: data.unwrap_or_else(|| urdf.with_extension("toml")),
            urdf,
            packages: uam_model::robot::PackagePath::from_env(&path_list(
                "package_paths",
                package_paths,
            )?),
            controller: controller_kind(&text_or("controller", Some(controller), "")?)
                .or_value_error()?
                .name()
                .to_owned(),
            gains,
            seeds: r("seeds", seeds, "1000..1003")?,
            holdout: r("holdout", holdout, "2000..2010")?,
            rapier_seeds: if flag_or("rapier", rapier, true)? {
                Some(r("rapier_seeds", rapier_seeds, "2000..2003")?)
            } else {
                None
            },
            duration: opt_f64("duration", duration)?,
            engine: engine_kind(&text_or("engine", engine, "analytic")?).or_value_error()?,
            jobs: usize_or("jobs", jobs, 0)?,
            search: uam_study::tune_search::SearchOptions {
                budget: usize_or("budget", budget, 160)?,
                particles,
                seed: u64_or("seed", seed, 1)?,
                restarts: usize_or("restarts", restarts, 1)?,
                tol: f64_or("tol", tol, 1e-3)?,
                patience: usize_or("patience", patience, 5)?,
                initial_factor: uam_study::tune_search::INITIAL_FACTOR,
                max_factor: f64_or("max_factor", max_factor, uam_study::tune_search::MAX_FACTOR)?,
            },
            agree: f64_or("agree", agree, 2.0)? / 100.0,
            out: path("out", out)?,
            command: String::new(),
        };
        let req = uam_study::any_tune::AnyTuneRequest {
            command: format!(
                "uam.tune({:?}, robot={:?}, data={:?}, controller={:?}, seeds=\"{}..{}\", \
                 holdout=\"{}..{}\", engine={:?}, budget={}, particles={}, restarts={}, seed={}, \
                 out={:?}) (Python)",
                req.scene.display().to_string(),
                req.urdf.display().to_string(),
                req.data.display().to_string(),
                req.controller,
                req.seeds.start,
                req.seeds.end,
                req.holdout.start,
                req.holdout.end,
                req.engine.name(),
                req.search.budget,
                req.search.particles,
                req.search.restarts,
                req.search.seed,
                req.out.display().to_string()
            ),
            ..req
        };
        let (result, raised) = detached(py, |stop| {
            uam_study::any_tune::run_any_tune(&req, stop, &|_| {})
                .and_then(|t| Ok(serde_json::to_string_pretty(&t)?))
        });
        return match (result, raised) {
            (Ok(text), raised) => Ok((Some(text), raised)),
            (Err(e), Some(raised)) if e.is::<uam_study::any_tune::AnyTuneInterrupted>() => {
                Ok((None, Some(raised)))
            }
            (Err(e), _) if uam_run::output::is_output_failure(&e) => Err(
                pyo3::exceptions::PyOSError::new_err(format!("output failed: {e:#}")),
            ),
            (Err(e), _) => Err(value_error(e)),
        };
    }
    for (given, name) in [(data.is_some(), "data"), (gains.is_some(), "gains")] {
        if given {
            return Err(value_error(anyhow::anyhow!(
                "{name}: only on a scene of any robot ([[body_waypoints]] or [tool]); {} is a \
                 scene of the paper robot",
                scene_path.display()
            )));
        }
    }
    let req = TuneRequest {
        scene: scene_path,
        controller: controller_kind(&text_or("controller", Some(controller), "")?)
            .or_value_error()?,
        out: path("out", out)?,
        budget: usize_or("budget", budget, 160)?,
        particles: usize_or("particles", particles, 16)?,
        tol: f64_or("tol", tol, 1e-3)?,
        patience: usize_or("patience", patience, 5)?,
        restarts: usize_or("restarts", restarts, 1)?,
        agree: f64_or("agree", agree, 2.0)?,
        max_factor: f64_or("max_factor", max_factor, uam_study::tune_search::MAX_FACTOR)?,
        vary: varied(&texts("vary", vary)?)?,
        seeds: range("seeds", seeds, "1000..1003")?,
        holdout: range("holdout", holdout, "2000..2010")?,
        rapier_seeds: range("rapier_seeds", rapier_seeds, "2000..2003")?,
        no_rapier: !flag_or("rapier", rapier, true)?,
        engine: engine_kind(&text_or("engine", engine, "analytic")?).or_value_error()?,
        seed: u64_or("seed", seed, 1)?,
        duration: opt_f64("duration", duration)?,
        robot: opt_path("robot", robot)?,
        package_paths: path_list("package_paths", package_paths)?,
        jobs: usize_or("jobs", jobs, 0)?,
        command: vec!["uam.tune (Python)".into()],
    };
    let (result, raised) = detached(py, |stop| {
        run_tune(&req, stop, &Silent).and_then(|r| Ok(r.to_json()?))
    });
    ended(result, raised)
}
