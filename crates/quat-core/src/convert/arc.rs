//! The shortest-arc rotation taking one direction onto another.

use crate::exact::{diff_of_products, pow2_scale};
use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The rotation by the smallest angle that turns the direction of `from` onto the direction of
    /// `to` (neither need be unit length), about the axis `from x to`.
    ///
    /// `q = normalize(|a||b| + a.b, a x b)`, which is `(cos(t/2), sin(t/2) n)` scaled by
    /// `2 |a||b| cos(t/2)`, evaluated without the two cancellations that make the textbook form
    /// inaccurate near 180 degrees:
    /// - the cross product is computed with exact products (Dekker's two-product), so the tiny
    ///   axis of nearly opposite vectors keeps full relative precision (the inputs are first scaled
    ///   by a power of two, exactly);
    /// - for `a.b < 0` the scalar part is `|a x b|^2 / (|a||b| - a.b)`, the same value without
    ///   cancellation.
    ///
    /// For exactly opposite directions the result is the half turn about an axis perpendicular to
    /// `from`: `from` crossed with the coordinate axis of its smallest component (that cross product
    /// is at least `0.8 |from|` long). Rotation error within 2 eps of the exact shortest arc of the
    /// given (rounded) vectors for every angle, 180 degrees included; `|q|` within 2 eps of 1. Zero
    /// or non-finite vectors give NaN; see [`Quat::try_from_rotation_arc`].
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
        let a = pow2_scale(from, na);
        let b = pow2_scale(to, nb);
        let n = exact_cross(a, b);
        let d = vec3::dot(a, b);
        let ab = vec3::norm(a) * vec3::norm(b);
        let w = if d >= T::ZERO {
            ab + d
        } else {
            vec3::dot(n, n) / (ab - d)
        };
        Some(match Self::from_parts(w, n).try_normalize() {
            Some(q) => q,
            None => Self::from_parts(T::ZERO, perpendicular(a)),
        })
    }
}

/// `a x b` with each component within about 1 ulp of its exact value, however much it cancels.
#[inline]
fn exact_cross<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T> {
    let det = diff_of_products;
    [
        det(a[1], b[2], a[2], b[1]),
        det(a[2], b[0], a[0], b[2]),
        det(a[0], b[1], a[1], b[0]),
    ]
}
/// A unit vector perpendicular to `a`: `a` crossed with the coordinate axis of its
/// smallest component (that cross product is at least `sqrt(2/3) |a|` long).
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
