//! Euler angles: the 12 axis sequences, each extrinsic or intrinsic (24 conventions), both ways.
//!
//! Conventions (scipy's): `"xyz"` lowercase is extrinsic (rotations about the fixed axes, applied
//! in the order written), `"XYZ"` uppercase is intrinsic (about the moving axes). Angles are in
//! radians, in the order of the sequence. Extrinsic `"xyz"` with `[a, b, c]` is
//! `R_z(c) R_y(b) R_x(a)`; intrinsic `"XYZ"` with `[a, b, c]` is `R_X(a) R_Y(b) R_Z(c)`.

use super::euler_seq::same;
pub use super::euler_seq::{Axis, EulerSeq, EulerSeqError, Frame};
use crate::{Quat, Real};

/// The vector-part component of `q` along `axis`.
#[inline]
fn comp<T: Real>(q: Quat<T>, axis: Axis) -> T {
    match axis {
        Axis::X => q.x,
        Axis::Y => q.y,
        Axis::Z => q.z,
    }
}

/// The axis that is neither `i` nor `j` (`i != j`).
#[inline]
pub(crate) fn third_axis(i: Axis, j: Axis) -> Axis {
    match (i, j) {
        (Axis::X, Axis::Y) | (Axis::Y, Axis::X) => Axis::Z,
        (Axis::X, Axis::Z) | (Axis::Z, Axis::X) => Axis::Y,
        _ => Axis::X,
    }
}

/// True when `(i, j, k)` is a cyclic permutation of `(x, y, z)` (parity `e = +1`).
#[inline]
pub(crate) const fn cyclic(i: Axis, j: Axis) -> bool {
    matches!(
        (i, j),
        (Axis::X, Axis::Y) | (Axis::Y, Axis::Z) | (Axis::Z, Axis::X)
    )
}

/// How Bernardes & Viollet's method reads a quaternion for one convention: the extrinsic axes
/// `(i, j, k)` (intrinsic sequences are the reversed extrinsic ones), with `k` the third axis
/// for proper sequences, and the parity of `(i, j, k)`. Shared by the scalar and batch paths.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EulerPlan {
    pub(crate) i: Axis,
    pub(crate) j: Axis,
    pub(crate) k: Axis,
    pub(crate) intrinsic: bool,
    pub(crate) proper: bool,
    pub(crate) positive: bool,
}

impl EulerPlan {
    pub(crate) fn new(seq: EulerSeq) -> Self {
        let (i, j, k, intrinsic) = match seq.frame() {
            Frame::Extrinsic => (seq.axes()[0], seq.axes()[1], seq.axes()[2], false),
            Frame::Intrinsic => (seq.axes()[2], seq.axes()[1], seq.axes()[0], true),
        };
        let proper = same(i, k);
        let k = if proper { third_axis(i, j) } else { k };
        Self {
            i,
            j,
            k,
            intrinsic,
            proper,
            positive: cyclic(i, j),
        }
    }
}

/// `p (c + s e_axis)`: right multiplication by the rotation about a coordinate axis with half
/// angle cosine `c` and sine `s` (8 multiplies; where `p` has zeros, the zero terms are exact).
#[inline]
fn mul_axis<T: Real>(p: Quat<T>, axis: Axis, c: T, s: T) -> Quat<T> {
    match axis {
        Axis::X => Quat::new(
            c * p.w - s * p.x,
            c * p.x + s * p.w,
            c * p.y + s * p.z,
            c * p.z - s * p.y,
        ),
        Axis::Y => Quat::new(
            c * p.w - s * p.y,
            c * p.x - s * p.z,
            c * p.y + s * p.w,
            c * p.z + s * p.x,
        ),
        Axis::Z => Quat::new(
            c * p.w - s * p.z,
            c * p.x + s * p.y,
            c * p.y - s * p.x,
            c * p.z + s * p.w,
        ),
    }
}

/// `(x + pi) mod 2 pi - pi` for `x` in `[-pi, pi]`: only `-pi` moves, to `pi`. Branch-free
/// once inlined (a select), so the batch kernels share it.
#[inline(always)]
pub(crate) fn wrap<T: Real>(x: T) -> T {
    if x <= -T::PI {
        x + T::TAU
    } else {
        x
    }
}

