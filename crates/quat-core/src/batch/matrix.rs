//! Batch rotation matrices: `Quat::to_matrix`, `Quat::from_matrix` and `Quat::from_matrix_nearest`
//! over rows. Matrices are `[T; 9]` rows, row-major (`m[3 i + j]` is row `i`, column `j`), acting
//! on column vectors.
//!
//! `quat_to_matrix` is a straight polynomial (no branch, no fallback). `matrix_to_quat` is the
//! scalar Shepperd + Markley method written branch-free: the four candidate columns are computed
//! and the one of the largest of `tr, m00, m11, m22` is selected, then normalised; a lane group
//! whose chosen column has a squared norm outside the normal range (a non-finite or huge entry, a
//! zero column) is redone by the scalar function, so each row equals the scalar result.
//! `matrix_to_quat_checked` is the conversion of matrices that should be rotations: those within
//! the tolerance through `Quat::from_matrix_refined` (the same loop), the others through the
//! nearest rotation.

use super::rows::{by_lane_groups, normal_norm2, order_kernel, rows_kernel, RowKernel};
use super::{kernel, same_len, BatchError, Order};
use crate::convert::matrix::{markley_columns, power_step, shepperd_column};
use crate::ortho::is_rotation;
use crate::vec3::Mat3;
use crate::{Quat, Real};

#[inline(always)]
fn mat3<T: Real>(m: &[T; 9]) -> Mat3<T> {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

/// The branch-free `Quat::from_matrix` (`refined`: `Quat::from_matrix_refined`): the unit
/// quaternion, and whether the scalar function would have taken the same arithmetic (the squared
/// norm of the column is a normal float).
#[inline(always)]
fn shepperd<T: Real>(m: &Mat3<T>, refined: bool) -> (Quat<T>, bool) {
    let k = markley_columns(m);
    let col = shepperd_column(m, &k);
    let col = if refined { power_step(&k, col) } else { col };
    let s = col.norm_squared();
    (col.scale(T::ONE / s.sqrt()), normal_norm2(s))
}

/// [`shepperd`] of a matrix row.
#[inline(always)]
fn shepperd_row<T: Real>(m: [T; 9]) -> (Quat<T>, bool) {
    shepperd(&mat3(&m), false)
}

/// `Quat::from_matrix` of a matrix row.
#[inline(always)]
fn from_matrix_row<T: Real>(m: [T; 9]) -> Quat<T> {
    Quat::from_matrix(&mat3(&m))
}

order_kernel! {
    /// `Quat::from_matrix` per row, the result in the given storage order.
    FromMatrix: [T; 9] => quat, shepperd_row, from_matrix_row;
}

rows_kernel! {
    /// `out[i]` = the rotation matrix of `q[i]`, row-major ([`Quat::to_matrix`]: the non-reduced
    /// form, each element within 2 eps of the exact value for unit `q`; a non-unit `q` gives
    /// `|q|² R(q/|q|)`). NaN rows give NaN matrices. Runs at the memory bandwidth at large sizes.
    pub fn quat_to_matrix(q: &[[T; 4]], order: Order, out: &mut [[T; 9]]);
    each (q) -> (out) {
        |r| {
            let [a, b, c] = order.load(&r).to_matrix();
            [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]]
        }
    }

    /// `out[i]` = the unit quaternion of the rotation matrix `m[i]` (row-major), as
    /// [`Quat::from_matrix`]: Shepperd's choice of the largest of `tr, m00, m11, m22`, Markley's
    /// column, normalised; within 2 eps of the exact rotation, 180 degrees included. Sign: the
    /// chosen largest component is positive (not canonicalised). The input is not checked (use
    /// [`matrix_to_quat_nearest`] for noisy or scaled matrices). NaN or infinite entries give a NaN
    /// row. Each row equals the scalar result exactly.
    pub fn matrix_to_quat(m: &[[T; 9]], out: &mut [[T; 4]], order: Order);
    lanes (m) -> (out) { FromMatrix(order) }

    /// `out[i]` = the unit quaternion of the rotation nearest to `m[i]` (row-major) in the
    /// Frobenius norm, as [`Quat::from_matrix_nearest`]: any noise, drift or uniform scale is
    /// absorbed; within 10 eps of the exact polar factor. Sign `w >= 0`. NaN rows for a non-finite
    /// entry or `det <= 0`. Row by row (an iterative 4x4 eigen solve with a fixed sweep cap; no
    /// allocation).
    pub fn matrix_to_quat_nearest(m: &[[T; 9]], out: &mut [[T; 4]], order: Order);
    each (m) -> (out) { |r| order.store(Quat::from_matrix_nearest(&mat3(&r))) }
}

/// `Quat::from_matrix_refined` of rotations within `tol`, `Quat::from_matrix_nearest` of the
/// others, with the validity flag.
struct Checked<T> {
    tol: T,
    order: Order,
}

impl<T: Real> RowKernel<T> for Checked<T> {
    type In = [T; 9];
    type Out = ([T; 4], bool);
    #[inline(always)]
    fn fast(&self, m: [T; 9]) -> (([T; 4], bool), bool) {
        let a = mat3(&m);
        let valid = m.iter().fold(true, |f, v| f & v.is_finite())
            & (crate::ortho::orthogonality_error(&a) <= self.tol)
            & (crate::ortho::determinant(&a) > T::ZERO);
        let (q, ok) = shepperd(&a, true);
        ((self.order.store(q), valid), ok & valid)
    }
    #[inline(always)]
    fn exact(&self, m: [T; 9]) -> ([T; 4], bool) {
        let a = mat3(&m);
        if is_rotation(&a, self.tol) {
            (self.order.store(Quat::from_matrix_refined(&a)), true)
        } else {
            (self.order.store(Quat::from_matrix_nearest(&a)), false)
        }
    }
}

kernel! {
    /// The conversion of matrices that should be rotations (row-major): where `m[i]` is a rotation
    /// within `tol` ([`crate::ortho::is_rotation`]: finite, `|M^T M - I|_F <= tol`, `det > 0`),
    /// `out[i]` = [`Quat::from_matrix_refined`] (within 2.5 eps of its nearest rotation) and
    /// `valid[i] = true`; elsewhere `out[i]` = [`Quat::from_matrix_nearest`] (noise, drift or
    /// scale absorbed; NaN for a non-finite entry or `det <= 0`) and `valid[i] = false`. So every
    /// row is within a few eps of the nearest rotation of its matrix, and `valid` tells which rows
    /// were rotations. `tol = 1e-12` (f64) or `1e-5` (f32) accepts stored rotations. Returns the
    /// number of rows that were not.
    pub fn matrix_to_quat_checked<T: Real>(
        m: &[[T; 9]],
        tol: T,
        out: &mut [[T; 4]],
        order: Order,
        valid: &mut [bool],
    ) -> Result<usize, BatchError> {
        same_len("out", m.len(), out.len())?;
        same_len("valid", m.len(), valid.len())?;
        by_lane_groups::<T, _, _, _>(&Checked { tol, order }, m, (&mut *out, &mut *valid));
        Ok(valid.iter().filter(|&&v| !v).count())
    }
}
