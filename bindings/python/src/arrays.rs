//! numpy in and out. Inputs are checked here for what the Rust API cannot see
//! (type, dtype, shape, memory layout); their values (NaN, range) are the core's
//! to judge, with its messages. Outputs are fresh copies flagged read-only, so no
//! array aliases the simulation's state.

use numpy::prelude::*;
use numpy::{dtype, PyArray1, PyArrayDyn, PyUntypedArray};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The checked view of an input array: float64, C-contiguous, of the given shape
/// (`None` entries match any length).
fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    shape: &[Option<usize>],
    shape_text: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    let Ok(a) = obj.cast::<PyUntypedArray>() else {
        return Err(PyTypeError::new_err(format!(
            "`{name}` must be a numpy.ndarray of float64 with shape {shape_text}, got {}",
            obj.get_type().name()?
        )));
    };
    if !a.dtype().is_equiv_to(&dtype::<f64>(py)) {
        return Err(PyTypeError::new_err(format!(
            "array `{name}` has dtype {}, expected float64 (convert with numpy.asarray({name}, dtype=float))",
            a.dtype().str()?
        )));
    }
    let ok = a.ndim() == shape.len()
        && a.shape()
            .iter()
            .zip(shape)
            .all(|(&s, want)| want.is_none_or(|w| w == s));
    if !ok {
        return Err(PyValueError::new_err(format!(
            "array `{name}` has shape {:?}, expected {shape_text}",
            a.shape()
        )));
    }
    if !a.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "array `{name}` is not C-contiguous (pass numpy.ascontiguousarray({name}))"
        )));
    }
    Ok(obj.cast::<PyArrayDyn<f64>>()?.clone())
}

/// An (N, 2) float64 array as points.
pub fn points(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; 2]>> {
    let a = float_array(obj, name, &[None, Some(2)], "(N, 2)")?;
    let ro = a.readonly();
    let flat = ro.as_slice()?;
    let mut p = crate::errors::room(flat.len() / 2, name)?;
    p.extend(flat.chunks_exact(2).map(|c| [c[0], c[1]]));
    Ok(p)
}

/// An (N,) float64 array.
pub fn values(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let a = float_array(obj, name, &[None], "(N,)")?;
    let ro = a.readonly();
    let flat = ro.as_slice()?;
    let mut v = crate::errors::room(flat.len(), name)?;
    v.extend_from_slice(flat);
    Ok(v)
}

/// A float, or an (N,) float64 array: one value for all disks, or one each.
pub enum PerDiskValue {
    All(f64),
    Each(Vec<f64>),
}

impl PerDiskValue {
    pub fn extract(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<PerDiskValue> {
        if obj.cast::<PyUntypedArray>().is_ok() {
            return Ok(PerDiskValue::Each(values(obj, name)?));
        }
        match obj.extract::<f64>() {
            Ok(x) => Ok(PerDiskValue::All(x)),
            Err(_) => Err(PyTypeError::new_err(format!(
                "`{name}` must be a float (one for all disks) or a float64 array of shape (N,), got {}",
                obj.get_type().name()?
            ))),
        }
    }

    pub fn as_per_disk(&self) -> granular::observe::PerDisk<'_> {
        match self {
            PerDiskValue::All(x) => granular::observe::PerDisk::All(*x),
            PerDiskValue::Each(v) => granular::observe::PerDisk::Each(v),
        }
    }
}

/// A count (bins, bullets, collisions, events): a negative one is refused with
/// the core's wording for an invalid parameter, instead of pyo3's OverflowError.
pub fn count(value: i128, name: &'static str) -> PyResult<u64> {
    u64::try_from(value).map_err(|_| {
        PyValueError::new_err(format!(
            "parameter `{name}` = {value} is invalid: allowed an integer from 0 to 2^64 - 1"
        ))
    })
}

/// Sets the array read-only: it is a copy, and writing to it would suggest
/// otherwise.
fn frozen(a: Bound<'_, PyAny>) -> PyResult<Bound<'_, PyAny>> {
    a.call_method1("setflags", (false,))?;
    Ok(a)
}

/// Points as a read-only (N, 2) float64 array, without a second copy.
pub fn points_out<'py>(py: Python<'py>, p: Vec<[f64; 2]>) -> PyResult<Bound<'py, PyAny>> {
    let n = p.len();
    let flat = p.into_flattened().into_pyarray(py);
    frozen(flat.reshape([n, 2])?.into_any())
}

/// A vector as a read-only 1-D array.
pub fn vec_out<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>) -> PyResult<Bound<'py, PyAny>> {
    frozen(PyArray1::from_vec(py, v).into_any())
}
