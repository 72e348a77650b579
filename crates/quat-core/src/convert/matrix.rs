//! Rotation matrices: quaternion to matrix, matrix to quaternion (exact rotations and the nearest
//! rotation of a noisy, scaled or drifted matrix), and the Rodrigues formula.
//!
//! Matrices are row-major (`m[i][j]`, row `i`, column `j`) and act on column vectors: `v' = R v`.

use crate::eigen::max_eigenvector;
use crate::ortho::{determinant, is_rotation};
use crate::vec3::{self, Mat3, Vec3};
use crate::{Quat, Real};

impl<T: Real> Quat<T> {
    /// The rotation matrix `R` with `R v = q v q*`, in the non-reduced form
    /// `R = [[w²+x²-y²-z², 2(xy-wz), 2(xz+wy)], [2(xy+wz), w²-x²+y²-z², 2(yz-wx)],
    /// [2(xz-wy), 2(yz+wx), w²-x²-y²+z²]]`. Its diagonal has no `1 - 2(..)` cancellation, so every
    /// element is within 2 eps of the exact value for unit `q`.
    ///
    /// For a non-unit `q` the result is `|q|² R(q/|q|)`: the rotation of `q/|q|` times the uniform
    /// scale `|q|²` (no division is done; normalise first if `q` has drifted, or recover the rotation
    /// with [`Quat::from_matrix_nearest`], which ignores the scale). NaN in gives NaN out.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 0.0, 1.0], core::f64::consts::FRAC_PI_2);
    /// let m = q.to_matrix(); // 90 deg about z: x -> y
    /// assert!((m[1][0] - 1.0).abs() < 1e-15 && m[0][0].abs() < 1e-15);
    /// assert_eq!(Quat::new(2.0, 0.0, 0.0, 0.0).to_matrix()[2][2], 4.0); // scaled by |q|²
    /// ```
    #[inline]
    pub fn to_matrix(self) -> Mat3<T> {
        let Self { w, x, y, z } = self;
        let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        let two = T::TWO;
        [
            [(ww + xx) - (yy + zz), two * (xy - wz), two * (xz + wy)],
            [two * (xy + wz), (ww - xx) + (yy - zz), two * (yz - wx)],
            [two * (xz - wy), two * (yz + wx), (ww - xx) - (yy - zz)],
        ]
    }

    /// The unit quaternion of a rotation matrix (orthonormal, det +1). Shepperd's choice (1978, JGC
    /// 1(3):223) of the largest of `tr, m00, m11, m22` picks the largest `|q_i|`; Markley's
    /// unnormalised column `4 q_i q` (2008, JGCD 31(2):440) is built from the diagonal and
    /// off-diagonal identities, e.g. for `w`: `(1 + tr, m21 - m12, m02 - m20, m10 - m01)`, then
    /// normalised. Within 2 eps (rotation angle) of the exact answer everywhere, 180 degrees
    /// included. For a matrix that is a rotation only up to drift or noise `E`, the result is
    /// `O(|E|)` from its nearest rotation: [`Quat::from_matrix_refined`] takes it to `O(|E|^2)`.
    ///
    /// Sign: as computed, i.e. the chosen largest component is positive; not canonicalised.
    /// The input is not checked: a finite non-rotation gives some unit quaternion (use
    /// [`Quat::try_from_matrix`] to validate, or [`Quat::from_matrix_nearest`] for noisy, scaled or
    /// drifted matrices). NaN or infinity in any entry gives NaN.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let m = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]; // 180 deg about x
    /// assert_eq!(Quat::from_matrix(&m), Quat::new(0.0, 1.0, 0.0, 0.0));
    /// ```
    #[inline]
    pub fn from_matrix(m: &Mat3<T>) -> Self {
        shepperd_column(m, &markley_columns(m)).normalize()
    }

