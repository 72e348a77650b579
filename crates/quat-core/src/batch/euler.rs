//! Batch Euler angles, all 24 conventions: `Quat::to_euler` and `Quat::from_euler` over rows.
//!
//! The same Bernardes & Viollet 2022 method as the scalar path, written branch-free (the
//! polynomial `atan2` of `vmath`) so that rows are processed in vector lanes. A lane group that
//! holds a non-finite row, a norm outside the safe range or a row at gimbal lock falls back to the
//! scalar function for that group, so every row meets the scalar bounds.

use super::groups::{E2Q_LANES, EULER_GROUP};
use super::soa::{row, to_soa, Soa};
use super::{kernel, same_len, BatchError, Order};
use crate::convert::euler::{cyclic, third_axis, wrap, Axis, EulerPlan};
use crate::exact::{sum_of_squares, two_sum};
use crate::vmath::VMath;
use crate::{EulerSeq, Frame, Quat, Real};

/// Index of an axis in a `[w, x, y, z]` row.
const fn slot(a: Axis) -> usize {
    match a {
        Axis::X => 1,
        Axis::Y => 2,
        Axis::Z => 3,
    }
}

/// One lane group in component arrays (structure of arrays, so that the lane loop vectorises):
/// the Bernardes & Viollet decomposition of `Quat::try_to_euler`, branch-free, from the permuted
/// components `(a, b, c, d)`, for rows away from gimbal lock. Outputs the extrinsic
/// `(first, middle, third)` and the lock flags; a locked row's angles are not the locked
/// convention's, so the caller redoes a group with a locked row by the scalar function (the
/// locked rows' own atan2 would cost every row a fourth polynomial).
///
/// The middle angle comes from the squared lengths `A = a^2 + b^2`, `C = c^2 + d^2` (exact
/// products): with `phi = atan2(sqrt C, sqrt A)`, `cos 2 phi = (A - C)/(A + C)` and
/// `sin 2 phi = 2 sqrt(AC)/(A + C)`, so the middle angle `2 phi` (proper) is
/// `atan2(2 sqrt(AC), A - C)` and `2 phi - pi/2` (Tait-Bryan) is `atan2(C - A, 2 sqrt(AC))`. `A - C`
/// is nearly exact however much it cancels; `sqrt(AC)` is within about 1.25 ulp, which moves the
/// angle by at most half of that. One square root and no division, where two accurate lengths
/// cost two of each; and more accurate: 1.43 eps worst in the long bands against 1.70 for
/// `2 atan2(|(c, d)|, |(a, b)|)`.
#[inline(always)]
fn group<T: Real, const PROPER: bool, const FMA: bool>(
    e: T,
    abcd: &[[T; EULER_GROUP]; 4],
    out: &mut [[T; EULER_GROUP]; 3],
    locked: &mut [bool; EULER_GROUP],
) {
    // The lock test on squares: (eps/2)^2, doubled so that a row near the threshold is flagged
    // and redone by the scalar function, which decides it.
    let tol2 = T::EPSILON * T::EPSILON * T::HALF;
    for l in 0..EULER_GROUP {
        let (a, b, c, d) = (abcd[0][l], abcd[1][l], abcd[2][l], abcd[3][l]);
        let (ab2, ab2_lo) = sum_of_squares::<T, FMA>(a, b);
        let (cd2, cd2_lo) = sum_of_squares::<T, FMA>(c, d);
        let (x, x_lo) = two_sum(ab2, -cd2);
        let diff = x + (x_lo + (ab2_lo - cd2_lo));
        let (ab2, cd2) = (ab2 + ab2_lo, cd2 + cd2_lo);
        let y = T::TWO * (ab2 * cd2).sqrt();
        let middle = if PROPER {
            y.v_atan2::<FMA, true>(diff)
        } else {
            (-diff).v_atan2::<FMA, true>(y)
        };
        let lock = (cd2 <= tol2 * ab2) | (ab2 <= tol2 * cd2);
        // The middle angle's atan2 keeps the quotient's correction: its bound (2 eps) is the
        // tightest. The outer angles skip it (f32 11% faster): they enter only the round trip
        // (5 eps; worst 3.6 measured either way).
        let first = (b * c - a * d).v_atan2::<FMA, false>(a * c + b * d);
        let third = (b * c + a * d).v_atan2::<FMA, false>(a * c - b * d);
        let third = if PROPER { third } else { e * third };
        out[0][l] = wrap(first);
        out[1][l] = middle;
        out[2][l] = wrap(third);
        locked[l] = lock;
    }
}

