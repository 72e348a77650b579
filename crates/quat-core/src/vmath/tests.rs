//! The error bounds of the polynomial functions against libm, on both evaluations (plain and
//! FMA), and the exact products' agreement.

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
    assert!(f64::NAN.v_sin_cos::<FMA>().0.is_nan() && f64::INFINITY.v_sin_cos::<FMA>().1.is_nan());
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
        abs32 = abs32
            .max((x.v_sin_small::<FMA>() as f64 - (x as f64).sin()).abs() / f32::EPSILON as f64);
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
