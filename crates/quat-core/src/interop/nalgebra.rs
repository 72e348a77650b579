//! Conversions to and from [nalgebra](https://docs.rs/nalgebra) (feature `nalgebra`):
//! `Quaternion<T>`, `UnitQuaternion<T>` and `Matrix3<T>`.
//!
//! nalgebra uses the same Hamilton, active convention (`Quaternion::new(w, i, j, k)`, stored
//! `[i, j, k, w]`), so a converted quaternion rotates vectors the same way. All conversions are
//! exact. `Quat -> UnitQuaternion` uses `Unit::new_unchecked`: it does **not** normalise, so the
//! round trip is lossless and costs nothing; pass a unit quaternion (call [`Quat::normalize`] first
//! if the input may have drifted, or use [`Quat::try_normalize`] to reject zero and non-finite
//! input).
//!
//! ```
//! use quat_core::Quat;
//! let q = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.3f64);
//! let u: nalgebra::UnitQuaternion<f64> = q.into();
//! let v = u * nalgebra::Vector3::new(1.0, 0.0, 0.0);
//! assert_eq!([v.x, v.y, v.z], q.rotate([1.0, 0.0, 0.0]));
//! assert_eq!(Quat::from(u), q);
//! ```

use crate::vec3::{self, Mat3};
use crate::{Quat, Real};

impl<T: Real> From<Quat<T>> for ::nalgebra::Quaternion<T> {
    /// `Quaternion::new(w, x, y, z)`: exact.
    #[inline]
    fn from(q: Quat<T>) -> Self {
        ::nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)
    }
}

impl<T: Real> From<::nalgebra::Quaternion<T>> for Quat<T> {
    /// `Quat::new(w, i, j, k)`: exact.
    #[inline]
    fn from(q: ::nalgebra::Quaternion<T>) -> Self {
        // nalgebra stores the coordinates vector part first.
        let [i, j, k, w]: [T; 4] = q.coords.into();
        Quat::new(w, i, j, k)
    }
}

impl<T: Real> From<Quat<T>> for ::nalgebra::UnitQuaternion<T> {
    /// `Unit::new_unchecked(Quaternion::new(w, x, y, z))`: exact, **not normalised** (the caller
    /// passes a unit quaternion).
    #[inline]
    fn from(q: Quat<T>) -> Self {
        ::nalgebra::Unit::new_unchecked(q.into())
    }
}

impl<T: Real> From<::nalgebra::UnitQuaternion<T>> for Quat<T> {
    /// The components of the unit quaternion: exact.
    #[inline]
    fn from(q: ::nalgebra::UnitQuaternion<T>) -> Self {
        q.into_inner().into()
    }
}

/// Our row-major `m[i][j]` as a `nalgebra::Matrix3` with the same element at `(i, j)` (nalgebra
/// stores column-major; `Matrix3::new` takes row-major arguments). Exact.
///
/// ```
/// let m = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
/// let n = quat_core::interop::nalgebra::to_matrix3(&m);
/// assert_eq!(n[(1, 0)], 4.0);
/// ```
#[inline]
pub fn to_matrix3<T: Real>(m: &Mat3<T>) -> ::nalgebra::Matrix3<T> {
    ::nalgebra::Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    )
}

/// A `nalgebra::Matrix3` as our row-major [`Mat3`] (`m[i][j]` = element `(i, j)`). Exact; the
/// inverse of [`to_matrix3`].
///
/// ```
/// let n = nalgebra::Matrix3::new(1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// let m = quat_core::interop::nalgebra::from_matrix3(&n);
/// assert_eq!(m[0], [1.0, 2.0, 3.0]);
/// assert_eq!(quat_core::interop::nalgebra::to_matrix3(&m), n);
/// ```
#[inline]
pub fn from_matrix3<T: Real>(m: &::nalgebra::Matrix3<T>) -> Mat3<T> {
    // nalgebra's array conversion gives the columns.
    let cols: Mat3<T> = (*m).into();
    vec3::transpose(&cols)
}
