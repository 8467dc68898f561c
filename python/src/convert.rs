//! Arguments in, numbers out: the one checked conversion of every argument the native
//! module takes (integers in a range, reals, flags, strings, paths, sequences of strings;
//! each refuses another type with a `ValueError` naming the parameter, where pyo3's own
//! extraction would raise `TypeError` or `OverflowError`), sequences or numpy arrays to
//! fixed-size vectors (checked), vectors and matrices to numpy arrays.

use std::path::PathBuf;

use nalgebra::{Dim, Matrix, RawStorage};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyString};

use crate::errors::OrValueError;

/// The floats of a sequence or a 1-D numpy array (any length, not checked finite), named
/// `name` in errors; `what` says what was expected ("a sequence of 8 numbers"), formatted only
/// on an error.
fn floats(name: &str, v: &Bound<'_, PyAny>, what: impl FnOnce() -> String) -> PyResult<Vec<f64>> {
    // A float64 array is copied without numpy's borrow tracking (the fast path of `Sim.step`).
    if let Ok(a) = v.cast::<PyArray1<f64>>() {
        return Ok(match a.to_vec() {
            Ok(v) => v,
            Err(_) => a.readonly().as_array().to_vec(),
        });
    }
    v.extract::<Vec<f64>>()
        .map_err(|_| PyValueError::new_err(format!("{name}: expected {}", what())))
}

/// Finite floats of any length from a sequence or a 1-D numpy array (the caller checks the
/// length), named `name` in errors.
pub(crate) fn values(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let values = floats(name, v, || "a sequence of numbers".into())?;
    uam_run::queries::finite_input(name, &values).or_value_error()?;
    Ok(values)
}

/// `N` finite floats from a sequence or a 1-D numpy array, named `name` in errors.
pub(crate) fn vector<const N: usize>(name: &str, v: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    let values = floats(name, v, || format!("a sequence of {N} numbers"))?;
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
pub(crate) fn shown(v: &Bound<'_, PyAny>) -> String {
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

/// `v` unless it is missing or `None`.
fn given<'a, 'py>(v: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    v.filter(|v| !v.is_none())
}

/// The one conversion of an integer argument: `v` (a Python `int` or anything with
/// `__index__`, numpy's integers included) from `low` to `high`, or a `ValueError` naming
/// `name` for another type (a float, a string), a `bool`, or a value out of the range
/// (where pyo3 would raise `TypeError` or `OverflowError`):
/// `name: expected an integer from LOW to HIGH, got 2.5 (float)`.
pub(crate) fn integer(name: &str, v: &Bound<'_, PyAny>, low: u64, high: u64) -> PyResult<u64> {
    let bad = |what: String| {
        PyValueError::new_err(format!(
            "{name}: expected an integer from {low} to {high}, got {what}"
        ))
    };
    if v.is_instance_of::<PyBool>() {
        return Err(bad(shown(v)));
    }
    // Through i128 so that a negative value is out of range rather than a type error.
    match v.extract::<i128>() {
        Ok(n) if n >= i128::from(low) && n <= i128::from(high) => Ok(n as u64),
        Ok(_) => Err(bad(format!("{} (out of range)", shown(v)))),
        Err(e) if e.is_instance_of::<PyOverflowError>(v.py()) => {
            Err(bad(format!("{} (out of range)", shown(v))))
        }
        Err(_) => Err(bad(shown(v))),
    }
}

/// [`integer`] for the package's Python half (`uam._uam._integer`), so that its integer
/// arguments (the seeds of `reset`) are checked by the same code, with the same messages.
#[pyfunction]
#[pyo3(name = "_integer")]
pub(crate) fn integer_arg(
    name: &Bound<'_, PyAny>,
    value: &Bound<'_, PyAny>,
    low: &Bound<'_, PyAny>,
    high: &Bound<'_, PyAny>,
) -> PyResult<u64> {
    let name = text_or("name", Some(name), "")?;
    let low = integer("low", low, 0, u64::MAX)?;
    let high = integer("high", high, 0, u64::MAX)?;
    integer(&name, value, low, high)
}

/// [`texts`] for the package's Python half (`uam._uam._texts`: `compare`'s list of
/// controllers).
#[pyfunction]
#[pyo3(name = "_texts")]
pub(crate) fn texts_arg(
    name: &Bound<'_, PyAny>,
    value: &Bound<'_, PyAny>,
) -> PyResult<Vec<String>> {
    let name = text_or("name", Some(name), "")?;
    texts(&name, Some(value))
}

/// An optional integer argument `name` from 0 to 2^64 - 1 ([`integer`]); `None` or missing:
/// `None`.
pub(crate) fn opt_u64(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    given(v).map(|v| integer(name, v, 0, u64::MAX)).transpose()
}

/// An integer argument `name` from 0 to 2^64 - 1, `default` when missing or `None`.
pub(crate) fn u64_or(name: &str, v: Option<&Bound<'_, PyAny>>, default: u64) -> PyResult<u64> {
    Ok(opt_u64(name, v)?.unwrap_or(default))
}

/// An optional count `name` from `low` to `high` ([`integer`]).
pub(crate) fn opt_count(
    name: &str,
    v: Option<&Bound<'_, PyAny>>,
    low: usize,
    high: usize,
) -> PyResult<Option<usize>> {
    given(v)
        .map(|v| integer(name, v, low as u64, high as u64).map(|n| n as usize))
        .transpose()
}

/// An optional count `name` (as [`opt_u64`], at most the platform's `usize`).
pub(crate) fn opt_usize(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    opt_count(name, v, 0, usize::MAX)
}

/// A count `name` (0 to the platform's `usize`), `default` when missing or `None`.
pub(crate) fn usize_or(
    name: &str,
    v: Option<&Bound<'_, PyAny>>,
    default: usize,
) -> PyResult<usize> {
    Ok(opt_usize(name, v)?.unwrap_or(default))
}

/// An optional real argument `name` (a Python `float` or `int`, or anything with
/// `__float__`): `ValueError` naming `name` for another type, a `bool` or an integer too large
/// for a float. Finiteness and range are the callee's checks (with the CLI's messages).
pub(crate) fn opt_f64(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<f64>> {
    let Some(v) = given(v) else {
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

/// A real argument `name` that must be given ([`opt_f64`]; `None` is refused).
pub(crate) fn real(name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    opt_f64(name, Some(v))?
        .ok_or_else(|| PyValueError::new_err(format!("{name}: expected a number, got None")))
}

/// A real argument `name` ([`opt_f64`]), `default` when missing or `None`.
pub(crate) fn f64_or(name: &str, v: Option<&Bound<'_, PyAny>>, default: f64) -> PyResult<f64> {
    Ok(opt_f64(name, v)?.unwrap_or(default))
}

/// A `True`/`False` argument `name` (a `bool` or numpy's), `default` when missing or `None`:
/// `ValueError` naming `name` for anything else (`1`, `"no"`).
pub(crate) fn flag_or(name: &str, v: Option<&Bound<'_, PyAny>>, default: bool) -> PyResult<bool> {
    let Some(v) = given(v) else {
        return Ok(default);
    };
    let numpy_bool = v
        .get_type()
        .name()
        .is_ok_and(|n| n == "bool" || n == "bool_");
    if (v.is_instance_of::<PyBool>() || numpy_bool)
        && let Ok(b) = v.extract::<bool>()
    {
        return Ok(b);
    }
    Err(PyValueError::new_err(format!(
        "{name}: expected True or False, got {}",
        shown(v)
    )))
}

/// An optional string argument `name`: `ValueError` naming `name` for anything but a `str`.
pub(crate) fn opt_text(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<String>> {
    let Some(v) = given(v) else {
        return Ok(None);
    };
    if !v.is_instance_of::<PyString>() {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a string, got {}",
            shown(v)
        )));
    }
    v.extract::<String>()
        .map(Some)
        .map_err(|_| PyValueError::new_err(format!("{name}: not valid text, got {}", shown(v))))
}

/// A string argument `name` ([`opt_text`]), `default` when missing or `None`.
pub(crate) fn text_or(name: &str, v: Option<&Bound<'_, PyAny>>, default: &str) -> PyResult<String> {
    Ok(opt_text(name, v)?.unwrap_or_else(|| default.to_owned()))
}

/// An optional path argument `name` (a `str` or an `os.PathLike`, `pathlib.Path` included):
/// `ValueError` naming `name` for anything else.
pub(crate) fn opt_path(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<PathBuf>> {
    let Some(v) = given(v) else {
        return Ok(None);
    };
    if v.is_instance_of::<PyBytes>() {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a path (str or os.PathLike), got {}",
            shown(v)
        )));
    }
    v.extract::<PathBuf>().map(Some).map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a path (str or os.PathLike), got {}",
            shown(v)
        ))
    })
}

