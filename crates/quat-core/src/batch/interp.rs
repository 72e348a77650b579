//! Batch slerp: `Quat::slerp` over rows, with a `t` per row or one `t` for all.
//!
//! The rows of a group of `GROUP` rows are turned into component arrays and go through a
//! branch-free body that LLVM vectorises across rows, with the scalar function's formula:
//! shortest-path flip by a select, the half angle `alpha = 2 atan(|b - a| / |b + a|)` (the
//! ratio as `sqrt(|b - a|^2 |b + a|^2) / |b + a|^2`: one square root), the three sines
//! `sin alpha`, `sin((1 - t) alpha)` and `sin(t alpha)`, and divisions by `sin alpha` (not a
//! reciprocal: the weights must be exactly 1 and 0 at `t = 0` and `t = 1`). The range of a
//! group's angles picks the polynomials ([`Trig`]): the Taylor ones for the small steps of a
//! smooth log, one-step reductions while every `t` is in `[0, 1]`, the full `v_sin_cos`. A
//! group that holds a row the fast body cannot take (non-finite or zero or huge/tiny input, `|t|`
//! so large that `t alpha` leaves the range of `v_sin_cos`) falls back to the scalar
//! [`crate::Quat::slerp`] for that group.

use super::groups::GROUP;
use super::soa::{from_soa, row, to_soa, Soa};
use super::{kernel, same_len, BatchError, Order};
use crate::vmath::madd;
use crate::Real;

/// True when the fast body computes slerp of these inputs as the scalar path does: `|a|^2` and
/// `|b|^2` between `sqrt(MIN_POSITIVE) / eps` and `sqrt(MAX) / 16`, so that no norm needs the
/// scalar rescaling and the product `|b - a|^2 |b + a|^2` neither overflows nor loses digits to
/// underflow (zero and non-finite rows fail), and `(|t| + 1) pi/2 <= TRIG_LIMIT`.
#[inline(always)]
fn fast_ok<T: Real, const FMA: bool>(a: [T; 4], b: [T; 4], t: T) -> bool {
    let lo = T::MIN_POSITIVE.sqrt() / T::EPSILON;
    let hi = T::MAX.sqrt() / T::from_f64(16.0);
    // For a range test the norms' rounding does not matter: fused where that is cheaper.
    let norm2 = |q: [T; 4]| {
        let s = madd::<T, FMA>(q[1], q[1], q[0] * q[0]);
        madd::<T, FMA>(q[3], q[3], madd::<T, FMA>(q[2], q[2], s))
    };
    let (na, nb) = (norm2(a), norm2(b));
    (na > lo) & (na < hi) & (nb > lo) & (nb < hi) & (t.abs() <= T::TRIG_LIMIT * T::HALF - T::ONE)
}

/// Which body computes a full group as the scalar function does: `Some(unit)` when every row
/// passes [`fast_ok`], `unit` when moreover every `t` is in `[0, 1]` (see [`sine`]); `None` when
/// a row needs the scalar function.
#[inline(always)]
pub(super) fn fast_body<T: Real, const FMA: bool>(
    a: &Soa<T>,
    b: &Soa<T>,
    t: &[T; GROUP],
) -> Option<bool> {
    // Flags or-ed over the rows (bit 1: not fast, bit 0: `t` outside [0, 1]), one vector OR per
    // vector of rows; `bool &=` packed each vector's mask to bytes first (the test took 7% of
    // the time of a slerp, f64 AVX2).
    let mut flags = 0u32;
    for (l, &tl) in t.iter().enumerate() {
        let fast = fast_ok::<T, FMA>(row(a, l), row(b, l), tl);
        let unit = (tl >= T::ZERO) & (tl <= T::ONE);
        flags |= if fast { 0 } else { 2 } | if unit { 0 } else { 1 };
    }
    match flags {
        0 => Some(true),
        1 => Some(false),
        _ => None,
    }
}

