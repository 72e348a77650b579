//! Bindings of quat-io's trajectory comparison (association, alignment, APE, RPE, KITTI
//! segments, clock offset) over numpy arrays.
//!
//! A trajectory comes as an object with `t` (int64 ns, `(n,)`), `p` (float64 `(n, 3)`) and `q`
//! (float64 `(n, 4)`, w x y z), C-contiguous (Python makes them so), and is checked and copied
//! into a `quat_io::compare::Trajectory` (sorted stamps, finite values, normalised quaternions).
//! Results go out as dicts of numpy arrays (the Rust vectors become the buffers), ints and floats. The
//! work runs with the GIL released; quat-io's errors become exceptions through `error::py_err`
//! (`ValueError`, or `LogFormatError` for an input's fault) with its one-line message.

use crate::error::py_err;
use crate::io::{Callback, Opts};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_core::align::Similarity;
use quat_core::{Quat, Rigid};
use quat_io::compare::{
    self as qc, AlignOn, Associated, CompareOptions, Comparison, RpeOptions, Stats, Trajectory,
};
use std::sync::atomic::{AtomicBool, Ordering::Relaxed};
use std::sync::{mpsc, mpsc::RecvTimeoutError, Arc};
use std::time::Duration;

/// Rows of a `(n, K)` float64 array named `name`.
fn rows<'a, const K: usize>(
    a: &'a PyReadonlyArray2<'_, f64>,
    name: &str,
) -> PyResult<&'a [[f64; K]]> {
    if a.shape()[1] != K {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (n, {K}), got {:?}",
            a.shape()
        )));
    }
    Ok(a.as_slice()?.as_chunks::<K>().0)
}

/// A trajectory as Python hands it over: any object with the arrays `t` (int64 ns, `(n,)`),
/// `p` (float64 `(n, 3)`) and `q` (float64 `(n, 4)`, w x y z): `quatkit.compare.Trajectory`.
#[derive(FromPyObject)]
pub struct TrajArg<'py> {
    #[pyo3(attribute)]
    t: PyReadonlyArray1<'py, i64>,
    #[pyo3(attribute)]
    p: PyReadonlyArray2<'py, f64>,
    #[pyo3(attribute)]
    q: PyReadonlyArray2<'py, f64>,
}

impl TrajArg<'_> {
    /// The checked trajectory named `name` in errors.
    fn check(&self, name: &str) -> PyResult<Trajectory> {
        let (p, q) = (rows::<3>(&self.p, "p")?, rows::<4>(&self.q, "q")?);
        let t = self.t.as_slice()?.to_vec();
        Trajectory::new(name, t, p.to_vec(), q.to_vec()).map_err(py_err)
    }
}

fn vec1<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_vec(py, v)
}

fn usizes<'py>(py: Python<'py>, v: &[usize]) -> Bound<'py, PyArray1<i64>> {
    vec1(py, v.iter().map(|&i| i as i64).collect())
}

pub(crate) fn traj_dict<'py>(py: Python<'py>, tr: Trajectory) -> PyResult<Bound<'py, PyDict>> {
    let n = tr.len();
    let d = PyDict::new(py);
    d.set_item("t", vec1(py, tr.t))?;
    d.set_item("p", vec1(py, tr.p.into_flattened()).reshape([n, 3])?)?;
    d.set_item("q", vec1(py, tr.q.into_flattened()).reshape([n, 4])?)?;
    Ok(d)
}

fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in [
        ("rmse", s.rmse),
        ("mean", s.mean),
        ("median", s.median),
        ("std", s.std),
        ("min", s.min),
        ("max", s.max),
        ("sse", s.sse),
    ] {
        d.set_item(k, v)?;
    }
    d.set_item("count", s.count)?;
    Ok(d)
}

fn similarity_dict<'py>(
    py: Python<'py>,
    s: &Similarity<f64>,
    pairs: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rotation", s.rigid.rotation.to_wxyz().to_vec())?;
    d.set_item("translation", s.rigid.translation.to_vec())?;
    d.set_item("scale", s.scale)?;
    d.set_item("pairs", pairs)?;
    Ok(d)
}

fn associated_dict<'py>(py: Python<'py>, a: Associated) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("est_index", usizes(py, &a.est_index))?;
    d.set_item("max_abs_dt", a.max_abs_dt_ns)?;
    d.set_item("in_gap", a.in_gaps)?;
    d.set_item("unmatched", a.unmatched)?;
    d.set_item("reference", traj_dict(py, a.reference)?)?;
    d.set_item("estimate", traj_dict(py, a.estimate)?)?;
    Ok(d)
}

