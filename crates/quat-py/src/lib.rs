//! `quatkit._quatkit`: the compiled core of the Python package `quatkit`.
//!
//! Thin bindings over `quat_core::batch`: each function takes C-contiguous float32 or float64
//! arrays (inputs and a caller-allocated `out` of the same dtype), checks the buffers
//! ([`arrays`]), and runs the kernel with the GIL released, over rayon threads above a size
//! threshold ([`par::run`]). No maths and no argument policy here: broadcasting, dtype promotion,
//! `out=` and `errors=` live in the Python package; the option strings are parsed once, in the
//! signatures ([`args`]). This file only registers the functions of [`ops`].

mod alloc;
mod args;
mod arrays;
mod compare;
mod compare_files;
mod error;
mod io;
mod ops;
mod par;
mod vocabularies;

#[global_allocator]
static ALLOC: alloc::HugePages = alloc::HugePages;

/// The compiled core of quatkit (use the functions of `quatkit` itself).
#[pyo3::pymodule]
mod _quatkit {
    #[pymodule_export]
    use crate::alloc::keep_freed_memory;
    #[pymodule_export]
    use crate::args::{parse_euler_seq, parse_order};
    #[pymodule_export]
    use crate::ops::algebra::{
        compose, compose_one, one_multiply, one_rotate, rotate, rotate_by_one,
    };
    #[pymodule_export]
    use crate::ops::convert::{
        axis_angle_to_quat, euler_to_quat, matrix_to_quat, matrix_validity, one_as_euler,
        one_euler, one_from_matrix, quat_to_axis_angle, quat_to_euler, validity,
    };
    #[pymodule_export]
    use crate::ops::interp::{one_slerp, slerp};
    #[pymodule_export]
    use crate::ops::row_maps::{
        angle, canonical, conjugate, inverse, mrp_to_quat, normalize, one_as_matrix, one_as_mrp,
        one_as_rotvec, one_from_mrp, one_from_rotvec, one_normalize, quat_to_matrix, quat_to_mrp,
        quat_to_rotvec, rotvec_to_quat,
    };
    #[pymodule_export]
    use crate::ops::series::{resample, unflip};
    #[pymodule_export]
    use crate::ops::stats::{angle_between, mean};
    #[pymodule_export]
    use crate::ops::threads::{
        _panic_for_test, default_num_threads, get_min_parallel_rows, get_num_threads,
        set_min_parallel_rows, set_num_threads, simd_path,
    };
    #[pymodule_export]
    use crate::vocabularies::{guess_format, log_formats, parse_choice, vocabularies};

    #[pymodule_export]
    const DEFAULT_MIN_PARALLEL_ROWS: usize = crate::par::DEFAULT_MIN_PARALLEL_ROWS;

    /// The log readers, writers and the convert pipeline (quat-io): functions, classes and the
    /// `LogFormatError` exception; the trajectory comparison (quat-core, quat-io).
    #[pymodule_init]
    fn init(m: &pyo3::Bound<'_, pyo3::types::PyModule>) -> pyo3::PyResult<()> {
        use pyo3::types::PyModuleMethods;
        // The package's version: the Cargo workspace's, which maturin also writes into the
        // package metadata (read here, it costs nothing at start-up).
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        // rust-numpy loads NumPy's C API on first use, running Python code: done now, so that
        // a signal arriving then cannot fail that load (a panic) in the middle of a job.
        numpy::PyArray1::<f64>::zeros(m.py(), 0, false);
        crate::io::register(m)?;
        crate::compare::register(m)?;
        crate::compare_files::register(m)
    }
}