/// The permuted components `(a, b, c, d)` of the plan, from a lane group in component arrays:
/// the plan's axes pick whole arrays, so the loop is plain vector arithmetic.
#[inline(always)]
fn permuted<T: Real>(p: &EulerPlan, s: &Soa<T, EULER_GROUP>, abcd: &mut [[T; EULER_GROUP]; 4]) {
    let e = if p.positive { T::ONE } else { -T::ONE };
    let (w, qi, qj, qk) = (&s[0], &s[slot(p.i)], &s[slot(p.j)], &s[slot(p.k)]);
    for l in 0..EULER_GROUP {
        let k = e * qk[l];
        let (a, b, c, d) = if p.proper {
            (w[l], qi[l], qj[l], k)
        } else {
            (w[l] - qj[l], qi[l] + k, qj[l] + w[l], k - qi[l])
        };
        (abcd[0][l], abcd[1][l], abcd[2][l], abcd[3][l]) = (a, b, c, d);
    }
}

/// The working arrays of one lane group: made at a call's first full group and overwritten by
/// every group (fresh arrays per group cost three memsets of 0.75 to 1 KB, 6% of the f64 kernel's
/// time; a call shorter than a group makes none).
struct Scratch<T> {
    rows: Soa<T, EULER_GROUP>,
    abcd: [[T; EULER_GROUP]; 4],
    angles: [[T; EULER_GROUP]; 3],
}

impl<T: Real> Scratch<T> {
    fn new() -> Self {
        Scratch {
            rows: [[T::ZERO; EULER_GROUP]; 4],
            abcd: [[T::ZERO; EULER_GROUP]; 4],
            angles: [[T::ZERO; EULER_GROUP]; 3],
        }
    }
}

/// The fast path over one full lane group, for the plan's kind of sequence. False, with nothing
/// written, when a row is outside the fast range ([`in_fast_range`]).
#[inline(always)]
fn fast_group<T: Real, const FMA: bool>(
    p: &EulerPlan,
    order: Order,
    rows: &[[T; 4]],
    out: &mut [[T; 3]],
    w: &mut Scratch<T>,
    locked: &mut [bool; EULER_GROUP],
) -> bool {
    to_soa(rows, order, &mut w.rows);
    // A plain loop: `Iterator::fold` here stayed a call, compiled without the kernel's features.
    let mut ok = true;
    for l in 0..EULER_GROUP {
        ok &= in_fast_range(&row(&w.rows, l));
    }
    if !ok {
        return false;
    }
    let e = if p.positive { T::ONE } else { -T::ONE };
    permuted(p, &w.rows, &mut w.abcd);
    if p.proper {
        group::<T, true, FMA>(e, &w.abcd, &mut w.angles, locked);
    } else {
        group::<T, false, FMA>(e, &w.abcd, &mut w.angles, locked);
    }
    let ang = &w.angles;
    for (l, o) in out.iter_mut().enumerate().take(EULER_GROUP) {
        *o = if p.intrinsic {
            [ang[2][l], ang[1][l], ang[0][l]]
        } else {
            [ang[0][l], ang[1][l], ang[2][l]]
        };
    }
    true
}

