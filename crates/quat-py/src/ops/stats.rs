//! Statistics over rotations: the weighted mean of a whole array, and the angle between pairs.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quat_core::batch::{self, Order};

use super::map2;
use crate::args::Choice;
use crate::arrays::{by_dtype, dtype, flat, read, rows, rows_mut, write, Arr, Float};
use crate::par;

fn mean_t<T: Float>(
    py: Python<'_>,
    (q, out, weights): (&Arr, &Arr, Option<&Arr>),
    o: Order,
) -> PyResult<bool> {
    let qa = read::<T, 4>(q, "q")?;
    let wa = weights.map(|w| read::<T, 1>(w, "weights")).transpose()?;
    let ws = wa.as_ref().map(|w| flat(w));
    let mut oa = write::<T, 4>(out, "out")?;
    let outs = rows_mut::<T, 4>(&mut oa);
    let qi = rows(&qa);
    let groups = outs.len();
    if groups == 0 || qi.len() % groups != 0 {
        return Err(PyValueError::new_err(
            "the rows of `q` must split into as many equal groups as `out` has rows",
        ));
    }
    let n = qi.len() / groups;
    par::serial(py, qi.len(), || {
        let mut all = true;
        for (k, oo) in outs.iter_mut().enumerate() {
            let wk = ws.map(|w| &w[k * n..(k + 1) * n]);
            all &= batch::mean(&qi[k * n..(k + 1) * n], o, wk, oo, o)?;
        }
        Ok(all)
    })
}

/// The weighted mean of the rows of `q`, in groups: `out` (shape (..., 4)) has one row per
/// group, and group `k` is rows `k n .. (k + 1) n` of `q`, `n` = rows / groups (all rows for an
/// `out` of shape (4,)); `weights` one per row or None. Returns whether every mean is defined
/// (an undefined one is a NaN row).
#[pyfunction]
#[pyo3(signature = (q, out, order, weights=None))]
pub fn mean(
    py: Python<'_>,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
    weights: Option<&Arr>,
) -> PyResult<bool> {
    by_dtype!(dtype(q, "q")?, T => mean_t::<T>(py, (q, out, weights), order.0))
}

/// `out[i]` = the angle between the rotations `p[i]` and `q[i]`, one value per row.
#[pyfunction]
pub fn angle_between(
    py: Python<'_>,
    p: &Arr,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
) -> PyResult<()> {
    let (o, p, q) = (order.0, (p, "p"), (q, "q"));
    by_dtype!(dtype(p.0, "p")?, T => map2::<T, 4, 4, 1>(py, p, q, out, |p, q, r| batch::angle_between(p, o, q, o, r.as_flattened_mut())))
}
