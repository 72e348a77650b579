//! Modified Rodrigues parameters (MRP): `p = axis tan(angle / 4)`, the stereographic projection
//! of the unit quaternion from `-1` (Schaub & Junkins, "Analytical Mechanics of Space Systems").

use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The modified Rodrigues parameters `p = v / (|q| + w)` with the sign of `q` chosen so that
    /// `w >= 0`: the shortest set, `|p| = tan(angle/4) <= 1` (`|p| = 1` exactly at 180 degrees).
    ///
    /// Dividing by `|q| + |w|` (not `1 + w`) makes the result independent of the norm of `q`, and
    /// `|q| + |w| >= |q|` never cancels, so each component has relative error within 2 eps of `|p|`
    /// for every angle, near identity and near pi included. A zero or non-finite quaternion gives
    /// NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 0.0, 1.0], core::f64::consts::PI);
    /// assert!((q.to_mrp()[2] - 1.0).abs() < 1e-16);
    /// ```
    #[inline]
    pub fn to_mrp(self) -> Vec3<T> {
        let n = self.norm();
        if !(n > T::ZERO && n.is_finite()) {
            return [T::NAN; 3];
        }
        let d = n + self.w.abs();
        let v = if self.w < T::ZERO {
            vec3::scale(self.vector(), -T::ONE)
        } else {
            self.vector()
        };
        [v[0] / d, v[1] / d, v[2] / d]
    }

    /// The shadow MRP set `-p / |p|^2` of [`Quat::to_mrp`]: the other parameters of the same
    /// rotation, `|p_s| = cot(angle/4) >= 1` (the MRP of `-q`). Computed as `-(p/|p|)/|p|`, so it
    /// neither overflows nor underflows early; relative error within 3 eps. The identity has no
    /// finite shadow set: NaN, as for zero or non-finite input.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([1.0, 0.0, 0.0], 1.0f64);
    /// let s = q.to_mrp_shadow();
    /// assert!(Quat::from_mrp(s).angle_between(q) < 1e-15);
    /// ```
    #[inline]
    pub fn to_mrp_shadow(self) -> Vec3<T> {
        let p = self.to_mrp();
        let k = T::ONE / vec3::norm(p);
        vec3::scale(vec3::scale(p, k), -k)
    }

    /// The unit quaternion of modified Rodrigues parameters `p` (any length, shadow sets
    /// included): `q = ((1 - |p|^2), 2 p) / (1 + |p|^2)`. Rotation error within 2 eps and `|q|`
    /// within 2 eps of 1; near 180 degrees (`|p| -> 1`) the difference `1 - |p|^2` is exact, so only
    /// the rounding of `|p|^2` enters. `|p|^2` beyond the float range is handled by scaling (the
    /// limit is `q = (-1, 2 p / |p|^2)`). NaN in gives NaN out.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_mrp([0.0, (0.25f64).tan(), 0.0]); // 1 rad about y
    /// assert!(q.angle_between(Quat::from_axis_angle([0.0, 1.0, 0.0], 1.0)) < 1e-15);
    /// ```
    #[inline]
    pub fn from_mrp(p: Vec3<T>) -> Self {
        let s = vec3::dot(p, p);
        if s <= T::MAX {
            let k = T::ONE / (T::ONE + s);
            return Self::from_parts((T::ONE - s) * k, vec3::scale(p, T::TWO * k));
        }
        if !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()) {
            return Self::nan();
        }
        // |p| > 1e19 (f32) or 1e154 (f64): with r = 1/|p|, q = (r^2 - 1, 2 r p/|p|) / (1 + r^2).
        // (|p| itself may overflow: r = 0 then gives the limit (-1, 0).)
        let r = T::ONE / vec3::norm(p);
        let k = T::ONE / (T::ONE + r * r);
        Self::from_parts(
            (r * r - T::ONE) * k,
            vec3::scale(vec3::scale(p, r), T::TWO * k * r),
        )
    }
}
