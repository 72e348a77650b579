//! `quatkit._quatkit`: the compiled core of the Python package `quatkit`.
//!
//! Thin bindings over `quat_core::batch`: each function takes C-contiguous float32 or float64
//! arrays (inputs and a caller-allocated `out` of the same dtype), checks dtype and trailing shape,
//! and runs the kernel with the GIL released, over rayon threads above a size threshold
//! ([`par::run`]). No maths here: the public, documented API with broadcasting, dtype promotion,
//! `out=` handling and `errors=` lives in `python/quatkit/__init__.py`.

mod arrays;
mod io;
mod par;

use arrays::{flat, flat_mut, is_f64, one_quat, ro, rows, rows_mut, rw};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quat_core::batch::{self, ResampleMethod, UnflipState};
use quat_core::{EulerSeq, Quat};

/// Runs `$body` with `$T` the float type of array `$a` (`TypeError` for other dtypes).
macro_rules! with_float {
    ($a:expr, $name:expr, $T:ident => $body:block) => {
        if is_f64($a, $name)? {
            type $T = f64;
            $body
        } else {
            type $T = f32;
            $body
        }
    };
}

/// A kernel of one row-array input and one row-array output:
/// `map_rows!(py, x "name" [IN], out [OUT], |x, out| kernel(x, out))`.
/// `OUT = 1` means a flat output (one value per row).
macro_rules! map_rows {
    ($py:expr, $x:ident $xname:literal [$a:literal], $out:ident [1], |$i:ident, $o:ident| $call:expr) => {
        with_float!($x, $xname, T => {
            map_rows!(@ $py, T, $x $xname [$a], $out [1], |$i, $o| $call, flat_mut::<T>)
        })
    };
    ($py:expr, $x:ident $xname:literal [$a:literal], $out:ident [$b:literal], |$i:ident, $o:ident| $call:expr) => {
        with_float!($x, $xname, T => {
            map_rows!(@ $py, T, $x $xname [$a], $out [$b], |$i, $o| $call)
        })
    };
    // The same with the float type `$T` already chosen.
    (@ $py:expr, $T:ty, $x:ident $xname:literal [$a:literal], $out:ident [$b:literal], |$i:ident, $o:ident| $call:expr) => {
        map_rows!(@ $py, $T, $x $xname [$a], $out [$b], |$i, $o| $call, rows_mut::<$T, $b>)
    };
    (@ $py:expr, $T:ty, $x:ident $xname:literal [$a:literal], $out:ident [$b:literal], |$i:ident, $o:ident| $call:expr, $view:expr) => {{
        let xa = ro::<$T>($x, $xname, $a)?;
        let mut oa = rw::<$T>($out, "out", $b)?;
        let $i = rows::<$T, $a>(&xa, $xname)?;
        let $o = $view(&mut oa, "out")?;
        par::run($py, $i, $o, |$i, $o| $call)?;
        Ok(())
    }};
}

/// `out = p * q` row by row (Hamilton product), all three in `order`.
#[pyfunction]
fn compose(
    py: Python<'_>,
    p: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(p, "p", T => {
        let (pa, qa) = (ro::<T>(p, "p", 4)?, ro::<T>(q, "q", 4)?);
        let mut oa = rw::<T>(out, "out", 4)?;
        let ins = (rows::<T, 4>(&pa, "p")?, rows::<T, 4>(&qa, "q")?);
        let out = rows_mut::<T, 4>(&mut oa, "out")?;
        par::run(py, ins, out, |(p, q), out| batch::compose(p, o, q, o, out, o))?;
        Ok(())
    })
}

/// `out = p * q[i]` (`p_first = false`) or `out = q[i] * p` (`p_first = true`) for one `p` of
/// shape `(4,)`.
#[pyfunction]
fn compose_one(
    py: Python<'_>,
    p: &Bound<'_, PyAny>,
    p_first: bool,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let pa = ro::<T>(p, "p", 4)?;
        let p1: Quat<T> = o.load(&one_quat(&pa, "p")?);
        map_rows!(@ py, T, q "q" [4], out [4], |q, out| batch::compose_one(p1, p_first, q, o, out, o))
    })
}

