//! Running a batch kernel: the GIL released, the rows split into chunks over a rayon pool above a
//! size threshold, panics turned into Python exceptions.
//!
//! A kernel is a closure over row slices (`Fn(inputs, outputs) -> Result<R, BatchError>`); the
//! inputs and outputs are slices or tuples of slices of the same number of rows ([`Rows`],
//! [`RowsMut`]). Every chunk is a whole number of [`ALIGN`] rows, so the kernels see the same lane
//! groups as in a one-thread call and give identical bits whatever the thread count.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Arc, Mutex, OnceLock};

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use quat_core::batch::BatchError;
use rayon::prelude::*;

use crate::error::{batch_err, panic_err};

/// Chunk boundaries fall on multiples of this many rows, so every kernel sees the lane groups of
/// a one-thread call: the bits do not depend on the thread count.
pub const ALIGN: usize = 64;
const _: () = assert!(ALIGN.is_multiple_of(quat_core::batch::MAX_GROUP_ROWS));

/// Rows below which a call stays on the calling thread (the default of the threshold).
pub const DEFAULT_MIN_PARALLEL_ROWS: usize = 65_536;

/// The smallest chunk given to one task once a call runs in parallel.
const MIN_CHUNK: usize = 4_096;

/// Input row slices, split at a row index.
pub trait Rows: Copy + Send + Sync {
    /// The common number of rows, or `None` when the members differ (the kernel reports it).
    fn rows(&self) -> Option<usize>;
    /// The first `mid` rows and the rest.
    fn split(self, mid: usize) -> (Self, Self);
}

impl<X: Sync> Rows for &[X] {
    fn rows(&self) -> Option<usize> {
        Some(self.len())
    }
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at(mid)
    }
}

impl Rows for () {
    fn rows(&self) -> Option<usize> {
        None
    }
    fn split(self, _: usize) -> (Self, Self) {
        ((), ())
    }
}

impl<A: Rows, B: Rows> Rows for (A, B) {
    fn rows(&self) -> Option<usize> {
        match (self.0.rows(), self.1.rows()) {
            (Some(a), Some(b)) if a == b => Some(a),
            _ => None,
        }
    }
    fn split(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split(mid);
        let (b0, b1) = self.1.split(mid);
        ((a0, b0), (a1, b1))
    }
}

/// Output row slices, split at a row index.
pub trait RowsMut: Send + Sized {
    /// The common number of rows, or `None` when the members differ.
    fn rows(&self) -> Option<usize>;
    /// The first `mid` rows and the rest.
    fn split(self, mid: usize) -> (Self, Self);
}

impl<X: Send> RowsMut for &mut [X] {
    fn rows(&self) -> Option<usize> {
        Some(self.len())
    }
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
}

impl<X: Send> RowsMut for Option<&mut [X]> {
    fn rows(&self) -> Option<usize> {
        self.as_ref().map(|s| s.len())
    }
    fn split(self, mid: usize) -> (Self, Self) {
        match self {
            Some(s) => {
                let (a, b) = s.split_at_mut(mid);
                (Some(a), Some(b))
            }
            None => (None, None),
        }
    }
}

impl<A: RowsMut, B: RowsMut> RowsMut for (A, B) {
    /// The rows of `A`; `B` may be absent (an `Option` output such as the gimbal mask).
    fn rows(&self) -> Option<usize> {
        match (self.0.rows(), self.1.rows()) {
            (Some(a), Some(b)) if a == b => Some(a),
            (Some(a), None) => Some(a),
            _ => None,
        }
    }
    fn split(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split(mid);
        let (b0, b1) = self.1.split(mid);
        ((a0, b0), (a1, b1))
    }
}

struct Config {
    threads: usize,
    min_rows: usize,
    pool: Option<Arc<rayon::ThreadPool>>,
}

static CONFIG: Mutex<Config> = Mutex::new(Config {
    threads: 0,
    min_rows: DEFAULT_MIN_PARALLEL_ROWS,
    pool: None,
});

fn lock() -> std::sync::MutexGuard<'static, Config> {
    // A poisoned lock only means a panic happened while it was held; the data stays usable.
    CONFIG.lock().unwrap_or_else(|e| e.into_inner())
}

/// All cores this process may use (asked once: `available_parallelism` reads cgroup files, about
/// 10 us a call).
pub fn default_threads() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The thread count in force (0 in the configuration means "all cores").
pub fn num_threads() -> usize {
    let t = lock().threads;
    if t == 0 {
        default_threads()
    } else {
        t
    }
}

