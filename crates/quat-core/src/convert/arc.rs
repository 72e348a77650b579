//! The shortest-arc rotation taking one direction onto another.

use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The rotation by the smallest angle that turns the direction of `from` onto the direction of
    /// `to` (neither need be unit length), about the axis `from x to`.
    ///
    /// Half-way vector form: with `a = from/|from|`, `b = to/|to|` and `h = a + b`,
    /// `q = normalize(a.h, a x h)`; this is `(cos(t/2), sin(t/2) n)` scaled by `2 cos(t/2)`, with no
    /// `1 + a.b` cancellation. For exactly opposite directions (`h = 0`) the result is the half turn
    /// about an axis perpendicular to `from`: `a` crossed with the coordinate axis of its smallest
    /// component, which keeps that cross product at least `0.8 |a|` long.
    ///
    /// Rotation error within 2 eps, `|q|` within 1 ulp of 1, except close to opposite directions:
    /// there the axis is set by the tiny part of `to` perpendicular to `from`, and the problem is
    /// ill-conditioned, error about `eps / (pi - t)` for an angle `t`, for any formula that rounds
    /// the inputs. Zero or non-finite vectors give NaN; see [`Quat::try_from_rotation_arc`].
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_rotation_arc([2.0, 0.0, 0.0], [0.0, 3.0, 0.0]);
    /// let v = q.rotate([1.0f64, 0.0, 0.0]);
    /// assert!(v[0].abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15);
    /// let h = Quat::from_rotation_arc([0.0, 0.0, 1.0], [0.0, 0.0, -1.0f64]); // half turn
    /// assert!(h.w.abs() < 1e-16 && (h.rotate([0.0, 0.0, 1.0])[2] + 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn from_rotation_arc(from: Vec3<T>, to: Vec3<T>) -> Self {
        Self::try_from_rotation_arc(from, to).unwrap_or(Self::nan())
    }

    /// As [`Quat::from_rotation_arc`], but `None` when either vector is zero or not finite.
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert!(Quat::try_from_rotation_arc([0.0f32; 3], [1.0, 0.0, 0.0]).is_none());
    /// ```
    #[inline]
    pub fn try_from_rotation_arc(from: Vec3<T>, to: Vec3<T>) -> Option<Self> {
        let na = vec3::norm(from);
        let nb = vec3::norm(to);
        if !(na > T::ZERO && na.is_finite() && nb > T::ZERO && nb.is_finite()) {
            return None;
        }
        let a = vec3::scale(from, T::ONE / na);
        let b = vec3::scale(to, T::ONE / nb);
        let h = vec3::add(a, b);
        let q = Self::from_parts(vec3::dot(a, h), vec3::cross(a, h));
        let q = match q.try_normalize() {
            Some(q) => q,
            None => Self::from_parts(T::ZERO, perpendicular(a)),
        };
        Some(q)
    }
}

/// A unit vector perpendicular to the unit vector `a`: `a` crossed with the coordinate axis of its
/// smallest component (that cross product has length `sqrt(1 - a_min^2) >= sqrt(2/3)`).
#[inline]
fn perpendicular<T: Real>(a: Vec3<T>) -> Vec3<T> {
    let (x, y, z) = (a[0].abs(), a[1].abs(), a[2].abs());
    let e = if x <= y && x <= z {
        [T::ONE, T::ZERO, T::ZERO]
    } else if y <= z {
        [T::ZERO, T::ONE, T::ZERO]
    } else {
        [T::ZERO, T::ZERO, T::ONE]
    };
    let c = vec3::cross(a, e);
    vec3::scale(c, T::ONE / vec3::norm(c))
}
