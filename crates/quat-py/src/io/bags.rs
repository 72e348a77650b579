//! Bags from Python: the topic list; one topic (or tf transform) as arrays; and one topic
//! converted by the pipeline as it is decoded, in bounded memory (`io_convert_bag`).

use super::files::chunk_dict;
use super::{convert_options, summary_dict, Callback, Opts};
use crate::args::Choice;
use crate::error::py_err;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quat_io::bag::{self, BagOptions, Stamp};
use quat_io::{pipeline, Format};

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
#[pyo3(signature = (path, topic=None, tf=None, stamp=Choice(Stamp::Header)))]
fn io_bag_read<'py>(
    py: Python<'py>,
    path: &str,
    topic: Option<String>,
    tf: Option<&str>,
    stamp: Choice<Stamp>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = BagOptions {
        topic,
        tf: tf.map(bag::parse_tf).transpose().map_err(py_err)?,
        stamp: stamp.0,
    };
    let c = py.detach(|| bag::read(path, &opts)).map_err(py_err)?;
    chunk_dict(py, c)
}

/// Converts one topic of the bag at `path` as `io_convert` converts a file (the options dict,
/// `frames` the input's frames), streaming it from the bag in blocks ([`bag::with_topic_chunks`]):
/// memory does not grow with the bag. `progress(rows_read)` after each block, and at least
/// every 100 ms, so that Ctrl-C stops it at once. Returns the summary.
#[pyfunction]
#[pyo3(signature = (path, opts, topic=None, stamp=Choice(Stamp::Header), frames=None, progress=None))]
fn io_convert_bag<'py>(
    py: Python<'py>,
    path: &str,
    opts: &Bound<'py, PyDict>,
    topic: Option<String>,
    stamp: Choice<Stamp>,
    frames: Option<&str>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = convert_options(&Opts(opts), Format::Csv, frames)?;
    let bag_opts = BagOptions {
        topic,
        tf: None,
        stamp: stamp.0,
    };
    let cb = Callback::new(progress.as_ref());
    let r = py.detach(|| {
        bag::with_topic_chunks(path, &bag_opts, |chunks| {
            pipeline::convert(chunks, path, &o, &mut |rows| cb.call(rows))
        })
    });
    summary_dict(py, &cb.finish(r)?)
}

/// Registers the bag functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(io_bag_topics, m)?)?;
    m.add_function(wrap_pyfunction!(io_bag_read, m)?)?;
    m.add_function(wrap_pyfunction!(io_convert_bag, m)?)?;
    Ok(())
}
