//! Sine and cosine: the full range with Cody-Waite's reduction, and the sine of slerp's angles with
//! one reduction step.

use super::poly::Poly;
use crate::exact::two_sum;
use crate::Real;

/// `(sin x, cos x)` for `|x| <= TRIG_LIMIT`: see [`super::VMath::v_sin_cos`].
#[inline(always)]
pub(super) fn sin_cos<T: Real, const FMA: bool>(x: T) -> (T, T) {
    // Round x * 2/pi to an integer by the add-and-subtract trick (no SSE4.1 `round`).
    let m = x * T::FRAC_2_PI + T::ROUND;
    let (odd, neg) = m.quadrant_bits();
    let k = m - T::ROUND;
    // Cody-Waite: x - k P1 and k P2 are exact; the rounding of the next subtraction is kept in
    // `rl`, so that r = rh + rl carries about twice the precision.
    let [p1, p2, p3] = T::PI_2_PARTS;
    let (rh, e) = two_sum(x - k * p1, -(k * p2));
    let rl = e - k * p3;
    let r = rh;
    let s = r * r;
    let hz = T::HALF * s;
    let w = T::ONE - hz;
    // 1 - s/2 with its rounding error recovered (Sterbenz, s <= 1).
    let sin_tail = r * s * T::SIN.estrin::<FMA>(s);
    let cos_tail = ((T::ONE - w) - hz) + s * s * T::COS.estrin::<FMA>(s);
    // sin(rh + rl) = sin rh + rl cos rh, cos(rh + rl) = cos rh - rl sin rh: rl can reach a few
    // ulp of 1 for large k, so the corrections use full values, and they join the small terms so
    // that each result is rounded once.
    let (sin0, cos0) = (r + sin_tail, w + cos_tail);
    let sin_r = r + (sin_tail + rl * cos0);
    let cos_r = w + (cos_tail - rl * sin0);
    let (sn, cs) = if odd { (cos_r, -sin_r) } else { (sin_r, cos_r) };
    if neg {
        (-sn, -cs)
    } else {
        (sn, cs)
    }
}

/// `sin x` for `|x| <= SIN_SMALL_LIMIT`: see [`super::VMath::v_sin_small`].
#[inline(always)]
pub(super) fn sin_small<T: Real, const FMA: bool>(x: T) -> T {
    // Above pi/4, sin x = sign(x) cos(pi/2 - |x|): `P1 - |x|` is exact there (Sterbenz), and the
    // rounding of `+ P2` moves the cosine by under 0.2 ulp (the slope is small where that
    // rounding is large). One polynomial on all of [0, pi/2] was cheaper but reached 1.5 eps near
    // pi/2, where its tail is 0.57 of the result.
    let [p1, p2, _] = T::PI_2_PARTS;
    let big = x.abs() > T::FRAC_PI_4;
    let r = if big { p1 - x.abs() + p2 } else { x };
    let s = r * r;
    let hz = T::HALF * s;
    let w = T::ONE - hz;
    let sin_r = r + r * s * T::SIN.estrin::<FMA>(s);
    let cos_r = w + (((T::ONE - w) - hz) + s * s * T::COS.estrin::<FMA>(s));
    if big {
        cos_r.copysign(x)
    } else {
        sin_r
    }
}
