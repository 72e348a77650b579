//! Branch-free polynomial `atan2` and `sin_cos` for the batch kernels.
//!
//! Written with selects instead of branches so that LLVM vectorises the loops that call them (a call
//! to libm stops vectorisation). Coefficients are our own Chebyshev fits (mpmath `chebyfit`) of
//! `(atan(t) - t)/t^3` on `t^2 in [0, 1/4]` and of `(sin r - r)/r^3`, `(cos r - 1 + r^2/2)/r^4`
//! on `r^2 in [0, (pi/4)^2]`; their truncation error is below 0.05 ulp. They are evaluated by
//! Estrin's scheme (depth log2 n instead of Horner's n, so that the long chains of the lanes
//! overlap), with fused multiply-adds in the kernels' FMA copies. Measured error, both ways: within
//! 1.5 ulp for `atan2` and 1 ulp for `sin_cos` (the unit tests below).

// The coefficients keep the digits of the fit; rounding them to the type is the compiler's job.
#![allow(clippy::excessive_precision)]

use crate::exact::{two_product, two_sum};
use crate::Real;
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64 as arch;

/// Polynomial elementary functions for one type: a supertrait of [`Real`], sealed (this module is
/// private), used by the batch kernels only.
pub trait VMath: Sized {
    /// `atan2(self, x)` in `[-pi, pi]`, within 1.5 ulp; NaN for NaN or two infinite inputs. `FMA`
    /// as in [`two_product`] (same bits either way). `CORRECT`: carry the rounding error of the
    /// reduced quotient as a correction term (one more division and exact product), which keeps
    /// that error out of the result. Without it the quotient's half ulp adds to the polynomial's:
    /// still within 1 ulp of libm, but more often one off (1.6% of the test's results against
    /// 1.5%), which shows in the tails of sums of errors (the Euler middle angle keeps it).
    fn v_atan2<const FMA: bool, const CORRECT: bool>(self, x: Self) -> Self;
    /// `atan(self / x)` for finite `self >= 0` and `x > 0`, in `[0, pi/2)`: the first octant's
    /// reduction and polynomial of `v_atan2` (without its correction term), with neither the
    /// swap nor the quadrants nor the zero and sign cases, which slerp's half angle never needs
    /// (a third fewer operations). Within 1.5 ulp, as `v_atan2` without `CORRECT`.
    fn v_atan_ratio<const FMA: bool>(self, x: Self) -> Self;
    /// `self * b + c` rounded once, by the FMA instruction.
    ///
    /// # Safety
    ///
    /// The code must be compiled for the `fma` target feature and run on a CPU that has it.
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    unsafe fn fused(self, b: Self, c: Self) -> Self;
    /// `(sin self, cos self)` within 1 ulp for `|self| <= TRIG_LIMIT`. `FMA`: the polynomials by
    /// fused multiply-adds (the last bit may differ from the plain evaluation, within the bound).
    fn v_sin_cos<const FMA: bool>(self) -> (Self, Self);
    /// The largest argument for which the 3-part Cody-Waite reduction in `v_sin_cos` is exact.
    const TRIG_LIMIT: Self;
    /// `sin self` for `|self| <= SIN_SMALL_LIMIT` (3 pi/4), within 1 ulp, as `v_sin_cos` but
    /// with one reduction step (`pi/2 - |x|` above pi/4) in place of the Cody-Waite reduction,
    /// its carried low part and the quadrant logic: about half the work. Slerp's angles lie in
    /// that range whenever `t` is in `[0, 1]`.
    fn v_sin_small<const FMA: bool>(self) -> Self;
    /// The top of the range of `v_sin_small`: `pi/2 - |x|` stays within `[-pi/4, pi/4]`.
    const SIN_SMALL_LIMIT: Self;
    /// `sin self` for `|self| <= TINY_LIMIT` (1/8), within 1 ulp: `x + x s P(s)` with `s = x^2`
    /// and `P` the Taylor series through `x^11` (f32: `x^5`), whose next term is below 1e-20
    /// (f32: 1e-9) of the result; no reduction and no second polynomial, a third of the work
    /// of `v_sin_small`.
    fn v_sin_tiny<const FMA: bool>(self) -> Self;
    /// `atan(self / x)` for `0 <= self <= TINY_RATIO x`, within 1.5 ulp as `v_atan_ratio` (the
    /// quotient's rounding is not corrected): `u + u s P(s)` with `u = self / x`, `s = u^2` and
    /// `P` the Taylor series through `u^13` (f32: `u^7`), whose next term is below 1e-18 (f32:
    /// 3e-11) of the result; no reduction.
    fn v_atan_ratio_tiny<const FMA: bool>(self, x: Self) -> Self;
    /// The top of the range of `v_sin_tiny`: 1/8.
    const TINY_LIMIT: Self;
    /// The top of the range of `v_atan_ratio_tiny`: 1/16, twice whose atan (0.1248) is below
    /// `TINY_LIMIT`, so that slerp's angles are in range when its half angle's ratio is.
    const TINY_RATIO: Self;
}

