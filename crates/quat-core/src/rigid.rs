//! `Rigid<T>`: a rigid transform (rotation then translation), `x' = q x q* + d`.

use core::ops::{Mul, MulAssign};

use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

/// A rigid transform of 3D space (proper isometry): rotate by the unit quaternion `rotation`, then
/// translate by `translation`, `x' = q x q* + d` (the same as nalgebra's `Isometry3`).
///
/// `a * b` applies `b` first: `(qa, da) * (qb, db) = (qa qb, qa db qa* + da)`. The rotation must be
/// a unit quaternion (normalise a drifted one first).
///
/// ```
/// use quat_core::{Quat, Rigid};
/// let quarter = Quat::from_axis_angle([0.0, 0.0, 1.0], core::f64::consts::FRAC_PI_2);
/// let t = Rigid::new(quarter, [1.0, 0.0, 0.0]);
/// let p = t.transform_point([1.0, 0.0, 0.0]);
/// assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rigid<T> {
    /// The rotation, a unit quaternion, applied first.
    pub rotation: Quat<T>,
    /// The translation, applied after the rotation.
    pub translation: Vec3<T>,
}

impl<T: Real> Rigid<T> {
    /// The identity transform: no rotation, no translation.
    pub const IDENTITY: Self = Self {
        rotation: Quat::IDENTITY,
        translation: [T::ZERO; 3],
    };

    /// The identity transform (same as [`Rigid::IDENTITY`]).
    ///
    /// ```
    /// use quat_core::Rigid;
    /// assert_eq!(Rigid::<f32>::identity().transform_point([1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    /// ```
    #[inline]
    pub const fn identity() -> Self {
        Self::IDENTITY
    }

    /// The transform `x -> rotation x rotation* + translation` (`rotation` a unit quaternion).
    #[inline]
    pub const fn new(rotation: Quat<T>, translation: Vec3<T>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The inverse transform `(q*, -(q* d q))`: `t.inverse() * t` is the identity. Exact in the
    /// rotation; translation within 3 eps of `|d|` per component for unit `q`.
    ///
    /// ```
    /// use quat_core::{Quat, Rigid};
    /// let t = Rigid::new(Quat::from_axis_angle([1.0, 2.0, 3.0], 0.7f64), [4.0, 5.0, 6.0]);
    /// let p = t.inverse().transform_point(t.transform_point([1.0, -1.0, 2.0]));
    /// assert!((p[0] - 1.0).abs() < 1e-14 && (p[1] + 1.0).abs() < 1e-14 && (p[2] - 2.0).abs() < 1e-14);
    /// ```
    #[inline]
    pub fn inverse(self) -> Self {
        let qi = self.rotation.conjugate();
        Self::new(qi, vec3::scale(qi.rotate(self.translation), -T::ONE))
    }

    /// Applies the transform to a point: `q x q* + d`. Within 3 eps of `|x|` plus 1 ulp of the
    /// sum per component (see [`Quat::rotate`]).
    #[inline]
    pub fn transform_point(self, x: Vec3<T>) -> Vec3<T> {
        vec3::add(self.rotation.rotate(x), self.translation)
    }

    /// Applies the rotation only to a direction or displacement: `q v q*` (translation ignored).
    ///
    /// ```
    /// use quat_core::{Quat, Rigid};
    /// let t = Rigid::new(Quat::<f64>::identity(), [4.0, 5.0, 6.0]);
    /// assert_eq!(t.transform_vector([1.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
    /// ```
    #[inline]
    pub fn transform_vector(self, v: Vec3<T>) -> Vec3<T> {
        self.rotation.rotate(v)
    }
}

impl<T: Real> Rigid<T> {
    /// The homogeneous 4x4 matrix `[[R, d], [0, 1]]`, row-major, acting on column vectors
    /// `(x, 1)`: `R = rotation.to_matrix()` (2 eps per element for a unit rotation), `d` exact.
    ///
    /// ```
    /// use quat_core::{Quat, Rigid};
    /// let t = Rigid::new(Quat::<f64>::identity(), [1.0, 2.0, 3.0]);
    /// let h = t.to_homogeneous();
    /// assert_eq!(h[0], [1.0, 0.0, 0.0, 1.0]);
    /// assert_eq!(h[3], [0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[inline]
    pub fn to_homogeneous(self) -> [[T; 4]; 4] {
        let r = self.rotation.to_matrix();
        let d = self.translation;
        [
            [r[0][0], r[0][1], r[0][2], d[0]],
            [r[1][0], r[1][1], r[1][2], d[1]],
            [r[2][0], r[2][1], r[2][2], d[2]],
            [T::ZERO, T::ZERO, T::ZERO, T::ONE],
        ]
    }

