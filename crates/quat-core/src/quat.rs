//! `Quat<T>`: the quaternion algebra.
//!
//! Conventions: `q = w + x i + y j + z k`, Hamilton product (`ij = k`), scalar stored first.
//! A unit quaternion rotates vectors actively: `v' = q v q*`. `q` and `-q` are the same rotation;
//! results keep the sign they compute unless a function says `canonical`.

use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::vec3::{self, Vec3};
use crate::Real;

/// A quaternion `w + x i + y j + z k`, stored scalar first (`repr(C)`, `[w, x, y, z]`).
///
/// ```
/// use quat_core::Quat;
/// let i = Quat::new(0.0, 1.0, 0.0, 0.0);
/// let j = Quat::new(0.0, 0.0, 1.0, 0.0);
/// assert_eq!(i * j, Quat::new(0.0, 0.0, 0.0, 1.0)); // ij = k (Hamilton)
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[repr(C)]
pub struct Quat<T> {
    /// Scalar part.
    pub w: T,
    /// `i` component.
    pub x: T,
    /// `j` component.
    pub y: T,
    /// `k` component.
    pub z: T,
}

impl<T: Real> Quat<T> {
    /// The identity rotation `1 + 0i + 0j + 0k`.
    pub const IDENTITY: Self = Self {
        w: T::ONE,
        x: T::ZERO,
        y: T::ZERO,
        z: T::ZERO,
    };

    /// `w + x i + y j + z k`.
    #[inline]
    pub const fn new(w: T, x: T, y: T, z: T) -> Self {
        Self { w, x, y, z }
    }

