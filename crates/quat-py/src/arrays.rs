//! Borrowing numpy arrays as row slices, with the checks that keep the kernels safe: dtype,
//! C-contiguity, the trailing shape, writability, no overlap between an output and the inputs.
//!
//! The Python layer (`quatkit/__init__.py`) already gives C-contiguous arrays of one float dtype
//! with the right shapes; these checks are the last line, so a direct call of `_quatkit` with bad
//! arguments is an exception, never undefined behaviour.

use numpy::{
    Element, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use quat_core::batch::Order;

/// Parses `"wxyz"` / `"xyzw"`.
pub fn order(s: &str) -> PyResult<Order> {
    match s {
        "wxyz" => Ok(Order::Wxyz),
        "xyzw" => Ok(Order::Xyzw),
        _ => Err(PyValueError::new_err(format!(
            "order must be 'wxyz' or 'xyzw', got {s:?}"
        ))),
    }
}

fn shape_str(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn expected_str(last: usize) -> String {
    if last == 1 {
        "(...)".to_string()
    } else {
        format!("(..., {last})")
    }
}

fn typed<'a, 'py, T: Element>(
    a: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, PyArrayDyn<T>>> {
    a.cast::<PyArrayDyn<T>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "`{name}` must be a numpy array of {}",
            std::any::type_name::<T>()
                .replace("f64", "float64")
                .replace("f32", "float32")
        ))
    })
}

fn check<T: Element>(a: &Bound<'_, PyArrayDyn<T>>, name: &str, last: usize) -> PyResult<()> {
    let shape = a.shape();
    if last > 1 && shape.last() != Some(&last) {
        return Err(PyValueError::new_err(format!(
            "`{name}` must have shape {}, got {}",
            expected_str(last),
            shape_str(shape)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "`{name}` must be C-contiguous"
        )));
    }
    Ok(())
}

/// `a` borrowed read-only; its shape must end in `last` (any shape when `last == 1`).
pub fn ro<'py, T: Element>(
    a: &Bound<'py, PyAny>,
    name: &str,
    last: usize,
) -> PyResult<PyReadonlyArrayDyn<'py, T>> {
    let a = typed::<T>(a, name)?;
    check(a, name, last)?;
    a.try_readonly()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// `a` borrowed writable (it must not be an input of the same call).
pub fn rw<'py, T: Element>(
    a: &Bound<'py, PyAny>,
    name: &str,
    last: usize,
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let a = typed::<T>(a, name)?;
    check(a, name, last)?;
    a.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "`{name}` must be writable and must not overlap an input ({e})"
        ))
    })
}

/// The data of a checked read-only array as rows of `N`.
pub fn rows<'a, T: Element, const N: usize>(
    a: &'a PyReadonlyArrayDyn<'_, T>,
    name: &str,
) -> PyResult<&'a [[T; N]]> {
    let s = a
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?;
    let (r, rest) = s.as_chunks::<N>();
    if !rest.is_empty() {
        return Err(PyValueError::new_err(format!(
            "`{name}` must have shape (..., {N})"
        )));
    }
    Ok(r)
}

/// The data of a checked writable array as rows of `N`.
pub fn rows_mut<'a, T: Element, const N: usize>(
    a: &'a mut PyReadwriteArrayDyn<'_, T>,
    name: &str,
) -> PyResult<&'a mut [[T; N]]> {
    let s = a
        .as_slice_mut()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?;
    let (r, rest) = s.as_chunks_mut::<N>();
    if !rest.is_empty() {
        return Err(PyValueError::new_err(format!(
            "`{name}` must have shape (..., {N})"
        )));
    }
    Ok(r)
}

/// The data of a checked read-only array as a flat slice.
pub fn flat<'a, T: Element>(a: &'a PyReadonlyArrayDyn<'_, T>, name: &str) -> PyResult<&'a [T]> {
    a.as_slice()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// The data of a checked writable array as a flat slice.
pub fn flat_mut<'a, T: Element>(
    a: &'a mut PyReadwriteArrayDyn<'_, T>,
    name: &str,
) -> PyResult<&'a mut [T]> {
    a.as_slice_mut()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// One quaternion given as an array of shape `(4,)`.
pub fn one_quat<T: Element + Copy>(a: &PyReadonlyArrayDyn<'_, T>, name: &str) -> PyResult<[T; 4]> {
    let s = flat(a, name)?;
    <[T; 4]>::try_from(s).map_err(|_| {
        PyValueError::new_err(format!(
            "`{name}` must have shape (4,), got {}",
            shape_str(a.shape())
        ))
    })
}

/// The float dtype of `a`: true for float64, false for float32, else a `TypeError`.
pub fn is_f64(a: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    if a.cast::<PyArrayDyn<f64>>().is_ok() {
        Ok(true)
    } else if a.cast::<PyArrayDyn<f32>>().is_ok() {
        Ok(false)
    } else {
        Err(PyTypeError::new_err(format!(
            "`{name}` must be a numpy array of float32 or float64"
        )))
    }
}
