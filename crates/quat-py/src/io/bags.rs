//! Bags from Python: the topic list, and one topic (or tf transform) as arrays; the pipeline then
//! runs over them through `io_convert_arrays`.

use super::files::chunk_dict;
use crate::args::Choice;
use crate::error::py_err;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quat_io::bag::{self, BagOptions, Stamp};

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

/// Registers the bag functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(io_bag_topics, m)?)?;
    m.add_function(wrap_pyfunction!(io_bag_read, m)?)?;
    Ok(())
}