    /// The identity rotation (same as [`Quat::IDENTITY`]).
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::<f64>::identity().rotate([1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    /// ```
    #[inline]
    pub const fn identity() -> Self {
        Self::IDENTITY
    }

    /// From a scalar and a vector part.
    #[inline]
    pub const fn from_parts(w: T, v: Vec3<T>) -> Self {
        Self::new(w, v[0], v[1], v[2])
    }

    /// From `[w, x, y, z]` (scalar first).
    #[inline]
    pub const fn from_wxyz(a: [T; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// From `[x, y, z, w]` (scalar last: ROS, scipy, Eigen storage).
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::from_xyzw([1.0, 2.0, 3.0, 4.0]), Quat::new(4.0, 1.0, 2.0, 3.0));
    /// ```
    #[inline]
    pub const fn from_xyzw(a: [T; 4]) -> Self {
        Self::new(a[3], a[0], a[1], a[2])
    }

    /// `[w, x, y, z]`.
    #[inline]
    pub const fn to_wxyz(self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// `[x, y, z, w]`.
    #[inline]
    pub const fn to_xyzw(self) -> [T; 4] {
        [self.x, self.y, self.z, self.w]
    }

    /// The vector part `[x, y, z]`.
    #[inline]
    pub const fn vector(self) -> Vec3<T> {
        [self.x, self.y, self.z]
    }

    /// `s q`, componentwise.
    #[inline]
    pub fn scale(self, s: T) -> Self {
        Self::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }

    /// The conjugate `q* = w - x i - y j - z k`; for a unit quaternion, the inverse rotation. Exact.
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::new(1.0, 2.0, 3.0, 4.0).conjugate(), Quat::new(1.0, -2.0, -3.0, -4.0));
    /// ```
    #[inline]
    pub fn conjugate(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// Euclidean dot product `p.w q.w + p.x q.x + p.y q.y + p.z q.z` (the cosine of half the angle
    /// between two unit rotations, up to sign).
    #[inline]
    pub fn dot(self, other: Self) -> T {
        self.w * other.w + self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// `|q|^2 = w^2 + x^2 + y^2 + z^2`.
    #[inline]
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }

    /// `|q| = sqrt(w^2 + x^2 + y^2 + z^2)`, within 1 ulp; rescaled internally so that it neither
    /// overflows nor underflows for finite input. NaN if any component is NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::new(1.0, 1.0, 1.0, 1.0).norm(), 2.0);
    /// assert!((Quat::new(3e200f64, 0.0, 0.0, 4e200).norm() / 5e200 - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn norm(self) -> T {
        let s = self.norm_squared();
        if s >= T::MIN_POSITIVE && s <= T::MAX {
            s.sqrt()
        } else {
            vec3::scaled_norm(&self.to_wxyz())
        }
    }

    /// `q / |q|`: within 1 ulp of unit norm per component, for every finite non-zero `q`, subnormal
    /// or near `MAX` included. A zero or non-finite quaternion gives NaN in every component (never
    /// a panic); use [`Quat::try_normalize`] to get `None` instead.
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::new(0.0, 0.0, 0.0, 2.0).normalize(), Quat::new(0.0, 0.0, 0.0, 1.0));
    /// assert_eq!(Quat::new(0.0, 0.0, 0.0, 1e-310f64).normalize(), Quat::new(0.0, 0.0, 0.0, 1.0));
    /// assert!(Quat::<f32>::new(0.0, 0.0, 0.0, 0.0).normalize().w.is_nan());
    /// ```
    #[inline]
    pub fn normalize(self) -> Self {
        self.try_normalize().unwrap_or(Self::nan())
    }

    /// `Some(q / |q|)`, or `None` when `q` is zero or has an infinite or NaN component.
    #[inline]
    pub fn try_normalize(self) -> Option<Self> {
        let q = self.direction()?;
        // |q|^2 is a normal float now, so 1/|q| is finite.
        Some(q.scale(T::ONE / q.norm_squared().sqrt()))
    }

    /// `Some(c q)` for a positive `c` that makes `|q|^2` a normal float (`c = 1` when it already
    /// is), for the functions that depend only on the direction of `q`; `None` when `q` is zero or
    /// not finite.
    #[inline]
    pub(crate) fn direction(self) -> Option<Self> {
        let s = self.norm_squared();
        if s >= T::MIN_POSITIVE && s <= T::MAX {
            Some(self)
        } else {
            self.rescaled()
        }
    }

    /// The slow path of [`Quat::direction`]: `|q|^2` under- or overflowed (or `q` is zero, NaN or
    /// infinite). Dividing by the largest component puts `|q|` in `[1, 2]`, each component
    /// correctly rounded.
    #[inline(never)]
    fn rescaled(self) -> Option<Self> {
        self.largest_component().map(|m| self / m)
    }

    /// The largest absolute value of the components, the divisor that rescales `q` to a norm in
    /// `[1, 2]`; `None` when `q` is zero, NaN or infinite.
    #[inline]
    pub(crate) fn largest_component(self) -> Option<T> {
        if !self.is_finite() {
            return None;
        }
        let m = (self.w.abs().max(self.x.abs())).max(self.y.abs().max(self.z.abs()));
        (m != T::ZERO).then_some(m)
    }

    /// The multiplicative inverse `q* / |q|^2` (for a unit quaternion, equal to the conjugate).
    /// A zero quaternion gives NaN; see [`Quat::try_inverse`].
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::new(1.0, 1.0, 1.0, 1.0);
    /// assert_eq!(q * q.inverse(), Quat::identity());
    /// ```
    #[inline]
    pub fn inverse(self) -> Self {
        self.try_inverse().unwrap_or(Self::nan())
    }

    /// `Some(q* / |q|^2)`, or `None` when `|q|` is zero, infinite or NaN.
    #[inline]
    pub fn try_inverse(self) -> Option<Self> {
        let n = self.norm();
        if n > T::ZERO && n.is_finite() {
            // Divide by |q| twice: |q|^2 alone would overflow or underflow sooner.
            let r = T::ONE / n;
            Some(self.conjugate().scale(r).scale(r))
        } else {
            None
        }
    }

    /// A quaternion with every component NaN: the result of an operation on invalid input.
    #[inline]
    pub const fn nan() -> Self {
        Self::new(T::NAN, T::NAN, T::NAN, T::NAN)
    }

    /// True when all four components are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// True when any component is NaN.
    #[inline]
    pub fn is_nan(self) -> bool {
        self.w.is_nan() || self.x.is_nan() || self.y.is_nan() || self.z.is_nan()
    }

    /// True when `| |q| - 1 | <= tol`.
    #[inline]
    pub fn is_unit(self, tol: T) -> bool {
        (self.norm() - T::ONE).abs() <= tol
    }

    /// The exponential `e^q = e^w (cos|v| + v sin|v| / |v|)`. For a pure quaternion
    /// `(0, r/2)` this is the unit quaternion of rotation vector `r`. Relative error within 2 eps
    /// of each component for |v| up to a few pi. `sin(t)/t` is evaluated directly: it has no
    /// cancellation, only `t = 0` needs its own branch (value 1).
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::new(0.0, core::f64::consts::FRAC_PI_4, 0.0, 0.0).exp(); // 90 deg about x
    /// assert!((q.w - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-16);
    /// ```
    #[inline]
    pub fn exp(self) -> Self {
        let v = self.vector();
        let t = vec3::norm(v);
        let (s, c) = t.sin_cos();
        let sinc = if t == T::ZERO { T::ONE } else { s / t };
        let e = self.w.exp();
        Self::from_parts(e * c, vec3::scale(v, e * sinc))
    }

    /// The natural logarithm `ln q = ln|q| + (v/|v|) atan2(|v|, w)`: the principal value, with the
    /// vector part of length in `[0, pi]`. For a unit quaternion with `w >= 0` the vector part is
    /// half the rotation vector. The angle uses `atan2(|v|, w)`, never `acos`, so its relative error
    /// stays within 2 eps down to the smallest angles (the vector part's length within 2.5 eps,
    /// after the scaling of its components). A negative real `q` has no unique axis: its
    /// log takes the `i` axis (`ln|w| + pi i`). Zero gives `-inf` in the scalar part.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let l = Quat::new(0.0f64, 1.0, 0.0, 0.0).ln(); // 180 deg about x
    /// assert!((l.x - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn ln(self) -> Self {
        let n = self.norm();
        // The vector part depends on the direction of q only: rescale subnormal or huge input.
        let q = self.direction().unwrap_or(self);
        let v = q.vector();
        let vn = vec3::norm(v);
        let phi = vn.atan2(q.w);
        if vn == T::ZERO {
            // Real quaternion: atan2(0, w) is 0 or pi; the limit of phi/|v| is 1/w for w > 0.
            return if self.w.is_sign_negative() {
                Self::new(n.ln(), T::PI, T::ZERO, T::ZERO)
            } else {
                Self::new(n.ln(), T::ZERO, T::ZERO, T::ZERO)
            };
        }
        // The axis from v rescaled on its own: |v| may be subnormal beside a normal w, and then
        // phi / |v| overflows and v / |v| loses digits.
        let a = Self::from_parts(T::ZERO, v)
            .direction()
            .map_or(v, |u| u.vector());
        Self::from_parts(n.ln(), vec3::scale(a, phi / vec3::norm(a)))
    }

    /// The power `q^s = e^(s ln q)`. For a unit quaternion it rotates by `s` times its angle about
    /// the same axis; the sign of `q` chooses the path (canonicalise first for the short way).
    /// Relative error within a few eps for moderate `s`.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 0.0, 1.0], 1.0f64);
    /// assert!(q.powf(0.5).angle_between(Quat::from_axis_angle([0.0, 0.0, 1.0], 0.5)) < 1e-15);
    /// ```
    #[inline]
    pub fn powf(self, s: T) -> Self {
        let l = self.ln();
        if !(l.w.is_finite()) && self.norm() == T::ZERO {
            // 0^s: 0 for s > 0, as for reals.
            return if s > T::ZERO {
                Self::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO)
            } else {
                Self::nan()
            };
        }
        l.scale(s).exp()
    }

