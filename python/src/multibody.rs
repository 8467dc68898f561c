//! `uam.Multibody`: the model queries of any robot from its URDF (the answers of `uam model`
//! and `uam fk`, [`uam_run::model_query`]): the paper's closed forms on its arm chain, the
//! generic multibody model on any other tree, each answer sized by the robot's coordinates.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_run::model_query::{self, QueryRobot};

use crate::convert::{array, matrix, opt_path, opt_text, path_list, values};
use crate::errors::OrValueError;

/// Any robot's model: its coordinates, `M`, `C qd`, `G`, any link's pose and Jacobian, and
/// the forward dynamics.
#[pyclass(frozen, module = "uam._uam")]
pub(crate) struct Multibody {
    robot: QueryRobot,
}

#[pymethods]
impl Multibody {
    /// Loads a URDF (`None`: the default robot, the paper's) with its robot data file `data`
    /// (`None`: the URDF's path with `.toml`, where it exists; given, the generic model
    /// answers), its `package://` meshes searched in the folders `package_paths` first, then
    /// in `ROS_PACKAGE_PATH`'s, as `uam model --robot PATH [--data FILE] [--package-path DIR]`
    /// does.
    #[staticmethod]
    #[pyo3(signature = (path=None, data=None, package_paths=None))]
    fn load(
        path: Option<&Bound<'_, PyAny>>,
        data: Option<&Bound<'_, PyAny>>,
        package_paths: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let path = opt_path("path", path)?;
        let data = opt_path("data", data)?;
        let dirs = path_list("package_paths", package_paths)?;
        let packages = uam_model::robot::PackagePath::from_env(&dirs);
        let robot =
            model_query::load(path.as_deref(), data.as_deref(), &packages).or_value_error()?;
        Ok(Self { robot })
    }

    /// The coordinates' names, in order (`x, y, z, psi, theta, phi`, then the joints).
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.robot.coordinates().to_vec()
    }

    /// `"closed-form"` (the paper's arm chain) or `"multibody"`.
    #[getter]
    fn method(&self) -> &'static str {
        self.robot.method()
    }

    /// Why the paper's loader refused the robot (so the generic model answers), or `None`.
    #[getter]
    fn closed_form_refused(&self) -> Option<String> {
        self.robot.closed_form_refused.clone()
    }

    /// The robot's name (the URDF's).
    #[getter]
    fn name(&self) -> String {
        self.robot.model.name().to_owned()
    }

    /// `(M, Cqd, G)` at `(q, qd)`, one value per coordinate each: the n x n mass matrix, the
    /// velocity-product forces C(q, qd) qd and the gravity forces.
    #[allow(clippy::type_complexity)]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let q = values("q", q)?;
        let qd = values("qd", qd)?;
        let t = model_query::dynamics(&self.robot, &q, &qd, None, ["q", "qd"]).or_value_error()?;
        Ok((
            matrix(py, &t.mass_matrix),
            array(py, t.coriolis.as_slice()),
            array(py, t.gravity.as_slice()),
        ))
    }

    /// The world pose at `q` of the link `frame` (`None`: the paper chain's end effector):
    /// `{"position": (3,), "rotation": (3, 3), "euler_zyx": (3,), "method": str}`.
    #[pyo3(signature = (q, frame=None))]
    fn pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = values("q", q)?;
        let frame = opt_text("frame", frame)?;
        let p = model_query::pose(&self.robot, &q, frame.as_deref(), "q").or_value_error()?;
        let d = PyDict::new(py);
        d.set_item("position", array(py, p.position.as_slice()))?;
        d.set_item("rotation", matrix(py, &p.rotation))?;
        d.set_item("euler_zyx", array(py, &p.euler_zyx))?;
        d.set_item("method", p.method)?;
        Ok(d)
    }

    /// The link `frame`'s Jacobian at `q` (6 x n): column `i` maps coordinate `i`'s rate (the
    /// Euler angles' plain time derivatives for the base) to the link origin's velocity (rows
    /// 0-2, m/s) and its angular velocity (rows 3-5, rad/s), both in world axes. The generic
    /// multibody model answers on every robot.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = values("q", q)?;
        let frame = opt_text("frame", Some(frame))?.unwrap_or_default();
        let j = model_query::jacobian(&self.robot, &q, &frame, "q").or_value_error()?;
        Ok(matrix(py, &j))
    }

    /// The accelerations `qdd = M^-1 (tau - C qd - G)` (n,) at `(q, qd)` under the generalized
    /// forces `tau` (one per coordinate, conjugate to it: N for positions and prismatic
    /// joints, N m for the Euler angles and revolute joints). The generic multibody model
    /// answers on every robot.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = values("q", q)?;
        let qd = values("qd", qd)?;
        let tau = values("tau", tau)?;
        let qdd = model_query::forward_dynamics(&self.robot, &q, &qd, &tau, ["q", "qd", "tau"])
            .or_value_error()?;
        Ok(array(py, qdd.as_slice()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Multibody(name={:?}, coordinates={}, method={:?})",
            self.robot.model.name(),
            self.robot.coordinates().len(),
            self.robot.method()
        )
    }
}