/// A path argument `name` that must be given ([`opt_path`]).
pub(crate) fn path(name: &str, v: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    opt_path(name, Some(v))?.ok_or_else(|| {
        PyValueError::new_err(format!(
            "{name}: expected a path (str or os.PathLike), got None"
        ))
    })
}

/// A sequence-of-strings argument `name` (a list, a tuple, any iterable of `str`), empty when
/// missing or `None`: a bare string is refused (it would be iterated into its letters), as is
/// anything not iterable or an item that is not a string, each with a `ValueError` naming
/// `name` (and the item's index).
pub(crate) fn texts(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(v) = given(v) else {
        return Ok(Vec::new());
    };
    if v.is_instance_of::<PyString>() {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a list of strings, got the string {}: pass [{}]",
            shown(v),
            v.repr().map_or_else(|_| "...".into(), |r| r.to_string())
        )));
    }
    let items = v.try_iter().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a list of strings, got {}",
            shown(v)
        ))
    })?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        let item = item?;
        out.push(
            opt_text(&format!("{name}[{i}]"), Some(&item))?.ok_or_else(|| {
                PyValueError::new_err(format!("{name}[{i}]: expected a string, got None"))
            })?,
        );
    }
    Ok(out)
}

/// A list of paths `name` (each a str or os.PathLike), empty where missing or `None`; a bare
/// string or path is refused (pass a list), as is an item that is not a path, each with a
/// `ValueError` naming `name` (and the item's index).
pub(crate) fn path_list(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<PathBuf>> {
    let Some(v) = given(v) else {
        return Ok(Vec::new());
    };
    if v.is_instance_of::<PyString>() || v.hasattr("__fspath__").unwrap_or(false) {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a list of paths, got the path {}: pass [{}]",
            shown(v),
            v.repr().map_or_else(|_| "...".into(), |r| r.to_string())
        )));
    }
    let items = v.try_iter().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a list of paths, got {}",
            shown(v)
        ))
    })?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        let item = item?;
        out.push(path(&format!("{name}[{i}]"), &item)?);
    }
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