/// The branch-free slerp of one group of [`GROUP`] rows in component arrays: the formula of
/// [`crate::Quat::slerp`] with the polynomial `atan` and `sin`, in stages, each a short loop of
/// independent iterations, so that the out-of-order core overlaps the rows' long dependency
/// chains (square root, division, polynomials). One loop body per row, on the rows as stored,
/// was 1.4x slower (f32, AVX2); the flip's sign, the two lengths and the half angle in one loop
/// took 8% longer than in three, whose shorter chains let more rows overlap. `UNIT`: every `t`
/// is in `[0, 1]`; the angles' range then picks the polynomials ([`Trig`]).
#[inline(always)]
pub(super) fn slerp_group<T: Real, const FMA: bool, const UNIT: bool>(
    a: &Soa<T>,
    b: &Soa<T>,
    t: &[T; GROUP],
    out: &mut Soa<T>,
) {
    // The flip as a sign, folded into b's weight below (negating the product is exact): no
    // flipped copy of b.
    let mut sign = [T::ZERO; GROUP];
    let (mut y, mut x) = ([T::ZERO; GROUP], [T::ZERO; GROUP]);
    for l in 0..GROUP {
        let d = a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l] + a[3][l] * b[3][l];
        sign[l] = if d < T::ZERO { -T::ONE } else { T::ONE };
    }
    for l in 0..GROUP {
        let (mut nm, mut np) = (T::ZERO, T::ZERO);
        for c in 0..4 {
            let bc = sign[l] * b[c][l];
            nm += (bc - a[c][l]) * (bc - a[c][l]);
            np += (bc + a[c][l]) * (bc + a[c][l]);
        }
        // alpha/2 = atan(|b - a| / |b + a|) with the ratio as y / x: one square root instead
        // of two (faster), and no less accurate (the band maxima within 0.2 eps of the two
        // roots', at 100,000 cases per band).
        (y[l], x[l]) = ((nm * np).sqrt(), np);
    }
    // The ratio within `TINY_RATIO` in every row (flags or-ed as integers, as in `fast_body`).
    let mut wide = 0u32;
    for l in 0..GROUP {
        wide |= u32::from(y[l] > T::TINY_RATIO * x[l]);
    }
    let half = (&sign, &y, &x);
    match (UNIT, wide) {
        (true, 0) => weigh::<T, FMA, Tiny>(a, b, t, half, out),
        (true, _) => weigh::<T, FMA, Unit>(a, b, t, half, out),
        _ => weigh::<T, FMA, Any>(a, b, t, half, out),
    }
}

/// The rest of [`slerp_group`] from the flip's sign and the half angle's ratio `y / x`: the
/// angle, the weights and the result, with the polynomials of `R`.
#[inline(always)]
fn weigh<T: Real, const FMA: bool, R: Trig>(
    a: &Soa<T>,
    b: &Soa<T>,
    t: &[T; GROUP],
    (sign, y, x): (&[T; GROUP], &[T; GROUP], &[T; GROUP]),
    out: &mut Soa<T>,
) {
    let mut alpha = [T::ZERO; GROUP];
    for l in 0..GROUP {
        // Without the quotient's correction (5% faster): every sine below takes the same
        // `alpha`, so an ulp in it moves the weights consistently, and the bands' maxima were
        // unchanged at 100,000 cases each.
        alpha[l] = T::TWO * R::atan_ratio::<T, FMA>(y[l], x[l]);
    }
    // Three sines, as the scalar function. The two-sine form `wa = cos t alpha - cos alpha wb`
    // was 4% faster in f64 but reached 2.6 eps for rotations over 2 rad apart (three sines: 2.3)
    // and 2.0 below (1.5), at 100,000 cases per band. `sin alpha` without a polynomial, as
    // `2 sqrt(nm np) / (nm + np)` (`sin(2 atan r) = 2 r / (1 + r^2)`) with one reciprocal for
    // both weights, was 12% faster, but its rounding and the atan's no longer cancel in the
    // weights' common factor: `|r|` reached 2.33 eps beyond the inputs' (2.03 from the atan's
    // reduced ratio; bound 2, three sines 1.79), and correcting for the rounding of `alpha` cost
    // the whole gain.
    let mut sa = [T::ZERO; GROUP];
    let (mut wa, mut wb) = ([T::ZERO; GROUP], [T::ZERO; GROUP]);
    for l in 0..GROUP {
        sa[l] = R::sin::<T, FMA>(alpha[l]);
    }
    for l in 0..GROUP {
        wa[l] = R::sin::<T, FMA>((T::ONE - t[l]) * alpha[l]) / sa[l];
    }
    for l in 0..GROUP {
        wb[l] = sign[l] * (R::sin::<T, FMA>(t[l] * alpha[l]) / sa[l]);
    }
    for c in 0..4 {
        for l in 0..GROUP {
            let r = a[c][l] * wa[l] + b[c][l] * wb[l];
            out[c][l] = if alpha[l] == T::ZERO { a[c][l] } else { r };
        }
    }
}