/// `a x + b`: one fused multiply-add with `FMA` (one rounding), else a product and a sum.
#[inline(always)]
pub(super) fn madd<T: Real, const FMA: bool>(a: T, x: T, b: T) -> T {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // SAFETY: FMA is true only in code compiled for the fma feature (see `two_product`).
        #[allow(unsafe_code)]
        return unsafe { a.fused(x, b) };
    }
    a * x + b
}

/// The polynomial with coefficients `c` (highest degree first) at `s`, by Estrin's scheme:
/// neighbouring coefficients paired as `c_{2i+1} s + c_{2i}`, then the pairs in `s^2`, and so on.
/// The loops have constant bounds, so they unroll into straight-line code.
#[inline(always)]
fn estrin<T: Real, const FMA: bool, const N: usize>(s: T, c: &[T; N]) -> T {
    let mut a = [T::ZERO; N];
    for i in 0..N {
        a[i] = c[N - 1 - i];
    }
    let mut len = N;
    let mut x = s;
    while len > 1 {
        let half = len.div_ceil(2);
        for i in 0..half {
            a[i] = if 2 * i + 1 < len {
                madd::<T, FMA>(a[2 * i + 1], x, a[2 * i])
            } else {
                a[2 * i]
            };
        }
        len = half;
        x = x * x;
    }
    a[0]
}

