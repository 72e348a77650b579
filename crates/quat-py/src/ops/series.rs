//! Time series: keyframe resampling on int64 or float64 times and sign continuity. Each walks its whole
//! series in order, so it runs on the calling thread ([`par::serial`]).

use numpy::PyArrayDyn;
use pyo3::prelude::*;
use quat_core::batch::{self, Order, ResampleMethod, UnflipState};
use quat_core::Quat;

use super::with_rows;
use crate::args::Choice;
use crate::arrays::{by_dtype, dtype, flat, read, Arr, Float};
use crate::par;

type Arrays<'a, 'py> = (&'a Arr<'py>, &'a Arr<'py>, &'a Arr<'py>, &'a Arr<'py>);

fn resample_t<T: Float>(
    py: Python<'_>,
    (times, q, new_times, out): Arrays<'_, '_>,
    o: Order,
    m: ResampleMethod,
) -> PyResult<usize> {
    if times.cast::<PyArrayDyn<f64>>().is_ok() {
        let ta = read::<f64, 1>(times, "times")?;
        let na = read::<f64, 1>(new_times, "new_times")?;
        let (ts, ns) = (flat(&ta), flat(&na));
        return with_rows::<T, 4, 4, _>((q, "q"), out, |q, out| {
            par::serial(py, ns.len(), || {
                batch::resample_f64_times(ts, q, o, ns, out, o, m)
            })
        });
    }
    let ta = read::<i64, 1>(times, "times")?;
    let na = read::<i64, 1>(new_times, "new_times")?;
    let (ts, ns) = (flat(&ta), flat(&na));
    with_rows::<T, 4, 4, _>((q, "q"), out, |q, out| {
        par::serial(py, ns.len(), || batch::resample(ts, q, o, ns, out, o, m))
    })
}

/// Keyframes `(times, q)` resampled at `new_times`, both sorted and of one dtype: int64 (exact,
/// [`batch::resample`]) or float64 in any unit ([`batch::resample_f64_times`]: the fractions in
/// f64, NaN or infinite times a `ValueError`). Returns the rows outside.
#[pyfunction]
pub fn resample(
    py: Python<'_>,
    times: &Arr,
    q: &Arr,
    new_times: &Arr,
    out: &Arr,
    order: Choice<Order>,
    method: Choice<ResampleMethod>,
) -> PyResult<usize> {
    let arrays = (times, q, new_times, out);
    by_dtype!(dtype(q, "q")?, T => resample_t::<T>(py, arrays, order.0, method.0))
}

/// The reference row carried between chunks, as Python holds it: wxyz float64.
type State = Option<[f64; 4]>;

fn unflip_t<T: Float>(
    py: Python<'_>,
    (q, out): (&Arr, &Arr),
    o: Order,
    state: State,
) -> PyResult<(usize, State)> {
    let mut st = UnflipState::<T> {
        last: state.map(|s| Quat::from_wxyz(s.map(T::from_f64))),
    };
    let flips = with_rows::<T, 4, 4, _>((q, "q"), out, |q, out| {
        par::serial(py, q.len(), || batch::unflip(q, o, out, &mut st))
    })?;
    Ok((flips, st.last.map(|p| p.to_wxyz().map(|v| v.to_f64()))))
}

/// Sign continuity of a series into `out`; `state` is the last reference (wxyz, float64) or
/// None. Returns `(flips, new state or None)`.
#[pyfunction]
#[pyo3(signature = (q, out, order, state=None))]
pub fn unflip(
    py: Python<'_>,
    q: &Arr,
    out: &Arr,
    order: Choice<Order>,
    state: State,
) -> PyResult<(usize, State)> {
    by_dtype!(dtype(q, "q")?, T => unflip_t::<T>(py, (q, out), order.0, state))
}
