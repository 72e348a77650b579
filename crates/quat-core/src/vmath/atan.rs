//! The arc tangents: the four-quadrant `atan2` and the first octant's `atan` of a ratio.

use super::poly::Poly;
use crate::exact::{two_product, two_sum};
use crate::Real;

/// `atan2(y, x)`: see [`super::VMath::v_atan2`].
#[inline(always)]
pub(super) fn atan2<T: Real, const FMA: bool, const CORRECT: bool>(y: T, x: T) -> T {
    let (ax, ay) = (x.abs(), y.abs());
    // Selects, not min/max, so that a NaN on either side reaches the result.
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // atan(num/den) in [0, pi/4]; above num/den = 1/2 reduce by
    // atan(t) = pi/4 + atan((t - 1)/(t + 1)), where `num - den` is exact (Sterbenz).
    let big = num >= T::HALF * den && den != T::ZERO;
    let n = if big { num - den } else { num };
    let (dh, dl) = if big {
        two_sum(num, den)
    } else {
        (den, T::ZERO)
    };
    let u = n / dh;
    // The division's rounding error, recovered exactly and carried as a correction
    // d/(1 + u^2) (to first order), so that the one final rounding dominates.
    let d = if CORRECT {
        let (ph, pl) = two_product::<T, FMA>(u, dh);
        (((n - ph) - pl) - u * dl) / dh
    } else {
        T::ZERO
    };
    let u = if den == T::ZERO { T::ZERO } else { u };
    let d = if den == T::ZERO { T::ZERO } else { d };
    let s = u * u;
    let p = u * s * T::ATAN.estrin::<FMA>(s) + d * (T::ONE - s);
    // All quadrants at once: result = k pi/4 + sign (u + p), k in 0..=4, one rounding at the end
    // (k * PI_4_PARTS[0] is exact).
    let negx = x.is_sign_negative();
    let sign = if swap == negx { T::ONE } else { -T::ONE };
    let base = match (swap, negx) {
        (false, false) => T::ZERO,
        (true, _) => T::TWO,
        (false, true) => T::from_f64(4.0),
    };
    let k = base + if big { sign } else { T::ZERO };
    let [hi, lo] = T::PI_4_PARTS;
    let r = k * hi + ((sign * p + k * lo) + sign * u);
    r.copysign(y)
}

/// `atan(y / x)` for `0 <= y`, `0 < x`: see [`super::VMath::v_atan_ratio`].
#[inline(always)]
pub(super) fn atan_ratio<T: Real, const FMA: bool>(y: T, x: T) -> T {
    // As in `atan2`: above a ratio of 1/2, atan(u) = pi/4 + atan((u - 1)/(u + 1)) with `y - x`
    // exact (Sterbenz). A ratio above 1 (rounding in the caller) takes the same branch, where
    // the reduced quotient is small and positive. `k` in {0, 1} as a factor, not selects of the
    // quotient's terms, which LLVM turned into two quotients and two polynomials.
    let k = if y >= T::HALF * x { T::ONE } else { T::ZERO };
    let u = (y - k * x) / (x + k * y);
    let s = u * u;
    let p = u * s * T::ATAN.estrin::<FMA>(s);
    let [hi, lo] = T::PI_4_PARTS;
    k * hi + ((p + k * lo) + u)
}
