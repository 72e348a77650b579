//! Orthonormality of 3x3 matrices: checks (determinant, orthogonality error, is a rotation) and
//! repairs (Gram-Schmidt, nearest rotation).
//!
//! Matrices are row-major (`m[i][j]`, row `i`, column `j`) acting on column vectors, so the axes of
//! a rotation are its columns.

use crate::vec3::{self, Mat3, Vec3};
use crate::{Quat, Real};

/// `det M`, by cofactor expansion along the first row:
/// `m00 (m11 m22 - m12 m21) - m01 (m10 m22 - m12 m20) + m02 (m10 m21 - m11 m20)`. Within a few eps
/// of `|M|³` of the exact determinant. NaN in gives NaN out.
///
/// ```
/// use quat_core::ortho::determinant;
/// assert_eq!(determinant(&[[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), -1.0);
/// ```
#[inline]
pub fn determinant<T: Real>(m: &Mat3<T>) -> T {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// The Frobenius norm `|M^T M - I|_F`: zero exactly for an orthogonal matrix (a rotation or a
/// reflection); a matrix rounded from a rotation gives a few eps. Infinite or NaN for non-finite
/// input.
///
/// ```
/// use quat_core::ortho::orthogonality_error;
/// assert_eq!(orthogonality_error(&[[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), 3.0);
/// ```
#[inline]
pub fn orthogonality_error<T: Real>(m: &Mat3<T>) -> T {
    let c = columns(m);
    let mut s = T::ZERO;
    for i in 0..3 {
        for j in 0..3 {
            let g = vec3::dot(c[i], c[j]);
            let e = if i == j { g - T::ONE } else { g };
            s += e * e;
        }
    }
    s.sqrt()
}

/// True when `m` is a rotation within `tol`: every entry finite, [`orthogonality_error`]`(m) <= tol`
/// and [`determinant`]`(m) > 0` (reflections, singular and scaled matrices fail). A rounded rotation
/// has an orthogonality error of a few eps of its type.
///
/// ```
/// use quat_core::{ortho::is_rotation, Quat};
/// assert!(is_rotation(&Quat::from_axis_angle([1.0f32, 1.0, 0.0], 2.0).to_matrix(), 1e-5));
/// assert!(!is_rotation(&[[-1.0f32, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], 1e-5));
/// ```
#[inline]
pub fn is_rotation<T: Real>(m: &Mat3<T>, tol: T) -> bool {
    m.iter().flatten().all(|v| v.is_finite())
        && orthogonality_error(m) <= tol
        && determinant(m) > T::ZERO
}

/// Gram-Schmidt on the columns: `e0 = c0/|c0|`; `e1` = `c1` minus its `e0` part (projected out
/// twice, which keeps `e1 . e0` at rounding level even for nearly parallel columns), normalised;
/// `e2 = e0 x e1`. The first column's direction is kept exactly, so the result is biased (about
/// 3.4 sigma from the nearest rotation for noise sigma): use it when one axis must be kept (look-at
/// frames), and [`nearest_rotation`] otherwise. Always a rotation (det +1), orthonormal within a
/// few eps; the third input column only takes part in the NaN check. NaN when `c0` is zero, `c1`
/// is parallel to `c0` (what is left after the projection is below `4 eps |c1|`), or any entry is
/// not finite.
///
/// ```
/// use quat_core::ortho::{gram_schmidt, orthogonality_error};
/// let r = gram_schmidt(&[[2.0f64, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 5.0]]);
/// assert_eq!([r[0][0], r[1][0], r[2][0]], [1.0, 0.0, 0.0]);
/// assert!(orthogonality_error(&r) < 1e-15);
/// ```
#[inline]
pub fn gram_schmidt<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    if !m.iter().flatten().all(|v| v.is_finite()) {
        return [[T::NAN; 3]; 3];
    }
    let [c0, c1, _] = columns(m);
    let e0 = unit(c0);
    if e0[0].is_nan() {
        return [[T::NAN; 3]; 3];
    }
    // Only c1's direction matters: bring it to unit size so that tiny (subnormal) columns are
    // projected with full precision.
    let big = c1[0].abs().max(c1[1].abs()).max(c1[2].abs());
    if big == T::ZERO {
        return [[T::NAN; 3]; 3];
    }
    let c1 = [c1[0] / big, c1[1] / big, c1[2] / big];
    let mut u = c1;
    for _ in 0..2 {
        u = vec3::sub(u, vec3::scale(e0, vec3::dot(e0, u)));
    }
    // What is left of a c1 parallel to c0 is rounding noise with no direction to keep.
    if vec3::norm(u) <= T::TWO * T::TWO * T::EPSILON * vec3::norm(c1) {
        return [[T::NAN; 3]; 3];
    }
    let e1 = unit(u);
    let e2 = vec3::cross(e0, e1);
    [
        [e0[0], e1[0], e2[0]],
        [e0[1], e1[1], e2[1]],
        [e0[2], e1[2], e2[2]],
    ]
}

/// The rotation nearest to `m` in the Frobenius norm (the polar factor `U V^T` of the SVD, for
/// `det M > 0`): [`Quat::from_matrix_nearest`] then [`Quat::to_matrix`]. Unbiased for any noise,
/// drift or uniform scale; the angle to the exact polar factor is within 10 eps and the elements
/// within 2 eps more. NaN when an entry is not finite or `det M <= 0`; see
/// [`try_nearest_rotation`].
///
/// ```
/// use quat_core::ortho::{nearest_rotation, orthogonality_error};
/// let r = nearest_rotation(&[[1.0f64, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
/// assert!(orthogonality_error(&r) < 1e-15);
/// assert!((r[0][1] - 0.005).abs() < 1e-4 && (r[1][0] + 0.005).abs() < 1e-4);
/// ```
#[inline]
pub fn nearest_rotation<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    Quat::from_matrix_nearest(m).to_matrix()
}

/// As [`nearest_rotation`], but `None` for a non-finite entry or `det M <= 0`.
///
/// ```
/// use quat_core::ortho::try_nearest_rotation;
/// assert!(try_nearest_rotation(&[[1.0f32, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]).is_none());
/// ```
#[inline]
pub fn try_nearest_rotation<T: Real>(m: &Mat3<T>) -> Option<Mat3<T>> {
    Quat::try_from_matrix_nearest(m).map(Quat::to_matrix)
}

/// The columns of `m`.
#[inline]
fn columns<T: Real>(m: &Mat3<T>) -> [Vec3<T>; 3] {
    vec3::transpose(m)
}

/// `v / |v|`; NaN for a zero or non-finite `v`. Divided by its largest component first, so that
/// subnormal vectors (whose norm would round to a few bits) normalise as accurately as others.
#[inline]
fn unit<T: Real>(v: Vec3<T>) -> Vec3<T> {
    let m = v[0].abs().max(v[1].abs()).max(v[2].abs());
    if !(m > T::ZERO && m.is_finite()) {
        return [T::NAN; 3];
    }
    let w = [v[0] / m, v[1] / m, v[2] / m];
    let n = vec3::norm(w);
    [w[0] / n, w[1] / n, w[2] / n]
}