/// `out[i] = q[i] v[i] q[i]*`.
#[pyfunction]
fn rotate(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let (qa, va) = (ro::<T>(q, "q", 4)?, ro::<T>(v, "v", 3)?);
        let mut oa = rw::<T>(out, "out", 3)?;
        let ins = (rows::<T, 4>(&qa, "q")?, rows::<T, 3>(&va, "v")?);
        let out = rows_mut::<T, 3>(&mut oa, "out")?;
        par::run(py, ins, out, |(q, v), out| batch::rotate(q, o, v, out))?;
        Ok(())
    })
}

/// `out[i] = R v[i]` for one quaternion `q` of shape `(4,)`.
#[pyfunction]
fn rotate_by_one(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(v, "v", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let q1: Quat<T> = o.load(&one_quat(&qa, "q")?);
        map_rows!(@ py, T, v "v" [3], out [3], |v, out| batch::rotate_by_one(q1, v, out))
    })
}

/// `out[i] = q[i]^-1`.
#[pyfunction]
fn inverse(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [4], |q, out| batch::inverse(q, o, out))
}

/// `out[i] = q[i] / |q[i]|`.
#[pyfunction]
fn normalize(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [4], |q, out| batch::normalize(q, o, out))
}

/// `out[i]` = the canonical sign of `q[i]`.
#[pyfunction]
fn canonical(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [4], |q, out| batch::canonical(q, o, out))
}

/// `out[i]` = the rotation angle of `q[i]` in `[0, pi]`; `out` has one value per row.
#[pyfunction]
fn angle(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [1], |q, out| batch::angle(q, o, out))
}

/// Parses an Euler sequence (`"xyz"`, `"ZYX"`, `"sxyz"`, `"rzyx"`), `ValueError` otherwise.
fn euler_seq(seq: &str) -> PyResult<EulerSeq> {
    EulerSeq::parse(seq)
        .map_err(|e| PyValueError::new_err(format!("invalid Euler sequence {seq:?}: {e}")))
}

/// Checks an Euler sequence string; returns its canonical (scipy) spelling.
#[pyfunction]
fn parse_euler_seq(seq: &str) -> PyResult<String> {
    Ok(euler_seq(seq)?.to_string())
}

/// `out[i]` = the Euler angles (radians) of `q[i]` in convention `seq`; `gimbal[i]` (a bool array,
/// optional) whether row `i` is at gimbal lock. Returns the number of locked rows.
#[pyfunction]
#[pyo3(signature = (q, seq, out, order, gimbal=None))]
fn quat_to_euler(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    seq: &str,
    out: &Bound<'_, PyAny>,
    order: &str,
    gimbal: Option<&Bound<'_, PyAny>>,
) -> PyResult<usize> {
    let o = arrays::order(order)?;
    let s = euler_seq(seq)?;
    let mut ga = gimbal.map(|g| rw::<bool>(g, "gimbal", 1)).transpose()?;
    let g = match ga.as_mut() {
        Some(g) => Some(flat_mut::<bool>(g, "gimbal")?),
        None => None,
    };
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let mut oa = rw::<T>(out, "out", 3)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let oo = rows_mut::<T, 3>(&mut oa, "out")?;
        let counts = par::run(py, qi, (oo, g), |q, (out, g)| batch::quat_to_euler(q, o, s, out, g))?;
        Ok(counts.into_iter().sum())
    })
}

/// `out[i]` (shape (..., 3, 3)) = the rotation matrix of `q[i]`, row-major.
#[pyfunction]
fn quat_to_matrix(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let mut oa = rw::<T>(out, "out", 3)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let oo = rows_mut::<T, 9>(&mut oa, "out")?;
        par::run(py, qi, oo, |q, out| batch::quat_to_matrix(q, o, out))?;
        Ok(())
    })
}

