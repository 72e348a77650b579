//! Bags from Python: the topic list, one topic (or tf transform) as arrays, and the convert
//! pipeline over an in-memory log with positions (bags, Parquet, rosbags' fallback).

use super::files::chunk_dict;
use super::options::{convert_options, Opts};
use super::{py_err, quat_rows, summary_dict, Callback, ARRAY_CHUNK};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quat_io::bag::{self, BagOptions, Stamp};
use quat_io::pipeline;
use quat_io::{Chunk, Format};
use std::sync::Mutex;

/// The topics of a bag: `[{topic, type, count, first, last, decoded}]`, times in bag ns.
#[pyfunction]
fn io_bag_topics<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyList>> {
    let all = py.detach(|| bag::topics(path)).map_err(py_err)?;
    let out = PyList::empty(py);
    for t in all {
        let d = PyDict::new(py);
        d.set_item("topic", &t.topic)?;
        d.set_item("type", &t.typ)?;
        d.set_item("count", t.count)?;
        d.set_item("first", t.first)?;
        d.set_item("last", t.last)?;
        d.set_item("decoded", bag::decode::Kind::of(&t.typ).is_some())?;
        out.append(d)?;
    }
    Ok(out)
}

/// One topic (or, with `tf="PARENT:CHILD"`, one transform of the tf tree) of a bag, decoded in
/// Rust: a dict of `t` (int64 ns), `q` ((n, 4) w x y z) and `p` ((n, 3), when the type has it).
#[pyfunction]
#[pyo3(signature = (path, topic=None, tf=None, stamp="header"))]
fn io_bag_read<'py>(
    py: Python<'py>,
    path: &str,
    topic: Option<String>,
    tf: Option<&str>,
    stamp: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let tf = match tf {
        Some(s) => match s.split_once(':') {
            Some((a, b)) if !a.is_empty() && !b.is_empty() => Some((a.to_owned(), b.to_owned())),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "--tf must be PARENT:CHILD, not {s:?}"
                )))
            }
        },
        None => None,
    };
    let opts = BagOptions {
        topic,
        tf,
        stamp: Stamp::parse(stamp).map_err(py_err)?,
    };
    let c = py.detach(|| bag::read(path, &opts)).map_err(py_err)?;
    chunk_dict(py, c)
}

/// Converts an in-memory log named `name` with optional positions `p` ((n, 3)) in frames
/// `frames` (None: unnamed); returns the summary counts.
#[pyfunction]
#[pyo3(signature = (name, t, q, p, frames, opts, progress=None))]
#[allow(clippy::too_many_arguments)]
fn io_convert_log<'py>(
    py: Python<'py>,
    name: &str,
    t: PyReadonlyArray1<'py, i64>,
    q: PyReadonlyArray2<'py, f64>,
    p: Option<PyReadonlyArray2<'py, f64>>,
    frames: Option<&str>,
    opts: &Bound<'py, PyDict>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = convert_options(&Opts(opts), Format::Csv, frames)?;
    let t = t.as_slice()?;
    let q = quat_rows(&q, t.len())?;
    let p = match &p {
        Some(p) if p.shape() == [t.len(), 3] => Some(p.as_slice()?.as_chunks::<3>().0),
        Some(p) => {
            return Err(PyValueError::new_err(format!(
                "p must have shape ({}, 3), got {:?}",
                t.len(),
                p.shape()
            )))
        }
        None => None,
    };
    let chunks = (0..t.len()).step_by(ARRAY_CHUNK).map(|a| {
        let b = (a + ARRAY_CHUNK).min(t.len());
        let mut c = Chunk::quats(
            t[a..b].to_vec(),
            q[a..b].to_vec(),
            (a as u64 + 1..b as u64 + 1).collect(),
        );
        c.p = p.map(|p| p[a..b].to_vec());
        Ok(c)
    });
    let cb = Callback {
        f: progress.as_ref(),
        err: Mutex::new(None),
    };
    let r = py.detach(|| pipeline::convert(chunks, name, &o, &mut |rows| cb.call(rows)));
    let s = cb.finish(r)?;
    summary_dict(py, &s)
}

/// Registers the bag functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(io_bag_topics, m)?)?;
    m.add_function(wrap_pyfunction!(io_bag_read, m)?)?;
    m.add_function(wrap_pyfunction!(io_convert_log, m)?)?;
    Ok(())
}