/// Sets the thread count (0: all cores); the pool is rebuilt on next use.
pub fn set_num_threads(n: usize) {
    let mut c = lock();
    if c.threads != n {
        c.threads = n;
        c.pool = None;
    }
}

/// Rows from which a call goes parallel.
pub fn min_parallel_rows() -> usize {
    lock().min_rows
}

/// Sets the rows from which a call goes parallel (at least 1).
pub fn set_min_parallel_rows(n: usize) {
    lock().min_rows = n.max(1);
}

/// The pool and thread count for a call of `n` rows, or `None` to run on the calling thread.
fn pool_for(n: usize) -> PyResult<Option<(Arc<rayon::ThreadPool>, usize)>> {
    let mut c = lock();
    if n < c.min_rows {
        return Ok(None);
    }
    let threads = if c.threads == 0 {
        default_threads()
    } else {
        c.threads
    };
    if threads <= 1 || n < c.min_rows {
        return Ok(None);
    }
    if c.pool.is_none() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("quatkit-{i}"))
            .build()
            .map_err(|e| PyRuntimeError::new_err(format!("quatkit: cannot start threads: {e}")))?;
        c.pool = Some(Arc::new(pool));
    }
    Ok(c.pool.clone().map(|p| (p, threads)))
}

/// Rows per chunk for `n` rows on `threads` threads: a few chunks per thread (the machine may be
/// shared), never under [`MIN_CHUNK`], always a multiple of [`ALIGN`].
fn chunk_rows(n: usize, threads: usize) -> usize {
    let pieces = (threads * 4).max(1);
    let c = n.div_ceil(pieces).max(MIN_CHUNK);
    c.div_ceil(ALIGN) * ALIGN
}

/// Runs `f` once on the calling thread (for kernels that walk a whole series, such as `resample`,
/// `unflip` or `mean`), with the GIL released above [`SMALL_ROWS`] rows; a panic is a
/// `RuntimeError`.
pub fn serial<R: Send>(
    py: Python<'_>,
    rows: usize,
    f: impl FnOnce() -> Result<R, BatchError> + Send,
) -> PyResult<R> {
    let res = if rows < SMALL_ROWS {
        catch_unwind(AssertUnwindSafe(f))
    } else {
        py.detach(move || catch_unwind(AssertUnwindSafe(f)))
    };
    match res {
        Ok(r) => r.map_err(batch_err),
        Err(p) => Err(panic_err(p)),
    }
}

/// Calls of fewer rows keep the GIL: releasing and taking it back costs more than the work.
pub const SMALL_ROWS: usize = 256;

/// Runs `kernel(inputs, outputs)` with the GIL released: on the calling thread for small calls,
/// else over chunks of rows on the pool. Returns the result of each chunk, in row order. A length
/// mismatch is the kernel's own `BatchError` (a `ValueError`); a panic is a `RuntimeError`.
pub fn run<I, O, R, F>(py: Python<'_>, inputs: I, outputs: O, kernel: F) -> PyResult<Vec<R>>
where
    I: Rows,
    O: RowsMut,
    R: Send,
    F: Fn(I, O) -> Result<R, BatchError> + Sync + Send,
{
    let n = outputs.rows();
    // Inputs with no row slice (`()`) take the output's length.
    let same = match inputs.rows() {
        None => n.is_some(),
        m => m == n,
    };
    let plan = match n {
        Some(n) if same => pool_for(n)?.map(|(p, t)| (p, t, n)),
        _ => None,
    };
    let small = plan.is_none() && n.is_some_and(|n| n < SMALL_ROWS);
    let work = move || {
        catch_unwind(AssertUnwindSafe(move || match plan {
            None => kernel(inputs, outputs).map(|r| vec![r]),
            Some((pool, threads, n)) => {
                let step = chunk_rows(n, threads);
                let mut pieces = Vec::with_capacity(n.div_ceil(step));
                let (mut i, mut o, mut left) = (inputs, outputs, n);
                while left > step {
                    let (i0, i1) = i.split(step);
                    let (o0, o1) = o.split(step);
                    pieces.push((i0, o0));
                    (i, o, left) = (i1, o1, left - step);
                }
                pieces.push((i, o));
                pool.install(|| {
                    pieces
                        .into_par_iter()
                        .map(|(i, o)| kernel(i, o))
                        .collect::<Result<Vec<R>, BatchError>>()
                })
            }
        }))
    };
    let res = if small { work() } else { py.detach(work) };
    match res {
        Ok(r) => r.map_err(batch_err),
        Err(p) => Err(panic_err(p)),
    }
}