/// Matrices to quaternions. `mode`: `"plain"` (Shepperd, unchecked), `"nearest"` (every row the
/// nearest rotation), `"checked"` (rows that are rotations within `tol`: Shepperd; the others the
/// nearest rotation, NaN for non-finite or `det <= 0`), `"validate"` (only the validity test, no
/// output written). Returns `(invalid rows, first invalid row or -1)` (0, -1 for `"plain"` and
/// `"nearest"`).
#[pyfunction]
fn matrix_to_quat(
    py: Python<'_>,
    m: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
    mode: &str,
    tol: f64,
) -> PyResult<(usize, i64)> {
    let o = arrays::order(order)?;
    with_float!(m, "m", T => {
        let ma = ro::<T>(m, "m", 3)?;
        let mi = rows::<T, 9>(&ma, "m")?;
        let tol = tol as T;
        let fold = |parts: Vec<(usize, Option<usize>, usize)>| {
            let (mut bad, mut first, mut base) = (0usize, -1i64, 0usize);
            for (b, f, len) in parts {
                if first < 0 {
                    if let Some(f) = f {
                        first = (base + f) as i64;
                    }
                }
                bad += b;
                base += len;
            }
            (bad, first)
        };
        const BLOCK: usize = 256;
        if mode == "validate" {
            let mut mask = vec![false; mi.len()];
            let parts = par::run(py, mi, mask.as_mut_slice(), |m, mask| {
                let bad = batch::matrix_validity(m, tol, mask)?;
                let first = if bad > 0 { mask.iter().position(|v| !v) } else { None };
                Ok((bad, first, m.len()))
            })?;
            return Ok(fold(parts));
        }
        let mut oa = rw::<T>(out, "out", 4)?;
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        match mode {
            "plain" => {
                par::run(py, mi, oo, |m, out| batch::matrix_to_quat(m, out, o))?;
                Ok((0, -1))
            }
            "nearest" => {
                par::run(py, mi, oo, |m, out| batch::matrix_to_quat_nearest(m, out, o))?;
                Ok((0, -1))
            }
            "checked" => {
                let parts = par::run(py, mi, oo, |m, out| {
                                        let mut mask = [false; BLOCK];
                    let (mut bad, mut first) = (0usize, None);
                    for (k, (mb, ob)) in m.chunks(BLOCK).zip(out.chunks_mut(BLOCK)).enumerate() {
                        let mk = &mut mask[..mb.len()];
                        let nb = batch::matrix_validity(mb, tol, mk)?;
                        batch::matrix_to_quat(mb, ob, o)?;
                        if nb > 0 {
                            for (i, ok) in mk.iter().enumerate() {
                                if !ok {
                                    first = first.or(Some(k * BLOCK + i));
                                    batch::matrix_to_quat_nearest(
                                        &mb[i..i + 1],
                                        &mut ob[i..i + 1],
                                        o,
                                    )?;
                                }
                            }
                        }
                        bad += nb;
                    }
                    Ok((bad, first, m.len()))
                })?;
                Ok(fold(parts))
            }
            _ => Err(PyValueError::new_err(format!(
                "mode must be 'plain', 'nearest', 'checked' or 'validate', got {mode:?}"
            ))),
        }
    })
}

/// `out[i]` = whether `q[i]` is a finite unit quaternion within `tol`; returns the invalid count.
#[pyfunction]
fn validity(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    tol: f64,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<usize> {
    let o = arrays::order(order)?;
    let mut ma = rw::<bool>(out, "out", 1)?;
    let mask = flat_mut::<bool>(&mut ma, "out")?;
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let tol = tol as T;
        let n = par::run(py, qi, mask, |q, m| batch::validity(q, o, tol, m))?;
        Ok(n.into_iter().sum())
    })
}

/// `out[i]` = the quaternion of the Euler angles `angles[i]` (radians) in convention `seq`.
#[pyfunction]
fn euler_to_quat(
    py: Python<'_>,
    angles: &Bound<'_, PyAny>,
    seq: &str,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    let s = euler_seq(seq)?;
    map_rows!(py, angles "angles" [3], out [4], |a, out| batch::euler_to_quat(a, s, out, o))
}

/// `out[i]` = the rotation vector (radians) of `q[i]`.
#[pyfunction]
fn quat_to_rotvec(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [3], |q, out| batch::quat_to_rotvec(q, o, out))
}

/// `out[i]` = the quaternion of the rotation vector `v[i]` (radians).
#[pyfunction]
fn rotvec_to_quat(
    py: Python<'_>,
    v: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, v "v" [3], out [4], |v, out| batch::rotvec_to_quat(v, out, o))
}

