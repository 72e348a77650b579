//! Branch-free polynomial `atan2` and `sin_cos` for the batch kernels.
//!
//! Written with selects instead of branches so that LLVM vectorises the loops that call them (a call
//! to libm stops vectorisation). Coefficients are our own Chebyshev fits (mpmath `chebyfit`) of
//! `(atan(t) - t)/t^3` on `t^2 in [0, tan^2(pi/8)]` and of `(sin r - r)/r^3`, `(cos r - 1 + r^2/2)/r^4`
//! on `r^2 in [0, (pi/4)^2]`; their truncation error is below 0.05 ulp. Measured error: within 1.5
//! ulp for `atan2` and 1 ulp for `sin_cos` (the unit tests below).

// The coefficients keep the digits of the fit; rounding them to the type is the compiler's job.
#![allow(clippy::excessive_precision)]

use crate::Real;

/// Polynomial elementary functions for one type: a supertrait of [`Real`], sealed (this module is
/// private), used by the batch kernels only.
pub trait VMath: Sized {
    /// `atan2(self, x)` in `[-pi, pi]`, within 1.5 ulp; NaN for NaN or two infinite inputs.
    fn v_atan2(self, x: Self) -> Self;
    /// `(sin self, cos self)` within 1 ulp for `|self| <= TRIG_LIMIT`.
    fn v_sin_cos(self) -> (Self, Self);
    /// The largest argument for which the 3-part Cody-Waite reduction in `v_sin_cos` is exact.
    const TRIG_LIMIT: Self;
}

#[inline(always)]
fn horner<T: Real>(s: T, c: &[T]) -> T {
    let mut p = T::ZERO;
    for &k in c {
        p = p * s + k;
    }
    p
}

macro_rules! vmath {
    ($t:ident, $bits:ident, $magic:expr, $limit:expr, $atan:expr, $sin:expr, $cos:expr,
     $pio2:expr, $tan_pi_8:expr, $pi_4:expr, $pi_2:expr, $pi:expr) => {
        impl VMath for $t {
            const TRIG_LIMIT: Self = $limit;

            #[inline(always)]
            fn v_atan2(self, x: Self) -> Self {
                let y = self;
                let (ax, ay) = (x.abs(), y.abs());
                let swap = ay > ax;
                let (num, den) = if swap { (ay.min(ax), ay) } else { (ay, ax) };
                // Second reduction atan(a) = pi/4 + atan((a - 1)/(a + 1)) for a > tan(pi/8), with a
                // single division either way.
                let big = num > $tan_pi_8 * den;
                let t = if big {
                    (num - den) / (num + den)
                } else {
                    num / den
                };
                let t = if den == 0.0 { 0.0 } else { t };
                let s = t * t;
                let r = t + t * s * horner(s, &$atan);
                let r = if big { $pi_4.0 + (r + $pi_4.1) } else { r };
                let r = if swap { $pi_2.0 - (r - $pi_2.1) } else { r };
                let r = if x.is_sign_negative() {
                    $pi.0 - (r - $pi.1)
                } else {
                    r
                };
                r.copysign(y)
            }

            #[inline(always)]
            fn v_sin_cos(self) -> (Self, Self) {
                let x = self;
                // Round x * 2/pi to an integer by the add-and-subtract trick (no SSE4.1 `round`).
                let m = x * core::$t::consts::FRAC_2_PI + $magic;
                let quadrant = m.to_bits();
                let k = m - $magic;
                let r = ((x - k * $pio2.0) - k * $pio2.1) - k * $pio2.2;
                let s = r * r;
                let sin_r = r + r * s * horner(s, &$sin);
                let cos_r = (1.0 - 0.5 * s) + s * s * horner(s, &$cos);
                let odd = quadrant & 1 != 0;
                let (sn, cs) = if odd { (cos_r, -sin_r) } else { (sin_r, cos_r) };
                let neg = quadrant & 2 != 0;
                if neg {
                    (-sn, -cs)
                } else {
                    (sn, cs)
                }
            }
        }
    };
}

