//! The option arguments of the bindings, parsed once, in the function signature: a Python `str`
//! becomes the quat-core value or a `ValueError` that names the valid spellings.

use std::borrow::Cow;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use quat_core::batch::{Order, ResampleMethod};
use quat_core::EulerSeq;

/// The text of a `str` argument, or a `ValueError` saying what `what` must be.
fn text<'a>(ob: Borrowed<'a, '_, PyAny>, what: &str) -> PyResult<Cow<'a, str>> {
    match ob.extract::<Cow<'a, str>>() {
        Ok(s) => Ok(s),
        Err(_) => Err(PyValueError::new_err(format!(
            "{what}, got {}",
            ob.repr().map_or_else(|_| "?".into(), |r| r.to_string())
        ))),
    }
}

/// The component order of quaternion rows: `"wxyz"` or `"xyzw"`.
#[derive(Clone, Copy)]
pub struct OrderArg(pub Order);

impl<'a, 'py> FromPyObject<'a, 'py> for OrderArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        const WHAT: &str = "order must be 'wxyz' or 'xyzw'";
        match text(ob, WHAT)?.as_ref() {
            "wxyz" => Ok(OrderArg(Order::Wxyz)),
            "xyzw" => Ok(OrderArg(Order::Xyzw)),
            s => Err(PyValueError::new_err(format!("{WHAT}, got {s:?}"))),
        }
    }
}

/// An Euler sequence as quat-core spells it (`"xyz"`, `"ZYX"`, `"sxyz"`, `"rzyx"`, ...).
#[derive(Clone, Copy)]
pub struct EulerSeqArg(pub EulerSeq);

impl<'a, 'py> FromPyObject<'a, 'py> for EulerSeqArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let s = text(ob, "an Euler sequence must be a string")?;
        EulerSeq::parse(&s)
            .map(EulerSeqArg)
            .map_err(|e| PyValueError::new_err(format!("invalid Euler sequence {s:?}: {e}")))
    }
}

/// The interpolation of `resample`: `"slerp"`, `"nlerp"` or `"nearest"`.
#[derive(Clone, Copy)]
pub struct MethodArg(pub ResampleMethod);

impl<'a, 'py> FromPyObject<'a, 'py> for MethodArg {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        const WHAT: &str = "method must be 'slerp', 'nlerp' or 'nearest'";
        match text(ob, WHAT)?.as_ref() {
            "slerp" => Ok(MethodArg(ResampleMethod::Slerp)),
            "nlerp" => Ok(MethodArg(ResampleMethod::Nlerp)),
            "nearest" => Ok(MethodArg(ResampleMethod::Nearest)),
            s => Err(PyValueError::new_err(format!("{WHAT}, got {s:?}"))),
        }
    }
}

/// How `matrix_to_quat` treats its rows: `"checked"` (rotations within `tol` exactly, the others
/// through the nearest rotation, counted) or `"nearest"` (every row the nearest rotation).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum MatrixMode {
    Checked,
    Nearest,
}

impl<'a, 'py> FromPyObject<'a, 'py> for MatrixMode {
    type Error = PyErr;

    fn extract(ob: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        const WHAT: &str = "mode must be 'checked' or 'nearest'";
        match text(ob, WHAT)?.as_ref() {
            "checked" => Ok(MatrixMode::Checked),
            "nearest" => Ok(MatrixMode::Nearest),
            s => Err(PyValueError::new_err(format!("{WHAT}, got {s:?}"))),
        }
    }
}

/// `order` checked by [`OrderArg`], for the Python functions that never reach a kernel with it.
#[pyfunction]
pub fn parse_order(order: OrderArg) -> &'static str {
    match order.0 {
        Order::Wxyz => "wxyz",
        Order::Xyzw => "xyzw",
    }
}

/// The canonical (scipy) spelling of an Euler sequence; `ValueError` if it is not one.
#[pyfunction]
pub fn parse_euler_seq(seq: EulerSeqArg) -> String {
    seq.0.to_string()
}
