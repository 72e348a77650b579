//! Conversions to and from [mint](https://docs.rs/mint) (feature `mint`), the interchange types
//! that many graphics and maths crates accept.
//!
//! `mint::Quaternion { v: [x, y, z], s: w }` is converted both ways with `From` (exact, not
//! normalised), and `Quat<T>` implements `mint::IntoMint`. Matrices go through functions, as
//! [`Mat3`] is an alias of a plain array: [`to_row_matrix3`] (`x, y, z` are the rows) and
//! [`to_column_matrix3`] (`x, y, z` are the columns) and their inverses.
//!
//! ```
//! use quat_core::Quat;
//! let q = Quat::new(1.0f64, 2.0, 3.0, 4.0);
//! let m: mint::Quaternion<f64> = q.into();
//! assert_eq!((m.s, m.v.x), (1.0, 2.0));
//! assert_eq!(Quat::from(m), q);
//! ```

use crate::vec3::{self, Mat3};
use crate::{Quat, Real};

impl<T: Real> From<Quat<T>> for ::mint::Quaternion<T> {
    /// `s = w`, `v = [x, y, z]`: exact.
    #[inline]
    fn from(q: Quat<T>) -> Self {
        ::mint::Quaternion {
            v: ::mint::Vector3 {
                x: q.x,
                y: q.y,
                z: q.z,
            },
            s: q.w,
        }
    }
}

impl<T: Real> From<::mint::Quaternion<T>> for Quat<T> {
    /// `w = s`, `[x, y, z] = v`: exact.
    #[inline]
    fn from(q: ::mint::Quaternion<T>) -> Self {
        Quat::new(q.s, q.v.x, q.v.y, q.v.z)
    }
}

impl<T: Real> ::mint::IntoMint for Quat<T> {
    type MintType = ::mint::Quaternion<T>;
}

/// Our row-major `m[i][j]` as a `mint::RowMatrix3` (`x`, `y`, `z` are rows 0, 1, 2). Exact.
///
/// ```
/// let m = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// let r = quat_core::interop::mint::to_row_matrix3(&m);
/// assert_eq!(r.y.x, 4.0);
/// ```
#[inline]
pub fn to_row_matrix3<T: Real>(m: &Mat3<T>) -> ::mint::RowMatrix3<T> {
    ::mint::RowMatrix3::from(*m)
}

/// A `mint::RowMatrix3` as our row-major [`Mat3`]. Exact; the inverse of [`to_row_matrix3`].
///
/// ```
/// let m = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// let r = quat_core::interop::mint::to_row_matrix3(&m);
/// assert_eq!(quat_core::interop::mint::from_row_matrix3(&r), m);
/// ```
#[inline]
pub fn from_row_matrix3<T: Real>(m: &::mint::RowMatrix3<T>) -> Mat3<T> {
    (*m).into()
}

/// Our row-major `m[i][j]` as a `mint::ColumnMatrix3` (`x`, `y`, `z` are columns 0, 1, 2, so
/// `c.x.y == m[1][0]`). Exact.
///
/// ```
/// let m = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// let c = quat_core::interop::mint::to_column_matrix3(&m);
/// assert_eq!((c.x.y, c.y.x), (4.0, 2.0));
/// ```
#[inline]
pub fn to_column_matrix3<T: Real>(m: &Mat3<T>) -> ::mint::ColumnMatrix3<T> {
    ::mint::ColumnMatrix3::from(vec3::transpose(m))
}

/// A `mint::ColumnMatrix3` as our row-major [`Mat3`]. Exact; the inverse of
/// [`to_column_matrix3`].
///
/// ```
/// let m = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// let c = quat_core::interop::mint::to_column_matrix3(&m);
/// assert_eq!(quat_core::interop::mint::from_column_matrix3(&c), m);
/// ```
#[inline]
pub fn from_column_matrix3<T: Real>(m: &::mint::ColumnMatrix3<T>) -> Mat3<T> {
    vec3::transpose(&(*m).into())
}
