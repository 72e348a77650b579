//! Log files read as comparison trajectories: one (`compare_read`), or a reference and an
//! estimate at once (`compare_read_pair`), by quat-io's readers with the options `io_convert`
//! takes. The trajectories go out as `compare.rs` hands them over (`t`, `p`, `q`). And the
//! per-pose errors written as CSV (`compare_write_errors`).

use crate::compare::traj_dict;
use crate::io::{format_of, input_meaning, read_options, Callback, Opts};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_io::compare::{write_errors_csv, ErrorRows, Trajectory};
use quat_io::pipeline::{Invalid, Meaning};
use quat_io::{Error, ReadOptions, Reader};
use std::io::Write;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering::Relaxed};
use std::time::Duration;

fn invalid(o: &Opts) -> PyResult<Invalid> {
    o.choice("invalid", Invalid::Error)
}

/// A log file to read as a comparison trajectory: the reader and meaning options of `opts` as
/// `io_convert` takes them, `invalid` error or drop; parsed with the GIL, read without it.
struct LogFile {
    path: String,
    read: ReadOptions,
    meaning: Meaning,
    invalid: Invalid,
}

impl LogFile {
    fn new(path: &str, fmt: &str, opts: &Bound<'_, PyDict>) -> PyResult<Self> {
        let o = Opts(opts);
        let format = format_of(fmt)?;
        Ok(LogFile {
            path: path.to_owned(),
            read: read_options(&o, format)?,
            meaning: input_meaning(&o, format.frames())?,
            invalid: invalid(&o)?,
        })
    }

    /// The trajectory, `done(rows)` after each block.
    fn read(
        &self,
        done: &mut dyn FnMut(u64) -> quat_io::Result<()>,
    ) -> quat_io::Result<Trajectory> {
        let mut rows = 0u64;
        let chunks = Reader::open(&self.path, &self.read)?.map(|c| {
            let c = c?;
            rows += c.len() as u64;
            done(rows)?;
            Ok(c)
        });
        Trajectory::from_chunks(&self.path, chunks, &self.meaning, self.invalid)
    }
}

/// Reads the log at `path` (format `fmt`, the reader and meaning options of `opts` as
/// `io_convert` takes them, `invalid` error or drop) into a comparison trajectory: Hamilton,
/// body -> world, sorted; `progress(rows)` after each block. Returns `t`, `p`, `q`.
#[pyfunction]
#[pyo3(signature = (path, fmt, opts, progress=None))]
pub fn compare_read<'py>(
    py: Python<'py>,
    path: &str,
    fmt: &str,
    opts: &Bound<'py, PyDict>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let file = LogFile::new(path, fmt, opts)?;
    let cb = Callback::new(progress.as_ref());
    let r = py.detach(|| file.read(&mut |rows| cb.call(rows)));
    traj_dict(py, cb.finish(r)?)
}

/// A file given as `(path, format, options)`.
type Spec<'py> = (String, String, Bound<'py, PyDict>);

/// Reads the reference and the estimate at once, each as `compare_read` reads one: the estimate
/// on a second thread, so that the two readers' serial parts overlap. `progress(rows)` gets the
/// rows of both, always from this thread (Python delivers signals to the main thread only, and
/// Ctrl-C must stop both). Returns the two trajectories.
#[pyfunction]
#[pyo3(signature = (reference, estimate, progress=None))]
pub fn compare_read_pair<'py>(
    py: Python<'py>,
    reference: Spec<'py>,
    estimate: Spec<'py>,
    progress: Option<Py<PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let rf = LogFile::new(&reference.0, &reference.1, &reference.2)?;
    let ef = LogFile::new(&estimate.0, &estimate.1, &estimate.2)?;
    let cb = Callback::new(progress.as_ref());
    let (r, e) = py.detach(|| read_both(&rf, &ef, &cb));
    // The first real failure: a side stopped because the other failed reports the other's.
    let both = match (r, e) {
        (Err(Error::Stopped), Err(e)) if !matches!(e, Error::Stopped) => Err(e),
        (r, e) => r.and_then(|r| e.map(|e| (r, e))),
    };
    let (r, e) = cb.finish(both)?;
    Ok((traj_dict(py, r)?, traj_dict(py, e)?))
}

/// Both files, the estimate on a scoped thread; once the reference is read, this thread polls
/// (the progress and the interrupt check) until the estimate is done. A failure on either side
/// stops the other at its next block.
fn read_both(
    rf: &LogFile,
    ef: &LogFile,
    cb: &Callback,
) -> (quat_io::Result<Trajectory>, quat_io::Result<Trajectory>) {
    let est_rows = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let h = s.spawn(|| {
            let r = ef.read(&mut |rows| {
                est_rows.store(rows, Relaxed);
                if stop.load(Relaxed) {
                    Err(Error::Stopped)
                } else {
                    Ok(())
                }
            });
            if r.is_err() {
                stop.store(true, Relaxed);
            }
            r
        });
        let mut ref_rows = 0;
        let r = rf.read(&mut |rows| {
            ref_rows = rows;
            if stop.load(Relaxed) {
                return Err(Error::Stopped);
            }
            cb.call(rows + est_rows.load(Relaxed))
        });
        if r.is_err() {
            stop.store(true, Relaxed);
        }
        while !h.is_finished() {
            if !stop.load(Relaxed) && cb.call(ref_rows + est_rows.load(Relaxed)).is_err() {
                stop.store(true, Relaxed);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let e = h
            .join()
            .unwrap_or_else(|_| Err(Error::Usage("the estimate's reader panicked".into())));
        (r, e)
    })
}

/// One estimate's errors: its name, the stamps (int64 ns) and the error columns.
type Run<'py> = (
    String,
    PyReadonlyArray1<'py, i64>,
    Vec<PyReadonlyArray1<'py, f64>>,
);

/// Writes the per-pose errors CSV (quat-io's `write_errors_csv`) to the file `path`, named
/// `dest` in messages: `header` the column names, `runs` one `(estimate, t, columns)` per
/// estimate, the arrays contiguous. Ctrl-C is acted on after each block of lines.
#[pyfunction]
pub fn compare_write_errors(
    py: Python<'_>,
    path: &str,
    dest: &str,
    header: Vec<String>,
    runs: Vec<Run<'_>>,
) -> PyResult<()> {
    let mut rows = Vec::with_capacity(runs.len());
    for (name, t, cols) in &runs {
        rows.push(ErrorRows {
            estimate: name,
            t: t.as_slice()?,
            columns: cols
                .iter()
                .map(|c| c.as_slice())
                .collect::<Result<_, _>>()?,
        });
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let cb = Callback::new(None);
    let r = py.detach(|| {
        let f = std::fs::File::create(path).map_err(|e| Error::io(dest, e))?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, f);
        write_errors_csv(&mut out, dest, &header, &rows, &mut || cb.call(0))?;
        out.flush().map_err(|e| Error::io(dest, e))
    });
    cb.finish(r)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(compare_read, m)?)?;
    m.add_function(wrap_pyfunction!(compare_read_pair, m)?)?;
    m.add_function(wrap_pyfunction!(compare_write_errors, m)?)?;
    Ok(())
}