macro_rules! vmath {
    ($t:ident, $magic:expr, $limit:expr, $atan:expr, $sin:expr, $cos:expr, $atan_tiny:expr,
     $sin_tiny:expr, $pio2:expr, $pi_4:expr, $fma:ident, $set:ident, $get:ident) => {
        impl VMath for $t {
            const TRIG_LIMIT: Self = $limit;
            const SIN_SMALL_LIMIT: Self = 3.0 * core::$t::consts::FRAC_PI_4;
            const TINY_LIMIT: Self = 0.125;
            const TINY_RATIO: Self = 0.0625;

            #[cfg(target_arch = "x86_64")]
            #[inline(always)]
            #[allow(unsafe_code)]
            unsafe fn fused(self, b: Self, c: Self) -> Self {
                // One scalar lane; LLVM vectorises the loops around it into packed FMAs.
                // SAFETY: the caller guarantees the fma feature.
                unsafe { arch::$get(arch::$fma(arch::$set(self), arch::$set(b), arch::$set(c))) }
            }

            #[inline(always)]
            fn v_atan2<const FMA: bool, const CORRECT: bool>(self, x: Self) -> Self {
                let y = self;
                let (ax, ay) = (x.abs(), y.abs());
                // Selects, not min/max, so that a NaN on either side reaches the result.
                let swap = ay > ax;
                let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
                // atan(num/den) in [0, pi/4]; above num/den = 1/2 reduce by
                // atan(t) = pi/4 + atan((t - 1)/(t + 1)), where `num - den` is exact (Sterbenz).
                let big = num >= 0.5 * den && den != 0.0;
                let n = if big { num - den } else { num };
                let (dh, dl) = if big { two_sum(num, den) } else { (den, 0.0) };
                let u = n / dh;
                // The division's rounding error, recovered exactly and carried as a correction
                // d/(1 + u^2) (to first order), so that the one final rounding dominates.
                let d = if CORRECT {
                    let (ph, pl) = two_product::<$t, FMA>(u, dh);
                    (((n - ph) - pl) - u * dl) / dh
                } else {
                    0.0
                };
                let u = if den == 0.0 { 0.0 } else { u };
                let d = if den == 0.0 { 0.0 } else { d };
                let s = u * u;
                let p = u * s * estrin::<$t, FMA, _>(s, &$atan) + d * (1.0 - s);
                // All quadrants at once: result = k pi/4 + sign (u + p), k in 0..=4, one rounding
                // at the end (k * PI_4_HI is exact).
                let negx = x.is_sign_negative();
                let sign: $t = if swap == negx { 1.0 } else { -1.0 };
                let base: $t = match (swap, negx) {
                    (false, false) => 0.0,
                    (true, _) => 2.0,
                    (false, true) => 4.0,
                };
                let k = base + if big { sign } else { 0.0 };
                let r = k * $pi_4.0 + ((sign * p + k * $pi_4.1) + sign * u);
                r.copysign(y)
            }

            #[inline(always)]
            fn v_atan_ratio<const FMA: bool>(self, x: Self) -> Self {
                // As in `v_atan2`: above a ratio of 1/2, atan(u) = pi/4 + atan((u - 1)/(u + 1))
                // with `self - x` exact (Sterbenz). A ratio above 1 (rounding in the caller)
                // takes the same branch, where the reduced quotient is small and positive.
                // `k` in {0, 1} as a factor, not selects of the quotient's terms, which LLVM
                // turned into two quotients and two polynomials.
                let k: $t = if self >= 0.5 * x { 1.0 } else { 0.0 };
                let u = (self - k * x) / (x + k * self);
                let s = u * u;
                let p = u * s * estrin::<$t, FMA, _>(s, &$atan);
                k * $pi_4.0 + ((p + k * $pi_4.1) + u)
            }

            #[inline(always)]
            fn v_atan_ratio_tiny<const FMA: bool>(self, x: Self) -> Self {
                let u = self / x;
                let s = u * u;
                u + u * s * estrin::<$t, FMA, _>(s, &$atan_tiny)
            }

            #[inline(always)]
            fn v_sin_tiny<const FMA: bool>(self) -> Self {
                let s = self * self;
                self + self * s * estrin::<$t, FMA, _>(s, &$sin_tiny)
            }

            #[inline(always)]
            fn v_sin_cos<const FMA: bool>(self) -> (Self, Self) {
                let x = self;
                // Round x * 2/pi to an integer by the add-and-subtract trick (no SSE4.1 `round`).
                let m = x * core::$t::consts::FRAC_2_PI + $magic;
                let quadrant = m.to_bits();
                let k = m - $magic;
                // Cody-Waite: x - k P1 and k P2 are exact; the rounding of the next subtraction
                // is kept in `rl`, so that r = rh + rl carries about twice the precision.
                let (rh, e) = two_sum(x - k * $pio2.0, -(k * $pio2.1));
                let rl = e - k * $pio2.2;
                let r = rh;
                let s = r * r;
                let hz = 0.5 * s;
                let w = 1.0 - hz;
                // 1 - s/2 with its rounding error recovered (Sterbenz, s <= 1).
                let sin_tail = r * s * estrin::<$t, FMA, _>(s, &$sin);
                let cos_tail = ((1.0 - w) - hz) + s * s * estrin::<$t, FMA, _>(s, &$cos);
                // sin(rh + rl) = sin rh + rl cos rh, cos(rh + rl) = cos rh - rl sin rh: rl can
                // reach a few ulp of 1 for large k, so the corrections use full values, and they
                // join the small terms so that each result is rounded once.
                let (sin0, cos0) = (r + sin_tail, w + cos_tail);
                let sin_r = r + (sin_tail + rl * cos0);
                let cos_r = w + (cos_tail - rl * sin0);
                let odd = quadrant & 1 != 0;
                let (sn, cs) = if odd { (cos_r, -sin_r) } else { (sin_r, cos_r) };
                let neg = quadrant & 2 != 0;
                if neg {
                    (-sn, -cs)
                } else {
                    (sn, cs)
                }
            }

            #[inline(always)]
            fn v_sin_small<const FMA: bool>(self) -> Self {
                // Above pi/4, sin x = sign(x) cos(pi/2 - |x|): `pio2.0 - |x|` is exact there
                // (Sterbenz), and the rounding of `+ pio2.1` moves the cosine by under 0.2 ulp
                // (the slope is small where that rounding is large). One polynomial on all of
                // [0, pi/2] was cheaper but reached 1.5 eps near pi/2, where its tail is 0.57 of
                // the result.
                let x = self;
                let big = x.abs() > core::$t::consts::FRAC_PI_4;
                let r = if big { $pio2.0 - x.abs() + $pio2.1 } else { x };
                let s = r * r;
                let hz = 0.5 * s;
                let w = 1.0 - hz;
                let sin_r = r + r * s * estrin::<$t, FMA, _>(s, &$sin);
                let cos_r = w + (((1.0 - w) - hz) + s * s * estrin::<$t, FMA, _>(s, &$cos));
                if big {
                    cos_r.copysign(x)
                } else {
                    sin_r
                }
            }
        }
    };
}

