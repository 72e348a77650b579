//! Bindings of quat-io: log readers, writers, the convert pipeline and `info`, over numpy arrays.
//!
//! Options come as a dict of the command line's names (parsed and checked here, once, into
//! quat-io's types); arrays go out zero-copy (the Rust vectors become the numpy buffers). Long
//! calls run with the GIL released and call `progress(rows_read)` after each block read and each
//! piece of resampled rows written, with the GIL, so Ctrl-C (or an exception in the callback)
//! stops the conversion at once and removes the partial output.

use crate::args::EulerSeqArg;
use crate::error::{py_err, LogFormatError};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_io::gimbal;
use quat_io::info::{self, Info};
use quat_io::pipeline::{self, Summary};
use quat_io::{Chunk, Error, Format, Reader};
use std::sync::Mutex;

mod bags;
mod files;
mod options;

use options::convert_options;
pub(crate) use options::{format_of, input_meaning, read_options, Opts};

/// Rows per chunk for in-memory logs.
const ARRAY_CHUNK: usize = 1 << 18;

/// The progress callback, with the GIL, keeping the first Python exception for the caller.
pub(crate) struct Callback<'a> {
    f: Option<&'a Py<PyAny>>,
    err: Mutex<Option<PyErr>>,
}

impl<'a> Callback<'a> {
    pub(crate) fn new(f: Option<&'a Py<PyAny>>) -> Self {
        Callback {
            f,
            err: Mutex::new(None),
        }
    }

    pub(crate) fn call(&self, rows: u64) -> quat_io::Result<()> {
        Python::attach(|py| {
            let r = py.check_signals().and_then(|_| match self.f {
                Some(f) => f.call1(py, (rows,)).map(|_| ()),
                None => Ok(()),
            });
            r.map_err(|e| {
                *self.err.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                Error::Stopped
            })
        })
    }

    /// The result, or the error the callback raised (an interrupt) even when the work ended
    /// anyway: a thread that finished its last block before it heard of the stop must not
    /// swallow a Ctrl-C.
    pub(crate) fn finish<T>(self, r: quat_io::Result<T>) -> PyResult<T> {
        let raised = self.err.into_inner().unwrap_or_else(|p| p.into_inner());
        match (r, raised) {
            (Err(Error::Stopped), None) => Err(py_err(Error::Stopped)),
            (Err(Error::Stopped), Some(e)) | (Ok(_), Some(e)) => Err(e),
            (Ok(v), None) => Ok(v),
            (Err(e), _) => Err(py_err(e)),
        }
    }
}

fn summary_dict<'py>(py: Python<'py>, s: &Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("read", s.read),
        ("skipped", s.skipped),
        ("invalid", s.invalid),
        ("dropped_invalid", s.dropped_invalid),
        ("renormalised", s.renormalised),
        ("beyond_tolerance", s.beyond_tolerance),
        ("duplicates", s.duplicates),
        ("unsorted", s.unsorted),
        ("unsorted_dropped", s.unsorted_dropped),
        ("flipped", s.flipped),
        ("negated", s.negated),
        ("gimbal", s.gimbal),
        ("outside", s.outside),
        ("in_gap", s.in_gap),
        ("written", s.written),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// Converts the log at `path` (format `from`) as the options say; returns the summary counts.
#[pyfunction]
#[pyo3(signature = (path, fmt, opts, progress=None))]
fn io_convert<'py>(
    py: Python<'py>,
    path: &str,
    fmt: &str,
    opts: &Bound<'py, PyDict>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let input = format_of(fmt)?;
    let o = convert_options(&Opts(opts), input, input.frames())?;
    let cb = Callback::new(progress.as_ref());
    let r = py.detach(|| pipeline::convert_file(path, &o, &mut |rows| cb.call(rows)));
    let s = cb.finish(r)?;
    summary_dict(py, &s)
}