/// `out[i]` = the MRPs of `q[i]`.
#[pyfunction]
fn quat_to_mrp(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, q "q" [4], out [3], |q, out| batch::quat_to_mrp(q, o, out))
}

/// `out[i]` = the quaternion of the MRPs `p[i]`.
#[pyfunction]
fn mrp_to_quat(
    py: Python<'_>,
    p: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    map_rows!(py, p "p" [3], out [4], |p, out| batch::mrp_to_quat(p, out, o))
}

/// `axis_out[i]`, `angle_out[i]` = the unit axis and angle (radians) of `q[i]`.
#[pyfunction]
fn quat_to_axis_angle(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    axis_out: &Bound<'_, PyAny>,
    angle_out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let mut aa = rw::<T>(axis_out, "axis_out", 3)?;
        let mut ta = rw::<T>(angle_out, "angle_out", 1)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let outs = (rows_mut::<T, 3>(&mut aa, "axis_out")?, flat_mut::<T>(&mut ta, "angle_out")?);
        par::run(py, qi, outs, |q, (a, t)| batch::quat_to_axis_angle(q, o, a, t))?;
        Ok(())
    })
}

/// `out[i]` = the rotation by `angle[i]` radians about `axis[i]`.
#[pyfunction]
fn axis_angle_to_quat(
    py: Python<'_>,
    axis: &Bound<'_, PyAny>,
    angle: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(axis, "axis", T => {
        let (aa, ta) = (ro::<T>(axis, "axis", 3)?, ro::<T>(angle, "angle", 1)?);
        let mut oa = rw::<T>(out, "out", 4)?;
        let ins = (rows::<T, 3>(&aa, "axis")?, flat::<T>(&ta, "angle")?);
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        par::run(py, ins, oo, |(a, t), out| batch::axis_angle_to_quat(a, t, out, o))?;
        Ok(())
    })
}

/// `out[i] = slerp(a[i], b[i], t[i])`; `t` an array with one value per row, or a float for all.
#[pyfunction]
fn slerp(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    t: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(a, "a", T => {
        let (aa, ba) = (ro::<T>(a, "a", 4)?, ro::<T>(b, "b", 4)?);
        let mut oa = rw::<T>(out, "out", 4)?;
        let ins = (rows::<T, 4>(&aa, "a")?, rows::<T, 4>(&ba, "b")?);
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        if let Ok(ts) = t.extract::<f64>() {
            let ts = ts as T;
            par::run(py, ins, oo, |(a, b), out| batch::slerp_scalar_t(a, o, b, o, ts, out, o))?;
        } else {
            let tt = ro::<T>(t, "t", 1)?;
            let ins = (ins, flat::<T>(&tt, "t")?);
            par::run(py, ins, oo, |((a, b), t), out| batch::slerp(a, o, b, o, t, out, o))?;
        }
        Ok(())
    })
}

/// Keyframes `(times, q)` resampled at `new_times` (int64, sorted); returns the rows outside.
#[pyfunction]
fn resample(
    py: Python<'_>,
    times: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    new_times: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
    method: &str,
) -> PyResult<usize> {
    let o = arrays::order(order)?;
    let m = match method {
        "slerp" => ResampleMethod::Slerp,
        "nlerp" => ResampleMethod::Nlerp,
        "nearest" => ResampleMethod::Nearest,
        _ => {
            return Err(PyValueError::new_err(format!(
                "method must be 'slerp', 'nlerp' or 'nearest', got {method:?}"
            )))
        }
    };
    let (ta, na) = (
        ro::<i64>(times, "times", 1)?,
        ro::<i64>(new_times, "new_times", 1)?,
    );
    let (ts, ns) = (flat(&ta, "times")?, flat(&na, "new_times")?);
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let mut oa = rw::<T>(out, "out", 4)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        par::serial(py, ns.len(), || batch::resample(ts, qi, o, ns, oo, o, m))
    })
}

