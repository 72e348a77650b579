//! The table the Python layer builds its choices from: every vocabulary of quat-core and
//! quat-io that the bindings accept, with its spellings in order, and the facts of every log
//! format. argparse's `choices`, the `.pyi` `Literal`s, the format notes and the output
//! extensions are read from here (a test checks each against it).

use crate::error::py_err;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_core::batch::{Order, ResampleMethod};
use quat_io::bag::Stamp;
use quat_io::compare::{Align, DeltaUnit, Sync};
use quat_io::conventions::{Convention, Direction};
use quat_io::pipeline::{Duplicates, GapPolicy, Invalid, Signs, Unsorted};
use quat_io::table::OnError;
use quat_io::{Format, LogFormat, TimeUnit, Vocab};

use crate::args::MatrixMode;

/// Calls `$f::<T>()` for every vocabulary, in the table's order.
macro_rules! each_vocabulary {
    ($f:ident($($arg:expr),*)) => {
        [
            $f::<Order>($($arg),*),
            $f::<ResampleMethod>($($arg),*),
            $f::<MatrixMode>($($arg),*),
            $f::<LogFormat>($($arg),*),
            $f::<Format>($($arg),*),
            $f::<TimeUnit>($($arg),*),
            $f::<Convention>($($arg),*),
            $f::<Direction>($($arg),*),
            $f::<Invalid>($($arg),*),
            $f::<Duplicates>($($arg),*),
            $f::<Unsorted>($($arg),*),
            $f::<Signs>($($arg),*),
            $f::<GapPolicy>($($arg),*),
            $f::<OnError>($($arg),*),
            $f::<Stamp>($($arg),*),
            $f::<Sync>($($arg),*),
            $f::<Align>($($arg),*),
            $f::<DeltaUnit>($($arg),*),
        ]
    };
}

fn spellings<T: Vocab>() -> (&'static str, Vec<&'static str>) {
    (T::KEY, T::names().collect())
}

/// `{key: [spelling, ...]}` for every vocabulary, in a fixed order.
#[pyfunction]
pub fn vocabularies(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (key, names) in each_vocabulary!(spellings()) {
        d.set_item(key, names)?;
    }
    Ok(d)
}

/// `Some(parse(text).name())` when `key` is `T`'s.
fn reparse<T: Vocab>(key: &str, text: &str) -> Option<PyResult<&'static str>> {
    (key == T::KEY).then(|| {
        T::parse(text)
            .map(|v| v.name())
            .map_err(|e| py_err(e.into()))
    })
}

/// The spelling of `text` in the vocabulary `key`, through that vocabulary's own `parse` and
/// `name` (a `ValueError` listing the choices when `text` is not one; `KeyError` for an
/// unknown key).
#[pyfunction]
pub fn parse_choice(key: &str, text: &str) -> PyResult<&'static str> {
    each_vocabulary!(reparse(key, text))
        .into_iter()
        .flatten()
        .next()
        .unwrap_or_else(|| Err(PyKeyError::new_err(format!("no vocabulary {key:?}"))))
}

/// `{format: {text, writable, extension, order, convention, direction, frames, time}}`: what
/// each log format is and what its numbers mean.
#[pyfunction]
pub fn log_formats(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for &f in LogFormat::ALL {
        let facts = f.facts();
        let e = PyDict::new(py);
        e.set_item("text", f.text().is_some())?;
        e.set_item("writable", f.writable())?;
        e.set_item("extension", f.extension())?;
        e.set_item("order", facts.order)?;
        e.set_item("convention", facts.convention)?;
        e.set_item("direction", facts.direction)?;
        e.set_item("frames", facts.frames)?;
        e.set_item("time", facts.time)?;
        d.set_item(f.name(), e)?;
    }
    Ok(d)
}

/// The format a path's name makes certain (`.bag`, `.mcap`, `.db3` or a ROS 2 bag folder,
/// `.parquet`, `.ulg`, `.tum`), or `None`.
#[pyfunction]
pub fn guess_format(path: &str) -> Option<&'static str> {
    LogFormat::guess(path).map(|f| f.name())
}
