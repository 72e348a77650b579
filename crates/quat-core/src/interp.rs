//! Interpolation between rotations: `lerp`, `nlerp`, `slerp`, `slerp_long`, `squad`.
//!
//! These are methods on [`Quat`] (`a.slerp(b, t)`), as in glam and nalgebra. `t = 0` gives `a`,
//! `t = 1` gives `b` (or `-b`, the same rotation, after a shortest-path flip); `t` outside `[0, 1]`
//! extrapolates. Inputs are unit quaternions (normalise drifted ones first); zero or non-finite
//! inputs, or a non-finite `t`, give NaN, never a panic.
//!
//! `slerp` uses the half angle `alpha = 2 atan2(|b - a|, |b + a|)` (Kahan's angle between vectors)
//! in place of `acos(a.b)`, so it needs no cut-off or lerp fallback near `alpha = 0` and keeps its
//! accuracy at every angle (2 eps, 2.5 eps for rotations over 2 rad apart; ACCURACY.md).

use crate::vec3;
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// Raw componentwise linear interpolation `(1 - t) a + t b`: no normalisation and no
    /// hemisphere flip, so the result is in general not a unit quaternion. Exact at `t = 0` and
    /// `t = 1`; each component within 1.5 ulp of the exact value for `t` in `[0, 1]`.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let a = Quat::new(1.0, 0.0, 0.0, 0.0);
    /// let b = Quat::new(0.0, 1.0, 0.0, 0.0);
    /// assert_eq!(a.lerp(b, 0.5), Quat::new(0.5, 0.5, 0.0, 0.0));
    /// ```
    #[inline]
    pub fn lerp(self, other: Self, t: T) -> Self {
        self.scale(T::ONE - t) + other.scale(t)
    }

    /// Normalised linear interpolation: flips `b` to the shortest path when `a.b < 0`, then
    /// `normalize((1 - t) a + t b)`.
    ///
    /// **Approximate**: it follows the slerp path but not at constant speed. Exact (to rounding) at
    /// `t = 0, 1/2, 1`; in between, the rotation-angle error against slerp grows as the cube of the
    /// angle between the inputs: about 3e-9 rad for rotations 0.01 rad apart, 4e-6 rad at 0.1 rad
    /// and 0.14 rad at 180 degrees (measured maxima). The
    /// result is unit within 1 ulp per component; zero or non-finite input gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let a = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.0f64);
    /// let b = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.1);
    /// let m = a.nlerp(-b, 0.5); // the sign of b does not matter
    /// assert!(m.angle_between(Quat::from_axis_angle([0.0, 0.0, 1.0], 0.05)) < 1e-15);
    /// ```
    #[inline]
    pub fn nlerp(self, other: Self, t: T) -> Self {
        let b = if self.dot(other) < T::ZERO {
            -other
        } else {
            other
        };
        self.lerp(b, t).normalize()
    }

    /// Spherical linear interpolation along the shortest path: the rotation a fraction `t` of the
    /// way from `self` (`a`) to `other` (`b`) at constant angular speed.
    ///
    /// `b` is negated when `a.b < 0` (`q` and `-q` are one rotation). With
    /// `alpha = 2 atan2(|b - a|, |b + a|)` (half the rotation angle between them, in `[0, pi/2]`):
    /// `r = (sin((1 - t) alpha) a + sin(t alpha) b) / sin(alpha)`, and `r = a` when `alpha = 0`.
    /// `sin(alpha)` is small only for tiny `alpha`, where `sin` keeps full relative precision in
    /// numerator and denominator alike, so the weights need no series and no lerp fallback.
    ///
    /// For unit inputs and `t` in `[0, 1]`: rotation error within 2 eps for rotations up to 2 rad
    /// apart and 2.5 eps beyond (measured 1.5 and 2.3 eps; near 180 degrees the weights' rounding
    /// and the inputs' unequal norms no longer cancel along the arc), `|r|` within 2 eps of 1
    /// beyond the inputs' own `| |q| - 1 |`; exactly `a` at `t = 0` and exactly `b` (or `-b`
    /// after the flip) at `t = 1`; `slerp(q, q, t) = slerp(q, -q, t) = q`. `t` outside `[0, 1]` extrapolates along
    /// the same great circle. Zero or non-finite input, or non-finite `t`, gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let a = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.2f64);
    /// let b = Quat::from_axis_angle([0.0, 1.0, 0.0], 1.0);
    /// let m = a.slerp(-b, 0.25);
    /// assert!(m.angle_between(Quat::from_axis_angle([0.0, 1.0, 0.0], 0.4)) < 1e-15);
    /// assert_eq!(a.slerp(b, 1.0), b);
    /// ```
    #[inline]
    pub fn slerp(self, other: Self, t: T) -> Self {
        if !(self.usable() && other.usable() && t.is_finite()) {
            return Self::nan();
        }
        let b = if self.dot(other) < T::ZERO {
            -other
        } else {
            other
        };
        self.slerp_arc(b, t)
    }

    /// Spherical linear interpolation without the shortest-path flip: when `a.b < 0` it goes the
    /// long way round (a rotation angle of more than pi between the ends), as glam's `slerp_long`.
    /// For `a.b >= 0` it is [`Quat::slerp`].
    ///
    /// Long branch (`a.b < 0`), with `alpha = 2 atan2(|b - a|, |b + a|)` in `(pi/2, pi]`: while
    /// `sin(alpha) >= 1/2` the slerp sin form; closer to `b = -a`,
    /// `r = cos(t alpha) a + sin(t alpha) p` with `p` the unit direction of `b` perpendicular to
    /// `a`, `p ~ (b + a) - (|b + a|^2 / 2) a` on the normalised inputs (no cancellation) plus one
    /// Gram-Schmidt step. For `b = -a` exactly the great circle is not defined: the fixed
    /// quaternion `p = (-x, w, -z, y)`, perpendicular to `a`, is used, so `slerp_long(q, -q, 0.5)`
    /// is finite and unit (glam returns NaN there).
    ///
    /// **Ill-conditioned near `b = -a`**: the plane of the path is set by the tiny sum `a + b`, so
    /// a rounding of the inputs by `eps` moves the result by about `eps / sin(alpha)` (0.17 rad in
    /// f32 when `a` and `-b` are 1e-6 rad apart): inherent to the problem, for any formula. The
    /// rotation error is within `3 eps / sin(alpha)` and `|r|` within 4 eps of 1 (measured 2.7 eps
    /// and 3.4 eps); exact at `t = 0` and `t = 1`. NaN for zero or non-finite input or `t`.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([1.0, 0.0, 0.0], 0.5f64);
    /// let m = q.slerp_long(-q, 0.5); // half way round a full turn: 180 degrees from q
    /// assert!((m.norm() - 1.0).abs() < 1e-15 && q.dot(m).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn slerp_long(self, other: Self, t: T) -> Self {
        if !(self.usable() && other.usable() && t.is_finite()) {
            return Self::nan();
        }
        if self.dot(other) >= T::ZERO {
            return self.slerp_arc(other, t);
        }
        if t == T::ZERO {
            return self;
        }
        if t == T::ONE {
            return other;
        }
        let alpha = T::TWO * (other - self).norm().atan2((other + self).norm());
        if alpha.sin() >= T::HALF {
            return self.sin_form(other, alpha, t);
        }
        // Near b = -a: r = cos(t alpha) a + sin(t alpha) p with p the unit direction of
        // b - cos(alpha) a = (b + a) - (|b + a|^2 / 2) a for unit a, b, which does not cancel.
        let a = self.normalize();
        let sum = other.normalize() + a;
        let ns = sum.norm();
        let p = if ns == T::ZERO {
            Self::new(-a.x, a.w, -a.z, a.y)
        } else {
            let u = (sum - a.scale(ns * ns * T::HALF)).normalize();
            // One Gram-Schmidt step: p must be perpendicular to a to eps for |r| = 1.
            (u - a.scale(a.dot(u))).normalize()
        };
        let (s, c) = (t * alpha).sin_cos();
        a.scale(c) + p.scale(s)
    }

    /// Spherical quadrangle interpolation (Shoemake 1987, "Animating rotation with quaternion
    /// curves", SIGGRAPH course notes): a C1 spline through keys `q0 = self` and `q1`, shaped by
    /// the control points `s0` and `s1` from [`Quat::squad_control`]:
    /// `squad = slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2 t (1 - t))`.
    ///
    /// Every slerp takes the shortest path, so the signs of the keys do not matter. Equal to `q0`
    /// exactly at `t = 0` and to `q1` (up to sign) exactly at `t = 1`. Three slerps of 2 eps each
    /// bound the error by 6 eps against the exact curve through the same control points (measured
    /// 1.6 eps), `|r|` within 3 eps of 1. NaN for zero or non-finite input.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let z = |a: f64| Quat::from_axis_angle([0.0, 0.0, 1.0], a);
    /// let (q0, q1, q2, q3) = (z(0.0), z(0.5), z(1.0), z(1.5));
    /// let s1 = Quat::squad_control(q0, q1, q2);
    /// let s2 = Quat::squad_control(q1, q2, q3);
    /// // Evenly spaced keys about one axis: squad is slerp.
    /// assert!(q1.squad(q2, s1, s2, 0.3).angle_between(z(0.65)) < 1e-15);
    /// ```
    #[inline]
    pub fn squad(self, q1: Self, s0: Self, s1: Self, t: T) -> Self {
        let k = T::TWO * t * (T::ONE - t);
        self.slerp(q1, t).slerp(s0.slerp(s1, t), k)
    }

    /// The squad control point of key `q` between its neighbours (Shoemake 1987):
    /// `s = q exp(-(ln(q^-1 q_next) + ln(q^-1 q_prev)) / 4)`, with `q^-1 = q*` (unit keys).
    ///
    /// Each relative rotation `q^-1 q_next`, `q^-1 q_prev` is taken with `w >= 0` (the shorter way,
    /// the same choice [`Quat::slerp`] makes), so the signs of the neighbours do not matter and `s`
    /// lies in `q`'s hemisphere. For the first and last keys pass the key itself as the missing
    /// neighbour. The logarithm uses `atan2` (accurate for every angle); the result is within
    /// 4 eps (measured 1.6 eps), `|s|` within 2 eps of 1. NaN for zero or non-finite input.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.3f64);
    /// assert_eq!(Quat::squad_control(q, q, q), q); // no neighbours: no bend
    /// ```
    #[inline]
    pub fn squad_control(q_prev: Self, q: Self, q_next: Self) -> Self {
        if !(q_prev.usable() && q.usable() && q_next.usable()) {
            return Self::nan();
        }
        let qi = q.conjugate();
        let half_log = |n: Self| {
            let d = qi * n;
            let d = if d.w < T::ZERO { -d } else { d };
            d.ln().vector()
        };
        let v = vec3::add(half_log(q_next), half_log(q_prev));
        let quarter = T::HALF * T::HALF;
        q * Self::from_parts(T::ZERO, vec3::scale(v, -quarter)).exp()
    }

    /// Slerp from `a` to `b` along their great circle, for `a.b >= 0`. Exact at `t = 0` and
    /// `t = 1`: the weights are then exactly 0 and 1.
    #[inline]
    fn slerp_arc(self, b: Self, t: T) -> Self {
        let alpha = T::TWO * (b - self).norm().atan2((b + self).norm());
        if alpha == T::ZERO {
            return self;
        }
        self.sin_form(b, alpha, t)
    }

    /// `(sin((1 - t) alpha) a + sin(t alpha) b) / sin(alpha)` for unit `a`, `b` at angle `alpha`.
    #[inline]
    fn sin_form(self, b: Self, alpha: T, t: T) -> Self {
        let s = alpha.sin();
        let wa = ((T::ONE - t) * alpha).sin() / s;
        let wb = (t * alpha).sin() / s;
        self.scale(wa) + b.scale(wb)
    }

    /// Finite and not zero: an input the interpolators can use.
    #[inline]
    fn usable(self) -> bool {
        self.is_finite() && self != Self::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO)
    }
}