fn ape_dict<'py>(py: Python<'py>, e: qc::PoseErrors) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("translation_stats", stats_dict(py, &Stats::of(&e.trans))?)?;
    d.set_item("rotation_stats", stats_dict(py, &Stats::of(&e.rot_deg))?)?;
    d.set_item("t", vec1(py, e.t))?;
    d.set_item("translation", vec1(py, e.trans))?;
    d.set_item("rotation", vec1(py, e.rot_deg))?;
    Ok(d)
}

fn rpe_dict<'py>(py: Python<'py>, e: qc::RpeErrors) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("translation_stats", stats_dict(py, &Stats::of(&e.trans))?)?;
    d.set_item("rotation_stats", stats_dict(py, &Stats::of(&e.rot_deg))?)?;
    d.set_item("i", usizes(py, &e.i))?;
    d.set_item("j", usizes(py, &e.j))?;
    d.set_item("t", vec1(py, e.t))?;
    d.set_item("translation", vec1(py, e.trans))?;
    d.set_item("rotation", vec1(py, e.rot_deg))?;
    Ok(d)
}

fn segments_dict<'py>(py: Python<'py>, s: qc::Segments) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("count", s.errors.len())?;
    d.set_item("translation", s.t_err_percent)?;
    d.set_item("rotation", s.r_err_deg_per_100m)?;
    d.set_item(
        "lengths",
        vec1(py, s.per_length.iter().map(|r| r.0).collect()),
    )?;
    let counts: Vec<i64> = s.per_length.iter().map(|r| r.1 as i64).collect();
    d.set_item("count_by_length", vec1(py, counts))?;
    d.set_item(
        "translation_by_length",
        vec1(py, s.per_length.iter().map(|r| r.2).collect()),
    )?;
    d.set_item(
        "rotation_by_length",
        vec1(py, s.per_length.iter().map(|r| r.3).collect()),
    )?;
    let first: Vec<usize> = s.errors.iter().map(|e| e.first).collect();
    let last: Vec<usize> = s.errors.iter().map(|e| e.last).collect();
    d.set_item("first", usizes(py, &first))?;
    d.set_item("last", usizes(py, &last))?;
    Ok(d)
}

fn offset_dict<'py>(py: Python<'py>, o: &qc::OffsetEstimate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("offset", o.offset_ns)?;
    d.set_item("confidence", o.confidence)?;
    d.set_item("step", o.step_ns)?;
    Ok(d)
}

fn comparison_dict<'py>(py: Python<'py>, c: Comparison) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("offset", c.offset_ns)?;
    match &c.offset_estimate {
        Some(o) => d.set_item("offset_estimate", offset_dict(py, o)?)?,
        None => d.set_item("offset_estimate", py.None())?,
    }
    d.set_item(
        "alignment",
        similarity_dict(py, &c.alignment, c.aligned_on)?,
    )?;
    d.set_item("association", associated_dict(py, c.pairs)?)?;
    let ape = ape_dict(py, c.ape)?;
    d.set_item("ape", ape)?;
    match c.rpe {
        Some(e) => d.set_item("rpe", rpe_dict(py, e)?)?,
        None => d.set_item("rpe", py.None())?,
    }
    match c.segments {
        Some(s) => d.set_item("segments", segments_dict(py, s)?)?,
        None => d.set_item("segments", py.None())?,
    }
    Ok(d)
}

/// The RPE options of the dict (`delta` None: no RPE).
fn rpe_options(o: &Opts) -> PyResult<Option<RpeOptions>> {
    let Some(delta) = o.get::<f64>("delta")? else {
        return Ok(None);
    };
    let d = RpeOptions::default();
    Ok(Some(RpeOptions {
        delta,
        unit: o.choice("delta_unit", d.unit)?,
        all_pairs: o.get::<bool>("all_pairs")?.unwrap_or(false),
        rel_tol: o.get::<f64>("delta_tol")?.unwrap_or(d.rel_tol),
    }))
}

fn align_on(o: &Opts) -> PyResult<AlignOn> {
    Ok(
        match (
            o.get::<usize>("align_first")?,
            o.get::<(usize, usize)>("align_window")?,
        ) {
            (Some(_), Some(_)) => {
                return Err(PyValueError::new_err(
                    "give align_first or align_window, not both",
                ))
            }
            (Some(n), None) => AlignOn::First(n),
            (None, Some((a, b))) => AlignOn::Window(a, b),
            (None, None) => AlignOn::All,
        },
    )
}

