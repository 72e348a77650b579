//! The bindings, by topic, and the generic drivers they share: borrow the arrays as rows, run the
//! kernel on [`par::run`], or, for one float64 or float32 row, run it on that row and return a new
//! array of its dtype.
//!
//! Every binding takes its arrays first (inputs, then outputs), then `order`, then its other
//! options; the options are parsed in the signature ([`crate::conversion`]).

pub mod algebra;
pub mod convert;
pub mod interp;
pub mod row_maps;
pub mod series;
pub mod stats;
pub mod threads;

use numpy::{
    PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use quat_core::batch::BatchError;

use crate::arrays::{read, row_shape, rows, rows_mut, write, Arr, Dtype, Float};
use crate::error::batch_err;
use crate::par;
use std::ffi::c_int;

/// `f` on the rows of an input array (rows of `A` values) and of an output array (rows of `B`),
/// both borrowed and checked for as long as `f` runs.
pub fn with_rows<T: Float, const A: usize, const B: usize, R>(
    (x, name): (&Arr, &str),
    out: &Arr,
    f: impl FnOnce(&[[T; A]], &mut [[T; B]]) -> PyResult<R>,
) -> PyResult<R> {
    let xa = read::<T, A>(x, name)?;
    let mut oa = write::<T, B>(out, "out")?;
    f(rows(&xa), rows_mut(&mut oa))
}

/// One input array of rows of `A` values into one output of rows of `B`, on [`par::run`].
pub fn map<T: Float, const A: usize, const B: usize>(
    py: Python<'_>,
    x: (&Arr, &str),
    out: &Arr,
    kernel: impl Fn(&[[T; A]], &mut [[T; B]]) -> Result<(), BatchError> + Sync + Send,
) -> PyResult<()> {
    with_rows(x, out, |x, o| par::run(py, x, o, kernel).map(drop))
}

/// Two input arrays (rows of `A` and of `B` values, the same number) into one output of rows of
/// `C`, on [`par::run`].
pub fn map2<T: Float, const A: usize, const B: usize, const C: usize>(
    py: Python<'_>,
    (x, xname): (&Arr, &str),
    (y, yname): (&Arr, &str),
    out: &Arr,
    kernel: impl Fn(&[[T; A]], &[[T; B]], &mut [[T; C]]) -> Result<(), BatchError> + Sync + Send,
) -> PyResult<()> {
    let (xa, ya) = (read::<T, A>(x, xname)?, read::<T, B>(y, yname)?);
    let mut oa = write::<T, C>(out, "out")?;
    let ins = (rows(&xa), rows(&ya));
    par::run(py, ins, rows_mut(&mut oa), |(x, y), o| kernel(x, y, o))?;
    Ok(())
}

/// The single-rotation test, the one for every fast path: the `N` values of `x` if it is one
/// rotation, a C-contiguous array of `T` of exactly the row shape of `N` (`(4,)`, `(3,)`,
/// `(3, 3)`), else `None`. Called through [`one_row!`], which tries float64, then float32.
pub fn row<T: Float, const N: usize>(x: &Arr) -> Option<[T; N]> {
    // Shape and dtype number first: integer compares. The typed cast compares whole dtypes through
    // numpy's cast machinery, which made a float32 call (after its float64 attempt) 0.4 us slower.
    let u = x.cast::<PyUntypedArray>().ok()?;
    if u.shape() != row_shape(N) || u.dtype().num() != T::TYPE_NUM as c_int {
        return None;
    }
    // A copy under the GIL needs no borrow flag: `to_vec` skips the borrow tracking that
    // `try_readonly` takes and releases (about 0.1 us per array).
    let v = x.cast::<PyArrayDyn<T>>().ok()?.to_vec().ok()?;
    <[T; N]>::try_from(v.as_slice()).ok()
}

/// The float type of a single-row call, from the type number of its first argument: `None` when
/// that is not a float32 or float64 array (the general path then handles it).
pub fn row_dtype(x: &Arr) -> Option<Dtype> {
    let num = x.cast::<PyUntypedArray>().ok()?.dtype().num();
    if num == f64::TYPE_NUM as c_int {
        Some(Dtype::F64)
    } else if num == f32::TYPE_NUM as c_int {
        Some(Dtype::F32)
    } else {
        None
    }
}

/// The body of every single-row function: `one_row!((x: A, y: B), |T| body)` evaluates `body`
/// (a `PyResult`) with `T` = `f64` when every argument is one float64 rotation (see [`row`]),
/// with `T` = `f32` when every one is a float32 rotation, each `x` rebound to its `[T; A]`, and
/// gives `Ok(Some(result))`; else `Ok(None)`: Python then takes the general path, which handles or
/// reports everything else (mixed dtypes included). float32 in, float32 out, as in a batch call.
macro_rules! one_row {
    (($first:ident: $n0:literal $(, $x:ident: $n:literal)*), |$t:ident| $body:expr) => {
        // The first argument's dtype picks the type, so a float32 call makes no float64 attempt.
        match $crate::ops::row_dtype($first) {
            Some(d) => $crate::arrays::by_dtype!(d, $t => {
                if let (Some($first), $(Some($x),)*) =
                    ($crate::ops::row::<$t, $n0>($first), $($crate::ops::row::<$t, $n>($x),)*)
                {
                    $body.map(Some)
                } else {
                    Ok(None)
                }
            }),
            None => Ok(None),
        }
    };
}
pub(crate) use one_row;

/// A new array of shape `shape` holding `v`.
pub fn new_array<'py, T: Float, const N: usize>(
    py: Python<'py>,
    v: [T; N],
    shape: &[usize],
) -> PyResult<Arr<'py>> {
    let a = PyArray1::from_slice(py, &v);
    if shape.len() == 1 {
        return Ok(a.into_any());
    }
    Ok(a.reshape(shape)?.into_any())
}

/// The result of a single-row function: a new array, or `None` to take the general path.
pub type One<'py> = PyResult<Option<Arr<'py>>>;

/// A batch kernel run on one row (the GIL kept: the work is tens of nanoseconds), its result as
/// a new array of `T` of shape `shape`. The same kernel as the batch call, so the same bits.
pub fn single<'py, T: Float, const B: usize>(
    py: Python<'py>,
    shape: &[usize],
    kernel: impl FnOnce(&mut [[T; B]]) -> Result<(), BatchError>,
) -> PyResult<Arr<'py>> {
    let mut r = [[T::ZERO; B]];
    kernel(&mut r).map_err(batch_err)?;
    new_array(py, r[0], shape)
}
