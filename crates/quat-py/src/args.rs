//! Argument parsing: the option arguments of the bindings, parsed once, in the function
//! signature. A Python `str` becomes the quat-core or quat-io value (any [`Vocab`], through
//! [`Choice`]) or a `ValueError` that names the valid spellings.

use std::borrow::Cow;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quat_core::batch::Order;
use quat_core::{EulerSeq, Vocab};

/// The text of a `str` argument, or a `ValueError` saying what `what()` must be.
fn text<'a>(ob: Borrowed<'a, '_, PyAny>, what: impl Fn() -> String) -> PyResult<Cow<'a, str>> {
    ob.extract::<Cow<'a, str>>().map_err(|_| {
        let got = ob.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        PyValueError::new_err(format!("{}, got {got}", what()))
    })
}

/// `name must be 'a', 'b' or 'c'`: the spellings of `T`, under the argument's name.
pub fn must_be<T: Vocab>(name: &str) -> String {
    let quoted: Vec<String> = T::names().map(|s| format!("'{s}'")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => {
            format!("{name} must be {} or {last}", rest.join(", "))
        }
        _ => format!("{name} must be {}", quoted.concat()),
    }
}

/// Any quat-core or quat-io vocabulary ([`Vocab`]) as an argument: a Python `str` spelled as
/// `T` spells it, or a `ValueError` under the vocabulary's key listing the spellings
/// (`order must be 'wxyz' or 'xyzw', got "zyxw"`; the message is made only on error, as this
/// runs on every call).
#[derive(Clone, Copy)]
pub struct Choice<T>(pub T);

impl<'a, 'py, T: Vocab> FromPyObject<'a, 'py> for Choice<T> {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let s = text(ob, || must_be::<T>(T::KEY))?;
        T::parse(&s)
            .map(Choice)
            .map_err(|_| PyValueError::new_err(format!("{}, got {s:?}", must_be::<T>(T::KEY))))
    }
}

/// An Euler sequence as quat-core spells it (`"xyz"`, `"ZYX"`, `"sxyz"`, `"rzyx"`, ...).
#[derive(Clone, Copy)]
pub struct EulerSeqArg(pub EulerSeq);

impl<'a, 'py> FromPyObject<'a, 'py> for EulerSeqArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let s = text(ob, || "an Euler sequence must be a string".into())?;
        EulerSeq::parse(&s)
            .map(EulerSeqArg)
            .map_err(|e| PyValueError::new_err(format!("invalid Euler sequence {s:?}: {e}")))
    }
}

quat_core::vocab! {
    /// How `matrix_to_quat` treats its rows.
    pub enum MatrixMode("mode", "matrix mode") {
        /// Rotations within `tol` exactly, the others through the nearest rotation, counted.
        Checked = "checked",
        /// Every row the nearest rotation.
        Nearest = "nearest",
    }
}

/// `order` checked by [`Choice`], for the Python functions that never reach a kernel with it.
#[pyfunction]
pub fn parse_order(order: Choice<Order>) -> &'static str {
    order.0.name()
}

/// The canonical (scipy) spelling of an Euler sequence; `ValueError` if it is not one.
#[pyfunction]
pub fn parse_euler_seq(seq: EulerSeqArg) -> String {
    seq.0.to_string()
}