/// Sign continuity of a series into `out`; `state` is the last reference (wxyz, float64) or
/// None. Returns `(flips, new state or None)`.
#[pyfunction]
#[pyo3(signature = (q, out, order, state=None))]
fn unflip(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
    state: Option<[f64; 4]>,
) -> PyResult<(usize, Option<[f64; 4]>)> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let mut oa = rw::<T>(out, "out", 4)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        let mut st = UnflipState::<T> {
            last: state.map(|s| Quat::from_wxyz(s.map(|v| v as T))),
        };
        let flips = par::serial(py, qi.len(), || batch::unflip(qi, o, oo, &mut st))?;
        Ok((flips, st.last.map(|p| p.to_wxyz().map(f64::from))))
    })
}

/// The weighted mean of all rows of `q` into `out` (shape (4,)); `weights` one per row or None.
/// Returns whether a mean is defined (else `out` is NaN).
#[pyfunction]
#[pyo3(signature = (q, out, order, weights=None))]
fn mean(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
    weights: Option<&Bound<'_, PyAny>>,
) -> PyResult<bool> {
    let o = arrays::order(order)?;
    with_float!(q, "q", T => {
        let qa = ro::<T>(q, "q", 4)?;
        let qi = rows::<T, 4>(&qa, "q")?;
        let wa = weights.map(|w| ro::<T>(w, "weights", 1)).transpose()?;
        let ws = match wa.as_ref() {
            Some(w) => Some(flat::<T>(w, "weights")?),
            None => None,
        };
        let mut oa = rw::<T>(out, "out", 4)?;
        let oo = rows_mut::<T, 4>(&mut oa, "out")?;
        let [oo] = oo else {
            return Err(PyValueError::new_err("`out` must have shape (4,)"));
        };
        par::serial(py, qi.len(), || batch::mean(qi, o, ws, oo, o))
    })
}

/// `out[i]` = the angle between the rotations `p[i]` and `q[i]`.
#[pyfunction]
fn angle_between(
    py: Python<'_>,
    p: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    out: &Bound<'_, PyAny>,
    order: &str,
) -> PyResult<()> {
    let o = arrays::order(order)?;
    with_float!(p, "p", T => {
        let (pa, qa) = (ro::<T>(p, "p", 4)?, ro::<T>(q, "q", 4)?);
        let mut oa = rw::<T>(out, "out", 1)?;
        let ins = (rows::<T, 4>(&pa, "p")?, rows::<T, 4>(&qa, "q")?);
        let oo = flat_mut::<T>(&mut oa, "out")?;
        par::run(py, ins, oo, |(p, q), out| batch::angle_between(p, o, q, o, out))?;
        Ok(())
    })
}

// ------------------------------------------------------------------------------------------------
// The single-rotation fast path: one float64 C-contiguous array of one rotation in, a new array
// out, the GIL kept (the work is tens of nanoseconds), no thread plan, no borrow bookkeeping beyond
// numpy's own. The same batch kernels on one row, so the bits equal those of a batch call on that
// row alone.

/// The `N` float64 values of a C-contiguous float64 array of `N` elements.
fn one_in<const N: usize>(x: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; N]> {
    let a = x
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyValueError::new_err(format!("`{name}` must be a float64 numpy array")))?;
    let r = a
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?;
    let s = r
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("`{name}`: {e}")))?;
    <[f64; N]>::try_from(s).map_err(|_| {
        PyValueError::new_err(format!("`{name}` must have {N} elements, got {}", s.len()))
    })
}

/// A new float64 array of shape `shape` holding `v`.
fn one_out<'py, const N: usize>(
    py: Python<'py>,
    v: [f64; N],
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_slice(py, &v);
    if shape.len() == 1 {
        return Ok(a.into_any());
    }
    Ok(a.reshape(shape)?.into_any())
}