/// The comparison options dict (times in int64 ns) as quat-io's options.
fn compare_options(o: &Opts) -> PyResult<CompareOptions> {
    let d = CompareOptions::default();
    Ok(CompareOptions {
        sync: o.choice("sync", d.sync)?,
        max_diff_ns: o.get::<i64>("max_diff")?.unwrap_or(d.max_diff_ns),
        max_gap_ns: o.get::<i64>("max_gap")?,
        offset_ns: o.get::<i64>("offset")?.unwrap_or(0),
        estimate_offset: o.get::<bool>("estimate_offset")?.unwrap_or(false),
        max_offset_ns: o.get::<i64>("max_offset")?.unwrap_or(d.max_offset_ns),
        align: o.choice("align", d.align)?,
        align_on: align_on(o)?,
        rpe: rpe_options(o)?,
        segments: o.get::<bool>("segments")?.unwrap_or(false),
    })
}

/// Compares the estimate with the reference (named `ref_name`/`est_name` in
/// errors) as the options dict says (`sync`, `max_diff`, `max_gap`, `offset`, `max_offset` in
/// ns; `estimate_offset`, `align`, `align_first` or `align_window`, `delta` (None: no RPE),
/// `delta_unit`, `all_pairs`, `delta_tol`, `segments`). Returns the whole result.
#[pyfunction]
#[pyo3(signature = (reference, estimate, opts, ref_name="reference", est_name="estimate"))]
pub fn compare_run<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
    opts: &Bound<'py, PyDict>,
    ref_name: &str,
    est_name: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let o = compare_options(&Opts(opts))?;
    let (r, e) = (reference.check(ref_name)?, estimate.check(est_name)?);
    let cb = Callback::new(None);
    let c = py.detach(|| interruptible(r, e, o, &cb));
    comparison_dict(py, cb.finish(c)?)
}

/// How often the waiting thread checks for Ctrl-C.
const POLL: Duration = Duration::from_millis(20);

/// The comparison on a thread of its own while this one checks for Ctrl-C every [`POLL`]: an
/// interrupt returns at once, without waiting for the stage under way (one stage of 1e7 pairs
/// takes about a second). The abandoned comparison stops at its next stage (its check sees the
/// flag) and its result is dropped; it holds only its own copies of the trajectories.
fn interruptible(
    r: Trajectory,
    e: Trajectory,
    o: CompareOptions,
    cb: &Callback,
) -> quat_io::Result<Comparison> {
    let stop = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel();
    let flag = Arc::clone(&stop);
    std::thread::spawn(move || {
        let c = qc::compare_checked(&r, &e, &o, &mut || {
            if flag.load(Relaxed) {
                Err(quat_io::Error::Stopped)
            } else {
                Ok(())
            }
        });
        let _ = tx.send(c); // the receiver is gone when the caller was interrupted
    });
    loop {
        match rx.recv_timeout(POLL) {
            Ok(c) => return c,
            Err(RecvTimeoutError::Timeout) => {
                if let Err(err) = cb.call(0) {
                    stop.store(true, Relaxed);
                    return Err(err);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(quat_io::Error::Usage("the comparison panicked".into()))
            }
        }
    }
}

/// Pairs the estimate with the reference (`sync`, `max_diff`, `max_gap`, `offset` of the
/// options dict). Returns the paired `reference` and `estimate` (the estimate stamped in the
/// reference's clock), `est_index`, `max_abs_dt`, `in_gap`, `unmatched`.
#[pyfunction]
pub fn compare_associate<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
    opts: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = compare_options(&Opts(opts))?;
    let (r, e) = (reference.check("reference")?, estimate.check("estimate")?);
    let a = py
        .detach(|| qc::associate(&r, &e, o.sync, o.max_diff_ns, o.max_gap_ns, o.offset_ns))
        .map_err(py_err)?;
    associated_dict(py, a)
}

/// Paired rows (row `k` with row `k`) as an association, stamped as the estimate.
fn paired(reference: &TrajArg, estimate: &TrajArg) -> PyResult<Associated> {
    let reference = reference.check("reference")?;
    let estimate = estimate.check("estimate")?;
    if reference.len() != estimate.len() {
        return Err(PyValueError::new_err(format!(
            "paired trajectories must have as many rows: {} and {}",
            reference.len(),
            estimate.len()
        )));
    }
    Ok(Associated {
        est_index: (0..estimate.len()).collect(),
        reference,
        estimate,
        max_abs_dt_ns: 0,
        in_gaps: 0,
        unmatched: 0,
    })
}