/// An in-memory log (`t` int64 ns, `q` (n, 4) float64 w x y z, optional `reset`) as chunks.
fn array_chunks(
    t: &[i64],
    q: &[[f64; 4]],
    p: Option<&[[f64; 3]]>,
    reset: Option<&[i64]>,
) -> Vec<quat_io::Result<Chunk>> {
    (0..t.len())
        .step_by(ARRAY_CHUNK)
        .map(|a| {
            let b = (a + ARRAY_CHUNK).min(t.len());
            let mut c = Chunk::quats(
                t[a..b].to_vec(),
                q[a..b].to_vec(),
                (a as u64 + 1..b as u64 + 1).collect(),
            );
            c.p = p.map(|p| p[a..b].to_vec());
            c.reset = reset.map(|r| r[a..b].to_vec());
            Ok(c)
        })
        .collect()
}

/// Positions `(n, 3)`, when given.
fn position_rows<'a>(
    p: &'a Option<PyReadonlyArray2<'_, f64>>,
    n: usize,
) -> PyResult<Option<&'a [[f64; 3]]>> {
    match p {
        Some(p) if p.shape() == [n, 3] => Ok(Some(p.as_slice()?.as_chunks::<3>().0)),
        Some(p) => Err(PyValueError::new_err(format!(
            "p must have shape ({n}, 3), got {:?}",
            p.shape()
        ))),
        None => Ok(None),
    }
}

fn quat_rows<'a>(q: &'a PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<&'a [[f64; 4]]> {
    let rows = q.as_slice()?.as_chunks::<4>().0;
    if q.shape() != [n, 4] {
        return Err(PyValueError::new_err(format!(
            "q must have shape ({n}, 4), got {:?}",
            q.shape()
        )));
    }
    Ok(rows)
}

/// Converts an in-memory log named `name` (a ULog topic read by pyulog, for example) in frames
/// `frames` (None: unnamed): `t` int64 ns, `q` (n, 4) w x y z, positions `p` (n, 3) and PX4
/// reset counters when the log has them.
#[pyfunction]
#[pyo3(signature = (name, t, q, frames, opts, p=None, reset=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn io_convert_arrays<'py>(
    py: Python<'py>,
    name: &str,
    t: PyReadonlyArray1<'py, i64>,
    q: PyReadonlyArray2<'py, f64>,
    frames: Option<&str>,
    opts: &Bound<'py, PyDict>,
    p: Option<PyReadonlyArray2<'py, f64>>,
    reset: Option<PyReadonlyArray1<'py, i64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = convert_options(&Opts(opts), Format::Csv, frames)?;
    let t = t.as_slice()?;
    let q = quat_rows(&q, t.len())?;
    let p = position_rows(&p, t.len())?;
    let reset = reset.as_ref().map(|r| r.as_slice()).transpose()?;
    let chunks = array_chunks(t, q, p, reset);
    let cb = Callback::new(progress.as_ref());
    let r = py.detach(|| pipeline::convert(chunks, name, &o, &mut |rows| cb.call(rows)));
    let s = cb.finish(r)?;
    summary_dict(py, &s)
}

fn info_dict<'py>(py: Python<'py>, i: &Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rows", i.rows)?;
    d.set_item("start", i.start)?;
    d.set_item("duration", i.duration)?;
    d.set_item("median_dt", i.median_dt)?;
    d.set_item("gap_threshold", i.gap_threshold)?;
    d.set_item("gaps", i.gaps)?;
    d.set_item("longest_gap", i.longest_gap)?;
    d.set_item("duplicates", i.duplicates)?;
    d.set_item("unsorted", i.unsorted)?;
    d.set_item("nan_rows", i.nan_rows)?;
    d.set_item("zero_rows", i.zero_rows)?;
    d.set_item("norm_error_max", i.norm_error_max)?;
    d.set_item("norm_error_rms", i.norm_error_rms)?;
    d.set_item("sign_flips", i.sign_flips)?;
    d.set_item("w_negative_rows", i.w_negative_rows)?;
    d.set_item("gimbal_rows", i.gimbal_rows)?;
    d.set_item("quat_resets", i.quat_resets)?;
    d.set_item("skipped", i.skipped)?;
    Ok(d)
}

