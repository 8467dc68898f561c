//! Numbers in and out: sequences or numpy arrays to fixed-size vectors (checked), vectors and
//! matrices to numpy arrays.

use nalgebra::{Dim, Matrix, RawStorage};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBool;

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

/// What `v` is, for an error message: its `repr` (shortened) and type.
fn shown(v: &Bound<'_, PyAny>) -> String {
    let repr = v
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into());
    let repr = if repr.chars().count() > 40 {
        format!("{}...", repr.chars().take(40).collect::<String>())
    } else {
        repr
    };
    let ty = v
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    format!("{repr} ({ty})")
}

/// An optional integer argument `name` from 0 to 2^64 - 1 (a Python `int` or anything with
/// `__index__`, numpy's integers included): `ValueError` naming `name` for another type, a
/// `bool`, a negative value or one too large (where pyo3 would raise `TypeError` or
/// `OverflowError`).
pub(crate) fn opt_u64(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let range = |what: &str| {
        PyValueError::new_err(format!(
            "{name}: expected an integer from 0 to {}, got {what}",
            u64::MAX
        ))
    };
    if v.is_instance_of::<PyBool>() {
        return Err(range(&shown(v)));
    }
    v.extract::<u64>().map(Some).map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(v.py()) {
            range(&format!("{} (out of range)", shown(v)))
        } else {
            range(&shown(v))
        }
    })
}

/// An optional count `name` (as [`opt_u64`], at most the platform's `usize`).
pub(crate) fn opt_usize(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    match opt_u64(name, v)? {
        None => Ok(None),
        Some(n) => usize::try_from(n).map(Some).map_err(|_| {
            PyValueError::new_err(format!(
                "{name}: expected a count up to {}, got {n}",
                usize::MAX
            ))
        }),
    }
}

/// An optional real argument `name` (a Python `float` or `int`, or anything with
/// `__float__`): `ValueError` naming `name` for another type, a `bool` or an integer too large
/// for a float. Finiteness and range are the callee's checks (with the CLI's messages).
pub(crate) fn opt_f64(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    let Some(v) = v.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let bad =
        |what: String| PyValueError::new_err(format!("{name}: expected a number, got {what}"));
    if v.is_instance_of::<PyBool>() {
        return Err(bad(shown(v)));
    }
    v.extract::<f64>().map(Some).map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(v.py()) {
            bad(format!("{} (too large for a float)", shown(v)))
        } else {
            bad(shown(v))
        }
    })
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