/// True when the branch-free path applies to this row: finite, and `|q|^2` below
/// `sqrt(MAX) eps` and above `sqrt(MIN_POSITIVE) / eps^2`, where the product `AC` of the middle
/// angle neither overflows nor, away from gimbal lock, loses bits to underflow (f64: about 3e-123
/// to 3e138; f32: 8e-6 to 2e12). The scalar path takes the other rows.
#[inline(always)]
fn in_fast_range<T: Real>(q: &[T; 4]) -> bool {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    let e2 = T::EPSILON * T::EPSILON;
    n2 < T::MAX.sqrt() * T::EPSILON && n2 > T::MIN_POSITIVE.sqrt() / e2
}

kernel! {
    /// `out[i]` = the Euler angles of `q[i]` in convention `seq` ([`crate::Quat::to_euler`]: same
    /// ranges, gimbal rule and bounds: middle angle 2 eps, round trip 5 eps). When `gimbal` is
    /// given, `gimbal[i]` tells whether row `i` is at gimbal lock. Returns the number of locked
    /// rows. NaN rows give NaN angles (not locked).
    pub fn quat_to_euler<T: Real>(
        q: &[[T; 4]],
        order: Order,
        seq: EulerSeq,
        out: &mut [[T; 3]],
        gimbal: Option<&mut [bool]>,
    ) -> Result<usize, BatchError> {
        same_len("out", q.len(), out.len())?;
        if let Some(g) = &gimbal {
            same_len("gimbal", q.len(), g.len())?;
        }
        let plan = EulerPlan::new(seq);
        let mut scratch = None;
        let mut flags = [false; EULER_GROUP];
        let mut locked = 0usize;
        let mut gimbal = gimbal;
        for (n, (qc, oc)) in q.chunks(EULER_GROUP).zip(out.chunks_mut(EULER_GROUP)).enumerate() {
            let fast = qc.len() == EULER_GROUP && {
                let w = scratch.get_or_insert_with(Scratch::new);
                fast_group::<T, FMA>(&plan, order, qc, oc, w, &mut flags)
            };
            if !fast || flags.iter().any(|&f| f) {
                for ((o, f), r) in oc.iter_mut().zip(flags.iter_mut()).zip(qc) {
                    (*o, *f) = order.load(r).to_euler(seq);
                }
            }
            let flags = &flags[..qc.len()];
            locked += flags.iter().filter(|&&f| f).count();
            if let Some(g) = gimbal.as_deref_mut() {
                g[n * EULER_GROUP..n * EULER_GROUP + qc.len()].copy_from_slice(flags);
            }
        }
        Ok(locked)
    }
}

/// `(s, c)` of half the angles of one lane group (in intrinsic order), in f64, component arrays.
#[inline(always)]
fn half_sin_cos<T: Real, const FMA: bool>(
    angles: &[[T; 3]],
    reversed: bool,
) -> [[[f64; E2Q_LANES]; 2]; 3] {
    let mut sc = [[[0.0; E2Q_LANES]; 2]; 3];
    for (l, a) in angles.iter().enumerate().take(E2Q_LANES) {
        let a = if reversed { [a[2], a[1], a[0]] } else { *a };
        for k in 0..3 {
            let (s, c) = (a[k].to_f64() * 0.5).v_sin_cos::<FMA>();
            sc[k][0][l] = s;
            sc[k][1][l] = c;
        }
    }
    sc
}

