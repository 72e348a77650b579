//! The constants of the polynomials for `f64` and `f32`, by name, and each type's FMA instruction.
//!
//! The fits' coefficients keep their digits (rounding them to the type is the compiler's job);
//! the Taylor coefficients are `±1/n` and `±1/n!`, rounded by the compiler too.

// The coefficients keep the digits of the fit.
#![allow(clippy::excessive_precision)]

use super::VMath;
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64 as arch;

impl VMath for f64 {
    type Atan = [f64; 14];
    type Sin = [f64; 6];
    type Cos = [f64; 6];
    type AtanTaylor = [f64; 6];
    type SinTaylor = [f64; 5];
    const ATAN: [f64; 14] = [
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
        -0.33333333333333333314,
    ];
    const SIN: [f64; 6] = [
        1.5918129294866608667e-10,
        -2.5051131845003624417e-8,
        2.7557316102552440119e-6,
        -0.00019841269836758574323,
        0.0083333333333309484855,
        -0.16666666666666664624,
    ];
    const COS: [f64; 6] = [
        -1.1382632425521718005e-11,
        2.0876146268403197893e-9,
        -2.7557317271729792882e-7,
        0.000024801587298765687927,
        -0.0013888888888887397237,
        0.041666666666666665389,
    ];
    // atan u = u (1 - u^2/3 + u^4/5 - ...), through u^13.
    const ATAN_TAYLOR: [f64; 6] = [
        1.0 / 13.0,
        -1.0 / 11.0,
        1.0 / 9.0,
        -1.0 / 7.0,
        1.0 / 5.0,
        -1.0 / 3.0,
    ];
    // sin x = x (1 - x^2/6 + x^4/120 - ...), through x^11.
    const SIN_TAYLOR: [f64; 5] = [
        -1.0 / 39916800.0,
        1.0 / 362880.0,
        -1.0 / 5040.0,
        1.0 / 120.0,
        -1.0 / 6.0,
    ];
    const ROUND: f64 = 6755399441055744.0; // 1.5 * 2^52
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    const FRAC_PI_4: f64 = core::f64::consts::FRAC_PI_4;
    const PI_2_PARTS: [f64; 3] = [
        1.5707963267341256,
        6.077100506303966e-11,
        2.0222662487959506e-21,
    ];
    // The hi part has three trailing zero bits.
    const PI_4_PARTS: [f64; 2] = [core::f64::consts::FRAC_PI_4, 3.061616997868383e-17];
    const TRIG_LIMIT: f64 = 1.0e6;
    const SIN_SMALL_LIMIT: f64 = 3.0 * core::f64::consts::FRAC_PI_4;
    const TINY_LIMIT: f64 = 0.125;
    const TINY_RATIO: f64 = 0.0625;

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    #[allow(unsafe_code)]
    unsafe fn fused(self, b: f64, c: f64) -> f64 {
        // One scalar lane; LLVM vectorises the loops around it into packed FMAs.
        // SAFETY: the caller guarantees the fma feature.
        unsafe {
            arch::_mm_cvtsd_f64(arch::_mm_fmadd_sd(
                arch::_mm_set_sd(self),
                arch::_mm_set_sd(b),
                arch::_mm_set_sd(c),
            ))
        }
    }

    #[inline(always)]
    fn quadrant_bits(self) -> (bool, bool) {
        let q = self.to_bits();
        (q & 1 != 0, q & 2 != 0)
    }
}

impl VMath for f32 {
    type Atan = [f32; 7];
    type Sin = [f32; 4];
    type Cos = [f32; 4];
    type AtanTaylor = [f32; 3];
    type SinTaylor = [f32; 2];
    const ATAN: [f32; 7] = [
        -0.03274046897,
        0.06691303999,
        -0.08932458295,
        0.1109779975,
        -0.1428517226,
        0.1999999163,
        -0.3333333331,
    ];
    const SIN: [f32; 4] = [
        2.724992580e-6,
        -0.0001984008674,
        0.008333331875,
        -0.1666666666,
    ];
    const COS: [f32; 4] = [
        -2.730095920e-7,
        2.480060038e-5,
        -0.001388888767,
        0.04166666666,
    ];
    // Through u^7.
    const ATAN_TAYLOR: [f32; 3] = [-1.0 / 7.0, 1.0 / 5.0, -1.0 / 3.0];
    // Through x^5.
    const SIN_TAYLOR: [f32; 2] = [1.0 / 120.0, -1.0 / 6.0];
    const ROUND: f32 = 12582912.0; // 1.5 * 2^23
    const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
    const FRAC_PI_4: f32 = core::f32::consts::FRAC_PI_4;
    const PI_2_PARTS: [f32; 3] = [
        1.57080078125,
        -4.453584551811218e-06,
        -8.705515752716053e-10,
    ];
    // The hi part has 21 significant bits.
    const PI_4_PARTS: [f32; 2] = [0.785398006439209, 1.5695823663008923e-07];
    const TRIG_LIMIT: f32 = 6000.0;
    const SIN_SMALL_LIMIT: f32 = 3.0 * core::f32::consts::FRAC_PI_4;
    const TINY_LIMIT: f32 = 0.125;
    const TINY_RATIO: f32 = 0.0625;

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    #[allow(unsafe_code)]
    unsafe fn fused(self, b: f32, c: f32) -> f32 {
        // SAFETY: the caller guarantees the fma feature.
        unsafe {
            arch::_mm_cvtss_f32(arch::_mm_fmadd_ss(
                arch::_mm_set_ss(self),
                arch::_mm_set_ss(b),
                arch::_mm_set_ss(c),
            ))
        }
    }

    #[inline(always)]
    fn quadrant_bits(self) -> (bool, bool) {
        let q = self.to_bits();
        (q & 1 != 0, q & 2 != 0)
    }
}
