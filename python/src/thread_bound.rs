//! Objects that belong to the thread that made them (`uam.Sim`, `GraspBatch`): their state
//! behind a lock that only the owner thread may take, so a call from another thread is a
//! `RuntimeError` saying so (a `#[pyclass(unsendable)]` would panic there instead, a pyo3
//! `PanicException` with a Rust panic on stderr).

use std::sync::{Mutex, MutexGuard, TryLockError};
use std::thread::{self, ThreadId};

use pyo3::PyResult;
use pyo3::exceptions::PyRuntimeError;

/// A value used from the thread that made it only.
pub(crate) struct ThreadBound<T> {
    owner: ThreadId,
    /// The Python name of the object, for the message (`uam.Sim`).
    what: &'static str,
    value: Mutex<T>,
}

impl<T> ThreadBound<T> {
    /// `value`, owned by the calling thread.
    pub(crate) fn new(what: &'static str, value: T) -> Self {
        Self {
            owner: thread::current().id(),
            what,
            value: Mutex::new(value),
        }
    }

    /// The value, on the owner thread: from another thread a `RuntimeError` (`a uam.Sim
    /// belongs to the thread that made it ...`), and one too while a call on it is under way
    /// (a call that released the interpreter).
    pub(crate) fn get(&self) -> PyResult<MutexGuard<'_, T>> {
        let what = self.what;
        if thread::current().id() != self.owner {
            return Err(PyRuntimeError::new_err(format!(
                "a {what} belongs to the thread that made it ({:?}), not to this one ({:?}): \
                 make one in each thread that uses it",
                self.owner,
                thread::current().id()
            )));
        }
        match self.value.try_lock() {
            Ok(g) => Ok(g),
            // A panic while stepping is caught where it can happen (`vec_step.rs`); the
            // value is still whole.
            Err(TryLockError::Poisoned(p)) => Ok(p.into_inner()),
            Err(TryLockError::WouldBlock) => Err(PyRuntimeError::new_err(format!(
                "this {what} is in use by a call that has not returned"
            ))),
        }
    }
}