/// `quatkit info`'s statistics of the log at `path`.
#[pyfunction]
#[pyo3(signature = (path, fmt, opts, gimbal_deg=gimbal::GIMBAL_BAND_DEG, gap_ns=None))]
fn io_info<'py>(
    py: Python<'py>,
    path: &str,
    fmt: &str,
    opts: &Bound<'py, PyDict>,
    gimbal_deg: f64,
    gap_ns: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let f = format_of(fmt)?;
    let o = Opts(opts);
    let read = read_options(&o, f)?;
    let m = input_meaning(&o, f.frames())?;
    let r = py
        .detach(|| Reader::open(path, &read).and_then(|rd| info::info(rd, &m, gimbal_deg, gap_ns)));
    info_dict(py, &r.map_err(py_err)?)
}

/// `quatkit info`'s statistics of an in-memory log.
#[pyfunction]
#[pyo3(signature = (t, q, reset, opts, gimbal_deg=gimbal::GIMBAL_BAND_DEG, gap_ns=None))]
fn io_info_arrays<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, i64>,
    q: PyReadonlyArray2<'py, f64>,
    reset: Option<PyReadonlyArray1<'py, i64>>,
    opts: &Bound<'py, PyDict>,
    gimbal_deg: f64,
    gap_ns: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let t = t.as_slice()?;
    let q = quat_rows(&q, t.len())?;
    let reset = reset.as_ref().map(|r| r.as_slice()).transpose()?;
    let m = input_meaning(&Opts(opts), None)?;
    let chunks = array_chunks(t, q, None, reset);
    let r = py.detach(|| info::info(chunks, &m, gimbal_deg, gap_ns));
    info_dict(py, &r.map_err(py_err)?)
}

/// Whether each middle angle (radians) of `seq` is near gimbal lock: quat-io's one definition
/// ([`gimbal::near_gimbal_lock`]), for the rows `quatkit plot` marks.
#[pyfunction]
fn gimbal_mask<'py>(
    py: Python<'py>,
    middle: PyReadonlyArray1<'py, f64>,
    seq: EulerSeqArg,
    band_deg: f64,
) -> PyResult<Bound<'py, numpy::PyArray1<bool>>> {
    let m: Vec<bool> = middle
        .as_slice()?
        .iter()
        .map(|&b| gimbal::near_gimbal_lock(seq.0, b, band_deg))
        .collect();
    Ok(numpy::PyArray1::from_vec(py, m))
}

/// Registers the io functions and classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("LogFormatError", m.py().get_type::<LogFormatError>())?;
    m.add("REPR_GRAMMAR", quat_io::GRAMMAR)?;
    m.add("GIMBAL_BAND_DEG", gimbal::GIMBAL_BAND_DEG)?;
    m.add_function(wrap_pyfunction!(gimbal_mask, m)?)?;
    m.add_class::<files::Chunks>()?;
    m.add_class::<files::Writer>()?;
    m.add_function(wrap_pyfunction!(io_convert, m)?)?;
    m.add_function(wrap_pyfunction!(io_convert_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(io_info, m)?)?;
    m.add_function(wrap_pyfunction!(io_info_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(files::io_chunks, m)?)?;
    m.add_function(wrap_pyfunction!(files::io_writer, m)?)?;
    m.add_function(wrap_pyfunction!(files::parse_time, m)?)?;
    m.add_function(wrap_pyfunction!(files::format_time, m)?)?;
    m.add_function(wrap_pyfunction!(files::parse_repr, m)?)?;
    m.add_function(wrap_pyfunction!(files::repr_columns, m)?)?;
    m.add_function(wrap_pyfunction!(files::parse_columns, m)?)?;
    bags::register(m)?;
    Ok(())
}
