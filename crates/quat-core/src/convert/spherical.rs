//! Spherical angles: the rotation angle plus the axis given by its azimuth and elevation,
//! `axis = (cos(el) cos(az), cos(el) sin(az), sin(el))`.

use crate::vec3;
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// `(angle, azimuth, elevation)` of the rotation: with the sign of `q` chosen so that `w >= 0`,
    /// `angle = 2 atan2(|v|, w)` in `[0, pi]`, `azimuth = atan2(y, x)` in `(-pi, pi]` and
    /// `elevation = atan2(z, hypot(x, y))` in `[-pi/2, pi/2]`, on the vector part `v = (x, y, z)`
    /// directly (atan2 does not need a unit axis, so nothing is lost to normalising it).
    ///
    /// Convention: the identity has axis x (azimuth 0, elevation 0). Relative error of the angle
    /// within 2 eps; azimuth and elevation within 2 eps absolute. The input need not be unit
    /// length; a zero or non-finite quaternion gives NaN for all three.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 1.0, 1.0], 0.5f64);
    /// let (angle, az, el) = q.to_spherical();
    /// assert!((angle - 0.5).abs() < 1e-16);
    /// assert!((az - core::f64::consts::FRAC_PI_2).abs() < 1e-16);
    /// assert!((el - core::f64::consts::FRAC_PI_4).abs() < 1e-16);
    /// ```
    #[inline]
    pub fn to_spherical(self) -> (T, T, T) {
        let q = if self.w.is_sign_negative() {
            -self
        } else {
            self
        };
        if !q.is_finite() || q == Self::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO) {
            return (T::NAN, T::NAN, T::NAN);
        }
        let v = q.vector();
        let n = vec3::norm(v);
        if n == T::ZERO {
            return (T::ZERO, T::ZERO, T::ZERO);
        }
        let az = v[1].atan2(v[0]);
        // atan2(-0, x < 0) is -pi: fold it onto pi to keep azimuth in (-pi, pi].
        let az = if az == -T::PI { T::PI } else { az };
        let el = v[2].atan2(v[0].hypot(v[1]));
        (T::TWO * n.atan2(q.w), az, el)
    }

    /// The rotation by `angle` about the axis of azimuth `azimuth` and elevation `elevation`:
    /// `q = (cos(angle/2), sin(angle/2) (cos(el) cos(az), cos(el) sin(az), sin(el)))`. Any real
    /// angles are accepted (the conventions of [`Quat::to_spherical`] are its output ranges).
    /// Rotation error within 2 eps, `|q|` within 2 eps of 1. NaN or infinite input gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_spherical(1.0f64, 0.0, core::f64::consts::FRAC_PI_2); // 1 rad about z
    /// assert!(q.angle_between(Quat::from_axis_angle([0.0, 0.0, 1.0], 1.0)) < 1e-15);
    /// ```
    #[inline]
    pub fn from_spherical(angle: T, azimuth: T, elevation: T) -> Self {
        let (s, c) = (angle * T::HALF).sin_cos();
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        let sc = s * ce;
        Self::new(c, sc * ca, sc * sa, s * se)
    }
}
