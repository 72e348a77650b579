//! The plumbing of the polynomials: one multiply-add, fused or not, and Estrin's scheme on it.

use crate::Real;

/// `a x + b`: one fused multiply-add with `FMA` (one rounding), else a product and a sum.
#[inline(always)]
pub(crate) fn madd<T: Real, const FMA: bool>(a: T, x: T, b: T) -> T {
    #[cfg(target_arch = "x86_64")]
    if FMA {
        // SAFETY: FMA is true only in code compiled for the fma feature (see `two_product`).
        #[allow(unsafe_code)]
        return unsafe { a.fused(x, b) };
    }
    a * x + b
}

/// A polynomial given by its coefficients, evaluated at a point: implemented for the coefficient
/// arrays `[T; N]` (highest degree first), whatever their length.
pub trait Poly<T> {
    /// The polynomial at `s`, by Estrin's scheme: neighbouring coefficients paired as
    /// `c_{2i+1} s + c_{2i}`, then the pairs in `s^2`, and so on (depth `log2 N` instead of
    /// Horner's `N`, so that the long chains of the lanes overlap). `FMA` as in [`madd`].
    fn estrin<const FMA: bool>(&self, s: T) -> T;
}

impl<T: Real, const N: usize> Poly<T> for [T; N] {
    // The loops have constant bounds, so they unroll into straight-line code.
    #[inline(always)]
    fn estrin<const FMA: bool>(&self, s: T) -> T {
        let c = self;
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
}
