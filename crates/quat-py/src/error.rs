//! The one conversion of Rust failures into Python exceptions: kernel refusals, quat-io's
//! errors, and panics caught at the boundary.

use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyKeyboardInterrupt, PyOSError, PyPermissionError,
    PyRuntimeError, PyValueError,
};
use pyo3::PyErr;
use quat_core::batch::BatchError;
use quat_io::Error;

pyo3::create_exception!(
    _quatkit,
    LogFormatError,
    PyValueError,
    "A malformed input line (the message names file:line) or an inconsistent input."
);

/// quat-io's error as an exception: a bad line or input is a `LogFormatError` (a
/// `ValueError`), bad options a `ValueError`, a file error the matching `OSError`, a stop (the
/// progress callback's) a `KeyboardInterrupt`.
pub fn py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::Line { .. } | Error::Input { .. } => LogFormatError::new_err(msg),
        Error::Usage(_) => PyValueError::new_err(msg),
        Error::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
            std::io::ErrorKind::IsADirectory => PyIsADirectoryError::new_err(msg),
            _ => PyOSError::new_err(msg),
        },
        Error::Stopped => PyKeyboardInterrupt::new_err("stopped"),
    }
}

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
