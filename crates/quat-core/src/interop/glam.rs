//! Conversions to and from [glam](https://docs.rs/glam) (feature `glam`): `Quat<f32>` with
//! `glam::Quat`, `Quat<f64>` with `glam::DQuat`, and row-major [`Mat3`] with glam's column-major
//! `Mat3` / `DMat3`.
//!
//! glam stores quaternions `[x, y, z, w]` and uses the same Hamilton, active convention, so a
//! converted quaternion rotates vectors the same way. The conversions are exact (no arithmetic)
//! and do not normalise: glam's own functions assume unit quaternions, so normalise first
//! ([`Quat::normalize`]) if the input may have drifted.
//!
//! ```
//! use quat_core::Quat;
//! let q = Quat::from_axis_angle([0.0f32, 0.0, 1.0], 0.5);
//! let g: glam::Quat = q.into();
//! assert_eq!(g.w, q.w);
//! assert_eq!(Quat::from(g), q);
//! ```

use crate::vec3::{self, Mat3};
use crate::Quat;

/// The conversions of one float type: `From` both ways between `Quat<$t>` and glam's `$Q`
/// (`[x, y, z, w]`, exact, not normalised), and the matrix functions `$to` / `$from` between
/// our row-major [`Mat3`] and glam's column-major `$M` (a transpose: exact).
macro_rules! glam_conversions {
    (
        $t:ty, $Q:ident, $M:ident,
        $(#[$to_doc:meta])* fn $to:ident,
        $(#[$from_doc:meta])* fn $from:ident $(,)?
    ) => {
        impl From<Quat<$t>> for ::glam::$Q {
            /// glam's `from_xyzw(x, y, z, w)`: exact, not normalised.
            #[inline]
            fn from(q: Quat<$t>) -> Self {
                ::glam::$Q::from_xyzw(q.x, q.y, q.z, q.w)
            }
        }

        impl From<::glam::$Q> for Quat<$t> {
            /// `Quat::new(w, x, y, z)` from glam's components: exact.
            #[inline]
            fn from(q: ::glam::$Q) -> Self {
                Quat::new(q.w, q.x, q.y, q.z)
            }
        }

        $(#[$to_doc])*
        #[inline]
        pub fn $to(m: &Mat3<$t>) -> ::glam::$M {
            ::glam::$M::from_cols_array_2d(&vec3::transpose(m))
        }

        $(#[$from_doc])*
        #[inline]
        pub fn $from(m: &::glam::$M) -> Mat3<$t> {
            vec3::transpose(&m.to_cols_array_2d())
        }
    };
}

glam_conversions! {
    f32, Quat, Mat3,
    /// Our row-major `m[i][j]` as a `glam::Mat3` (column-major: column `j` is `[m[0][j], m[1][j],
    /// m[2][j]]`), so that `glam_m * v` equals [`vec3::mat_vec`]`(&m, v)`. Exact.
    ///
    /// ```
    /// let m = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
    /// let g = quat_core::interop::glam::to_mat3(&m);
    /// assert_eq!(g.row(0), glam::Vec3::new(1.0, 2.0, 3.0));
    /// assert_eq!(quat_core::interop::glam::from_mat3(&g), m);
    /// ```
    fn to_mat3,
    /// A `glam::Mat3` as our row-major [`Mat3`] (`m[i][j]` = row `i`, column `j` of the glam matrix).
    /// Exact; the inverse of [`to_mat3`].
    ///
    /// ```
    /// let g = glam::Mat3::from_rotation_z(0.5);
    /// let m = quat_core::interop::glam::from_mat3(&g);
    /// assert_eq!(m[1][0], g.col(0).y);
    /// ```
    fn from_mat3,
}

glam_conversions! {
    f64, DQuat, DMat3,
    /// Our row-major `m[i][j]` as a `glam::DMat3` (column-major). Exact. See [`to_mat3`].
    ///
    /// ```
    /// let m = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
    /// let g = quat_core::interop::glam::to_dmat3(&m);
    /// assert_eq!(g.col(0), glam::DVec3::new(1.0, 4.0, 7.0));
    /// ```
    fn to_dmat3,
    /// A `glam::DMat3` as our row-major [`Mat3`]. Exact; the inverse of [`to_dmat3`].
    ///
    /// ```
    /// let g = glam::DMat3::from_rotation_x(1.0);
    /// let m = quat_core::interop::glam::from_dmat3(&g);
    /// assert_eq!(quat_core::interop::glam::to_dmat3(&m), g);
    /// ```
    fn from_dmat3,
}
