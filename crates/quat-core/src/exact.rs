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

/// True when the whole crate is compiled for FMA (`-C target-feature=+fma` or a `target-cpu` that
/// has it): then the scalar functions use it too. The batch kernels choose per instruction set.
pub(crate) const HW_FMA: bool = cfg!(all(target_arch = "x86_64", target_feature = "fma"));

/// `(p, e)` with `p = fl(x y)` and `p + e = x y` exactly: with `FMA`, `e = fma(x, y, -p)`; without,
/// by Dekker's splitting (Dekker 1971, "A floating-point technique for extending the available
/// precision", Numer. Math. 18). Both are exact, so they give the same bits; FMA takes 2
/// operations instead of 17. Exact while `x y` and the split halves neither overflow nor underflow
/// (here: `|x|, |y|` within `eps^-3` of 1).
///
/// `FMA = true` only in code compiled for the `fma` target feature: the AVX2 and AVX-512 copies of
/// a batch kernel, or [`HW_FMA`].
#[inline(always)]
pub(crate) fn two_product<T: Real, const FMA: bool>(x: T, y: T) -> (T, T) {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        let p = x * y;
        // SAFETY: FMA is true only where the fma feature is enabled (see above).
        #[allow(unsafe_code)]
        return (p, unsafe { x.fused(y, -p) });
    }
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

/// `a b - c d` within about 1.5 ulp of the exact value, however much it cancels (Kahan's
/// difference of products; the exact products come from [`two_product`] instead of an FMA, so
/// the baseline instruction set gets the same result). Same range as [`two_product`].
#[inline(always)]
pub(crate) fn diff_of_products<T: Real>(a: T, b: T, c: T, d: T) -> T {
    let (ph, pl) = two_product::<T, HW_FMA>(a, b);
    let (rh, rl) = two_product::<T, HW_FMA>(c, d);
    (ph - rh) + (pl - rl)
}

/// `a^2 + b^2` as an unevaluated sum `(s, l)` with `|l| <= ulp(s)`: the exact squares of
/// [`two_product`] (same range and `FMA` as there) joined by [`two_sum`]; `s + l` is within about
/// `eps ulp(s)` of the exact value.
#[inline(always)]
pub(crate) fn sum_of_squares<T: Real, const FMA: bool>(a: T, b: T) -> (T, T) {
    let (a2, ea) = two_product::<T, FMA>(a, a);
    let (b2, eb) = two_product::<T, FMA>(b, b);
    let (s, e) = two_sum(a2, b2);
    (s, e + (ea + eb))
}

/// `(s, e)` with `s = fl(a + b)` and `s + e = a + b` exactly (Knuth's TwoSum, no ordering needed).
#[inline(always)]
pub(crate) fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `v 2^-e` with `2^e <= n < 2^(e+1)`, exact (a power-of-two scaling): for `n` the norm or the
/// largest `|component|` of `v`, the result has that size in `[1, 2)` (below 1 only for a
/// subnormal `f64` `n`), so that products of its components neither overflow nor lose bits to
/// underflow. Two factors, because `2^-e` alone may be out of range for `f32`. `n` must be finite
/// and positive.
#[inline]
pub(crate) fn pow2_scale<T: Real, const N: usize>(v: [T; N], n: T) -> [T; N] {
    let e = ((n.to_f64().to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let h = -e / 2;
    let pow2 = |k: i64| T::from_f64(f64::from_bits(((k + 1023) as u64) << 52));
    let (f, g) = (pow2(h), pow2(-e - h));
    v.map(|x| x * f * g)
}
