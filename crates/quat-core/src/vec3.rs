//! Small helpers on 3-vectors (`[T; 3]`) and 3x3 matrices (`[[T; 3]; 3]`, row-major).

use crate::Real;

/// A 3-vector, `[x, y, z]`.
pub type Vec3<T> = [T; 3];

/// A 3x3 matrix, row-major: `m[i][j]` is row `i`, column `j`, acting on column vectors (`y = M x`).
pub type Mat3<T> = [[T; 3]; 3];

/// Dot product `a . b`.
#[inline]
pub fn dot<T: Real>(a: Vec3<T>, b: Vec3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a x b` (right-handed).
#[inline]
pub fn cross<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean norm `|a|`, scaled so that it neither overflows nor underflows for finite input.
#[inline]
pub fn norm<T: Real>(a: Vec3<T>) -> T {
    let s = dot(a, a);
    if s >= T::MIN_POSITIVE && s <= T::MAX {
        s.sqrt()
    } else {
        scaled_norm(&a)
    }
}

/// `sqrt(s)` for `s` the sum of the squares of `a`, or [`scaled_norm`] of `a` where those squares
/// may have underflowed (`s` below `MIN_POSITIVE / EPSILON` but not zero).
#[inline(always)]
pub(crate) fn norm_of_squares<T: Real>(s: T, a: &[T]) -> T {
    if s >= T::MIN_POSITIVE / T::EPSILON || s == T::ZERO {
        s.sqrt()
    } else {
        scaled_norm(a)
    }
}

/// `sqrt(sum a_i^2)` computed as `m sqrt(sum (a_i/m)^2)` with `m = max |a_i|`: the slow path for
/// tiny, huge or non-finite components.
#[inline(never)]
pub(crate) fn scaled_norm<T: Real>(a: &[T]) -> T {
    let mut m = T::ZERO;
    for &v in a {
        if v.is_nan() {
            return T::NAN;
        }
        m = m.max(v.abs());
    }
    if m == T::ZERO || !m.is_finite() {
        return m;
    }
    let mut s = T::ZERO;
    for &v in a {
        let r = v / m;
        s += r * r;
    }
    m * s.sqrt()
}

/// `a * s`.
#[inline]
pub fn scale<T: Real>(a: Vec3<T>, s: T) -> Vec3<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `a + b`.
#[inline]
pub fn add<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a - b`.
#[inline]
pub fn sub<T: Real>(a: Vec3<T>, b: Vec3<T>) -> Vec3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `M v` for a row-major matrix.
#[inline]
pub fn mat_vec<T: Real>(m: &Mat3<T>, v: Vec3<T>) -> Vec3<T> {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// `A B`.
#[inline]
pub fn mat_mul<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut r = [[T::ZERO; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// `M^T`.
#[inline]
pub fn transpose<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    [
        [m[0][0], m[1][0], m[2][0]],
        [m[0][1], m[1][1], m[2][1]],
        [m[0][2], m[1][2], m[2][2]],
    ]
}

/// The identity matrix.
#[inline]
pub fn identity<T: Real>() -> Mat3<T> {
    [
        [T::ONE, T::ZERO, T::ZERO],
        [T::ZERO, T::ONE, T::ZERO],
        [T::ZERO, T::ZERO, T::ONE],
    ]
}