vmath!(
    f64,
    6755399441055744.0, // 1.5 * 2^52
    1.0e6,
    [
        0.0076562953621769764974,
        -0.021682234961125823571,
        0.033986343440473413313,
        -0.041833386159884720870,
        0.047299538343325618839,
        -0.052587189042770277741,
        0.058819133285179959272,
        -0.066666360878248678006,
        0.076923062405622835246,
        -0.090909090460735788208,
        0.11111111110278944061,
        -0.14285714285706203860,
        0.19999999999999969009,
        -0.33333333333333333314
    ],
    [
        1.5918129294866608667e-10,
        -2.5051131845003624417e-8,
        2.7557316102552440119e-6,
        -0.00019841269836758574323,
        0.0083333333333309484855,
        -0.16666666666666664624
    ],
    [
        -1.1382632425521718005e-11,
        2.0876146268403197893e-9,
        -2.7557317271729792882e-7,
        0.000024801587298765687927,
        -0.0013888888888887397237,
        0.041666666666666665389
    ],
    // Taylor: atan u = u (1 - u^2/3 + u^4/5 - ...), sin x = x (1 - x^2/6 + x^4/120 - ...).
    [
        1.0 / 13.0,
        -1.0 / 11.0,
        1.0 / 9.0,
        -1.0 / 7.0,
        1.0 / 5.0,
        -1.0 / 3.0
    ],
    [
        -1.0 / 39916800.0,
        1.0 / 362880.0,
        -1.0 / 5040.0,
        1.0 / 120.0,
        -1.0 / 6.0
    ],
    (
        1.5707963267341256,
        6.077100506303966e-11,
        2.0222662487959506e-21
    ),
    // pi/4 = hi + lo; hi has three trailing zero bits, so k * hi is exact for k <= 4.
    (core::f64::consts::FRAC_PI_4, 3.061616997868383e-17),
    _mm_fmadd_sd,
    _mm_set_sd,
    _mm_cvtsd_f64
);