    /// [`Quat::from_matrix`] followed by one power step: Markley's column is column `i` of `K + I`,
    /// with `K` the symmetric matrix of [`Quat::from_matrix_nearest`] (eigenvalues 3, -1, -1, -1
    /// for a rotation), i.e. one power step from `e_i`; one more, `q <- (K + I) q`, normalised,
    /// takes a matrix `R + E` that is a rotation up to a small `E` (drift, noise, a stored matrix
    /// with a few digits) from `O(|E|)` to `O(|E|^2)` of its nearest rotation, for a 4x4
    /// matrix-vector product more. Within 2.5 eps (rotation angle) of the exact answer for a
    /// rounded rotation (2.2 measured; the step mixes the rounding of all of `K`), and within 2.5
    /// eps of the nearest rotation while `|M^T M - I|_F` is below about `1e-9` in f64 (`1e-4` in
    /// f32), which covers every matrix that passes [`Quat::try_from_matrix`] with the usual
    /// tolerances. Same sign rule and NaN behaviour as [`Quat::from_matrix`].
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([1.0, 2.0, 3.0], 0.5f64);
    /// let mut m = q.to_matrix();
    /// m[0][1] += 4e-13; // passes as a rotation within 1e-12
    /// let nearest = Quat::from_matrix_nearest(&m);
    /// assert!(Quat::from_matrix_refined(&m).angle_between(nearest) < 1e-15);
    /// assert!(Quat::from_matrix(&m).angle_between(nearest) > 1e-14);
    /// ```
    #[inline]
    pub fn from_matrix_refined(m: &Mat3<T>) -> Self {
        let k = markley_columns(m);
        let q = power_step(&k, shepperd_column(m, &k));
        let s = q.norm_squared();
        if s >= T::MIN_POSITIVE && s <= T::MAX {
            q.normalize()
        } else {
            // Huge entries overflow the unnormalised step (tiny ones underflow it): scale first.
            power_step(&k, shepperd_column(m, &k).normalize()).normalize()
        }
    }

    /// As [`Quat::from_matrix`], but `None` unless `m` is a rotation within `tol`: every entry
    /// finite, `|M^T M - I|_F <= tol` and `det M > 0` (see [`crate::ortho::is_rotation`]). A
    /// rounded rotation has `|M^T M - I|_F` of a few eps; `tol = 1e-5` (f32) or `1e-12` (f64)
    /// accepts stored rotations and rejects reflections, scales and noise.
    ///
    /// ```
    /// use quat_core::Quat;
    /// let r = Quat::from_axis_angle([1.0, 2.0, 3.0], 0.5f64).to_matrix();
    /// assert!(Quat::try_from_matrix(&r, 1e-12).is_some());
    /// let flip = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    /// assert!(Quat::try_from_matrix(&flip, 1e-12).is_none());
    /// ```
    #[inline]
    pub fn try_from_matrix(m: &Mat3<T>, tol: T) -> Option<Self> {
        if is_rotation(m, tol) {
            Some(Self::from_matrix(m))
        } else {
            None
        }
    }

    /// The unit quaternion of the rotation nearest to `m` in the Frobenius norm, i.e. of the polar
    /// factor `U V^T` of its SVD: Bar-Itzhack's method (2000, JGCD 23(6):1085), the eigenvector of
    /// the largest eigenvalue of the symmetric 4x4 matrix
    /// `K = [[tr, m21-m12, m02-m20, m10-m01], [., m00-m11-m22, m01+m10, m02+m20],
    /// [., ., m11-m00-m22, m12+m21], [., ., ., m22-m00-m11]]` (order w, x, y, z), found by cyclic
    /// Jacobi rotations with a fixed cap on the sweeps (it never hangs), then polished by one power
    /// step on `K + (l/3) I` (`l` its Rayleigh quotient). Any noise, drift or uniform scale (`2 R`
    /// gives `R`) is absorbed; within 10 eps of the exact polar factor of the input as given (2 eps
    /// measured, for noise up to 0.1 and any scale). Costs a 4x4 eigen solve (at most 10 Jacobi
    /// sweeps) where [`Quat::from_matrix`] costs one square root: use that one for exact rotations.
    ///
    /// Sign: `w >= 0`. Entries outside `[eps, 1/eps]` in magnitude are first divided by the largest
    /// one, so nothing overflows. NaN when an entry is not finite or when `det M <= 0` (a reflection
    /// or a singular matrix has no nearest rotation worth returning); see
    /// [`Quat::try_from_matrix_nearest`].
    ///
    /// ```
    /// use quat_core::Quat;
    /// let q = Quat::from_axis_angle([0.0, 1.0, 0.0], 1.0f64);
    /// let mut m = q.to_matrix();
    /// m[0][1] += 1e-3; // noise
    /// for row in m.iter_mut() { for v in row.iter_mut() { *v *= 3.0; } } // and scale
    /// let p = Quat::from_matrix_nearest(&m);
    /// assert!(p.angle_between(q) < 1e-3);
    /// ```
    #[inline]
    pub fn from_matrix_nearest(m: &Mat3<T>) -> Self {
        Self::try_from_matrix_nearest(m).unwrap_or(Self::nan())
    }