    /// The rigid displacement of a homogeneous 4x4 matrix `[[R, d], [0, 1]]` (row-major): the
    /// rotation by [`Quat::from_matrix`] (2 eps for an orthonormal `R`), the translation exact. The
    /// bottom row is not read; see [`Rigid::try_from_homogeneous`] for a checked form.
    ///
    /// ```
    /// use quat_core::{Quat, Rigid};
    /// let t = Rigid::new(Quat::from_axis_angle([0.0, 0.0, 1.0], 0.5f64), [1.0, 2.0, 3.0]);
    /// let back = Rigid::from_homogeneous(&t.to_homogeneous());
    /// assert!(back.rotation.angle_between(t.rotation) < 1e-15 && back.translation == t.translation);
    /// ```
    #[inline]
    pub fn from_homogeneous(h: &[[T; 4]; 4]) -> Self {
        let r = [
            [h[0][0], h[0][1], h[0][2]],
            [h[1][0], h[1][1], h[1][2]],
            [h[2][0], h[2][1], h[2][2]],
        ];
        Self::new(Quat::from_matrix(&r), [h[0][3], h[1][3], h[2][3]])
    }

    /// As [`Rigid::from_homogeneous`], but `None` unless the bottom row is exactly `[0, 0, 0, 1]`,
    /// the translation is finite and `R` is a rotation within `tol` ([`crate::ortho::is_rotation`]).
    ///
    /// ```
    /// use quat_core::Rigid;
    /// let mut h = Rigid::<f64>::identity().to_homogeneous();
    /// h[3][0] = 0.5; // a projective row
    /// assert!(Rigid::try_from_homogeneous(&h, 1e-9).is_none());
    /// ```
    #[inline]
    pub fn try_from_homogeneous(h: &[[T; 4]; 4], tol: T) -> Option<Self> {
        let bottom = h[3] == [T::ZERO, T::ZERO, T::ZERO, T::ONE];
        let d = [h[0][3], h[1][3], h[2][3]];
        if !bottom || !d.iter().all(|v| v.is_finite()) {
            return None;
        }
        let r = [
            [h[0][0], h[0][1], h[0][2]],
            [h[1][0], h[1][1], h[1][2]],
            [h[2][0], h[2][1], h[2][2]],
        ];
        Quat::try_from_matrix(&r, tol).map(|q| Self::new(q, d))
    }
}

impl<T: Real> Default for Rigid<T> {
    /// The identity transform (as nalgebra's `Isometry3`), not the zero quaternion.
    #[inline]
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<T: Real> Mul for Rigid<T> {
    type Output = Self;
    /// Composition, `b` first: `(qa qb, qa db qa* + da)`. Rotation within 2 eps (the Hamilton
    /// product); translation within 3 eps of `|db|` plus 1 ulp of the sum per component.
    #[inline]
    fn mul(self, b: Self) -> Self {
        Self::new(
            self.rotation * b.rotation,
            self.transform_point(b.translation),
        )
    }
}

impl<T: Real> MulAssign for Rigid<T> {
    #[inline]
    fn mul_assign(&mut self, b: Self) {
        *self = *self * b;
    }
}