vmath!(
    f32,
    12582912.0, // 1.5 * 2^23
    6000.0,
    [
        -0.03274046897,
        0.06691303999,
        -0.08932458295,
        0.1109779975,
        -0.1428517226,
        0.1999999163,
        -0.3333333331
    ],
    [
        2.724992580e-6,
        -0.0001984008674,
        0.008333331875,
        -0.1666666666
    ],
    [
        -2.730095920e-7,
        2.480060038e-5,
        -0.001388888767,
        0.04166666666
    ],
    [-1.0 / 7.0, 1.0 / 5.0, -1.0 / 3.0],
    [1.0 / 120.0, -1.0 / 6.0],
    (
        1.57080078125,
        -4.453584551811218e-06,
        -8.705515752716053e-10
    ),
    // pi/4 = hi + lo with a 21-bit hi, so k * hi is exact for k <= 4.
    (0.785398006439209, 1.5695823663008923e-07),
    _mm_fmadd_ss,
    _mm_set_ss,
    _mm_cvtss_f32
);

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::VMath;

    /// A deterministic spread of test points (SplitMix64).
    fn points(n: usize, seed: u64) -> impl Iterator<Item = f64> {
        let mut s = seed;
        (0..n).map(move |_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        })
    }

    /// `|got - want|` in units of the last place of `want`.
    fn ulps64(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        let w = want.abs();
        (got - want).abs() / (f64::from_bits(w.to_bits() + 1) - w)
    }

    /// True where the FMA evaluations can run (the `fused` instruction is present).
    fn has_fma() -> bool {
        #[cfg(target_arch = "x86_64")]
        return std::is_x86_feature_detected!("fma");
        #[cfg(not(target_arch = "x86_64"))]
        false
    }

    /// A test of `check::<false>()` and, where this CPU has FMA, of `check::<true>()`: each
    /// bound holds for both evaluations.
    macro_rules! both_ways {
        ($name:ident, $check:ident) => {
            #[test]
            fn $name() {
                $check::<false>();
                if has_fma() {
                    $check::<true>();
                }
            }
        };
    }

    /// The atan2 checks for both evaluations, each with and without the quotient's correction.
    macro_rules! four_ways {
        ($name:ident, $check:ident) => {
            #[test]
            fn $name() {
                $check::<false, true>();
                $check::<false, false>();
                if has_fma() {
                    $check::<true, true>();
                    $check::<true, false>();
                }
            }
        };
    }

    fn atan2_f64<const FMA: bool, const C: bool>() {
        let u: Vec<f64> = points(200_000, 1).collect();
        let (mut worst, mut off) = (0.0f64, 0usize);
        for w in u.chunks(2) {
            let (y, x) = ((w[0] - 0.5) * 10f64.powf(w[1] * 8.0 - 4.0), w[1] - 0.5);
            let e = ulps64(y.v_atan2::<FMA, C>(x), y.atan2(x));
            worst = worst.max(e);
            off += usize::from(e > 0.0);
        }
        println!("atan2 f64 (FMA {FMA}, correct {C}): {off} of 100000 differ from libm");
        assert!(
            worst <= 1.5,
            "atan2 f64 (FMA {FMA}, correct {C}): {worst} ulp"
        );
    }
    four_ways!(atan2_f64_within_1_5_ulp_of_libm, atan2_f64);

    fn atan2_f32<const FMA: bool, const C: bool>() {
        let u: Vec<f64> = points(200_000, 2).collect();
        let mut worst = 0.0f64;
        for w in u.chunks(2) {
            let (y, x) = ((w[0] - 0.5) as f32, (w[1] - 0.5) as f32 * 3.0);
            let want = (y as f64).atan2(x as f64);
            let got = y.v_atan2::<FMA, C>(x) as f64;
            worst = worst.max((got - want).abs() / (f32::EPSILON as f64 * want.abs()));
        }
        assert!(
            worst <= 1.5,
            "atan2 f32 (FMA {FMA}, correct {C}): {worst} ulp"
        );
    }
    four_ways!(atan2_f32_within_1_5_ulp_of_f64, atan2_f32);

    fn atan2_special<const FMA: bool, const C: bool>() {
        for (y, x) in [
            (0.0f64, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 0.0),
            (0.0, -0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
        ] {
            assert_eq!(y.v_atan2::<FMA, C>(x), y.atan2(x), "atan2({y}, {x})");
        }
        assert!(
            f64::NAN.v_atan2::<FMA, C>(1.0).is_nan() && 1.0f64.v_atan2::<FMA, C>(f64::NAN).is_nan()
        );
    }
    four_ways!(atan2_special_values, atan2_special);

    fn atan_ratio<const FMA: bool>() {
        // Ratios in [0, 1 + 1e-6] (slerp's, with rounding above 1) over a wide range of scales.
        let (mut w64, mut w32) = (0.0f64, 0.0f64);
        let u: Vec<f64> = points(200_000, 5).collect();
        for w in u.chunks(2) {
            let x = 10f64.powf(w[1] * 8.0 - 4.0);
            let y = x * w[0] * (1.0 + 1e-6);
            w64 = w64.max(ulps64(y.v_atan_ratio::<FMA>(x), y.atan2(x)));
            let (y, x) = (y as f32, x as f32);
            let want = (y as f64).atan2(x as f64);
            let got = y.v_atan_ratio::<FMA>(x) as f64;
            w32 = w32.max((got - want).abs() / (f32::EPSILON as f64 * want.abs().max(1e-30)));
        }
        assert!(w64 <= 1.5, "atan_ratio f64 (FMA {FMA}): {w64} ulp");
        assert!(w32 <= 1.5, "atan_ratio f32 (FMA {FMA}): {w32} ulp");
        for (y, x) in [(0.0f64, 1.0), (1.0, 1.0), (1e-300, 1.0), (3.0, 3.0)] {
            assert_eq!(y.v_atan_ratio::<FMA>(x), y.atan2(x), "atan_ratio({y}, {x})");
        }
    }
    both_ways!(atan_ratio_within_1_5_ulp_of_libm, atan_ratio);

    fn sin_cos<const FMA: bool>() {
        let mut worst = 0.0f64;
        for u in points(100_000, 3) {
            let x = (u - 0.5) * 2.0 * f64::TRIG_LIMIT * if u < 0.5 { 1e-5 } else { 1.0 };
            let (s, c) = x.v_sin_cos::<FMA>();
            // Absolute error relative to 1 (the functions' scale), as the contract measures.
            worst = worst.max((s - x.sin()).abs().max((c - x.cos()).abs()) / f64::EPSILON);
        }
        assert!(worst <= 1.0, "sin_cos f64 (FMA {FMA}): {worst} eps");
        let mut worst = 0.0f64;
        for u in points(100_000, 4) {
            let x = ((u - 0.5) * 2.0 * f32::TRIG_LIMIT as f64) as f32;
            let (s, c) = x.v_sin_cos::<FMA>();
            let (ws, wc) = (x as f64).sin_cos();
            let e = (s as f64 - ws).abs().max((c as f64 - wc).abs()) / f32::EPSILON as f64;
            worst = worst.max(e);
        }
        assert!(worst <= 1.0, "sin_cos f32 (FMA {FMA}): {worst} eps");
        assert!(
            f64::NAN.v_sin_cos::<FMA>().0.is_nan() && f64::INFINITY.v_sin_cos::<FMA>().1.is_nan()
        );
    }
    both_ways!(sin_cos_within_1_ulp, sin_cos);

    fn sin_small<const FMA: bool>() {
        let (mut abs64, mut rel64, mut abs32) = (0.0f64, 0.0f64, 0.0f64);
        for u in points(200_000, 6) {
            let x = (u - 0.5) * 2.0 * f64::SIN_SMALL_LIMIT * if u < 0.6 { 1.0 } else { 1e-6 };
            let (got, want) = (x.v_sin_small::<FMA>(), x.sin());
            // As `v_sin_cos`: absolute error relative to 1; and relative below pi/4, where
            // the result is the plain polynomial.
            abs64 = abs64.max((got - want).abs() / f64::EPSILON);
            if x.abs() < core::f64::consts::FRAC_PI_4 {
                rel64 = rel64.max(ulps64(got, want));
            }
            let x = x as f32;
            abs32 = abs32.max(
                (x.v_sin_small::<FMA>() as f64 - (x as f64).sin()).abs() / f32::EPSILON as f64,
            );
        }
        println!("sin_small (FMA {FMA}): f64 {abs64} eps, {rel64} ulp below pi/4; f32 {abs32} eps");
        assert!(
            abs64 <= 1.0 && rel64 <= 1.0,
            "sin_small f64 (FMA {FMA}): {abs64} eps, {rel64} ulp"
        );
        assert!(abs32 <= 1.0, "sin_small f32 (FMA {FMA}): {abs32} eps");
        for x in [
            0.0f64,
            -0.0,
            1e-300,
            f64::SIN_SMALL_LIMIT,
            -f64::SIN_SMALL_LIMIT,
        ] {
            assert!(
                (x.v_sin_small::<FMA>() - x.sin()).abs() <= f64::EPSILON,
                "sin_small({x})"
            );
        }
        assert!(f64::NAN.v_sin_small::<FMA>().is_nan());
    }
    both_ways!(sin_small_within_1_ulp, sin_small);

    /// `got` against the f64 `want` in units of the last place of `want` rounded to f32.
    fn ulps32(got: f32, want: f64) -> f64 {
        let w = (want as f32).abs();
        (got as f64 - want).abs() / (f32::from_bits(w.to_bits() + 1) - w) as f64
    }

    fn tiny<const FMA: bool>() {
        // Relative errors over the whole ranges (both signs for the sine; the ratio's terms
        // over eight decades of scale), half the points up to six decades below them, where the
        // polynomial terms fall under the last place.
        let (mut s64, mut s32, mut a64, mut a32) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for w in points(300_000, 7).collect::<Vec<_>>().chunks(3) {
            let scale = if w[2] < 0.5 {
                1.0
            } else {
                10f64.powf(-6.0 * w[2])
            };
            let x = (w[0] * 2.0 - 1.0) * f64::TINY_LIMIT * scale;
            s64 = s64.max(ulps64(x.v_sin_tiny::<FMA>(), x.sin()));
            s32 = s32.max(ulps32(
                (x as f32).v_sin_tiny::<FMA>(),
                (x as f32 as f64).sin(),
            ));
            let d = 10f64.powf(w[1] * 8.0 - 4.0);
            let y = d * w[0] * f64::TINY_RATIO * scale;
            a64 = a64.max(ulps64(y.v_atan_ratio_tiny::<FMA>(d), y.atan2(d)));
            let (y, d) = (y as f32, d as f32);
            a32 = a32.max(ulps32(
                y.v_atan_ratio_tiny::<FMA>(d),
                (y as f64).atan2(d as f64),
            ));
        }
        println!("tiny (FMA {FMA}): sin f64 {s64} f32 {s32}, atan f64 {a64} f32 {a32} ulp");
        assert!(
            s64 <= 1.0 && s32 <= 1.0,
            "sin_tiny (FMA {FMA}): {s64}, {s32} ulp"
        );
        assert!(
            a64 <= 1.5 && a32 <= 1.5,
            "atan_ratio_tiny (FMA {FMA}): {a64}, {a32} ulp"
        );
        assert_eq!(0.0f64.v_sin_tiny::<FMA>(), 0.0);
        assert_eq!(0.0f64.v_atan_ratio_tiny::<FMA>(1.0), 0.0);
    }
    both_ways!(sin_tiny_within_1_ulp_atan_tiny_within_1_5, tiny);

    /// The two exact products agree bit for bit, so the FMA copies of the kernels that use only
    /// them (not the polynomials) give the baseline's results.
    #[test]
    fn two_product_fma_is_dekker() {
        if !has_fma() {
            return;
        }
        let u: Vec<f64> = points(100_000, 5).collect();
        for w in u.chunks(2) {
            let (x, y) = ((w[0] - 0.5) * 1e3, (w[1] - 0.5) * 1e-3);
            let a = crate::exact::two_product::<f64, false>(x, y);
            let b = crate::exact::two_product::<f64, true>(x, y);
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits())
            );
            let (x, y) = (x as f32, y as f32);
            let a = crate::exact::two_product::<f32, false>(x, y);
            let b = crate::exact::two_product::<f32, true>(x, y);
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits())
            );
        }
    }
}
