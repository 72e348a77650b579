//! The float trait: what the maths needs of `f32` and `f64`.
//!
//! Elementary functions come from the standard library when the `std` feature is on, and from the
//! pure-Rust [`libm`](https://docs.rs/libm) crate otherwise (feature `libm`). Both give correctly
//! rounded or faithfully rounded results (within 1 ulp), which is what the error bounds of this crate
//! assume.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A real floating-point type: implemented for `f32` and `f64` only.
///
/// ```
/// use quat_core::Real;
/// fn half_angle<T: Real>(x: T) -> T { x * T::HALF }
/// assert_eq!(half_angle(3.0f32), 1.5);
/// ```
pub trait Real:
    sealed::Sealed
    + crate::vmath::VMath
    + Copy
    + Default
    + Debug
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// pi.
    const PI: Self;
    /// pi / 2.
    const FRAC_PI_2: Self;
    /// 2 pi.
    const TAU: Self;
    /// Machine epsilon: the gap between 1 and the next float.
    const EPSILON: Self;
    /// Not a number.
    const NAN: Self;
    /// Positive infinity.
    const INFINITY: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The smallest positive normal value.
    const MIN_POSITIVE: Self;

    /// Converts from `f64`, rounding to nearest.
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine (radians).
    fn sin(self) -> Self;
    /// Cosine (radians).
    fn cos(self) -> Self;
    /// Sine and cosine together.
    fn sin_cos(self) -> (Self, Self);
    /// Tangent (radians).
    fn tan(self) -> Self;
    /// Arc sine.
    fn asin(self) -> Self;
    /// Arc cosine.
    fn acos(self) -> Self;
    /// Arc tangent.
    fn atan(self) -> Self;
    /// Four-quadrant arc tangent of `self / x`, in (-pi, pi].
    fn atan2(self, x: Self) -> Self;
    /// `sqrt(self^2 + y^2)` without undue overflow or underflow.
    fn hypot(self, y: Self) -> Self;
    /// `e^self`.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// `self^y`.
    fn powf(self, y: Self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// Largest integer not above `self`.
    fn floor(self) -> Self;
    /// Nearest integer, ties away from zero.
    fn round(self) -> Self;
    /// True for neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// True for NaN.
    fn is_nan(self) -> bool;
    /// True when the sign bit is set (also for -0.0 and negative NaN).
    fn is_sign_negative(self) -> bool;
    /// Minimum; NaN only when both are NaN.
    fn min(self, other: Self) -> Self;
    /// Maximum; NaN only when both are NaN.
    fn max(self, other: Self) -> Self;
}

/// Methods of [`Real`] that call the function of the same meaning, `$via::f` (an inherent method
/// of the float type, or `libm`): `name` alone calls the function of that name, `name = f` the
/// function `f`.
macro_rules! forward {
    (@callee $via:ident $name:ident) => { $via::$name };
    (@callee $via:ident $name:ident $f:ident) => { $via::$f };
    ($via:ident, (self) -> $ret:ty: $($name:ident $(= $f:ident)?),+) => {
        $(
            #[inline]
            fn $name(self) -> $ret {
                forward!(@callee $via $name $($f)?)(self)
            }
        )+
    };
    ($via:ident, (self, $y:ident) -> $ret:ty: $($name:ident $(= $f:ident)?),+) => {
        $(
            #[inline]
            fn $name(self, $y: Self) -> $ret {
                forward!(@callee $via $name $($f)?)(self, $y)
            }
        )+
    };
}

#[cfg(feature = "std")]
macro_rules! elementary {
    ($t:ident) => {
        forward!($t, (self) -> Self: sqrt, sin, cos, tan, asin, acos, atan, exp, ln, floor, round);
        forward!($t, (self, y) -> Self: atan2, hypot, powf);
        forward!($t, (self) -> (Self, Self): sin_cos);
    };
}

#[cfg(all(not(feature = "std"), feature = "libm"))]
macro_rules! elementary {
    (f32) => {
        forward!(libm, (self) -> Self: sqrt = sqrtf, sin = sinf, cos = cosf, tan = tanf, asin = asinf,
            acos = acosf, atan = atanf, exp = expf, ln = logf, floor = floorf, round = roundf);
        forward!(libm, (self, y) -> Self: atan2 = atan2f, hypot = hypotf, powf = powf);
        elementary!(@sin_cos sinf cosf);
    };
    (f64) => {
        forward!(libm, (self) -> Self: sqrt, sin, cos, tan, asin, acos, atan, exp, ln = log, floor,
            round);
        forward!(libm, (self, y) -> Self: atan2, hypot, powf = pow);
        elementary!(@sin_cos sin cos);
    };
    (@sin_cos $sin:ident $cos:ident) => {
        #[inline]
        fn sin_cos(self) -> (Self, Self) {
            (libm::$sin(self), libm::$cos(self))
        }
    };
}

macro_rules! impl_real {
    ($t:ident) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const PI: Self = core::$t::consts::PI;
            const FRAC_PI_2: Self = core::$t::consts::FRAC_PI_2;
            const TAU: Self = core::$t::consts::TAU;
            const EPSILON: Self = $t::EPSILON;
            const NAN: Self = $t::NAN;
            const INFINITY: Self = $t::INFINITY;
            const MAX: Self = $t::MAX;
            const MIN_POSITIVE: Self = $t::MIN_POSITIVE;

            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            elementary!($t);
            forward!($t, (self) -> Self: abs);
            forward!($t, (self, sign) -> Self: copysign);
            forward!($t, (self) -> bool: is_finite, is_nan, is_sign_negative);
            forward!($t, (self, other) -> Self: min, max);
        }
    };
}

impl_real!(f32);
impl_real!(f64);

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn elementary_functions_agree_with_known_values() {
        assert_eq!(Real::sqrt(4.0f64), 2.0);
        assert_eq!(Real::atan2(1.0f32, 1.0), core::f32::consts::FRAC_PI_4);
        assert_eq!(<f64 as Real>::from_f64(0.1).to_f64(), 0.1);
        assert!(Real::is_nan(Real::sqrt(-1.0f64)));
    }
}