fn kerr(e: batch::BatchError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// One rotation through a conversion: `op` in `as_matrix`, `from_matrix` (checked with the
/// float64 tolerance `tol`, the nearest rotation otherwise), `from_rotvec`, `as_rotvec`,
/// `from_mrp`, `as_mrp`.
#[pyfunction]
#[pyo3(signature = (op, x, order, tol=1e-12))]
fn one<'py>(
    py: Python<'py>,
    op: &str,
    x: &Bound<'py, PyAny>,
    order: &str,
    tol: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let o = arrays::order(order)?;
    match op {
        "as_matrix" => {
            let q = one_in::<4>(x, "q")?;
            let mut m = [[0.0; 9]];
            batch::quat_to_matrix(&[q], o, &mut m).map_err(kerr)?;
            one_out(py, m[0], &[3, 3])
        }
        "from_matrix" => {
            let m = one_in::<9>(x, "m")?;
            let mut ok = [false];
            let mut q = [[0.0; 4]];
            batch::matrix_validity(&[m], tol, &mut ok).map_err(kerr)?;
            if ok[0] {
                batch::matrix_to_quat(&[m], &mut q, o).map_err(kerr)?;
            } else {
                batch::matrix_to_quat_nearest(&[m], &mut q, o).map_err(kerr)?;
            }
            one_out(py, q[0], &[4])
        }
        "from_rotvec" | "from_mrp" => {
            let v = one_in::<3>(x, "v")?;
            let mut q = [[0.0; 4]];
            if op == "from_rotvec" {
                batch::rotvec_to_quat(&[v], &mut q, o).map_err(kerr)?;
            } else {
                batch::mrp_to_quat(&[v], &mut q, o).map_err(kerr)?;
            }
            one_out(py, q[0], &[4])
        }
        "as_rotvec" | "as_mrp" => {
            let q = one_in::<4>(x, "q")?;
            let mut v = [[0.0; 3]];
            if op == "as_rotvec" {
                batch::quat_to_rotvec(&[q], o, &mut v).map_err(kerr)?;
            } else {
                batch::quat_to_mrp(&[q], o, &mut v).map_err(kerr)?;
            }
            one_out(py, v[0], &[3])
        }
        _ => Err(PyValueError::new_err(format!("unknown operation {op:?}"))),
    }
}

/// One rotation from Euler angles (radians, float64 (3,)).
#[pyfunction]
fn one_euler<'py>(
    py: Python<'py>,
    angles: &Bound<'py, PyAny>,
    seq: &str,
    order: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let o = arrays::order(order)?;
    let s = euler_seq(seq)?;
    let a = one_in::<3>(angles, "angles")?;
    let mut q = [[0.0; 4]];
    batch::euler_to_quat(&[a], s, &mut q, o).map_err(kerr)?;
    one_out(py, q[0], &[4])
}

/// Euler angles (radians) of one float64 (4,) quaternion, and whether it is at gimbal lock.
#[pyfunction]
fn one_as_euler<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    seq: &str,
    order: &str,
) -> PyResult<(Bound<'py, PyAny>, bool)> {
    let o = arrays::order(order)?;
    let s = euler_seq(seq)?;
    let q = one_in::<4>(q, "q")?;
    let mut a = [[0.0; 3]];
    let locked = batch::quat_to_euler(&[q], o, s, &mut a, None).map_err(kerr)?;
    Ok((one_out(py, a[0], &[3])?, locked > 0))
}

/// `p * q` (`op = "multiply"`, both (4,)) or `q v q*` (`op = "rotate"`, `q` (4,), `v` (3,)).
#[pyfunction]
fn one2<'py>(
    py: Python<'py>,
    op: &str,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    order: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let o = arrays::order(order)?;
    let p = one_in::<4>(a, "p")?;
    if op == "rotate" {
        let v = one_in::<3>(b, "v")?;
        let mut r = [[0.0; 3]];
        batch::rotate(&[p], o, &[v], &mut r).map_err(kerr)?;
        return one_out(py, r[0], &[3]);
    }
    let q = one_in::<4>(b, "q")?;
    let mut r = [[0.0; 4]];
    batch::compose(&[p], o, &[q], o, &mut r, o).map_err(kerr)?;
    one_out(py, r[0], &[4])
}

/// One pair through slerp at one fraction `t` (the single-call fast path of `slerp`).
#[pyfunction]
fn one_slerp<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    t: f64,
    order: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let o = arrays::order(order)?;
    let p = one_in::<4>(a, "q0")?;
    let q = one_in::<4>(b, "q1")?;
    let mut r = [[0.0; 4]];
    batch::slerp_scalar_t(&[p], o, &[q], o, t, &mut r, o).map_err(kerr)?;
    one_out(py, r[0], &[4])
}

