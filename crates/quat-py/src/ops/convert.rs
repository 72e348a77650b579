//! Conversions that do not fit the one-in/one-out table: Euler angles (a sequence, a gimbal
//! mask), matrices (the checked conversion), axis-angle (two arrays), and the validity masks.

use pyo3::prelude::*;
use quat_core::batch::{self, Order};
use quat_core::{EulerSeq, Real};

use super::{map, map2, new_array, one_row, single, with_rows, One};
use crate::args::{Choice, EulerSeqArg, MatrixMode};
use crate::arrays::{by_dtype, dtype, flat_mut, read, rows, rows_mut, write, Arr, Float};
use crate::error::batch_err;
use crate::par;

fn quat_to_euler_t<T: Float>(
    py: Python<'_>,
    (q, out, gimbal): (&Arr, &Arr, Option<&mut [bool]>),
    o: Order,
    s: EulerSeq,
) -> PyResult<usize> {
    with_rows::<T, 4, 3, _>((q, "q"), out, |q, out| {
        let counts = par::run(py, q, (out, gimbal), |q, (out, g)| {
            batch::quat_to_euler(q, o, s, out, g)
        })?;
        Ok(counts.into_iter().sum())
    })
}

/// `out[i]` = the Euler angles (radians) of `q[i]` in convention `seq`; `gimbal[i]` (a bool array,
/// optional) whether row `i` is at gimbal lock. Returns the number of locked rows.
#[pyfunction]
#[pyo3(signature = (q, out, order, seq, gimbal=None))]
pub fn quat_to_euler(
    py: Python<'_>,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
    seq: EulerSeqArg,
    gimbal: Option<&Arr>,
) -> PyResult<usize> {
    let mut ga = gimbal.map(|g| write::<bool, 1>(g, "gimbal")).transpose()?;
    let g = ga.as_mut().map(|g| flat_mut(g));
    by_dtype!(dtype(q, "q")?, T => quat_to_euler_t::<T>(py, (q, out, g), order.0, seq.0))
}

/// `out[i]` = the quaternion of the Euler angles `angles[i]` (radians) in convention `seq`.
#[pyfunction]
pub fn euler_to_quat(
    py: Python<'_>,
    angles: &Arr,
    out: &Arr,
    order: Choice<Order>,
    seq: EulerSeqArg,
) -> PyResult<()> {
    let (o, s, a) = (order.0, seq.0, (angles, "angles"));
    by_dtype!(dtype(angles, "angles")?, T => map::<T, 3, 4>(py, a, out, |a, r| batch::euler_to_quat(a, s, r, o)))
}

/// [`euler_to_quat`] of one float64 or float32 triple of angles.
#[pyfunction]
pub fn one_euler<'py>(
    py: Python<'py>,
    angles: &Arr,
    order: Choice<Order>,
    seq: EulerSeqArg,
) -> One<'py> {
    one_row!((angles: 3), |T| single::<T, 4>(py, &[4], |r| {
        batch::euler_to_quat(&[angles], seq.0, r, order.0)
    }))
}

/// [`quat_to_euler`] of one float64 or float32 quaternion away from gimbal lock: its angles;
/// None at the lock, as for any input without the fast path, so that the caller's general path
/// reports it (the common call builds no tuple).
#[pyfunction]
pub fn one_as_euler<'py>(
    py: Python<'py>,
    q: &Arr,
    order: Choice<Order>,
    seq: EulerSeqArg,
) -> PyResult<Option<Arr<'py>>> {
    let angles = one_row!((q: 4), |T| {
        let mut a = [[T::ZERO; 3]];
        batch::quat_to_euler(&[q], order.0, seq.0, &mut a, None)
            .map_err(batch_err)
            .and_then(|locked| match locked {
                0 => new_array(py, a[0], &[3]).map(Some),
                _ => Ok(None),
            })
    });
    angles.map(Option::flatten)
}

/// What the matrix test found in one chunk of rows.
struct MatrixCheck {
    invalid: usize,
    first_invalid: Option<usize>,
}

impl MatrixCheck {
    fn of(invalid: usize, valid: &[bool]) -> Self {
        MatrixCheck {
            invalid,
            first_invalid: valid.iter().position(|ok| !ok),
        }
    }
}

/// The checks of the chunks of one call as `(invalid rows, first invalid row or -1)`.
fn fold(parts: Vec<(MatrixCheck, usize)>) -> (usize, i64) {
    let (mut bad, mut first, mut base) = (0, None, 0);
    for (c, len) in parts {
        first = first.or(c.first_invalid.map(|f| base + f));
        bad += c.invalid;
        base += len;
    }
    (bad, first.map_or(-1, |f| f as i64))
}

fn matrix_to_quat_t<T: Float>(
    py: Python<'_>,
    (m, out): (&Arr, &Arr),
    o: Order,
    mode: MatrixMode,
    tol: T,
) -> PyResult<(usize, i64)> {
    with_rows::<T, 9, 4, _>((m, "m"), out, |m, out| match mode {
        MatrixMode::Nearest => {
            par::run(py, m, out, |m, r| batch::matrix_to_quat_nearest(m, r, o))?;
            Ok((0, -1))
        }
        MatrixMode::Checked => {
            let parts = par::run(py, m, out, |m, r| {
                let mut valid = vec![false; m.len()];
                let invalid = batch::matrix_to_quat_checked(m, tol, r, o, &mut valid)?;
                Ok((MatrixCheck::of(invalid, &valid), m.len()))
            })?;
            Ok(fold(parts))
        }
    })
}