    /// As [`Quat::from_matrix_nearest`], but `None` for a non-finite entry or `det M <= 0`.
    ///
    /// ```
    /// use quat_core::Quat;
    /// assert!(Quat::try_from_matrix_nearest(&[[2.0f32, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]])
    ///     .is_some_and(|q| q == Quat::identity()));
    /// assert!(Quat::try_from_matrix_nearest(&[[0.0f32; 3]; 3]).is_none());
    /// ```
    pub fn try_from_matrix_nearest(m: &Mat3<T>) -> Option<Self> {
        let mut big = T::ZERO;
        for row in m {
            for &v in row {
                if !v.is_finite() {
                    return None;
                }
                big = big.max(v.abs());
            }
        }
        let mut m = *m;
        if big < T::EPSILON || big > T::ONE / T::EPSILON {
            if big == T::ZERO {
                return None;
            }
            // A division, not a reciprocal: 1/big overflows for subnormal big.
            for row in m.iter_mut() {
                for v in row.iter_mut() {
                    *v /= big;
                }
            }
        }
        // Finite after the scaling, so no NaN can slip past this test.
        if determinant(&m) <= T::ZERO {
            return None;
        }
        let (m00, m11, m22) = (m[0][0], m[1][1], m[2][2]);
        let (a01, a02, a12) = (m[1][0] - m[0][1], m[0][2] - m[2][0], m[2][1] - m[1][2]);
        let (s01, s02, s12) = (m[1][0] + m[0][1], m[0][2] + m[2][0], m[2][1] + m[1][2]);
        let k = [
            [m00 + m11 + m22, a12, a02, a01],
            [a12, m00 - m11 - m22, s01, s02],
            [a02, s01, m11 - m00 - m22, s12],
            [a01, s02, s12, m22 - m00 - m11],
        ];
        let e = max_eigenvector(k);
        // One power step on K + (l/3) I, l the Rayleigh quotient: the other eigenvalues of K
        // (near -l/3 for a near-rotation, never below -l) map near 0, so the step removes the
        // rounding that the Jacobi rotations accumulated (3 to 5 eps measured, under 2 after it).
        let ke: [T; 4] = core::array::from_fn(|i| {
            k[i][0] * e[0] + k[i][1] * e[1] + k[i][2] * e[2] + k[i][3] * e[3]
        });
        let c = (ke[0] * e[0] + ke[1] * e[1] + ke[2] * e[2] + ke[3] * e[3]) / (T::TWO + T::ONE);
        let q = Self::new(
            ke[0] + c * e[0],
            ke[1] + c * e[1],
            ke[2] + c * e[2],
            ke[3] + c * e[3],
        )
        .normalize();
        Some(if q.w.is_sign_negative() { -q } else { q })
    }
}

/// The columns of `K + I` (order w, x, y, z; `K` as in [`Quat::from_matrix_nearest`]), which
/// are Markley's columns `4 q_i q` of an exact rotation: `(1 + tr, m21 - m12, m02 - m20,
/// m10 - m01)` for `w`, and for `x, y, z` the diagonal `(1 + m_ii) - (m_jj + m_kk)` with the
/// sums and differences of the off-diagonal pairs.
#[inline(always)]
pub(crate) fn markley_columns<T: Real>(m: &Mat3<T>) -> [Quat<T>; 4] {
    let (m00, m11, m22) = (m[0][0], m[1][1], m[2][2]);
    let tr = m00 + m11 + m22;
    let (a01, a02, a12) = (m[1][0] - m[0][1], m[0][2] - m[2][0], m[2][1] - m[1][2]);
    let (s01, s02, s12) = (m[1][0] + m[0][1], m[0][2] + m[2][0], m[2][1] + m[1][2]);
    let one = T::ONE;
    [
        Quat::new(one + tr, a12, a02, a01),
        Quat::new(a12, (one + m00) - (m11 + m22), s01, s02),
        Quat::new(a02, s01, (one + m11) - (m00 + m22), s12),
        Quat::new(a01, s02, s12, (one + m22) - (m00 + m11)),
    ]
}

/// Shepperd's choice among the [`markley_columns`] `k`: the column of the largest of
/// `tr, m00, m11, m22` (the largest `|q_i|`, at least 1/2).
#[inline(always)]
pub(crate) fn shepperd_column<T: Real>(m: &Mat3<T>, k: &[Quat<T>; 4]) -> Quat<T> {
    let (m00, m11, m22) = (m[0][0], m[1][1], m[2][2]);
    let tr = m00 + m11 + m22;
    // `&` (not `&&`): no short-circuit branches, so that the batch kernels get selects.
    if (tr >= m00) & (tr >= m11) & (tr >= m22) {
        k[0]
    } else if (m00 >= m11) & (m00 >= m22) {
        k[1]
    } else if m11 >= m22 {
        k[2]
    } else {
        k[3]
    }
}

