//! Reading and writing log files from Python: a block iterator and an atomic writer.

use super::options::{format_of, read_options, Opts};
use crate::args::Choice;
use crate::error::py_err;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_io::{Chunk, Error, Format, Layout, LogWriter, Reader, Repr, Rot, TimeUnit};

/// A chunk as a dict of numpy arrays, moved without copying.
pub(super) fn chunk_dict<'py>(py: Python<'py>, c: Chunk) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = c.len();
    d.set_item("t", PyArray1::from_vec(py, c.t))?;
    match c.rot {
        Rot::Quat(q) => d.set_item(
            "q",
            PyArray1::from_vec(py, q.into_flattened()).reshape([n, 4])?,
        )?,
        Rot::Matrix(m) => d.set_item(
            "R",
            PyArray1::from_vec(py, m.into_flattened()).reshape([n, 9])?,
        )?,
    }
    if let Some(p) = c.p {
        d.set_item(
            "p",
            PyArray1::from_vec(py, p.into_flattened()).reshape([n, 3])?,
        )?;
    }
    if let Some(r) = c.reset {
        d.set_item("reset", PyArray1::from_vec(py, r))?;
    }
    d.set_item("first_line", c.line.first().copied().unwrap_or(0))?;
    d.set_item("skipped", c.skipped)?;
    Ok(d)
}

/// A log file read block by block: iterating gives one dict of arrays per block.
#[pyclass(module = "quatkit._quatkit")]
pub(super) struct Chunks {
    reader: Option<Reader>,
}

#[pymethods]
impl Chunks {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__<'py>(&mut self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(r) = self.reader.as_mut() else {
            return Ok(None);
        };
        match py.detach(|| r.next()) {
            Some(Ok(c)) => Ok(Some(chunk_dict(py, c)?)),
            Some(Err(e)) => {
                self.reader = None;
                Err(py_err(e))
            }
            None => {
                self.reader = None;
                Ok(None)
            }
        }
    }
}

/// Opens `path` as format `fmt` for reading in blocks.
#[pyfunction]
pub(super) fn io_chunks(path: &str, fmt: &str, opts: &Bound<'_, PyDict>) -> PyResult<Chunks> {
    let read = read_options(&Opts(opts), format_of(fmt)?)?;
    let reader = Reader::open(path, &read).map_err(py_err)?;
    Ok(Chunks {
        reader: Some(reader),
    })
}

/// A log being written in a format's layout; atomic: `commit` renames it into place, dropping
/// it (or `abort`) removes the temporary file.
#[pyclass(module = "quatkit._quatkit")]
pub(super) struct Writer {
    w: Option<LogWriter>,
}

impl Writer {
    fn live(&mut self) -> PyResult<&mut LogWriter> {
        self.w
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the writer is closed"))
    }
}

fn rows<'a, const N: usize>(
    a: &'a Option<PyReadonlyArray2<'_, f64>>,
    n: usize,
    name: &str,
) -> PyResult<Option<&'a [[f64; N]]>> {
    match a {
        None => Ok(None),
        Some(a) => {
            if a.shape() != [n, N] {
                return Err(PyValueError::new_err(format!(
                    "{name} must have shape ({n}, {N}), got {:?}",
                    a.shape()
                )));
            }
            Ok(Some(a.as_slice()?.as_chunks::<N>().0))
        }
    }
}

