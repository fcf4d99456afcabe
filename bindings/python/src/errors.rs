//! The core's errors as Python exceptions, each carrying the core's message.
//! All derive from ValueError: each says that an argument (a scene, a target
//! time, checkpoint bytes, a configuration) was wrong. The one exception is an
//! allocation that failed, which is Python's own MemoryError.

use pyo3::create_exception;
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::PyErr;

create_exception!(
    granular,
    SceneError,
    PyValueError,
    "A scene or a collision law was rejected (granular::SceneError); the message names the field or the disk."
);
create_exception!(
    granular,
    AdvanceError,
    PyValueError,
    "An advance was refused before it started (granular::AdvanceError), e.g. a target time in the past."
);
create_exception!(
    granular,
    CheckpointError,
    PyValueError,
    "Checkpoint bytes were rejected (granular::CheckpointError): truncated, corrupt, or of another format."
);
create_exception!(
    granular,
    ObserveError,
    PyValueError,
    "An observable refused its input (granular::observe::ObserveError); the message says what is wrong."
);

pub fn scene(e: granular::SceneError) -> PyErr {
    match e {
        granular::SceneError::OutOfMemory { .. } => PyMemoryError::new_err(e.to_string()),
        _ => SceneError::new_err(e.to_string()),
    }
}

pub fn advance(e: granular::AdvanceError) -> PyErr {
    AdvanceError::new_err(e.to_string())
}

pub fn checkpoint(e: granular::CheckpointError) -> PyErr {
    match e {
        granular::CheckpointError::OutOfMemory { .. } => PyMemoryError::new_err(e.to_string()),
        _ => CheckpointError::new_err(e.to_string()),
    }
}

pub fn observe(e: granular::observe::ObserveError) -> PyErr {
    match e {
        granular::observe::ObserveError::OutOfMemory { .. } => {
            PyMemoryError::new_err(e.to_string())
        }
        _ => ObserveError::new_err(e.to_string()),
    }
}

/// Room for `n` items of the array `name`, or a MemoryError naming it.
pub fn room<T>(n: usize, name: &str) -> Result<Vec<T>, PyErr> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        PyMemoryError::new_err(format!(
            "out of memory: no room for a copy of `{name}` ({n} items)"
        ))
    })?;
    Ok(v)
}