/// The polynomials of a group's half angle and sines, by the range of its angles. The half
/// angle `alpha` is in `[0, pi/2]` (after the flip `|b - a| <= |b + a|`, to within rounding).
trait Trig {
    /// `atan(y / x)`, for `0 <= y <= x` (to within rounding).
    #[inline(always)]
    fn atan_ratio<T: Real, const FMA: bool>(y: T, x: T) -> T {
        y.v_atan_ratio::<FMA>(x)
    }
    /// `sin x` for the group's angles.
    fn sin<T: Real, const FMA: bool>(x: T) -> T;
}

/// Any `t` (an extrapolating group): angles up to `TRIG_LIMIT`, by `v_sin_cos`.
struct Any;

/// Every `t` in `[0, 1]`: all three angles in `[0, pi/2]`, by `v_sin_small` (about half the
/// work of `v_sin_cos`; band maxima unchanged at 100,000 cases per band).
struct Unit;

/// Every `t` in `[0, 1]` and every ratio `y / x` at most `TINY_RATIO` (1/16: rotations up to
/// 0.25 rad apart, the steps of any smooth log): angles up to 1/8, by the Taylor polynomials
/// `v_atan_ratio_tiny` and `v_sin_tiny`, with no reduction and one polynomial per sine; band
/// maxima unchanged at 100,000 cases per band.
struct Tiny;

impl Trig for Any {
    #[inline(always)]
    fn sin<T: Real, const FMA: bool>(x: T) -> T {
        x.v_sin_cos::<FMA>().0
    }
}

impl Trig for Unit {
    #[inline(always)]
    fn sin<T: Real, const FMA: bool>(x: T) -> T {
        x.v_sin_small::<FMA>()
    }
}

impl Trig for Tiny {
    #[inline(always)]
    fn atan_ratio<T: Real, const FMA: bool>(y: T, x: T) -> T {
        y.v_atan_ratio_tiny::<FMA>(x)
    }
    #[inline(always)]
    fn sin<T: Real, const FMA: bool>(x: T) -> T {
        x.v_sin_tiny::<FMA>()
    }
}

/// The `t` of each row of a slerp: one per row (a slice) or one for all.
trait SlerpT<T>: Copy {
    /// `Ok` when there is a `t` for each of `rows` rows.
    fn check(self, rows: usize) -> Result<(), BatchError>;
    /// The `t` of the rows of full group `n` into `t`.
    fn group(self, n: usize, t: &mut [T; GROUP]);
    /// The `t` of row `i`.
    fn at(self, i: usize) -> T;
}

impl<T: Real> SlerpT<T> for &[T] {
    #[inline(always)]
    fn check(self, rows: usize) -> Result<(), BatchError> {
        same_len("t", rows, self.len())
    }
    #[inline(always)]
    fn group(self, n: usize, t: &mut [T; GROUP]) {
        if let Some(g) = self.as_chunks::<GROUP>().0.get(n) {
            *t = *g;
        }
    }
    #[inline(always)]
    fn at(self, i: usize) -> T {
        self[i]
    }
}

impl<T: Real> SlerpT<T> for T {
    #[inline(always)]
    fn check(self, _rows: usize) -> Result<(), BatchError> {
        Ok(())
    }
    #[inline(always)]
    fn group(self, _n: usize, t: &mut [T; GROUP]) {
        *t = [self; GROUP];
    }
    #[inline(always)]
    fn at(self, _i: usize) -> T {
        self
    }
}

