//! The thread settings of [`crate::par`], the kernels' instruction set, and the panic test hook.

use pyo3::prelude::*;
use quat_core::batch;

use crate::par;

/// Sets the number of threads used for large arrays (0: all cores).
#[pyfunction]
pub fn set_num_threads(n: usize) {
    par::set_num_threads(n);
}

/// The number of threads used for large arrays.
#[pyfunction]
pub fn get_num_threads() -> usize {
    par::num_threads()
}

/// The number of cores (the default thread count).
#[pyfunction]
pub fn default_num_threads() -> usize {
    par::default_threads()
}

/// Sets the number of rows from which a call runs on several threads (tests use small values).
#[pyfunction]
pub fn set_min_parallel_rows(n: usize) {
    par::set_min_parallel_rows(n);
}

/// The number of rows from which a call runs on several threads.
#[pyfunction]
pub fn get_min_parallel_rows() -> usize {
    par::min_parallel_rows()
}

/// The instruction set the kernels run on (`baseline`, `avx2+fma`, `avx512`, `neon`).
#[pyfunction]
pub fn simd_path() -> &'static str {
    batch::active_path().name()
}

/// Test hook: panics inside a kernel run, on the calling thread (`in_worker = false`) or in a
/// pool thread (`in_worker = true`), to show that a panic becomes a Python exception.
#[pyfunction]
pub fn _panic_for_test(py: Python<'_>, in_worker: bool) -> PyResult<()> {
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
