//! Validity masks: which rows are usable unit quaternions or rotation matrices.

use super::{kernel, same_len, BatchError, Order};
use crate::ortho::{determinant, orthogonality_error};
use crate::Real;

kernel! {
    /// `out[i]` = whether `q[i]` is a unit quaternion within `tol`: every component finite and
    /// `| |q[i]| - 1 | <= tol` (`|q|` as `sqrt` of the sum of squares, so a finite row whose square
    /// overflows is invalid). NaN rows are invalid; a NaN `tol` makes every row invalid. Returns the
    /// number of invalid rows. (`order` only names the layout: the test does not depend on it.)
    pub fn validity<T: Real>(
        q: &[[T; 4]],
        order: Order,
        tol: T,
        out: &mut [bool],
    ) -> Result<usize, BatchError> {
        same_len("out", q.len(), out.len())?;
        let _ = order;
        let mut bad = 0usize;
        for (o, r) in out.iter_mut().zip(q) {
            let finite = r[0].is_finite() & r[1].is_finite() & r[2].is_finite() & r[3].is_finite();
            let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt();
            let ok = finite & ((n - T::ONE).abs() <= tol);
            bad += !ok as usize;
            *o = ok;
        }
        Ok(bad)
    }
}

kernel! {
    /// `out[i]` = whether the row-major matrix `m[i]` is a rotation within `tol`, as
    /// [`crate::ortho::is_rotation`]: every entry finite, `|M^T M - I|_F <= tol`
    /// ([`crate::ortho::orthogonality_error`]) and `det M > 0` (reflections, singular and scaled
    /// matrices are invalid). A rounded rotation has an orthogonality error of a few eps. Returns
    /// the number of invalid rows.
    pub fn matrix_validity<T: Real>(
        m: &[[T; 9]],
        tol: T,
        out: &mut [bool],
    ) -> Result<usize, BatchError> {
        same_len("out", m.len(), out.len())?;
        let mut bad = 0usize;
        for (o, r) in out.iter_mut().zip(m) {
            let finite = r.iter().fold(true, |f, v| f & v.is_finite());
            let a = [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]];
            let ok = finite & (orthogonality_error(&a) <= tol) & (determinant(&a) > T::ZERO);
            bad += !ok as usize;
            *o = ok;
        }
        Ok(bad)
    }
}
