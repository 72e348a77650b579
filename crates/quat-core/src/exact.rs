//! Error-free transformations: sums and products with their exact rounding errors, for the few
//! places where one rounding more breaks an error bound and no wider type exists.

use crate::Real;

/// Dekker's splitting constant `2^ceil(p/2) + 1` for a `p`-bit significand.
#[inline(always)]
fn splitter<T: Real>() -> T {
    T::from_f64(if T::EPSILON.to_f64() < 1e-10 {
        134_217_729.0
    } else {
        4_097.0
    })
}

/// `(p, e)` with `p = fl(x y)` and `p + e = x y` exactly (Dekker 1971, "A floating-point technique
/// for extending the available precision", Numer. Math. 18), without FMA. Exact while `x y` and the
/// split halves neither overflow nor underflow (here: `|x|, |y|` within `eps^-3` of 1).
#[inline(always)]
pub(crate) fn two_product<T: Real>(x: T, y: T) -> (T, T) {
    let split = |v: T| {
        let c = splitter::<T>() * v;
        let hi = c - (c - v);
        (hi, v - hi)
    };
    let p = x * y;
    let (xh, xl) = split(x);
    let (yh, yl) = split(y);
    (p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl)
}

/// `(s, e)` with `s = fl(a + b)` and `s + e = a + b` exactly (Knuth's TwoSum, no ordering needed).
#[inline(always)]
pub(crate) fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `sqrt(a^2 + b^2)` within about 0.5 ulp, branch-free: the plain square root corrected by one
/// Newton step on the exactly computed residual `a^2 + b^2 - h^2`. Same range as [`two_product`].
#[inline(always)]
pub(crate) fn hypot_accurate<T: Real>(a: T, b: T) -> T {
    let (a2, ea) = two_product(a, a);
    let (b2, eb) = two_product(b, b);
    let (s, es) = two_sum(a2, b2);
    let h = s.sqrt();
    let (h2, eh) = two_product(h, h);
    // s - h2 is exact (Sterbenz: h^2 is within an ulp of s).
    let r = (s - h2) + (((es + ea) + eb) - eh);
    let h_fixed = h + r / (T::TWO * h);
    if h == T::ZERO {
        h
    } else {
        h_fixed
    }
}
