//! Numbers in and out: sequences or numpy arrays to fixed-size vectors (checked), vectors and
//! matrices to numpy arrays.

use nalgebra::{Dim, Matrix, RawStorage};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::OrValueError;

/// `N` finite floats from a sequence or a 1-D numpy array, named `name` in errors.
pub(crate) fn vector<const N: usize>(name: &str, v: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    // A float64 array is copied without numpy's borrow tracking (the fast path of `Sim.step`).
    let values: Vec<f64> = if let Ok(a) = v.cast::<PyArray1<f64>>() {
        match a.to_vec() {
            Ok(v) => v,
            Err(_) => a.readonly().as_array().to_vec(),
        }
    } else {
        v.extract::<Vec<f64>>().map_err(|_| {
            PyValueError::new_err(format!("{name}: expected a sequence of {N} numbers"))
        })?
    };
    if values.len() != N {
        return Err(PyValueError::new_err(format!(
            "{name}: expected {N} values, got {}",
            values.len()
        )));
    }
    uam_run::queries::finite_input(name, &values).or_value_error()?;
    let mut out = [0.0; N];
    out.copy_from_slice(&values);
    Ok(out)
}

/// A 1-D numpy array of `values`.
pub(crate) fn array<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A 2-D numpy array (row-major, as printed) of a nalgebra matrix.
pub(crate) fn matrix<'py, R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("rows of equal length")
}