/// `(K + I) u` from the columns of the symmetric `K + I` ([`markley_columns`]).
#[inline(always)]
pub(crate) fn power_step<T: Real>(k: &[Quat<T>; 4], u: Quat<T>) -> Quat<T> {
    k[0].scale(u.w) + k[1].scale(u.x) + k[2].scale(u.y) + k[3].scale(u.z)
}

/// The Rodrigues formula `R = c I + (1 - c) u u^T + s [u]x` for the rotation by `angle` radians
/// about `axis` (right-hand rule), with `u = axis/|axis|`, `c = cos(angle)`, `s = sin(angle)` and
/// `[u]x` the cross-product matrix (`[u]x v = u x v`). `1 - c` is computed as `2 sin²(angle/2)`
/// and `s` as `2 sin(angle/2) cos(angle/2)`, and the diagonal as `1 - (1 - c)(u_j² + u_k²)`: no
/// cancellation near 0 or near 180 degrees; each element within 5 eps of the exact matrix of the
/// given axis and angle. Equals `Quat::from_axis_angle(axis, angle).to_matrix()` to that
/// accuracy. A zero or non-finite axis gives NaN.
///
/// ```
/// use quat_core::rotation_matrix_from_axis_angle;
/// let m = rotation_matrix_from_axis_angle([0.0, 0.0, 2.0], core::f64::consts::FRAC_PI_2);
/// assert!((m[1][0] - 1.0).abs() < 1e-15 && (m[0][1] + 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn rotation_matrix_from_axis_angle<T: Real>(axis: Vec3<T>, angle: T) -> Mat3<T> {
    let n = vec3::norm(axis);
    if !(n > T::ZERO && n.is_finite()) {
        return [[T::NAN; 3]; 3];
    }
    let (sh, ch) = (angle * T::HALF).sin_cos();
    let a = T::TWO * sh * sh;
    rodrigues([axis[0] / n, axis[1] / n, axis[2] / n], a, T::TWO * sh * ch)
}

/// The Rodrigues formula for a rotation vector `r = angle * axis`: as
/// [`rotation_matrix_from_axis_angle`] with `angle = |r|` and `u = r/|r|`, i.e.
/// `R = c I + (1 - c) u u^T + s [u]x`; `r = 0` gives the identity exactly and tiny vectors need no
/// series (`1 - c = 2 sin²(t/2)`). Each element within 5 eps of the exact matrix of `r`; equals
/// `Quat::from_rotvec(r).to_matrix()` to that accuracy. NaN in gives NaN out.
///
/// ```
/// use quat_core::rotation_matrix_from_rotvec;
/// let m = rotation_matrix_from_rotvec([core::f64::consts::PI, 0.0, 0.0]); // 180 deg about x
/// assert!((m[1][1] + 1.0).abs() < 1e-15 && (m[0][0] - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn rotation_matrix_from_rotvec<T: Real>(r: Vec3<T>) -> Mat3<T> {
    let t = vec3::norm(r);
    let (sh, ch) = (t * T::HALF).sin_cos();
    if t == T::ZERO {
        return vec3::identity();
    }
    rodrigues(
        [r[0] / t, r[1] / t, r[2] / t],
        T::TWO * sh * sh,
        T::TWO * sh * ch,
    )
}

/// `I + a [u]x² + b [u]x`, which is `c I + (1 - c) u u^T + s [u]x` for a unit `u` with
/// `a = 1 - c`, `b = s`. The diagonal `1 - a (u_j² + u_k²)` avoids the cancellation of
/// `c + a u_i²` near 180 degrees (where `c` and `a u_i²` are both near one in magnitude).
#[inline]
fn rodrigues<T: Real>(u: Vec3<T>, a: T, b: T) -> Mat3<T> {
    let [x, y, z] = u;
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (ax, ay) = (a * x, a * y);
    let (bx, by, bz) = (b * x, b * y, b * z);
    let one = T::ONE;
    [
        [one - a * (yy + zz), ax * y - bz, ax * z + by],
        [ax * y + bz, one - a * (xx + zz), ay * z - bx],
        [ax * z - by, ay * z + bx, one - a * (xx + yy)],
    ]
}
