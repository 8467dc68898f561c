//! `uam.Robot`: the analytic model of a robot (FK, IK, M, C qd, G).

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use uam_model::RobotModel;
use uam_model::robot::PackagePath;
use uam_run::queries;

use crate::convert::{array, matrix, opt_f64, opt_path, path_list, vector};
use crate::errors::OrValueError;

pub(crate) use uam_model::{BUNDLED_DATA, BUNDLED_LABEL, BUNDLED_URDF};

/// A robot model: the URDF and its robot data file, checked.
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct Robot {
    pub(crate) model: Arc<RobotModel>,
    path: String,
}

impl Robot {
    pub(crate) fn from_model(model: Arc<RobotModel>, path: String) -> Self {
        Self { model, path }
    }

    pub(crate) fn bundled() -> anyhow::Result<RobotModel> {
        Ok(RobotModel::bundled()?)
    }
}

#[pymethods]
impl Robot {
    /// Loads a URDF (its robot data file is the same path with `.toml`), or the bundled robot;
    /// its `package://` meshes are searched in the folders `package_paths` first, then in
    /// `ROS_PACKAGE_PATH`'s, the robot data file's `package_paths` and the URDF's folder, as
    /// `uam robot PATH --package-path DIR` searches them.
    #[staticmethod]
    #[pyo3(signature = (path=None, package_paths=None))]
    fn load(
        path: Option<&Bound<'_, PyAny>>,
        package_paths: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let packages = PackagePath::from_env(&path_list("package_paths", package_paths)?);
        match opt_path("path", path)? {
            None => Ok(Self {
                model: Arc::new(Self::bundled().or_value_error()?),
                path: BUNDLED_LABEL.into(),
            }),
            Some(p) => {
                let model = RobotModel::load_with(&p, &packages)
                    .map_err(anyhow::Error::from)
                    .map_err(|e| e.context(format!("robot {}", p.display())))
                    .or_value_error()?;
                Ok(Self {
                    model: Arc::new(model),
                    path: p.display().to_string(),
                })
            }
        }
    }

    /// Where the robot was read from.
    #[getter]
    fn path(&self) -> &str {
        &self.path
    }

    /// Gravity (m/s^2).
    #[getter]
    fn gravity(&self) -> f64 {
        self.model.gravity
    }

    /// Total mass of the robot without payload (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// `[(low, high)]` of the six inputs F1..F4 (N), tau1, tau2 (N m).
    #[getter]
    fn input_limits(&self) -> Vec<(f64, f64)> {
        self.model.input_limits().to_vec()
    }

    /// Forward kinematics at `q = [x, y, z, psi, theta, phi, theta1, theta2]` (m, rad):
    /// `{"position": (3,), "rotation": (3, 3), "euler_zyx": (3,)}`.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let q = vector::<8>("q", q)?;
        let pose = queries::fk(&self.model, &q).or_value_error()?;
        let d = PyDict::new(py);
        d.set_item("position", array(py, pose.position.as_slice()))?;
        d.set_item("rotation", matrix(py, &pose.rotation))?;
        d.set_item("euler_zyx", array(py, &pose.euler_zyx))?;
        Ok(d)
    }

    /// Every analytic inverse-kinematics solution of the end-effector pose
    /// `[xe, ye, ze, psi_e, theta_e, phi_e]` (phi = theta = 0):
    /// `{"case": int, "solutions": [{"q": (8,), "within_limits": bool}], "within_limits": int}`.
    fn ik<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let pose = vector::<6>("pose", pose)?;
        let sol = queries::ik(&self.model, &pose)
            .map_err(|e| e.context("pose"))
            .or_value_error()?;
        let solutions = PyList::empty(py);
        for s in sol.as_slice() {
            let d = PyDict::new(py);
            d.set_item("q", array(py, s.q.as_slice()))?;
            d.set_item("within_limits", s.within_limits)?;
            solutions.append(d)?;
        }
        let d = PyDict::new(py);
        d.set_item("case", sol.case as u8)?;
        d.set_item("solutions", solutions)?;
        d.set_item(
            "within_limits",
            sol.as_slice().iter().filter(|s| s.within_limits).count(),
        )?;
        Ok(d)
    }

    /// `(M, Cqd, G)` at `(q, qd)`: the 8x8 mass matrix, the velocity-product forces
    /// C(q, qd) qd and the gravity forces, with a point payload of `payload_mass` kg at
    /// `payload_offset` (m, end-effector frame) if given.
    #[pyo3(signature = (q, qd, payload_mass=None, payload_offset=None))]
    #[allow(clippy::type_complexity)]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        payload_mass: Option<&Bound<'py, PyAny>>,
        payload_offset: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let q = vector::<8>("q", q)?;
        let qd = vector::<8>("qd", qd)?;
        let offset = match payload_offset {
            Some(o) => vector::<3>("payload_offset", o)?,
            None => [0.0; 3],
        };
        let payload_mass = opt_f64("payload_mass", payload_mass)?;
        let d = queries::dynamics_model(&self.model, payload_mass.map(|m| (m, offset)))
            .map_err(|e| anyhow::anyhow!("payload_mass: {e}"))
            .or_value_error()?;
        let t = queries::terms(&d, &q, &qd).or_value_error()?;
        Ok((
            matrix(py, &t.mass_matrix),
            array(py, t.coriolis.as_slice()),
            array(py, t.gravity.as_slice()),
        ))
    }

    /// The input matrix B(q) (8x6): the generalized forces of `u = [F1..F4, tau1, tau2]` are
    /// `B(q) @ u` (paper Eq. 30-32).
    fn input_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vector::<8>("q", q)?;
        let b = uam_model::actuation::input_matrix(
            &self.model.rotors,
            &uam_model::Vector8::from_column_slice(&q),
        );
        Ok(matrix(py, &b))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(path={:?}, mass={:.4} kg)",
            self.path,
            self.model.total_mass()
        )
    }
}
