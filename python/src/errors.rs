//! Errors as Python exceptions: bad input is `ValueError` with the CLI's one-line message.

use pyo3::PyErr;
use pyo3::exceptions::PyValueError;

/// The message the CLI prints after `error: ` (causes joined, one line).
pub(crate) fn message(e: &anyhow::Error) -> String {
    format!("{e:#}").replace('\n', " ")
}

/// A `ValueError` carrying `e`'s message.
pub(crate) fn value_error(e: anyhow::Error) -> PyErr {
    PyValueError::new_err(message(&e))
}

/// `Result<T, anyhow::Error>` to a Python result.
pub(crate) trait OrValueError<T> {
    /// The value, or a `ValueError` with the error's message.
    fn or_value_error(self) -> Result<T, PyErr>;
}

impl<T, E: Into<anyhow::Error>> OrValueError<T> for Result<T, E> {
    fn or_value_error(self) -> Result<T, PyErr> {
        self.map_err(|e| value_error(e.into()))
    }
}
