//! Batch rotation matrices: `Quat::to_matrix`, `Quat::from_matrix` and `Quat::from_matrix_nearest`
//! over rows. Matrices are `[T; 9]` rows, row-major (`m[3 i + j]` is row `i`, column `j`), acting
//! on column vectors.
//!
//! `quat_to_matrix` is a straight polynomial (no branch, no fallback). `matrix_to_quat` is the
//! scalar Shepperd + Markley method written branch-free: the four candidate columns are computed
//! and the one of the largest of `tr, m00, m11, m22` is selected, normalised, refined by one
//! power step and normalised again; a lane group in which a squared norm leaves the normal range
//! (a non-finite or huge entry, a zero column) is redone by the scalar function, so each row
//! equals the scalar result.

use super::rows::{by_lane_groups, normal_norm2, RowKernel};
use super::{kernel, same_len, BatchError, Order};
use crate::convert::matrix::{markley_columns, power_step};
use crate::vec3::Mat3;
use crate::{Quat, Real};

#[inline(always)]
fn mat3<T: Real>(m: &[T; 9]) -> Mat3<T> {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

/// The branch-free `Quat::from_matrix`: the unit quaternion, and whether the scalar function
/// would have taken the same arithmetic (both squared norms are normal floats).
#[inline(always)]
fn shepperd<T: Real>(m: &[T; 9]) -> (Quat<T>, bool) {
    let k = markley_columns(&mat3(m));
    let (m00, m11, m22) = (m[0], m[4], m[8]);
    let tr = m00 + m11 + m22;
    // `&` (not `&&`): no short-circuit branches, so the choice becomes selects.
    let pick_w = (tr >= m00) & (tr >= m11) & (tr >= m22);
    let pick_x = (m00 >= m11) & (m00 >= m22);
    let pick_y = m11 >= m22;
    let col = if pick_w {
        k[0]
    } else if pick_x {
        k[1]
    } else if pick_y {
        k[2]
    } else {
        k[3]
    };
    let s = col.norm_squared();
    let q = power_step(&k, col.scale(T::ONE / s.sqrt()));
    let s2 = q.norm_squared();
    (
        q.scale(T::ONE / s2.sqrt()),
        normal_norm2(s) & normal_norm2(s2),
    )
}

/// `Quat::from_matrix` per row, the result in the given storage order.
struct FromMatrix(Order);

impl<T: Real> RowKernel<T> for FromMatrix {
    type In = [T; 9];
    type Out = [T; 4];
    #[inline(always)]
    fn fast(&self, m: [T; 9]) -> ([T; 4], bool) {
        let (q, ok) = shepperd(&m);
        (self.0.store(q), ok)
    }
    #[inline(always)]
    fn exact(&self, m: [T; 9]) -> [T; 4] {
        self.0.store(Quat::from_matrix(&mat3(&m)))
    }
}

kernel! {
    /// `out[i]` = the rotation matrix of `q[i]`, row-major ([`Quat::to_matrix`]: the non-reduced
    /// form, each element within 2 eps of the exact value for unit `q`; a non-unit `q` gives
    /// `|q|² R(q/|q|)`). NaN rows give NaN matrices. Runs at the memory bandwidth at large sizes.
    pub fn quat_to_matrix<T: Real>(
        q: &[[T; 4]],
        order: Order,
        out: &mut [[T; 9]],
    ) -> Result<(), BatchError> {
        same_len("out", q.len(), out.len())?;
        for (o, r) in out.iter_mut().zip(q) {
            let [a, b, c] = order.load(r).to_matrix();
            *o = [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]];
        }
        Ok(())
    }
}

kernel! {
    /// `out[i]` = the unit quaternion of the rotation matrix `m[i]` (row-major), as
    /// [`Quat::from_matrix`]: Shepperd's choice of the largest of `tr, m00, m11, m22`, Markley's
    /// column, normalised; within 2 eps of the exact rotation, 180 degrees included. Sign: the
    /// chosen largest component is positive (not canonicalised). The input is not checked (use
    /// [`matrix_to_quat_nearest`] for noisy or scaled matrices). NaN or infinite entries give a NaN
    /// row. Each row equals the scalar result exactly.
    pub fn matrix_to_quat<T: Real>(
        m: &[[T; 9]],
        out: &mut [[T; 4]],
        order: Order,
    ) -> Result<(), BatchError> {
        same_len("out", m.len(), out.len())?;
        by_lane_groups::<T, _, _, _>(&FromMatrix(order), m, out);
        Ok(())
    }
}

kernel! {
    /// `out[i]` = the unit quaternion of the rotation nearest to `m[i]` (row-major) in the
    /// Frobenius norm, as [`Quat::from_matrix_nearest`]: any noise, drift or uniform scale is
    /// absorbed; within 10 eps of the exact polar factor. Sign `w >= 0`. NaN rows for a non-finite
    /// entry or `det <= 0`. Row by row (an iterative 4x4 eigen solve with a fixed sweep cap; no
    /// allocation).
    pub fn matrix_to_quat_nearest<T: Real>(
        m: &[[T; 9]],
        out: &mut [[T; 4]],
        order: Order,
    ) -> Result<(), BatchError> {
        same_len("out", m.len(), out.len())?;
        for (o, r) in out.iter_mut().zip(m) {
            *o = order.store(Quat::from_matrix_nearest(&mat3(r)));
        }
        Ok(())
    }
}
