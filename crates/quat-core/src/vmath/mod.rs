//! Branch-free polynomial `atan2` and `sin_cos`, for the scalar functions and the batch kernels.
//!
//! Written with selects instead of branches so that LLVM vectorises the loops that call them (a call
//! to libm stops vectorisation), and used by the scalar functions where they must give the batch
//! kernels' bits (`Quat::angle`). Coefficients are our own Chebyshev fits (mpmath `chebyfit`) of
//! `(atan(t) - t)/t^3` on `t^2 in [0, 1/4]` and of `(sin r - r)/r^3`, `(cos r - 1 + r^2/2)/r^4`
//! on `r^2 in [0, (pi/4)^2]`; their truncation error is below 0.05 ulp. They are evaluated by
//! Estrin's scheme ([`Poly`]), with fused multiply-adds in the kernels' FMA copies. Measured
//! error, both ways: within 1.5 ulp for `atan2` and 1 ulp for `sin_cos` (the unit tests).
//!
//! One file per family: `atan.rs` (`atan2` and the first octant's ratio), `sin_cos.rs` (the full
//! range and slerp's angles), `tiny.rs` (the Taylor polynomials of small arguments), `poly.rs`
//! (the multiply-add and Estrin's scheme); `coefficients.rs` holds each type's constants by name.

mod atan;
mod coefficients;
mod poly;
mod sin_cos;
#[cfg(all(test, feature = "std"))]
mod tests;
mod tiny;

pub(crate) use poly::madd;
use poly::Poly;

use crate::Real;

/// Polynomial elementary functions for one type: a supertrait of [`Real`], sealed (this module is
/// private). The functions are written once for both types; each type gives its constants by
/// name (`coefficients.rs`) and its fused multiply-add instruction.
pub trait VMath: Sized {
    /// The fit of `(atan(t) - t)/t^3` in `s = t^2`, highest degree first.
    type Atan: Poly<Self>;
    /// The fit of `(sin r - r)/r^3` in `s = r^2`.
    type Sin: Poly<Self>;
    /// The fit of `(cos r - 1 + r^2/2)/r^4` in `s = r^2`.
    type Cos: Poly<Self>;
    /// The Taylor series of `(atan u - u)/u^3` in `s = u^2`.
    type AtanTaylor: Poly<Self>;
    /// The Taylor series of `(sin x - x)/x^3` in `s = x^2`.
    type SinTaylor: Poly<Self>;
    /// Coefficients of the first octant's `atan`.
    const ATAN: Self::Atan;
    /// Coefficients of the sine on `[-pi/4, pi/4]`.
    const SIN: Self::Sin;
    /// Coefficients of the cosine on `[-pi/4, pi/4]`.
    const COS: Self::Cos;
    /// Coefficients of `v_atan_ratio_tiny`.
    const ATAN_TAYLOR: Self::AtanTaylor;
    /// Coefficients of `v_sin_tiny`.
    const SIN_TAYLOR: Self::SinTaylor;
    /// `1.5 2^(p-1)` for a `p`-bit significand: `x + ROUND - ROUND` is `x` rounded to an integer
    /// for `|x|` below `2^(p-2)`, and that integer stands in the last bits of `x + ROUND`.
    const ROUND: Self;
    /// `2/pi`.
    const FRAC_2_PI: Self;
    /// `pi/4`.
    const FRAC_PI_4: Self;
    /// `pi/2 = P1 + P2 + P3` (Cody-Waite), with trailing zeros in `P1` and `P2` so that `k P1`
    /// and `k P2` are exact for `|k| <= TRIG_LIMIT 2/pi`.
    const PI_2_PARTS: [Self; 3];
    /// `pi/4 = hi + lo`, with trailing zeros in `hi` so that `k hi` is exact for `k <= 4`.
    const PI_4_PARTS: [Self; 2];
    /// The largest argument for which the 3-part Cody-Waite reduction in `v_sin_cos` is exact.
    const TRIG_LIMIT: Self;
    /// The top of the range of `v_sin_small`, 3 pi/4: `pi/2 - |x|` stays within
    /// `[-pi/4, pi/4]`.
    const SIN_SMALL_LIMIT: Self;
    /// The top of the range of `v_sin_tiny`: 1/8.
    const TINY_LIMIT: Self;
    /// The top of the range of `v_atan_ratio_tiny`: 1/16, twice whose atan (0.1248) is below
    /// `TINY_LIMIT`, so that slerp's angles are in range when its half angle's ratio is.
    const TINY_RATIO: Self;

