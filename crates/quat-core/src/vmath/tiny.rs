//! The Taylor polynomials of the small arguments: no reduction, one polynomial each.

use super::poly::Poly;
use crate::Real;

/// `atan(y / x)` for `0 <= y <= TINY_RATIO x`: see [`super::VMath::v_atan_ratio_tiny`].
#[inline(always)]
pub(super) fn atan_ratio_tiny<T: Real, const FMA: bool>(y: T, x: T) -> T {
    let u = y / x;
    let s = u * u;
    u + u * s * T::ATAN_TAYLOR.estrin::<FMA>(s)
}

/// `sin x` for `|x| <= TINY_LIMIT`: see [`super::VMath::v_sin_tiny`].
#[inline(always)]
pub(super) fn sin_tiny<T: Real, const FMA: bool>(x: T) -> T {
    let s = x * x;
    x + x * s * T::SIN_TAYLOR.estrin::<FMA>(s)
}
