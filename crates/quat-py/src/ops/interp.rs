//! Pairwise interpolation: slerp with one fraction per row or one for all, and one pair.

use pyo3::prelude::*;
use quat_core::batch::{self, Order};
use quat_core::Real;

use super::{map2, one_row, single, One};
use crate::args::Choice;
use crate::arrays::{by_dtype, dtype, flat, read, rows, rows_mut, write, Arr, Float};
use crate::par;

fn slerp_t<T: Float>(
    py: Python<'_>,
    (a, b, t, out): (&Arr, &Arr, &Arr, &Arr),
    o: Order,
) -> PyResult<()> {
    if let Ok(ts) = t.extract::<f64>() {
        let ts = T::from_f64(ts);
        return map2::<T, 4, 4, 4>(py, (a, "a"), (b, "b"), out, |a, b, r| {
            batch::slerp_scalar_t(a, o, b, o, ts, r, o)
        });
    }
    let (aa, ba, ta) = (
        read::<T, 4>(a, "a")?,
        read::<T, 4>(b, "b")?,
        read::<T, 1>(t, "t")?,
    );
    let mut oa = write::<T, 4>(out, "out")?;
    let ins = ((rows(&aa), rows(&ba)), flat(&ta));
    par::run(py, ins, rows_mut(&mut oa), |((a, b), t), r| {
        batch::slerp(a, o, b, o, t, r, o)
    })?;
    Ok(())
}

/// `out[i] = slerp(a[i], b[i], t[i])`; `t` an array with one value per row, or a float for all.
#[pyfunction]
pub fn slerp(
    py: Python<'_>,
    a: &Arr,
    b: &Arr,
    t: &Arr,
    out: &Arr,
    order: Choice<Order>,
) -> PyResult<()> {
    by_dtype!(dtype(a, "a")?, T => slerp_t::<T>(py, (a, b, t, out), order.0))
}

/// [`slerp`] of one float64 or float32 pair at one fraction `t` (rounded to the pair's dtype,
/// as in [`slerp`]).
#[pyfunction]
pub fn one_slerp<'py>(py: Python<'py>, a: &Arr, b: &Arr, t: f64, order: Choice<Order>) -> One<'py> {
    let o = order.0;
    one_row!((a: 4, b: 4), |T| single::<T, 4>(py, &[4], |r| {
        batch::slerp_scalar_t(&[a], o, &[b], o, T::from_f64(t), r, o)
    }))
}