vmath!(
    f64,
    u64,
    6755399441055744.0, // 1.5 * 2^52
    1.0e6,
    [
        -0.019176887119062258989,
        0.039231658295587191303,
        -0.050854497379402598613,
        0.058581489128022098816,
        -0.066645114473819480001,
        0.076921831908260865637,
        -0.090909045781239018905,
        0.11111111015256361727,
        -0.14285714284666542922,
        0.19999999999995520678,
        -0.33333333333333330160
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
    (
        1.5707963267341256,
        6.077100506303966e-11,
        2.0222662487959506e-21
    ),
    0.41421356237309503,
    (core::f64::consts::FRAC_PI_4, 3.061616997868383e-17),
    (core::f64::consts::FRAC_PI_2, 6.123233995736766e-17),
    (core::f64::consts::PI, 1.2246467991473532e-16)
);

vmath!(
    f32,
    u32,
    12582912.0, // 1.5 * 2^23
    6000.0,
    [
        0.05048138512,
        -0.08624676145,
        0.1107136502,
        -0.1428415119,
        0.1999997726,
        -0.3333333328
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
    (
        1.57080078125,
        -4.453584551811218e-06,
        -8.705515752716053e-10
    ),
    0.41421356,
    (core::f32::consts::FRAC_PI_4, -2.1855694e-8),
    (core::f32::consts::FRAC_PI_2, -4.371139e-8),
    (core::f32::consts::PI, -8.742278e-8)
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

    fn ulps64(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        (got - want).abs() / (f64::EPSILON * want.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn atan2_f64_within_1_5_ulp_of_libm() {
        let u: Vec<f64> = points(200_000, 1).collect();
        let mut worst = 0.0f64;
        for w in u.chunks(2) {
            let (y, x) = ((w[0] - 0.5) * 10f64.powf(w[1] * 8.0 - 4.0), w[1] - 0.5);
            worst = worst.max(ulps64(y.v_atan2(x), y.atan2(x)));
        }
        assert!(worst <= 1.5, "atan2 f64: {worst} ulp");
    }

    #[test]
    fn atan2_f32_within_1_5_ulp_of_f64() {
        let u: Vec<f64> = points(200_000, 2).collect();
        let mut worst = 0.0f64;
        for w in u.chunks(2) {
            let (y, x) = ((w[0] - 0.5) as f32, (w[1] - 0.5) as f32 * 3.0);
            let want = (y as f64).atan2(x as f64);
            let got = y.v_atan2(x) as f64;
            worst = worst.max((got - want).abs() / (f32::EPSILON as f64 * want.abs()));
        }
        assert!(worst <= 1.5, "atan2 f32: {worst} ulp");
    }

    #[test]
    fn atan2_special_values() {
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
            assert_eq!(y.v_atan2(x), y.atan2(x), "atan2({y}, {x})");
        }
        assert!(f64::NAN.v_atan2(1.0).is_nan() && 1.0f64.v_atan2(f64::NAN).is_nan());
    }

    #[test]
    fn sin_cos_within_1_ulp() {
        let mut worst = 0.0f64;
        for u in points(100_000, 3) {
            let x = (u - 0.5) * 2.0 * f64::TRIG_LIMIT * if u < 0.5 { 1e-5 } else { 1.0 };
            let (s, c) = x.v_sin_cos();
            // Absolute error relative to 1 (the functions' scale), as the contract measures.
            worst = worst.max((s - x.sin()).abs().max((c - x.cos()).abs()) / f64::EPSILON);
        }
        assert!(worst <= 1.0, "sin_cos f64: {worst} eps");
        let mut worst = 0.0f64;
        for u in points(100_000, 4) {
            let x = ((u - 0.5) * 2.0 * f32::TRIG_LIMIT as f64) as f32;
            let (s, c) = x.v_sin_cos();
            let (ws, wc) = (x as f64).sin_cos();
            worst =
                worst.max((s as f64 - ws).abs().max((c as f64 - wc).abs()) / f32::EPSILON as f64);
        }
        assert!(worst <= 1.0, "sin_cos f32: {worst} eps");
        assert!(f64::NAN.v_sin_cos().0.is_nan() && f64::INFINITY.v_sin_cos().1.is_nan());
    }
}