/// Sets the number of threads used for large arrays (0: all cores).
#[pyfunction]
fn set_num_threads(n: usize) {
    par::set_num_threads(n);
}

/// The number of threads used for large arrays.
#[pyfunction]
fn get_num_threads() -> usize {
    par::num_threads()
}

/// The number of cores (the default thread count).
#[pyfunction]
fn default_num_threads() -> usize {
    par::default_threads()
}

/// Sets the number of rows from which a call runs on several threads (tests use small values).
#[pyfunction]
fn set_min_parallel_rows(n: usize) {
    par::set_min_parallel_rows(n);
}

/// The number of rows from which a call runs on several threads.
#[pyfunction]
fn get_min_parallel_rows() -> usize {
    par::min_parallel_rows()
}

/// The instruction set the kernels run on (`baseline`, `avx2+fma`, `avx512`, `neon`).
#[pyfunction]
fn simd_path() -> &'static str {
    batch::active_path().name()
}

/// Test hook: panics inside a kernel run, on the calling thread (`in_worker = false`) or in a
/// pool thread (`in_worker = true`), to show that a panic becomes a Python exception.
#[pyfunction]
fn _panic_for_test(py: Python<'_>, in_worker: bool) -> PyResult<()> {
    let n = if in_worker {
        par::min_parallel_rows().max(2 * 4096 + 1)
    } else {
        1
    };
    let mut buf = vec![0u8; n];
    let threads = par::num_threads();
    par::run(py, (), buf.as_mut_slice(), |(), s: &mut [u8]| {
        if !in_worker || threads <= 1 || s.len() < n {
            panic!("test panic ({} rows)", s.len());
        }
        Ok(())
    })?;
    Ok(())
}

/// The compiled core of quatkit (use the functions of `quatkit` itself).
#[pymodule]
fn _quatkit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    io::register(m)?;
    m.add_function(wrap_pyfunction!(compose, m)?)?;
    m.add_function(wrap_pyfunction!(compose_one, m)?)?;
    m.add_function(wrap_pyfunction!(rotate, m)?)?;
    m.add_function(wrap_pyfunction!(rotate_by_one, m)?)?;
    m.add_function(wrap_pyfunction!(inverse, m)?)?;
    m.add_function(wrap_pyfunction!(normalize, m)?)?;
    m.add_function(wrap_pyfunction!(canonical, m)?)?;
    m.add_function(wrap_pyfunction!(angle, m)?)?;
    m.add_function(wrap_pyfunction!(parse_euler_seq, m)?)?;
    m.add_function(wrap_pyfunction!(quat_to_euler, m)?)?;
    m.add_function(wrap_pyfunction!(quat_to_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(matrix_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(validity, m)?)?;
    m.add_function(wrap_pyfunction!(euler_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(quat_to_rotvec, m)?)?;
    m.add_function(wrap_pyfunction!(rotvec_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(quat_to_mrp, m)?)?;
    m.add_function(wrap_pyfunction!(mrp_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(quat_to_axis_angle, m)?)?;
    m.add_function(wrap_pyfunction!(axis_angle_to_quat, m)?)?;
    m.add_function(wrap_pyfunction!(slerp, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(unflip, m)?)?;
    m.add_function(wrap_pyfunction!(mean, m)?)?;
    m.add_function(wrap_pyfunction!(angle_between, m)?)?;
    m.add_function(wrap_pyfunction!(one, m)?)?;
    m.add_function(wrap_pyfunction!(one_euler, m)?)?;
    m.add_function(wrap_pyfunction!(one_as_euler, m)?)?;
    m.add_function(wrap_pyfunction!(one2, m)?)?;
    m.add_function(wrap_pyfunction!(one_slerp, m)?)?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(get_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(default_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(set_min_parallel_rows, m)?)?;
    m.add_function(wrap_pyfunction!(get_min_parallel_rows, m)?)?;
    m.add_function(wrap_pyfunction!(simd_path, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("DEFAULT_MIN_PARALLEL_ROWS", par::DEFAULT_MIN_PARALLEL_ROWS)?;
    Ok(())
}
