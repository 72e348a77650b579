//! The table of the one-in/one-out kernels: each row declares the batch binding (`name(x, out,
//! order)`) and, where Python has a single-rotation fast path, its single-row form
//! (`one_name(x, order)`, one float64 or float32 row in, a new array of its dtype out). Both run
//! the same kernel expression, so a single row has the bits of the batch call on that row.

use pyo3::prelude::*;
use quat_core::batch::{self, Order};

use super::{map, one_row, single, One};
use crate::args::Choice;
use crate::arrays::{by_dtype, dtype, Arr};

/// `fn name(x: A -> B) [, one_name [shape]] = |x, order, out| kernel;` (`B = 1`: one value per
/// row, any output shape).
macro_rules! row_maps {
    ($(
        $(#[doc = $doc:literal])*
        fn $name:ident($x:ident: $a:literal -> $b:literal) $(, $one:ident [$($dim:literal),+])?
            = |$i:ident, $o:ident, $out:ident| $call:expr;
    )*) => {$(
        $(#[doc = $doc])*
        #[pyfunction]
        pub fn $name(
            py: Python<'_>,
            $x: &Arr,
            out: &Arr,
            order: Choice<Order>,
        ) -> PyResult<()> {
            let $o = order.0;
            let x = ($x, stringify!($x));
            by_dtype!(dtype($x, stringify!($x))?, T => map::<T, $a, $b>(py, x, out, |$i, $out| $call))
        }
        $(
            #[doc = concat!("[`", stringify!($name), "`] of one float64 or float32 rotation.")]
            #[pyfunction]
            pub fn $one<'py>(
                py: Python<'py>,
                $x: &Arr,
                order: Choice<Order>,
            ) -> One<'py> {
                let $o = order.0;
                one_row!(($x: $a), |T| {
                    let $i = &[$x];
                    single::<T, $b>(py, &[$($dim),+], |$out| $call)
                })
            }
        )?
    )*};
}

row_maps! {
    /// `out[i] = q[i]*`, exact.
    fn conjugate(q: 4 -> 4) = |q, o, out| batch::conjugate(q, o, out);
    /// `out[i] = q[i]^-1 = q[i]* / |q[i]|^2`.
    fn inverse(q: 4 -> 4) = |q, o, out| batch::inverse(q, o, out);
    /// `out[i] = q[i] / |q[i]|`.
    fn normalize(q: 4 -> 4), one_normalize [4] = |q, o, out| batch::normalize(q, o, out);
    /// `out[i]` = the canonical sign of `q[i]` (`w > 0`, or the first non-zero of `x, y, z`).
    fn canonical(q: 4 -> 4) = |q, o, out| batch::canonical(q, o, out);
    /// `out[i]` = the rotation angle of `q[i]` in `[0, pi]`, one value per row.
    fn angle(q: 4 -> 1) = |q, o, out| batch::angle(q, o, out.as_flattened_mut());
    /// `out[i]` (shape (..., 3, 3)) = the rotation matrix of `q[i]`, row-major.
    fn quat_to_matrix(q: 4 -> 9), one_as_matrix [3, 3] = |q, o, out| batch::quat_to_matrix(q, o, out);
    /// `out[i]` = the rotation vector (radians) of `q[i]`.
    fn quat_to_rotvec(q: 4 -> 3), one_as_rotvec [3] = |q, o, out| batch::quat_to_rotvec(q, o, out);
    /// `out[i]` = the quaternion of the rotation vector `v[i]` (radians).
    fn rotvec_to_quat(v: 3 -> 4), one_from_rotvec [4] = |v, o, out| batch::rotvec_to_quat(v, out, o);
    /// `out[i]` = the modified Rodrigues parameters of `q[i]`.
    fn quat_to_mrp(q: 4 -> 3), one_as_mrp [3] = |q, o, out| batch::quat_to_mrp(q, o, out);
    /// `out[i]` = the quaternion of the modified Rodrigues parameters `p[i]`.
    fn mrp_to_quat(p: 3 -> 4), one_from_mrp [4] = |p, o, out| batch::mrp_to_quat(p, out, o);
}