    /// `self * b + c` rounded once, by the FMA instruction.
    ///
    /// # Safety
    ///
    /// The code must be compiled for the `fma` target feature and run on a CPU that has it.
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    unsafe fn fused(self, b: Self, c: Self) -> Self;

    /// Bits 0 and 1 (odd, negative half-turn) of the integer that `self = k + ROUND` holds in
    /// its last bits: the quadrant of `v_sin_cos`'s reduction.
    fn quadrant_bits(self) -> (bool, bool);

    /// `atan2(self, x)` in `[-pi, pi]`, within 1.5 ulp; NaN for NaN or two infinite inputs. `FMA`
    /// as in `two_product` (same bits either way). `CORRECT`: carry the rounding error of the
    /// reduced quotient as a correction term (one more division and exact product), which keeps
    /// that error out of the result. Without it the quotient's half ulp adds to the polynomial's:
    /// still within 1 ulp of libm, but more often one off (1.6% of the test's results against
    /// 1.5%), which shows in the tails of sums of errors (the Euler middle angle keeps it).
    #[inline(always)]
    fn v_atan2<const FMA: bool, const CORRECT: bool>(self, x: Self) -> Self
    where
        Self: Real,
    {
        atan::atan2::<Self, FMA, CORRECT>(self, x)
    }

    /// `atan(self / x)` for finite `self >= 0` and `x > 0`, in `[0, pi/2)`: the first octant's
    /// reduction and polynomial of `v_atan2` (without its correction term), with neither the
    /// swap nor the quadrants nor the zero and sign cases, which slerp's half angle never needs
    /// (a third fewer operations). Within 1.5 ulp, as `v_atan2` without `CORRECT`.
    #[inline(always)]
    fn v_atan_ratio<const FMA: bool>(self, x: Self) -> Self
    where
        Self: Real,
    {
        atan::atan_ratio::<Self, FMA>(self, x)
    }

    /// `atan(self / x)` for `0 <= self <= TINY_RATIO x`, within 1.5 ulp as `v_atan_ratio` (the
    /// quotient's rounding is not corrected): `u + u s P(s)` with `u = self / x`, `s = u^2` and
    /// `P` the Taylor series through `u^13` (f32: `u^7`), whose next term is below 1e-18 (f32:
    /// 3e-11) of the result; no reduction.
    #[inline(always)]
    fn v_atan_ratio_tiny<const FMA: bool>(self, x: Self) -> Self
    where
        Self: Real,
    {
        tiny::atan_ratio_tiny::<Self, FMA>(self, x)
    }

    /// `(sin self, cos self)` within 1 ulp for `|self| <= TRIG_LIMIT`. `FMA`: the polynomials by
    /// fused multiply-adds (the last bit may differ from the plain evaluation, within the bound).
    #[inline(always)]
    fn v_sin_cos<const FMA: bool>(self) -> (Self, Self)
    where
        Self: Real,
    {
        sin_cos::sin_cos::<Self, FMA>(self)
    }

    /// `sin self` for `|self| <= SIN_SMALL_LIMIT` (3 pi/4), within 1 ulp, as `v_sin_cos` but
    /// with one reduction step (`pi/2 - |x|` above pi/4) in place of the Cody-Waite reduction,
    /// its carried low part and the quadrant logic: about half the work. Slerp's angles lie in
    /// that range whenever `t` is in `[0, 1]`.
    #[inline(always)]
    fn v_sin_small<const FMA: bool>(self) -> Self
    where
        Self: Real,
    {
        sin_cos::sin_small::<Self, FMA>(self)
    }

    /// `sin self` for `|self| <= TINY_LIMIT` (1/8), within 1 ulp: `x + x s P(s)` with `s = x^2`
    /// and `P` the Taylor series through `x^11` (f32: `x^5`), whose next term is below 1e-20
    /// (f32: 1e-9) of the result; no reduction and no second polynomial, a third of the work
    /// of `v_sin_small`.
    #[inline(always)]
    fn v_sin_tiny<const FMA: bool>(self) -> Self
    where
        Self: Real,
    {
        tiny::sin_tiny::<Self, FMA>(self)
    }
}