/// The product of the three axis quaternions of `seq` (see [`Quat::from_euler`]).
#[inline]
fn euler_product<T: Real>(seq: EulerSeq, angles: [T; 3]) -> Quat<T> {
    // Extrinsic (i, j, k) with [a, b, c] is intrinsic (k, j, i) with [c, b, a].
    let (axes, angles) = match seq.frame() {
        Frame::Intrinsic => (seq.axes(), angles),
        Frame::Extrinsic => {
            let [i, j, k] = seq.axes();
            let [a, b, c] = angles;
            ([k, j, i], [c, b, a])
        }
    };
    let (s1, c1) = (angles[0] * T::HALF).sin_cos();
    let (s2, c2) = (angles[1] * T::HALF).sin_cos();
    let (s3, c3) = (angles[2] * T::HALF).sin_cos();
    let q = mul_axis(Quat::IDENTITY, axes[0], c1, s1);
    let q = mul_axis(q, axes[1], c2, s2);
    mul_axis(q, axes[2], c3, s3)
}

impl<T: Real> Quat<T> {
    /// The rotation given by Euler angles `[a, b, c]` (radians, in the order of `seq`): extrinsic
    /// `(i, j, k)` is `q_k(c) q_j(b) q_i(a)`, intrinsic `(I, J, K)` is `q_I(a) q_J(b) q_K(c)`, with
    /// `q_x(t) = (cos(t/2), sin(t/2), 0, 0)` and so on, as scipy's `from_euler`. Closed form from
    /// the half angles: the first axis quaternion times the other two, written out (8 multiplies
    /// each, exact zeros kept), in f64 also for f32 input. Error (rotation angle), for any
    /// angles: f32 within 1 eps; f64 within 2 eps in the test bands, with a rare tail to 2.5 eps
    /// (three sin/cos roundings and two product stages, without a wider type to absorb them).
    /// NaN or infinite angles give NaN.
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// // transforms3d: euler2quat(1, 2, 3, 'ryxz') = [0.435953, 0.310622, -0.718287, 0.444435]
    /// let q = Quat::from_euler(EulerSeq::INTRINSIC_YXZ, [1.0f64, 2.0, 3.0]);
    /// assert!((q.w - 0.435953).abs() < 1e-6 && (q.x - 0.310622).abs() < 1e-6);
    /// assert!((q.y + 0.718287).abs() < 1e-6 && (q.z - 0.444435).abs() < 1e-6);
    /// ```
    #[inline]
    pub fn from_euler(seq: EulerSeq, angles: [T; 3]) -> Self {
        // In f32 the three sin/cos roundings and two product stages add up to just over 2 eps;
        // in f64 (exact products of f32 inputs, sin/cos to 1/2 ulp of f64) one final rounding
        // remains. For f64 the conversions are the identity.
        let q = euler_product(
            seq,
            [angles[0].to_f64(), angles[1].to_f64(), angles[2].to_f64()],
        );
        Self::new(
            T::from_f64(q.w),
            T::from_f64(q.x),
            T::from_f64(q.y),
            T::from_f64(q.z),
        )
    }