/// The shared loop of [`slerp`] and [`slerp_scalar_t`]: the two inputs and the output, each with
/// its order. Full groups as arrays, so that every loop over a group has a constant trip count
/// (as slices of checked length, the transpositions and the copy of `t` kept scalar remainder
/// loops that took 4% of the time).
#[inline(always)]
fn slerp_rows<T: Real, const FMA: bool>(
    (a, a_order): (&[[T; 4]], Order),
    (b, b_order): (&[[T; 4]], Order),
    ts: impl SlerpT<T>,
    (out, out_order): (&mut [[T; 4]], Order),
) -> Result<(), BatchError> {
    same_len("b", a.len(), b.len())?;
    ts.check(a.len())?;
    same_len("out", a.len(), out.len())?;
    let one = |o: &mut [T; 4], p: &[T; 4], q: &[T; 4], t: T| {
        *o = out_order.store(a_order.load(p).slerp(b_order.load(q), t));
    };
    let ((ag, ar), (bg, br)) = (a.as_chunks::<GROUP>(), b.as_chunks::<GROUP>());
    let (og, or) = out.as_chunks_mut::<GROUP>();
    if !ag.is_empty() {
        let (mut t, [mut ra, mut rb, mut ro]) = ([T::ZERO; GROUP], <[Soa<T>; 3]>::default());
        for (n, ((ac, bc), oc)) in ag.iter().zip(bg).zip(og.iter_mut()).enumerate() {
            ts.group(n, &mut t);
            // The range test on the component arrays too: the rows are transposed once.
            to_soa(ac, a_order, &mut ra);
            to_soa(bc, b_order, &mut rb);
            match fast_body::<T, FMA>(&ra, &rb, &t) {
                Some(true) => slerp_group::<T, FMA, true>(&ra, &rb, &t, &mut ro),
                Some(false) => slerp_group::<T, FMA, false>(&ra, &rb, &t, &mut ro),
                None => {
                    for (((o, p), q), &tl) in oc.iter_mut().zip(ac).zip(bc).zip(&t) {
                        one(o, p, q, tl);
                    }
                    continue;
                }
            }
            from_soa(&ro, oc, out_order);
        }
    }
    let base = ag.len() * GROUP;
    for (i, ((o, p), q)) in or.iter_mut().zip(ar).zip(br).enumerate() {
        one(o, p, q, ts.at(base + i));
    }
    Ok(())
}

/// Defines the public slerp kernels, which differ in the type of `t`, each [`slerp_rows`]
/// compiled per instruction set.
macro_rules! slerp_kernels {
    ($($(#[$meta:meta])* pub fn $name:ident(t: $t:ty);)+) => {$(
        kernel! {
            $(#[$meta])*
            pub fn $name<T: Real>(
                a: &[[T; 4]],
                a_order: Order,
                b: &[[T; 4]],
                b_order: Order,
                t: $t,
                out: &mut [[T; 4]],
                out_order: Order,
            ) -> Result<(), BatchError> {
                slerp_rows::<T, FMA>((a, a_order), (b, b_order), t, (out, out_order))
            }
        }
    )+};
}

slerp_kernels! {
    /// `out[i] = slerp(a[i], b[i], t[i])`, as [`crate::Quat::slerp`]: shortest path (`b[i]` negated when
    /// `a[i].b[i] < 0`), half angle `alpha = 2 atan(|b - a| / |b + a|)`,
    /// `(sin((1 - t) alpha) a + sin(t alpha) b) / sin(alpha)`, and `a` when `alpha = 0` (so
    /// `b = +-a` gives `a`, never NaN). Same bounds as the scalar function: rotation error within
    /// 2 eps (2.5 eps for rotations over 2 rad apart), `|r|` within 2 eps of 1 beyond the inputs'
    /// own `| |q| - 1 |`, exactly `a[i]` at `t = 0` and exactly `b[i]` (or `-b[i]` after the
    /// flip) at `t = 1`; `t` outside `[0, 1]` extrapolates. Zero or non-finite rows, or a
    /// non-finite `t[i]`, give a NaN row. Each slice has its own [`Order`].
    pub fn slerp(t: &[T]);

    /// `out[i] = slerp(a[i], b[i], t)` with one `t` for every row: [`slerp`] (same conventions and
    /// bounds) without the `t` slice.
    pub fn slerp_scalar_t(t: T);
}
