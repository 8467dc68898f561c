//! `uam.Scene`: a scene file loaded, checked against its robot and ready to run, with the
//! overrides the CLI has (`--duration`, `--seed`, `--controller`, `--gains`, `--robot`) and the
//! engine.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::anyhow;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use uam_control::ControllerKind;
use uam_run::scene::EngineKind;
use uam_run::simulate::{Overrides, Prepared, RobotChoice, prepare_with};

use crate::convert::{self, opt_f64, opt_path, opt_text, opt_u64};
use crate::errors::OrValueError;
use crate::robot::{BUNDLED_DATA, BUNDLED_LABEL, BUNDLED_URDF, Robot};

/// A scene ready to run (immutable; load again for other overrides).
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct Scene {
    pub(crate) prepared: Arc<Prepared>,
}

/// A `uam.Scene` argument `name`: a `ValueError` naming it for anything else (a path, where
/// pyo3 would raise `TypeError`), pointing to `Scene.load`.
pub(crate) fn scene_arg<'a, 'py>(
    name: &str,
    v: &'a Bound<'py, PyAny>,
) -> PyResult<&'a Bound<'py, Scene>> {
    v.cast::<Scene>().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a uam.Scene (uam.Scene.load(path)), got {}",
            convert::shown(v)
        ))
    })
}

/// Parses a controller name.
pub(crate) fn controller_kind(name: &str) -> anyhow::Result<ControllerKind> {
    ControllerKind::parse(name)
        .ok_or_else(|| anyhow!("controller `{name}`: expected {}", kinds_text()))
}

/// Every controller kind's name in backticks: `` `dob-flc`, `dob-pd` or `dob-task` ``.
fn kinds_text() -> String {
    let names: Vec<String> = ControllerKind::ALL
        .iter()
        .map(|k| format!("`{}`", k.name()))
        .collect();
    match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// Parses an engine name.
pub(crate) fn engine_kind(name: &str) -> anyhow::Result<EngineKind> {
    EngineKind::parse(name)
        .ok_or_else(|| anyhow!("engine `{name}`: expected `rapier` or `analytic`"))
}

/// Loads and checks a scene as `uam run` does.
pub(crate) fn load_prepared(
    path: &Path,
    overrides: &Overrides,
    gains: Option<&Path>,
    robot: Option<&Path>,
) -> anyhow::Result<Prepared> {
    let choice = match robot {
        Some(r) => RobotChoice::File(r),
        None => RobotChoice::SceneOr {
            urdf: BUNDLED_URDF,
            data: BUNDLED_DATA,
            label: BUNDLED_LABEL,
        },
    };
    let mut p = prepare_with(path, choice, overrides)?;
    if let Some(g) = gains {
        uam_run::gains::apply_file(&mut p.controller, g)?;
    }
    Ok(p)
}

#[pymethods]
impl Scene {
    /// Loads a scene file, checks it against its robot (the scene's `robot`, else `robot`,
    /// else the bundled one) and applies the overrides; the robot's `package://` meshes are
    /// searched in the folders `package_paths` first (`--package-path`). Bad input raises
    /// `ValueError` with the CLI's message (file, line, key).
    #[staticmethod]
    #[pyo3(signature = (path, *, duration=None, seed=None, controller=None, engine=None, gains=None, robot=None, package_paths=None))]
    #[allow(clippy::too_many_arguments)]
    fn load(
        path: &Bound<'_, PyAny>,
        duration: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        controller: Option<&Bound<'_, PyAny>>,
        engine: Option<&Bound<'_, PyAny>>,
        gains: Option<&Bound<'_, PyAny>>,
        robot: Option<&Bound<'_, PyAny>>,
        package_paths: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let path = convert::path("path", path)?;
        let overrides = Overrides {
            controller: opt_text("controller", controller)?
                .map(|c| controller_kind(&c))
                .transpose()
                .or_value_error()?,
            seed: opt_u64("seed", seed)?,
            duration: opt_f64("duration", duration)?,
            engine: opt_text("engine", engine)?
                .map(|e| engine_kind(&e))
                .transpose()
                .or_value_error()?,
            package_paths: convert::path_list("package_paths", package_paths)?,
        };
        let gains = opt_path("gains", gains)?;
        let robot = opt_path("robot", robot)?;
        let p = load_prepared(&path, &overrides, gains.as_deref(), robot.as_deref())
            .or_value_error()?;
        Ok(Self {
            prepared: Arc::new(p),
        })
    }

    /// The scene's `name`.
    #[getter]
    fn name(&self) -> &str {
        &self.prepared.scene.name
    }

    /// The scene file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.prepared.scene_path.clone()
    }

    /// `sha256:<hex>` of the scene file's bytes.
    #[getter]
    fn hash(&self) -> &str {
        &self.prepared.scene_hash
    }

    /// Simulated duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.prepared.scene.duration
    }

    /// Seed of every random process.
    #[getter]
    fn seed(&self) -> u64 {
        self.prepared.scene.seed
    }

    /// `dob-flc`, `dob-pd` or `dob-task`.
    #[getter]
    fn controller(&self) -> &'static str {
        self.prepared.controller.kind.name()
    }

    /// `rapier` or `analytic`.
    #[getter]
    fn engine(&self) -> &'static str {
        self.prepared.scene.engine.name()
    }

    /// The sensing model (`paper` or `onboard`): with `onboard`, what a controller (and an
    /// environment's observation) reads is the onboard estimator's output.
    #[getter]
    fn sensing(&self) -> &'static str {
        self.prepared.scene.sensing.name()
    }

    /// Control period (s).
    #[getter]
    fn control_dt(&self) -> f64 {
        self.prepared.scene.control_dt()
    }

    /// Control periods of a whole run.
    #[getter]
    fn steps(&self) -> usize {
        self.prepared.size().control_periods as usize
    }

    /// Whether the scene has a payload.
    #[getter]
    fn has_payload(&self) -> bool {
        self.prepared.scene.payload.is_some()
    }

    /// The robot this scene runs.
    #[getter]
    fn robot(&self) -> Robot {
        Robot::from_model(
            self.prepared.robot.clone(),
            self.prepared.robot_path.display().to_string(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(name={:?}, engine={:?}, controller={:?}, duration={}, seed={})",
            self.name(),
            self.engine(),
            self.controller(),
            self.duration(),
            self.seed()
        )
    }
}
