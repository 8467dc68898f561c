//! `uam.study` and `uam.tune`: the CLI's `uam study` and `uam tune`, the same library drivers
//! (`uam_study::study_driver::run_study`, `uam_study::tune_driver::run_tune`) run with the
//! interpreter released; they return the folder's `study.json` / `tune.json` as text.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;
use uam_run::gains::LoadedGains;
use uam_study::batch::StopCheck;
use uam_study::driver::{DriverError, Silent};
use uam_study::study::Lineup;
use uam_study::study_driver::{StudyRequest, run_study};
use uam_study::sweep::SeedRange;
use uam_study::tune_driver::{TuneRequest, run_tune};
use uam_study::vary::Vary;

use crate::convert::{opt_f64, opt_usize};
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

/// Runs (or resumes) a paired study into `out` and returns `(study_json, error)`: the text of
/// `study.json`, and the `KeyboardInterrupt` that stopped it early, if one did (then the text
/// is `None`).
#[pyfunction]
#[pyo3(signature = (scene, out, seeds, controllers, baseline=None, gains=Vec::new(), jobs=None, engine=None, duration=None, robot=None, resamples=10_000, bootstrap_seed=1, alpha=0.05, margin=2.0, vary=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn study<'py>(
    py: Python<'py>,
    scene: PathBuf,
    out: PathBuf,
    seeds: &str,
    controllers: Vec<String>,
    baseline: Option<&str>,
    gains: Vec<(String, PathBuf)>,
    jobs: Option<&Bound<'py, PyAny>>,
    engine: Option<&str>,
    duration: Option<&Bound<'py, PyAny>>,
    robot: Option<PathBuf>,
    resamples: usize,
    bootstrap_seed: u64,
    alpha: f64,
    margin: f64,
    vary: Vec<String>,
) -> PyResult<(Option<String>, Option<PyErr>)> {
    let jobs = opt_usize("jobs", jobs)?.unwrap_or(0);
    let duration = opt_f64("duration", duration)?;
    let seeds = seed_range("seeds", seeds)?;
    let kinds = controllers
        .iter()
        .map(|c| controller_kind(c))
        .collect::<anyhow::Result<Vec<_>>>()
        .or_value_error()?;
    let baseline = baseline.map(controller_kind).transpose().or_value_error()?;
    let lineup = Lineup::new(kinds, baseline)
        .map_err(|e| anyhow::anyhow!("controllers: {e}"))
        .or_value_error()?;
    let mut loaded = BTreeMap::new();
    for (name, file) in gains {
        let k = controller_kind(&name).or_value_error()?;
        if !lineup.controllers.contains(&k) {
            return Err(value_error(anyhow::anyhow!(
                "gains: {name} is not among the controllers"
            )));
        }
        loaded.insert(k, LoadedGains::read(&file).or_value_error()?);
    }
    let req = StudyRequest {
        scene,
        out,
        engine: engine.map(engine_kind).transpose().or_value_error()?,
        duration,
        robot,
        jobs,
        seeds,
        lineup,
        gains: loaded,
        resamples,
        bootstrap_seed,
        alpha,
        margin_pct: margin,
        vary: varied(&vary)?,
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
#[pyfunction]
#[pyo3(signature = (scene, out, controller, budget=160, particles=16, tol=1e-3, patience=5, restarts=1, agree=2.0, max_factor=uam_study::tune_search::MAX_FACTOR, vary=Vec::new(), seeds="1000..1003", holdout="2000..2010", rapier_seeds="2000..2003", rapier=true, engine="analytic", seed=1, duration=None, robot=None, jobs=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn tune<'py>(
    py: Python<'py>,
    scene: PathBuf,
    out: PathBuf,
    controller: &str,
    budget: usize,
    particles: usize,
    tol: f64,
    patience: usize,
    restarts: usize,
    agree: f64,
    max_factor: f64,
    vary: Vec<String>,
    seeds: &str,
    holdout: &str,
    rapier_seeds: &str,
    rapier: bool,
    engine: &str,
    seed: u64,
    duration: Option<&Bound<'py, PyAny>>,
    robot: Option<PathBuf>,
    jobs: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Option<String>, Option<PyErr>)> {
    let req = TuneRequest {
        scene,
        controller: controller_kind(controller).or_value_error()?,
        out,
        budget,
        particles,
        tol,
        patience,
        restarts,
        agree,
        max_factor,
        vary: varied(&vary)?,
        seeds: seed_range("seeds", seeds)?,
        holdout: seed_range("holdout", holdout)?,
        rapier_seeds: seed_range("rapier_seeds", rapier_seeds)?,
        no_rapier: !rapier,
        engine: engine_kind(engine).or_value_error()?,
        seed,
        duration: opt_f64("duration", duration)?,
        robot,
        jobs: opt_usize("jobs", jobs)?.unwrap_or(0),
        command: vec!["uam.tune (Python)".into()],
    };
    let (result, raised) = detached(py, |stop| {
        run_tune(&req, stop, &Silent).and_then(|r| Ok(r.to_json()?))
    });
    ended(result, raised)
}