/// The product `(c1 + s1 e_i)(c2 + s2 e_j)(c3 + s3 e_k)` of one lane group in closed form, for an
/// intrinsic sequence `(i, j, k)` of parity `e` (proper: `k = i`, and `e` is the parity of `i, j`
/// and the third axis). Returns `(w, q_i, q_j, q_k)` in component arrays.
#[inline(always)]
fn product<const PROPER: bool>(e: f64, sc: &[[[f64; E2Q_LANES]; 2]; 3]) -> [[f64; E2Q_LANES]; 4] {
    let mut q = [[0.0; E2Q_LANES]; 4];
    for l in 0..E2Q_LANES {
        let (s1, c1) = (sc[0][0][l], sc[0][1][l]);
        let (s2, c2) = (sc[1][0][l], sc[1][1][l]);
        let (s3, c3) = (sc[2][0][l], sc[2][1][l]);
        let (w, a, b, c) = if PROPER {
            // (c1 + s1 i)(c2 + s2 j)(c3 + s3 i) with ji = -e k, ki = e j.
            (
                c2 * (c1 * c3) - c2 * (s1 * s3),
                c2 * (c1 * s3) + c2 * (s1 * c3),
                s2 * (c1 * c3) + s2 * (s1 * s3),
                e * (s2 * (s1 * c3) - s2 * (c1 * s3)),
            )
        } else {
            // (c1 + s1 i)(c2 + s2 j)(c3 + s3 k) with ij = e k, jk = e i, ik = -e j.
            (
                c2 * (c1 * c3) - e * (s2 * (s1 * s3)),
                c2 * (s1 * c3) + e * (s2 * (c1 * s3)),
                s2 * (c1 * c3) - e * (c2 * (s1 * s3)),
                c2 * (c1 * s3) + e * (s2 * (s1 * c3)),
            )
        };
        q[0][l] = w;
        q[1][l] = a;
        q[2][l] = b;
        q[3][l] = c;
    }
    q
}

kernel! {
    /// `out[i]` = the rotation of the Euler angles `angles[i]` in convention `seq`
    /// ([`crate::Quat::from_euler`]: closed form from the half angles, computed in f64 also for
    /// f32 rows; same bound: f32 1 eps, f64 2 eps with a rare tail to 2.5). NaN or infinite angles give NaN rows.
    pub fn euler_to_quat<T: Real>(
        angles: &[[T; 3]],
        seq: EulerSeq,
        out: &mut [[T; 4]],
        order: Order,
    ) -> Result<(), BatchError> {
        same_len("out", angles.len(), out.len())?;
        // In intrinsic form (I, J, K) with angles in that order; extrinsic (i, j, k) with
        // [a, b, c] is intrinsic (k, j, i) with [c, b, a], so the angles are read reversed.
        let [a0, a1, a2] = seq.axes();
        let (axes, reversed) = match seq.frame() {
            Frame::Intrinsic => ([a0, a1, a2], false),
            Frame::Extrinsic => ([a2, a1, a0], true),
        };
        let proper = seq.is_proper();
        let third = if proper { third_axis(axes[0], axes[1]) } else { axes[2] };
        let e = if cyclic(axes[0], axes[1]) { 1.0 } else { -1.0 };
        // Slots of (q_i, q_j, q_k) in a [w, x, y, z] row.
        let (si, sj, sk) = (slot(axes[0]), slot(axes[1]), slot(third));
        // |a/2| within the polynomial's exact range; NaN fails the test and takes the scalar path.
        let limit = 2.0 * f64::TRIG_LIMIT;
        for (ac, oc) in angles.chunks(E2Q_LANES).zip(out.chunks_mut(E2Q_LANES)) {
            let fast = ac.len() == E2Q_LANES
                && ac.iter().fold(true, |ok, a| {
                    ok & (a[0].to_f64().abs() <= limit)
                        & (a[1].to_f64().abs() <= limit)
                        & (a[2].to_f64().abs() <= limit)
                });
            if fast {
                let sc = half_sin_cos::<T, FMA>(ac, reversed);
                let q = if proper {
                    product::<true>(e, &sc)
                } else {
                    product::<false>(e, &sc)
                };
                for (l, o) in oc.iter_mut().enumerate() {
                    let mut r = [T::ZERO; 4];
                    r[0] = T::from_f64(q[0][l]);
                    r[si] = T::from_f64(q[1][l]);
                    r[sj] = T::from_f64(q[2][l]);
                    r[sk] = T::from_f64(q[3][l]);
                    *o = order.store(Quat::from_wxyz(r));
                }
            } else {
                for (o, a) in oc.iter_mut().zip(ac) {
                    *o = order.store(Quat::from_euler(seq, *a));
                }
            }
        }
        Ok(())
    }
}