    /// Rotates the vector `v` by the unit quaternion `q`: `v' = q v q*`, by the 15-multiply form
    /// `t = 2 (u x v); v' = v + w t + u x t` with `u` the vector part. Error within 3 eps of `|v|`
    /// per component for unit `q`; a drifted norm `1 + d` adds about `4 d |v|` (normalise first).
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 0.0, 1.0], core::f64::consts::FRAC_PI_2);
    /// let v = q.rotate([1.0, 0.0, 0.0]);
    /// assert!(v[0].abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn rotate(self, v: Vec3<T>) -> Vec3<T> {
        let u = self.vector();
        let t = vec3::scale(vec3::cross(u, v), T::TWO);
        vec3::add(vec3::add(v, vec3::scale(t, self.w)), vec3::cross(u, t))
    }

    /// Rotates `v` by the inverse rotation: `q* v q`.
    #[inline]
    pub fn rotate_inverse(self, v: Vec3<T>) -> Vec3<T> {
        self.conjugate().rotate(v)
    }

    /// The rotation angle, in `[0, pi]`: `2 atan2(|v|, |w|)`. Relative error within 2 eps for every
    /// angle (no `acos`). Nothing is normalised (the ratio does not depend on the norm), and the
    /// `atan2` is the batch kernels' polynomial: `batch::angle` gives these bits. NaN for zero or
    /// non-finite input.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([1.0, 0.0, 0.0], 1e-9f64);
    /// assert!((q.angle() - 1e-9).abs() < 1e-24);
    /// assert!(Quat::new(0.0f32, 0.0, 0.0, 0.0).angle().is_nan());
    /// ```
    #[inline]
    pub fn angle(self) -> T {
        let Some([w, x, y, z]) = self.exact_scale() else {
            return T::NAN;
        };
        wedge_angle(vec3::norm_of_squares(x * x + y * y + z * z, &[x, y, z]), w)
    }

    /// The angle of the rotation that takes `self` to `other`, in `[0, pi]`, treating `q` and `-q`
    /// as one rotation: `2 atan2(|a ^ b|, |a . b|)`, where `|a ^ b|^2 = sum_{i<j} (a_i b_j - a_j b_i)^2`
    /// (the wedge product; Lagrange's identity makes this `2 acos(|a . b| / (|a| |b|))`). The ratio
    /// does not depend on the norms, so nothing is normalised (inputs far from unit size are scaled
    /// by a power of two, exactly), and each 2x2 term is a difference of exact products (about
    /// 1.5 ulp however much it cancels); the `atan2` is the batch kernels' branch-free polynomial,
    /// so that `batch::angle_between` gives these bits. Relative error within 2.5 eps at every
    /// angle, 0 and pi included (an `acos` of the dot product loses `sqrt(eps)` near 0). NaN for
    /// zero or non-finite input.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let a = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.25f64);
    /// let b = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.75f64);
    /// assert!((a.angle_between(-b) - 0.5).abs() < 1e-15);
    /// let c = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.25 + 1e-12);
    /// assert!((a.angle_between(c) / 1e-12 - 1.0).abs() < 1e-3); // relative, not absolute
    /// ```
    #[inline]
    pub fn angle_between(self, other: Self) -> T {
        let (Some(a), Some(b)) = (self.exact_scale(), other.exact_scale()) else {
            return T::NAN;
        };
        let (w, d) = wedge_dot(a, b);
        // Some squares underflow for angles under ~1e-150 in f64.
        wedge_angle(vec3::norm_of_squares(wedge_norm2(&w), &w), d)
    }

    /// The components as `[w, x, y, z]`, multiplied by a power of two (exactly) when `|q|^2` is
    /// outside `[eps, 1/eps]`, so that [`wedge_dot`]'s exact products stay exact; `None` when `q`
    /// is zero or not finite.
    #[inline]
    fn exact_scale(self) -> Option<[T; 4]> {
        let s = self.norm_squared();
        let q = self.to_wxyz();
        if s >= T::EPSILON && s <= T::ONE / T::EPSILON {
            return Some(q);
        }
        if !self.is_finite() {
            return None;
        }
        let m = q.iter().fold(T::ZERO, |m, x| m.max(x.abs()));
        if m == T::ZERO {
            None
        } else {
            Some(crate::exact::pow2_scale(q, m))
        }
    }

    /// True when `self` and `other` are the same rotation within `tol` radians (q and -q equal).
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([1.0, 0.0, 0.0], 2.0f32);
    /// assert!(q.approx_eq_rotation(-q, 1e-6));
    /// ```
    #[inline]
    pub fn approx_eq_rotation(self, other: Self, tol: T) -> bool {
        self.angle_between(other) <= tol
    }

    /// The canonical sign: `w > 0`, or if `w = 0` the first non-zero of `x, y, z` positive (scipy's
    /// rule). Exact (a sign flip at most). A NaN component stays NaN (the sign may still flip on
    /// the other components' account).
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert_eq!(Quat::new(-0.5, 0.5, 0.5, 0.5).canonical(), Quat::new(0.5, -0.5, -0.5, -0.5));
    /// assert_eq!(Quat::new(0.0, 0.0, -1.0, 0.0).canonical(), Quat::new(0.0, 0.0, 1.0, 0.0));
    /// ```
    #[inline]
    pub fn canonical(self) -> Self {
        let lead = if self.w != T::ZERO {
            self.w
        } else if self.x != T::ZERO {
            self.x
        } else if self.y != T::ZERO {
            self.y
        } else {
            self.z
        };
        if lead < T::ZERO {
            -self
        } else {
            self
        }
    }
}

