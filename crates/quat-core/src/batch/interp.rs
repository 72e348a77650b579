//! Batch slerp: `Quat::slerp` over rows, with a `t` per row or one `t` for all.
//!
//! The rows of a group of `GROUP` rows go through a branch-free body that LLVM vectorises across
//! rows (interleaved loads of the `[T; 4]` rows): shortest-path flip by a select, the half
//! angle `alpha = 2 atan2(|b - a|, |b + a|)` with the polynomial `v_atan2`, three sines with
//! `v_sin_cos`, two divisions (not a reciprocal: the weights must be exactly 1 and 0 at `t = 0`
//! and `t = 1`). A group that holds a row the fast body cannot take (non-finite or zero or
//! huge/tiny input, `|t|` so large that `t alpha` leaves the range of `v_sin_cos`) falls back to
//! the scalar [`crate::Quat::slerp`] for that group.

use super::{kernel, same_len, BatchError, Order, LANES};
use crate::Real;

/// True when the fast body computes slerp of these inputs as the scalar path does: `|a|^2` and
/// `|b|^2` normal and far from overflow (so that no norm needs the scalar rescaling; zero and
/// non-finite rows fail), and `(|t| + 1) pi/2 <= TRIG_LIMIT`.
#[inline(always)]
pub(super) fn fast_ok<T: Real>(a: [T; 4], b: [T; 4], t: T) -> bool {
    let lo = T::MIN_POSITIVE / T::EPSILON;
    let hi = T::MAX / T::from_f64(16.0);
    let na = a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3];
    let nb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
    (na > lo) & (na < hi) & (nb > lo) & (nb < hi) & (t.abs() <= T::TRIG_LIMIT * T::HALF - T::ONE)
}

/// The branch-free slerp of one row (components in any one order shared by `a`, `b` and the
/// result): the formula of [`crate::Quat::slerp`] with the polynomial `atan2` and `sin`.
#[inline(always)]
pub(super) fn slerp_lane<T: Real, const FMA: bool>(a: [T; 4], b: [T; 4], t: T) -> [T; 4] {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    let b = if d < T::ZERO {
        [-b[0], -b[1], -b[2], -b[3]]
    } else {
        b
    };
    let m = [b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]];
    let p = [b[0] + a[0], b[1] + a[1], b[2] + a[2], b[3] + a[3]];
    let nm = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3]).sqrt();
    let np = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]).sqrt();
    let alpha = T::TWO * nm.v_atan2::<FMA>(np);
    let s = alpha.v_sin_cos::<FMA>().0;
    let wa = ((T::ONE - t) * alpha).v_sin_cos::<FMA>().0 / s;
    let wb = (t * alpha).v_sin_cos::<FMA>().0 / s;
    let r = [
        a[0] * wa + b[0] * wb,
        a[1] * wa + b[1] * wb,
        a[2] * wa + b[2] * wb,
        a[3] * wa + b[3] * wb,
    ];
    if alpha == T::ZERO {
        a
    } else {
        r
    }
}

/// Rows per fallback group of the slerp loops: several vectors' worth, so that the long
/// polynomial dependency chains of independent vectors overlap.
pub(super) const GROUP: usize = 2 * LANES;

/// The `t` of each row of a slerp: one per row (a slice) or one for all.
trait SlerpT<T>: Copy {
    /// `Ok` when there is a `t` for each of `rows` rows.
    fn check(self, rows: usize) -> Result<(), BatchError>;
    /// The `t` of row `i`.
    fn at(self, i: usize) -> T;
}

impl<T: Real> SlerpT<T> for &[T] {
    #[inline(always)]
    fn check(self, rows: usize) -> Result<(), BatchError> {
        same_len("t", rows, self.len())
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
    fn at(self, _i: usize) -> T {
        self
    }
}

/// The shared loop of [`slerp`] and [`slerp_scalar_t`]: the two inputs and the output, each with
/// its order.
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
    for (n, ((ac, bc), oc)) in a
        .chunks(GROUP)
        .zip(b.chunks(GROUP))
        .zip(out.chunks_mut(GROUP))
        .enumerate()
    {
        let base = n * GROUP;
        let mut t = [T::ZERO; GROUP];
        for (l, tl) in t.iter_mut().enumerate().take(ac.len()) {
            *tl = ts.at(base + l);
        }
        if ac.len() == GROUP {
            let ok = ac
                .iter()
                .zip(bc)
                .zip(&t)
                .fold(true, |ok, ((p, q), &tl)| ok & fast_ok(*p, *q, tl));
            if ok {
                for (((o, p), q), &tl) in oc.iter_mut().zip(ac).zip(bc).zip(&t) {
                    let r =
                        slerp_lane::<T, FMA>(a_order.row_to_wxyz(p), b_order.row_to_wxyz(q), tl);
                    *o = out_order.row_from_wxyz(r);
                }
                continue;
            }
        }
        for (((o, p), q), &tl) in oc.iter_mut().zip(ac).zip(bc).zip(&t) {
            *o = out_order.store(a_order.load(p).slerp(b_order.load(q), tl));
        }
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
    /// `a[i].b[i] < 0`), half angle `alpha = 2 atan2(|b - a|, |b + a|)`,
    /// `(sin((1 - t) alpha) a + sin(t alpha) b) / sin(alpha)`, and `a` when `alpha = 0` (so
    /// `b = +-a` gives `a`, never NaN). Same bounds as the scalar function: rotation error within
    /// 2 eps (2.5 eps for rotations close to 180 degrees apart), `|r|` within 2 eps of 1, exactly
    /// `a[i]` at `t = 0` and exactly `b[i]` (or `-b[i]` after the flip) at `t = 1`; `t` outside
    /// `[0, 1]` extrapolates. Zero or non-finite rows, or a non-finite `t[i]`, give a NaN row.
    /// Each slice has its own [`Order`].
    pub fn slerp(t: &[T]);

    /// `out[i] = slerp(a[i], b[i], t)` with one `t` for every row: [`slerp`] (same conventions and
    /// bounds) without the `t` slice.
    pub fn slerp_scalar_t(t: T);
}