    /// Euler angles `[a, b, c]` of the rotation in convention `seq` (the inverse of
    /// [`Quat::from_euler`]), and a gimbal-lock flag. Bernardes & Viollet 2022 (PLOS ONE 17(11),
    /// e0276302), as in scipy's `as_euler`: the quaternion is permuted (and for Tait-Bryan
    /// sequences turned by 45 degrees) into `(a, b, c, d)`, the middle angle is
    /// `2 atan2(hypot(c, d), hypot(a, b))` (minus `pi/2` for Tait-Bryan, evaluated as
    /// `2 atan2(hypot(c, d) - hypot(a, b), hypot(c, d) + hypot(a, b))`), and the outer angles are
    /// `atan2(b, a) -+ atan2(d, c)`, each evaluated as one `atan2` of the complex product
    /// `(a + ib)(c -+ id)`, so no wrapping of a sum is needed. Intrinsic sequences are the reversed
    /// extrinsic ones.
    ///
    /// Ranges: first and third angles in `(-pi, pi]`; the middle angle in `[0, pi]` for proper
    /// Euler sequences and `[-pi/2, pi/2]` for Tait-Bryan. The result matches scipy's `as_euler`
    /// away from gimbal lock.
    ///
    /// Gimbal lock (middle angle within 1 eps of 0 or pi for proper sequences, of `+-pi/2` for
    /// Tait-Bryan): only the sum or difference of the outer angles is defined there, so, as
    /// scipy does, the third angle is set to 0, the first takes the whole rotation, and the flag
    /// is `true`. The threshold is 1 eps (scipy's is 1e-7 rad): setting the third angle to 0 moves
    /// the rotation by at most twice the distance to the lock, so the result still rebuilds the
    /// input rotation within the bound below. At a distance of a few eps from the lock the input's
    /// own rounding decides the outer angles, which are then not meaningful on their own, but the
    /// rotation is.
    ///
    /// Accuracy: the middle angle within 2 eps (absolute); `from_euler(seq, angles)` within 5 eps
    /// (rotation angle) of the input everywhere, exact gimbal lock included. The input need not be
    /// unit length (the formulas are scale-invariant). NaN, infinite or zero input gives NaN
    /// angles and `false`; see [`Quat::try_to_euler`].
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// use core::f64::consts::FRAC_PI_2;
    /// // scipy: R.from_rotvec([0, 0, pi/2]).as_euler('zxy') == [pi/2, 0, 0]
    /// let q = Quat::from_rotvec([0.0, 0.0, FRAC_PI_2]);
    /// let (a, locked) = q.to_euler(EulerSeq::EXTRINSIC_ZXY);
    /// assert!((a[0] - FRAC_PI_2).abs() < 1e-15 && a[1].abs() < 1e-15 && a[2].abs() < 1e-15);
    /// assert!(!locked);
    /// // Pitch exactly 90 degrees: locked, the third angle is 0, the rotation is kept.
    /// let q = Quat::from_euler(EulerSeq::INTRINSIC_ZYX, [0.3, FRAC_PI_2, 0.2]);
    /// let (a, locked) = q.to_euler(EulerSeq::INTRINSIC_ZYX);
    /// assert!(locked && a[2] == 0.0 && (a[0] - 0.1).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn to_euler(self, seq: EulerSeq) -> ([T; 3], bool) {
        self.try_to_euler(seq).unwrap_or(([T::NAN; 3], false))
    }

    /// As [`Quat::to_euler`], but `None` when the quaternion is zero or not finite.
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// assert!(Quat::<f32>::new(0.0, 0.0, 0.0, 0.0).try_to_euler(EulerSeq::EXTRINSIC_XYZ).is_none());
    /// ```
    #[inline]
    pub fn try_to_euler(self, seq: EulerSeq) -> Option<([T; 3], bool)> {
        let m = self.largest_component()?;
        // The outer angles use products of components: rescale (rarely) so that they neither
        // overflow nor lose precision to underflow. Division by m keeps every ratio.
        let mm = m * m;
        let q = if mm > T::MAX / T::from_f64(16.0) || mm < T::MIN_POSITIVE / T::EPSILON {
            self / m
        } else {
            self
        };
        let EulerPlan {
            i,
            j,
            k,
            intrinsic,
            proper,
            positive,
        } = EulerPlan::new(seq);
        let e = if positive { T::ONE } else { -T::ONE };
        let (qi, qj, qk) = (comp(q, i), comp(q, j), e * comp(q, k));
        let (a, b, c, d) = if proper {
            (q.w, qi, qj, qk)
        } else {
            (q.w - qj, qi + qk, qj + q.w, qk - qi)
        };
        let n_ab = a.hypot(b);
        let n_cd = c.hypot(d);
        // Tait-Bryan: 2 atan2(n_cd, n_ab) - pi/2 = 2 atan2(n_cd - n_ab, n_cd + n_ab) (the tangent
        // of x - pi/4), which avoids the rounded pi/2 and rounds a small angle near 0.
        let middle = if proper {
            T::TWO * n_cd.atan2(n_ab)
        } else {
            T::TWO * (n_cd - n_ab).atan2(n_cd + n_ab)
        };
        // Within 1 eps of 0 (or pi) the middle angle cannot resolve the outer ones.
        let tol = T::EPSILON * T::HALF;
        let lock_zero = n_cd <= tol * n_ab;
        let lock_pi = n_ab <= tol * n_cd;
        let locked = lock_zero || lock_pi;
        // (first, third) of the extrinsic sequence; Tait-Bryan sequences flip the third by e.
        let (first, third) = if locked {
            // Only one combination of the outer angles is defined: with the third angle 0 it
            // is the first. Near 0 it is 2 theta+ = arg((a + ib)^2); near pi, third - first =
            // 2 theta- = arg((c + id)^2).
            let whole = if lock_zero {
                (T::TWO * a * b).atan2((a - b) * (a + b))
            } else if intrinsic {
                (T::TWO * c * d).atan2((c - d) * (c + d))
            } else {
                -(T::TWO * c * d).atan2((c - d) * (c + d))
            };
            if !intrinsic {
                (whole, T::ZERO)
            } else if proper {
                (T::ZERO, whole)
            } else {
                (T::ZERO, e * whole)
            }
        } else {
            let first = (b * c - a * d).atan2(a * c + b * d);
            let third = (b * c + a * d).atan2(a * c - b * d);
            (first, if proper { third } else { e * third })
        };
        let (first, third) = (wrap(first), wrap(third));
        let angles = if intrinsic {
            [third, middle, first]
        } else {
            [first, middle, third]
        };
        Some((angles, locked))
    }
}
