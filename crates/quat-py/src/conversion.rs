//! The option arguments of the bindings, parsed once, in the function signature: a Python `str`
//! becomes the quat-core value or a `ValueError` that names the valid spellings.

use std::borrow::Cow;

use pyo3::exceptions::PyValueError;
use pyo3::intern;
use pyo3::prelude::*;
use quat_core::batch::{Order, ResampleMethod};
use quat_core::EulerSeq;

/// The text of a `str` argument, or a `ValueError` saying what `what()` must be.
fn text<'a>(ob: Borrowed<'a, '_, PyAny>, what: impl Fn() -> String) -> PyResult<Cow<'a, str>> {
    ob.extract::<Cow<'a, str>>().map_err(|_| {
        let got = ob.repr().map_or_else(|_| "?".into(), |r| r.to_string());
        PyValueError::new_err(format!("{}, got {got}", what()))
    })
}

/// The value of `ob` among the `(spelling, value)` pairs of option `name`, or a `ValueError`
/// listing the spellings (`order must be 'wxyz' or 'xyzw', got "zyxw"`); the message is made only
/// on error (this runs on every call).
fn choice<T: Copy>(ob: Borrowed<'_, '_, PyAny>, name: &str, table: &[(&str, T)]) -> PyResult<T> {
    let what = || {
        let quoted: Vec<String> = table.iter().map(|(s, _)| format!("'{s}'")).collect();
        let (last, rest) = quoted.split_last().expect("an option has spellings");
        format!("{name} must be {} or {last}", rest.join(", "))
    };
    let s = text(ob, what)?;
    match table.iter().find(|(k, _)| *k == s) {
        Some(&(_, v)) => Ok(v),
        None => Err(PyValueError::new_err(format!("{}, got {s:?}", what()))),
    }
}

/// The component order of quaternion rows: `"wxyz"` or `"xyzw"`.
#[derive(Clone, Copy)]
pub struct OrderArg(pub Order);

const ORDERS: [(&str, Order); 2] = [("wxyz", Order::Wxyz), ("xyzw", Order::Xyzw)];

impl<'a, 'py> FromPyObject<'a, 'py> for OrderArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        // Python's literals "wxyz" and "xyzw" are interned: most calls end at a pointer test,
        // before the text is read.
        let py = ob.py();
        if ob.is(intern!(py, "wxyz")) {
            return Ok(OrderArg(Order::Wxyz));
        }
        if ob.is(intern!(py, "xyzw")) {
            return Ok(OrderArg(Order::Xyzw));
        }
        choice(ob, "order", &ORDERS).map(OrderArg)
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

/// The interpolation of `resample`: `"slerp"`, `"nlerp"` or `"nearest"`.
#[derive(Clone, Copy)]
pub struct MethodArg(pub ResampleMethod);

const METHODS: [(&str, ResampleMethod); 3] = [
    ("slerp", ResampleMethod::Slerp),
    ("nlerp", ResampleMethod::Nlerp),
    ("nearest", ResampleMethod::Nearest),
];

impl<'a, 'py> FromPyObject<'a, 'py> for MethodArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        choice(ob, "method", &METHODS).map(MethodArg)
    }
}

/// How `matrix_to_quat` treats its rows: `"checked"` (rotations within `tol` exactly, the others
/// through the nearest rotation, counted) or `"nearest"` (every row the nearest rotation).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum MatrixMode {
    Checked,
    Nearest,
}

const MODES: [(&str, MatrixMode); 2] = [
    ("checked", MatrixMode::Checked),
    ("nearest", MatrixMode::Nearest),
];

impl<'a, 'py> FromPyObject<'a, 'py> for MatrixMode {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        choice(ob, "mode", &MODES)
    }
}

/// `order` checked by [`OrderArg`], for the Python functions that never reach a kernel with it.
#[pyfunction]
pub fn parse_order(order: OrderArg) -> &'static str {
    ORDERS
        .iter()
        .find(|(_, o)| *o == order.0)
        .expect("every order has a spelling")
        .0
}

/// The canonical (scipy) spelling of an Euler sequence; `ValueError` if it is not one.
#[pyfunction]
pub fn parse_euler_seq(seq: EulerSeqArg) -> String {
    seq.0.to_string()
}
