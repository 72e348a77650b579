//! Products and rotations of vectors: row by row, one quaternion against many rows, and one
//! pair.

use pyo3::prelude::*;
use quat_core::batch::{self, Order};
use quat_core::Quat;

use super::{map, map2, one_row, single, One};
use crate::args::Choice;
use crate::arrays::{by_dtype, dtype, one_row, read, Arr, Float};

/// `out = p * q` row by row (Hamilton product), all three in `order`.
#[pyfunction]
pub fn compose(py: Python<'_>, p: &Arr, q: &Arr, out: &Arr, order: Choice<Order>) -> PyResult<()> {
    let o = order.0;
    let (p, q) = ((p, "p"), (q, "q"));
    by_dtype!(dtype(p.0, "p")?, T => map2::<T, 4, 4, 4>(py, p, q, out, |p, q, r| batch::compose(p, o, q, o, r, o)))
}

/// The one quaternion of a `(4,)` array.
fn one_quat<T: Float>(a: &Arr, name: &str, o: Order) -> PyResult<Quat<T>> {
    Ok(o.load(&one_row::<T, 4>(&read::<T, 4>(a, name)?, name)?))
}

fn compose_one_t<T: Float>(
    py: Python<'_>,
    (p, q, out): (&Arr, &Arr, &Arr),
    o: Order,
    p_first: bool,
) -> PyResult<()> {
    let p1 = one_quat::<T>(p, "p", o)?;
    map::<T, 4, 4>(py, (q, "q"), out, |q, r| {
        batch::compose_one(p1, p_first, q, o, r, o)
    })
}

/// `out = p * q[i]` (`p_first = false`) or `out = q[i] * p` (`p_first = true`) for one `p` of
/// shape `(4,)`.
#[pyfunction]
pub fn compose_one(
    py: Python<'_>,
    p: &Arr,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
    p_first: bool,
) -> PyResult<()> {
    by_dtype!(dtype(q, "q")?, T => compose_one_t::<T>(py, (p, q, out), order.0, p_first))
}

/// `out[i] = q[i] v[i] q[i]*`.
#[pyfunction]
pub fn rotate(py: Python<'_>, q: &Arr, v: &Arr, out: &Arr, order: Choice<Order>) -> PyResult<()> {
    let o = order.0;
    let (q, v) = ((q, "q"), (v, "v"));
    by_dtype!(dtype(q.0, "q")?, T => map2::<T, 4, 3, 3>(py, q, v, out, |q, v, r| batch::rotate(q, o, v, r)))
}

fn rotate_by_one_t<T: Float>(
    py: Python<'_>,
    (q, v, out): (&Arr, &Arr, &Arr),
    o: Order,
) -> PyResult<()> {
    let q1 = one_quat::<T>(q, "q", o)?;
    map::<T, 3, 3>(py, (v, "v"), out, |v, r| batch::rotate_by_one(q1, v, r))
}

/// `out[i] = R v[i]` for one quaternion `q` of shape `(4,)`.
#[pyfunction]
pub fn rotate_by_one(
    py: Python<'_>,
    q: &Arr,
    v: &Arr,
    out: &Arr,
    order: Choice<Order>,
) -> PyResult<()> {
    by_dtype!(dtype(v, "v")?, T => rotate_by_one_t::<T>(py, (q, v, out), order.0))
}

/// [`compose`] of one float64 or float32 pair.
#[pyfunction]
pub fn one_multiply<'py>(py: Python<'py>, p: &Arr, q: &Arr, order: Choice<Order>) -> One<'py> {
    let o = order.0;
    one_row!((p: 4, q: 4), |T| single::<T, 4>(py, &[4], |r| {
        batch::compose(&[p], o, &[q], o, r, o)
    }))
}

/// [`rotate`] of one quaternion and vector, both float64 or both float32.
#[pyfunction]
pub fn one_rotate<'py>(py: Python<'py>, q: &Arr, v: &Arr, order: Choice<Order>) -> One<'py> {
    one_row!((q: 4, v: 3), |T| single::<T, 3>(py, &[3], |r| {
        batch::rotate(&[q], order.0, &[v], r)
    }))
}