/// The alignment of paired trajectories, fitted as `compare` fits it (`align`, `align_first`
/// or `align_window` of the options dict). Returns `rotation` (w x y z), `translation`,
/// `scale` and the `pairs` it was fitted on.
#[pyfunction]
pub fn compare_align<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
    opts: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = compare_options(&Opts(opts))?;
    let a = paired(&reference, &estimate)?;
    let (s, n) = py
        .detach(|| qc::align_pairs(&a, o.align, o.align_on))
        .map_err(py_err)?;
    similarity_dict(py, &s, n)
}

/// The poses `(p, q)` moved by the similarity (`rotation` w x y z, `translation`, `scale`):
/// orientations `R q`, positions `s R p + t`. Returns `t`, `p`, `q`.
#[pyfunction]
pub fn compare_apply_alignment<'py>(
    py: Python<'py>,
    trajectory: TrajArg<'py>,
    rotation: [f64; 4],
    translation: [f64; 3],
    scale: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let tr = trajectory.check("trajectory")?;
    let s = Similarity {
        rigid: Rigid::new(Quat::from_wxyz(rotation).normalize(), translation),
        scale,
    };
    traj_dict(py, py.detach(|| qc::apply(s, &tr)))
}

/// The absolute errors of paired (aligned) trajectories, stamped as the estimate. Returns `t`,
/// `translation` (m), `rotation` (deg) and their statistics.
#[pyfunction]
pub fn compare_ape<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = paired(&reference, &estimate)?;
    ape_dict(py, py.detach(|| qc::ape(&a.reference, &a.estimate)))
}

/// The relative errors of paired (aligned) trajectories (`delta`, `delta_unit`, `all_pairs`,
/// `delta_tol` of the options dict; pairs chosen on the estimate). Returns `i`, `j`, `t` (of
/// `j`), `translation` (m), `rotation` (deg) and their statistics.
#[pyfunction]
pub fn compare_rpe<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
    opts: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let Some(r) = rpe_options(&Opts(opts))? else {
        return Err(PyValueError::new_err("the RPE needs a delta"));
    };
    let a = paired(&reference, &estimate)?;
    let e = py
        .detach(|| qc::rpe(&a.reference, &a.estimate, &r))
        .map_err(py_err)?;
    rpe_dict(py, e)
}

/// The KITTI segment metric of paired (aligned) trajectories. Returns `count`, `translation`
/// (%), `rotation` (deg / 100 m), per length `lengths`, `count_by_length`,
/// `translation_by_length`, `rotation_by_length`, and each segment's `first` and `last` row.
#[pyfunction]
pub fn compare_segments<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = paired(&reference, &estimate)?;
    segments_dict(py, py.detach(|| qc::segments(&a.reference, &a.estimate)))
}

/// The clock offset to add to the estimate's stamps (beyond `offset`, both ns), searched
/// within `max_offset`, from the correlation of the angular speeds. Returns `offset`,
/// `confidence` and the grid `step`.
#[pyfunction]
#[pyo3(signature = (reference, estimate, offset=0, max_offset=None))]
pub fn compare_estimate_offset<'py>(
    py: Python<'py>,
    reference: TrajArg<'py>,
    estimate: TrajArg<'py>,
    offset: i64,
    max_offset: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let (r, e) = (reference.check("reference")?, estimate.check("estimate")?);
    let max = max_offset.unwrap_or(CompareOptions::default().max_offset_ns);
    let o = py
        .detach(|| qc::estimate_offset(&r, &e, offset, max))
        .map_err(py_err)?;
    offset_dict(py, &o)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(compare_run, m)?)?;
    m.add_function(wrap_pyfunction!(compare_associate, m)?)?;
    m.add_function(wrap_pyfunction!(compare_align, m)?)?;
    m.add_function(wrap_pyfunction!(compare_apply_alignment, m)?)?;
    m.add_function(wrap_pyfunction!(compare_ape, m)?)?;
    m.add_function(wrap_pyfunction!(compare_rpe, m)?)?;
    m.add_function(wrap_pyfunction!(compare_segments, m)?)?;
    m.add_function(wrap_pyfunction!(compare_estimate_offset, m)?)?;
    Ok(())
}
