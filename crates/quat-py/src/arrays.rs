//! Borrowing numpy arrays as row slices, with the checks that keep the kernels safe: dtype,
//! C-contiguity, whole rows, writability, no overlap between an output and the inputs.
//!
//! These are the checks of the buffers, not of the user's arguments: `quatkit` has already
//! broadcast, converted and shape-checked them, so they fail only on a direct call of
//! `_quatkit`, and then as an exception, never as undefined behaviour.

use numpy::npyffi::NPY_TYPES;
use numpy::{
    Element, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use quat_core::Real;

/// Any Python object handed to a binding (an array, once checked).
pub type Arr<'py> = Bound<'py, PyAny>;

/// The float types the kernels run on: numpy's float32 and float64.
pub trait Float: Real + Element {
    /// numpy's type number of the type (a dtype's `num`, whatever its byte order).
    const TYPE_NUM: NPY_TYPES;
}
impl Float for f32 {
    const TYPE_NUM: NPY_TYPES = NPY_TYPES::NPY_FLOAT;
}
impl Float for f64 {
    const TYPE_NUM: NPY_TYPES = NPY_TYPES::NPY_DOUBLE;
}

/// The float dtype of the arrays of one call, read from its first array.
pub enum Dtype {
    F32,
    F64,
}

/// `$body` for the float type `$T` of a [`Dtype`]: the one dispatch from a numpy dtype to the
/// kernels' type parameter.
macro_rules! by_dtype {
    ($dtype:expr, $T:ident => $body:expr) => {
        match $dtype {
            $crate::arrays::Dtype::F64 => {
                type $T = f64;
                $body
            }
            $crate::arrays::Dtype::F32 => {
                type $T = f32;
                $body
            }
        }
    };
}
pub(crate) use by_dtype;

/// The dtype of `a`: float32 or float64, else a `TypeError`.
pub fn dtype(a: &Bound<'_, PyAny>, name: &str) -> PyResult<Dtype> {
    if a.cast::<PyArrayDyn<f64>>().is_ok() {
        Ok(Dtype::F64)
    } else if a.cast::<PyArrayDyn<f32>>().is_ok() {
        Ok(Dtype::F32)
    } else {
        Err(PyTypeError::new_err(format!(
            "`{name}` must be a numpy array of float32 or float64"
        )))
    }
}

fn shape_str(shape: &[usize]) -> String {
    match shape {
        [a] => format!("({a},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// The trailing dimensions of an array of rows of `n` values: `(3, 3)` for matrices, none for
/// one value per row.
pub fn row_shape(n: usize) -> &'static [usize] {
    match n {
        1 => &[],
        3 => &[3],
        4 => &[4],
        9 => &[3, 3],
        _ => unreachable!("no kernel has rows of {n}"),
    }
}

/// `a` as an array of `T` whose shape ends in the row shape of `N`, C-contiguous.
fn typed<'a, 'py, T: Element, const N: usize>(
    a: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, PyArrayDyn<T>>> {
    let a = a.cast::<PyArrayDyn<T>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "`{name}` must be a numpy array of {}",
            std::any::type_name::<T>()
                .replace("f64", "float64")
                .replace("f32", "float32")
        ))
    })?;
    let (shape, tail) = (a.shape(), row_shape(N));
    if !shape.ends_with(tail) {
        let dims: Vec<String> = tail.iter().map(|d| d.to_string()).collect();
        let expected = match tail {
            [] => "(...)".to_string(),
            _ => format!("(..., {})", dims.join(", ")),
        };
        return Err(PyValueError::new_err(format!(
            "`{name}` must have shape {expected}, got {}",
            shape_str(shape)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "`{name}` must be C-contiguous"
        )));
    }
    Ok(a)
}

/// `a` borrowed read-only, rows of `N` values (see [`rows`]).
pub fn read<'py, T: Element, const N: usize>(
    a: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, T>> {
    typed::<T, N>(a, name)?
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))
}

/// `a` borrowed writable (it must not be an input of the same call), rows of `N` values.
pub fn write<'py, T: Element, const N: usize>(
    a: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    typed::<T, N>(a, name)?.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "`{name}` must be writable and must not overlap an input ({e})"
        ))
    })
}

/// The rows of a borrowed array; whole rows, as [`read`] checked the trailing shape.
pub fn rows<'a, T: Element, const N: usize>(a: &'a PyReadonlyArrayDyn<'_, T>) -> &'a [[T; N]] {
    let s = a.as_slice().expect("checked C-contiguous");
    s.as_chunks::<N>().0
}

/// The rows of a writable borrowed array (see [`rows`]).
pub fn rows_mut<'a, T: Element, const N: usize>(
    a: &'a mut PyReadwriteArrayDyn<'_, T>,
) -> &'a mut [[T; N]] {
    let s = a.as_slice_mut().expect("checked C-contiguous");
    s.as_chunks_mut::<N>().0
}

/// The values of a borrowed array of one value per row, flat.
pub fn flat<'a, T: Element>(a: &'a PyReadonlyArrayDyn<'_, T>) -> &'a [T] {
    rows::<T, 1>(a).as_flattened()
}

/// The values of a writable borrowed array of one value per row, flat.
pub fn flat_mut<'a, T: Element>(a: &'a mut PyReadwriteArrayDyn<'_, T>) -> &'a mut [T] {
    rows_mut::<T, 1>(a).as_flattened_mut()
}

/// One row given as an array of `N` elements (shape `(N,)` or any other of `N` elements).
pub fn one_row<T: Element + Copy, const N: usize>(
    a: &PyReadonlyArrayDyn<'_, T>,
    name: &str,
) -> PyResult<[T; N]> {
    let s = a.as_slice().expect("checked C-contiguous");
    <[T; N]>::try_from(s).map_err(|_| {
        PyValueError::new_err(format!(
            "`{name}` must have shape ({N},), got {}",
            shape_str(a.shape())
        ))
    })
}