impl<T: Real> Add for Quat<T> {
    type Output = Self;
    /// Componentwise sum.
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.w + o.w, self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for Quat<T> {
    type Output = Self;
    /// Componentwise difference.
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.w - o.w, self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for Quat<T> {
    type Output = Self;
    /// `-q`: the same rotation.
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.w, -self.x, -self.y, -self.z)
    }
}

impl<T: Real> Mul for Quat<T> {
    type Output = Self;
    /// The Hamilton product `p q` (plain 16-multiply form; `ij = k`). As rotations, `p * q` applies
    /// `q` first, then `p`. Error within 2 eps of the exact product of unit inputs.
    #[inline]
    fn mul(self, q: Self) -> Self {
        let p = self;
        Self::new(
            p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
            p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
            p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x,
            p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w,
        )
    }
}

impl<T: Real> Mul<T> for Quat<T> {
    type Output = Self;
    /// Scaling by a real.
    #[inline]
    fn mul(self, s: T) -> Self {
        self.scale(s)
    }
}

impl<T: Real> Div for Quat<T> {
    type Output = Self;
    /// Right division `p q^-1` (for rotations: `p` after undoing `q`). NaN when `q` is zero.
    #[inline]
    // Division is multiplication by the inverse: the `*` is intended.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, q: Self) -> Self {
        self * q.inverse()
    }
}

