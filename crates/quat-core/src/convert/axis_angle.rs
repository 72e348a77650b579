//! Axis-angle: `q = cos(theta/2) + sin(theta/2) (a_x i + a_y j + a_z k)` for a unit axis `a`.

use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The rotation by `angle` radians about `axis` (right-hand rule):
    /// `q = (cos(angle/2), sin(angle/2) axis/|axis|)`. The axis need not be unit length (any finite
    /// non-zero length works, subnormal or near `MAX`). Error within 2 eps of the angle (relative). A zero or non-finite
    /// axis gives NaN; see [`Quat::try_from_axis_angle`].
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 0.0, 2.0], core::f64::consts::PI);
    /// assert!(q.w.abs() < 1e-16 && (q.z - 1.0).abs() < 1e-16);
    /// ```
    #[inline]
    pub fn from_axis_angle(axis: Vec3<T>, angle: T) -> Self {
        Self::try_from_axis_angle(axis, angle).unwrap_or(Self::nan())
    }

    /// As [`Quat::from_axis_angle`], but `None` when the axis is zero or not finite.
    #[inline]
    pub fn try_from_axis_angle(axis: Vec3<T>, angle: T) -> Option<Self> {
        // Rescaled when |axis|^2 under- or overflows, so that s / |axis| stays finite.
        let axis = Self::from_parts(T::ZERO, axis).direction()?.vector();
        let n = vec3::norm(axis);
        let (s, c) = (angle * T::HALF).sin_cos();
        Some(Self::from_parts(c, vec3::scale(axis, s / n)))
    }

    /// The unit axis and the angle in `[0, pi]` of the rotation: with `w >= 0` chosen,
    /// `angle = 2 atan2(|v|, w)` and `axis = v / |v|`. The input need not be unit length. Relative
    /// error of the angle within 2 eps for every angle. The identity gives axis `[1, 0, 0]` and angle
    /// 0; a zero or non-finite quaternion gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = -Quat::from_axis_angle([0.0, 1.0, 0.0], 0.5f64);
    /// let (axis, angle) = q.to_axis_angle();
    /// assert!((angle - 0.5).abs() < 1e-16 && (axis[1] - 1.0).abs() < 1e-16);
    /// ```
    #[inline]
    pub fn to_axis_angle(self) -> (Vec3<T>, T) {
        // Rescaled when |q|^2 under- or overflows; None for zero, NaN or infinite input.
        let Some(q) = self.direction() else {
            return ([T::NAN; 3], T::NAN);
        };
        let q = if q.w.is_sign_negative() { -q } else { q };
        let v = q.vector();
        // The axis from v rescaled on its own: |v| may be subnormal beside a normal w, and then
        // 1 / |v| overflows. None here means v = 0 (q is finite and not zero, so w > 0).
        let Some(a) = Self::from_parts(T::ZERO, v).direction() else {
            return ([T::ONE, T::ZERO, T::ZERO], T::ZERO);
        };
        let a = a.vector();
        (
            vec3::scale(a, T::ONE / vec3::norm(a)),
            T::TWO * vec3::norm(v).atan2(q.w),
        )
    }
}
