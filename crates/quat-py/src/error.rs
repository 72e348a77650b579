//! The one conversion of Rust failures into Python exceptions.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::PyErr;
use quat_core::batch::BatchError;

/// A kernel's refusal (length mismatch, unsorted times) as a `ValueError`; nothing was written.
pub fn batch_err(e: BatchError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A Rust panic caught at the binding boundary as a `RuntimeError` (a bug, never bad input).
pub fn panic_err(p: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    PyRuntimeError::new_err(format!("quatkit internal error (Rust panic): {msg}"))
}