impl<T: Real> Div<T> for Quat<T> {
    type Output = Self;
    /// Division by a real.
    #[inline]
    fn div(self, s: T) -> Self {
        Self::new(self.w / s, self.x / s, self.y / s, self.z / s)
    }
}

impl<T: Real> AddAssign for Quat<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Real> SubAssign for Quat<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<T: Real> MulAssign for Quat<T> {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<T: Real> From<[T; 4]> for Quat<T> {
    /// From `[w, x, y, z]`.
    #[inline]
    fn from(a: [T; 4]) -> Self {
        Self::from_wxyz(a)
    }
}

impl<T: Real> From<Quat<T>> for [T; 4] {
    /// To `[w, x, y, z]`.
    #[inline]
    fn from(q: Quat<T>) -> Self {
        q.to_wxyz()
    }
}

/// `sum w_i^2` of the wedge terms.
#[inline(always)]
pub(crate) fn wedge_norm2<T: Real>(w: &[T; 6]) -> T {
    w.iter().fold(T::ZERO, |s, &x| s + x * x)
}

/// `2 atan2(|a ^ b|, |a . b|)` with the polynomial `atan2` of the batch kernels (within 1.5 ulp,
/// branch-free), so that the scalar and batch paths give the same bits.
#[inline(always)]
pub(crate) fn wedge_angle<T: Real>(wedge: T, dot: T) -> T {
    T::TWO * wedge.v_atan2::<{ crate::exact::HW_FMA }, true>(dot.abs())
}

/// The six terms `a_i b_j - a_j b_i` (`i < j`) of the wedge product of two 4-vectors, each a
/// difference of exact products (within about 1.5 ulp however much it cancels), and the dot
/// product `a . b`. Exact products need `|a|^2`, `|b|^2` within `[eps, 1/eps]`.
#[inline(always)]
pub(crate) fn wedge_dot<T: Real>(a: [T; 4], b: [T; 4]) -> ([T; 6], T) {
    let d = |i: usize, j: usize| crate::exact::diff_of_products(a[i], b[j], a[j], b[i]);
    let w = [d(0, 1), d(0, 2), d(0, 3), d(1, 2), d(1, 3), d(2, 3)];
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    (w, dot)
}
