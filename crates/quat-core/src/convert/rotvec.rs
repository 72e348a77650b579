//! Rotation vectors (Rodrigues vectors, "scaled axis"): `r = angle * axis`, the exponential map.

use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The rotation by `|r|` radians about `r`: `q = (cos(t/2), r sin(t/2)/t)` with `t = |r|`
    /// (the exponential of `r/2`). `sin(t/2)/t` has no cancellation and is evaluated directly; only
    /// `t = 0` needs its own value (1/2). Relative error within 2 eps; `|r|` is computed with scaling,
    /// so tiny vectors keep full relative precision. NaN in gives NaN out.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_rotvec([1e-20f64, 0.0, 0.0]);
    /// assert_eq!((q.w, q.x), (1.0, 5e-21));
    /// ```
    #[inline]
    pub fn from_rotvec(r: Vec3<T>) -> Self {
        let t = vec3::norm(r);
        let (s, c) = (t * T::HALF).sin_cos();
        let k = if t == T::ZERO { T::HALF } else { s / t };
        Self::from_parts(c, vec3::scale(r, k))
    }

    /// The rotation vector `angle * axis` with the angle in `[0, pi]`: after choosing `w >= 0`,
    /// `r = v (2 atan2(|v|, w) / |v|)` (the limit `2/w` at `v = 0`). No `acos` and no small-angle
    /// cut-off, so the relative error stays within 2 eps for every angle down to the smallest. The
    /// input need not be unit length; a zero or non-finite quaternion gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let r = Quat::from_axis_angle([0.0, 0.0, 1.0], 1e-9f64).to_rotvec();
    /// assert!((r[2] - 1e-9).abs() < 1e-24);
    /// ```
    #[inline]
    pub fn to_rotvec(self) -> Vec3<T> {
        // Rescaled when |q|^2 under- or overflows, which keeps 2/w and atan2(|v|, w)/|v| finite;
        // None for zero, NaN or infinite input.
        let Some(q) = self.direction() else {
            return [T::NAN; 3];
        };
        let q = if q.w.is_sign_negative() { -q } else { q };
        let v = q.vector();
        let n = vec3::norm(v);
        let k = if n == T::ZERO {
            T::TWO / q.w
        } else {
            T::TWO * n.atan2(q.w) / n
        };
        vec3::scale(v, k)
    }
}
