//! `quatkit._quatkit`: the compiled core of the Python package `quatkit`.
//!
//! Thin bindings over `quat_core::batch`: each function takes C-contiguous float32 or float64
//! arrays (inputs and a caller-allocated `out` of the same dtype), checks dtype and trailing shape,
//! and runs the kernel with the GIL released, over rayon threads above a size threshold
//! ([`par::run`]). No maths here: the public, documented API with broadcasting, dtype promotion,
//! `out=` handling and `errors=` lives in `python/quatkit/__init__.py`.

mod arrays;
mod par;

use arrays::{flat_mut, is_f64, one_quat, ro, rows, rows_mut, rw};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quat_core::batch;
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
