//! Time series: keyframe resampling on int64 times and sign continuity. Each walks its whole
//! series in order, so it runs on the calling thread ([`par::serial`]).

use pyo3::prelude::*;
use quat_core::batch::{self, Order, ResampleMethod, UnflipState};
use quat_core::Quat;

use crate::arrays::{dtype, read, rows, rows_mut, write, Dtype, Float};
use crate::conversion::{MethodArg, OrderArg};
use crate::par;

type Arrays<'a, 'py> = (
    &'a Bound<'py, PyAny>,
    &'a Bound<'py, PyAny>,
    &'a Bound<'py, PyAny>,
    &'a Bound<'py, PyAny>,
);

fn resample_t<T: Float>(
    py: Python<'_>,
    (times, q, new_times, out): Arrays<'_, '_>,
    o: Order,
    m: ResampleMethod,
) -> PyResult<usize> {
    let (ta, na) = (
        read::<i64, 1>(times, "times")?,
        read::<i64, 1>(new_times, "new_times")?,
    );
    let (ts, ns) = (
        rows::<i64, 1>(&ta).as_flattened(),
        rows::<i64, 1>(&na).as_flattened(),
    );
    let qa = read::<T, 4>(q, "q")?;
    let mut oa = write::<T, 4>(out, "out")?;
    let (qi, oo) = (rows(&qa), rows_mut(&mut oa));
    par::serial(py, ns.len(), || batch::resample(ts, qi, o, ns, oo, o, m))
}

/// Keyframes `(times, q)` resampled at `new_times` (int64, sorted); returns the rows outside.
#[pyfunction]
pub fn resample(
    py: Python<'_>,
    times: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    new_times: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: OrderArg,
    method: MethodArg,
) -> PyResult<usize> {
    let arrays = (times, q, new_times, out);
    match dtype(q, "q")? {
        Dtype::F64 => resample_t::<f64>(py, arrays, order.0, method.0),
        Dtype::F32 => resample_t::<f32>(py, arrays, order.0, method.0),
    }
}

/// The reference row carried between chunks, as Python holds it: wxyz float64.
type State = Option<[f64; 4]>;

fn unflip_t<T: Float>(
    py: Python<'_>,
    (q, out): (&Bound<'_, PyAny>, &Bound<'_, PyAny>),
    o: Order,
    state: State,
) -> PyResult<(usize, State)> {
    let qa = read::<T, 4>(q, "q")?;
    let mut oa = write::<T, 4>(out, "out")?;
    let (qi, oo) = (rows(&qa), rows_mut(&mut oa));
    let mut st = UnflipState::<T> {
        last: state.map(|s| Quat::from_wxyz(s.map(T::from_f64))),
    };
    let flips = par::serial(py, qi.len(), || batch::unflip(qi, o, oo, &mut st))?;
    Ok((flips, st.last.map(|p| p.to_wxyz().map(|v| v.to_f64()))))
}

/// Sign continuity of a series into `out`; `state` is the last reference (wxyz, float64) or
/// None. Returns `(flips, new state or None)`.
#[pyfunction]
#[pyo3(signature = (q, out, order, state=None))]
pub fn unflip(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: OrderArg,
    state: State,
) -> PyResult<(usize, State)> {
    match dtype(q, "q")? {
        Dtype::F64 => unflip_t::<f64>(py, (q, out), order.0, state),
        Dtype::F32 => unflip_t::<f32>(py, (q, out), order.0, state),
    }
}
