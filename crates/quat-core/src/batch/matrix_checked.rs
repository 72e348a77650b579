//! The checked matrix conversion: the one place that decides what happens to a matrix that is not
//! a rotation (the policy `quatkit.from_matrix` documents).

use super::{matrix_to_quat, matrix_to_quat_nearest, matrix_validity, same_len, BatchError, Order};
use crate::Real;

/// Rows tested per step: the validity mask lives on the stack.
const BLOCK: usize = 256;

/// What [`matrix_to_quat_checked`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct MatrixCheck {
    /// The number of rows that were not rotations within `tol`.
    pub invalid: usize,
    /// The index of the first such row.
    pub first_invalid: Option<usize>,
}

/// `out[i]` = the unit quaternion of `m[i]` (row-major), every row tested first as
/// [`matrix_validity`] does (finite, `|M^T M - I|_F <= tol`, `det M > 0`). A rotation within `tol`
/// is converted by [`matrix_to_quat`] (Shepperd, within 2 eps); any other row by
/// [`matrix_to_quat_nearest`] (the nearest rotation, within 10 eps of the polar factor; NaN for a
/// non-finite entry or `det <= 0`). The invalid rows are counted, not refused: the caller decides
/// whether that is an error. Each row equals that of the kernel it went through.
pub fn matrix_to_quat_checked<T: Real>(
    m: &[[T; 9]],
    tol: T,
    out: &mut [[T; 4]],
    order: Order,
) -> Result<MatrixCheck, BatchError> {
    same_len("out", m.len(), out.len())?;
    let mut mask = [false; BLOCK];
    let mut check = MatrixCheck::default();
    for (k, (mb, ob)) in m.chunks(BLOCK).zip(out.chunks_mut(BLOCK)).enumerate() {
        let ok = &mut mask[..mb.len()];
        let bad = matrix_validity(mb, tol, ok)?;
        matrix_to_quat(mb, ob, order)?;
        if bad > 0 {
            for (i, &good) in ok.iter().enumerate() {
                if !good {
                    check.first_invalid = check.first_invalid.or(Some(k * BLOCK + i));
                    matrix_to_quat_nearest(&mb[i..i + 1], &mut ob[i..i + 1], order)?;
                }
            }
        }
        check.invalid += bad;
    }
    Ok(check)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_exact_others_nearest_and_counted() {
        let z90 = [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let scaled = z90.map(|v| 2.0 * v);
        let reflection = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0];
        let mut m = vec![z90; 600];
        m[300] = scaled;
        m[599] = reflection;
        let mut out = vec![[0.0f64; 4]; m.len()];
        let check = matrix_to_quat_checked(&m, 1e-12, &mut out, Order::Wxyz).unwrap();
        assert_eq!(
            check,
            MatrixCheck {
                invalid: 2,
                first_invalid: Some(300)
            }
        );
        let mut exact = [[0.0; 4]];
        matrix_to_quat(&[z90], &mut exact, Order::Wxyz).unwrap();
        assert_eq!(out[0], exact[0]);
        let mut nearest = [[0.0; 4]];
        matrix_to_quat_nearest(&[scaled], &mut nearest, Order::Wxyz).unwrap();
        assert_eq!(out[300], nearest[0]);
        assert!(out[599].iter().all(|v| v.is_nan()));
    }
}