/// Matrices (..., 3, 3) to quaternions, `mode` `"checked"` (see
/// [`batch::matrix_to_quat_checked`]) or `"nearest"` (every row the nearest rotation). Returns
/// `(invalid rows, first invalid row or -1)`; `(0, -1)` for `"nearest"`.
#[pyfunction]
pub fn matrix_to_quat(
    py: Python<'_>,
    m: &Arr,
    out: &Arr,
    order: Choice<Order>,
    mode: Choice<MatrixMode>,
    tol: f64,
) -> PyResult<(usize, i64)> {
    by_dtype!(dtype(m, "m")?, T => matrix_to_quat_t::<T>(py, (m, out), order.0, mode.0, T::from_f64(tol)))
}

/// [`matrix_to_quat`] `"checked"` of one float64 or float32 matrix, within `tols.0` (float64)
/// or `tols.1` (float32).
#[pyfunction]
pub fn one_from_matrix<'py>(
    py: Python<'py>,
    m: &Arr,
    order: Choice<Order>,
    tols: (f64, f32),
) -> One<'py> {
    let (t64, t32) = tols;
    one_row!((m: 9), |T| {
        let wide = std::mem::size_of::<T>() == 8;
        let tol = T::from_f64(if wide { t64 } else { f64::from(t32) });
        single::<T, 4>(py, &[4], |r| {
            batch::matrix_to_quat_checked(&[m], tol, r, order.0, &mut [false]).map(|_| ())
        })
    })
}

fn matrix_validity_t<T: Float>(py: Python<'_>, m: &Arr, tol: T) -> PyResult<(usize, i64)> {
    let ma = read::<T, 9>(m, "m")?;
    let mi = rows(&ma);
    let mut mask = vec![false; mi.len()];
    let parts = par::run(py, mi, mask.as_mut_slice(), |m, mask| {
        let invalid = batch::matrix_validity(m, tol, mask)?;
        Ok((MatrixCheck::of(invalid, mask), m.len()))
    })?;
    Ok(fold(parts))
}

/// Whether the matrices (..., 3, 3) are rotations within `tol` (nothing converted). Returns
/// `(invalid rows, first invalid row or -1)`.
#[pyfunction]
pub fn matrix_validity(py: Python<'_>, m: &Arr, tol: f64) -> PyResult<(usize, i64)> {
    by_dtype!(dtype(m, "m")?, T => matrix_validity_t::<T>(py, m, T::from_f64(tol)))
}

fn validity_t<T: Float>(
    py: Python<'_>,
    q: &Arr,
    mask: &mut [bool],
    o: Order,
    tol: T,
) -> PyResult<usize> {
    let qa = read::<T, 4>(q, "q")?;
    let n = par::run(py, rows(&qa), mask, |q, m| batch::validity(q, o, tol, m))?;
    Ok(n.into_iter().sum())
}

/// `out[i]` = whether `q[i]` is a finite unit quaternion within `tol`; returns the invalid count.
#[pyfunction]
pub fn validity(
    py: Python<'_>,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
    tol: f64,
) -> PyResult<usize> {
    let mut ma = write::<bool, 1>(out, "out")?;
    let mask = flat_mut(&mut ma);
    by_dtype!(dtype(q, "q")?, T => validity_t::<T>(py, q, mask, order.0, T::from_f64(tol)))
}

fn quat_to_axis_angle_t<T: Float>(
    py: Python<'_>,
    (q, axis_out, angle_out): (&Arr, &Arr, &Arr),
    o: Order,
) -> PyResult<()> {
    let qa = read::<T, 4>(q, "q")?;
    let mut aa = write::<T, 3>(axis_out, "axis_out")?;
    let mut ta = write::<T, 1>(angle_out, "angle_out")?;
    let outs = (rows_mut(&mut aa), flat_mut(&mut ta));
    par::run(py, rows(&qa), outs, |q, (a, t)| {
        batch::quat_to_axis_angle(q, o, a, t)
    })?;
    Ok(())
}

/// `axis_out[i]`, `angle_out[i]` = the unit axis and angle (radians) of `q[i]`.
#[pyfunction]
pub fn quat_to_axis_angle(
    py: Python<'_>,
    q: &Arr,
    axis_out: &Arr,
    angle_out: &Arr,
    order: Choice<Order>,
) -> PyResult<()> {
    by_dtype!(dtype(q, "q")?, T => quat_to_axis_angle_t::<T>(py, (q, axis_out, angle_out), order.0))
}

/// `out[i]` = the rotation by `angle[i]` radians about `axis[i]`.
#[pyfunction]
pub fn axis_angle_to_quat(
    py: Python<'_>,
    axis: &Arr,
    angle: &Arr,
    out: &Arr,
    order: Choice<Order>,
) -> PyResult<()> {
    let (o, a, t) = (order.0, (axis, "axis"), (angle, "angle"));
    by_dtype!(dtype(axis, "axis")?, T => map2::<T, 3, 1, 4>(py, a, t, out, |a, t, r| batch::axis_angle_to_quat(a, t.as_flattened(), r, o)))
}