#[pymethods]
impl Writer {
    /// Writes rows: `q` (n, 4) w x y z for tum/euroc/px4, `R` (n, 9) for kitti, `values` (n, k)
    /// for csv; `p` (n, 3) and `reset` (n,) where the format has them.
    #[pyo3(signature = (t, q=None, r=None, p=None, reset=None, values=None))]
    #[allow(clippy::too_many_arguments)]
    fn write(
        &mut self,
        py: Python<'_>,
        t: PyReadonlyArray1<'_, i64>,
        q: Option<PyReadonlyArray2<'_, f64>>,
        r: Option<PyReadonlyArray2<'_, f64>>,
        p: Option<PyReadonlyArray2<'_, f64>>,
        reset: Option<PyReadonlyArray1<'_, i64>>,
        values: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<()> {
        let t = t.as_slice()?;
        let n = t.len();
        let q = rows::<4>(&q, n, "q")?;
        let m = rows::<9>(&r, n, "R")?;
        let p = rows::<3>(&p, n, "p")?;
        let reset = reset.as_ref().map(|r| r.as_slice()).transpose()?;
        if reset.is_some_and(|r| r.len() != n) {
            return Err(PyValueError::new_err(format!("reset must have {n} rows")));
        }
        let v = match &values {
            Some(v) if v.shape()[0] == n => Some((v.as_slice()?, v.shape()[1])),
            Some(v) => {
                return Err(PyValueError::new_err(format!(
                    "values must have {n} rows, got {:?}",
                    v.shape()
                )))
            }
            None => None,
        };
        let w = self.live()?;
        py.detach(|| match (q, m, v) {
            (Some(q), None, None) => w.write_quats(t, q, p, reset),
            (None, Some(m), None) => w.write_matrices(t, m, p),
            (None, None, Some((v, k))) => w.write_values(t, v, k),
            _ => Err(Error::Usage("give exactly one of q, R or values".into())),
        })
        .map_err(py_err)
    }

    /// Renames the output into place.
    fn commit(&mut self, py: Python<'_>) -> PyResult<()> {
        match self.w.take() {
            Some(w) => py.detach(|| w.commit()).map_err(py_err),
            None => Err(PyValueError::new_err("the writer is closed")),
        }
    }

    /// Removes the temporary output.
    fn abort(&mut self) {
        self.w = None;
    }

    /// Rows written.
    #[getter]
    fn rows(&self) -> u64 {
        self.w.as_ref().map_or(0, LogWriter::rows)
    }
}

/// Creates a writer for format `fmt` at `path` (None or "-": stdout); csv takes `columns` (the
/// names, time first) and `time_unit`; kitti takes `times` (the stamps file).
#[pyfunction]
#[pyo3(signature = (path, fmt, times=None, columns=None, time_unit=Choice(TimeUnit::S)))]
pub(super) fn io_writer(
    path: Option<&str>,
    fmt: Choice<Format>,
    times: Option<&str>,
    columns: Option<Vec<String>>,
    time_unit: Choice<TimeUnit>,
) -> PyResult<Writer> {
    let f = fmt.0;
    let layout = match Layout::of(f) {
        Some(l) => l,
        None => Layout::Csv {
            names: columns
                .ok_or_else(|| PyValueError::new_err("the csv writer needs column names"))?,
            unit: time_unit.0,
        },
    };
    let w = LogWriter::create(path, layout, times).map_err(py_err)?;
    Ok(Writer { w: Some(w) })
}

/// One decimal time string in `unit` -> exact int64 nanoseconds.
#[pyfunction]
pub(super) fn parse_time(text: &str, unit: Choice<TimeUnit>) -> PyResult<i64> {
    quat_io::time::parse_ns(text.trim().as_bytes(), unit.0)
        .map_err(|e| PyValueError::new_err(format!("time {text:?} {e}")))
}

/// int64 nanoseconds -> the shortest exact decimal in `unit`.
#[pyfunction]
pub(super) fn format_time(ns: i64, unit: Choice<TimeUnit>) -> String {
    let mut s = Vec::new();
    quat_io::time::write_ns(ns, unit.0, &mut s);
    String::from_utf8_lossy(&s).into_owned()
}

/// The csv column map `t=COL,w=COL,...` as `(key, column)` pairs, by quat-io's grammar.
#[pyfunction]
pub(super) fn parse_columns(spec: &str) -> PyResult<Vec<(&'static str, String)>> {
    quat_io::parse_columns(spec).map_err(py_err)
}

/// The column names of a representation string (checks the grammar).
#[pyfunction]
pub(super) fn repr_columns(s: &str) -> PyResult<Vec<String>> {
    Ok(Repr::parse(s).map_err(PyValueError::new_err)?.columns())
}

/// A representation string parsed by quat-io's grammar (the one owner, for the API and the CLI):
/// `(kind, order or Euler sequence as written, degrees, unwrap)`.
#[pyfunction]
pub(super) fn parse_repr(s: &str) -> PyResult<(&'static str, Option<String>, bool, bool)> {
    let detail = s.split(':').nth(1).map(str::to_owned);
    Ok(match Repr::parse(s).map_err(PyValueError::new_err)? {
        Repr::Quat(o) => (
            "quat",
            Some(
                if o == quat_core::batch::Order::Xyzw {
                    "xyzw"
                } else {
                    "wxyz"
                }
                .into(),
            ),
            false,
            false,
        ),
        Repr::Matrix => ("matrix", None, false, false),
        Repr::Mrp => ("mrp", None, false, false),
        Repr::Rotvec { deg } => ("rotvec", None, deg, false),
        Repr::AxisAngle { deg } => ("axis_angle", None, deg, false),
        Repr::Euler { deg, unwrap, .. } => ("euler", detail, deg, unwrap),
    })
}
