//! Batch Euler angles, all 24 conventions: `Quat::to_euler` and `Quat::from_euler` over rows.
//!
//! The same Bernardes & Viollet 2022 method as the scalar path, written branch-free (selects for
//! the gimbal cases, the polynomial `atan2` of `vmath`) so that rows are processed in vector lanes.
//! A lane group that holds a non-finite row or a norm outside the safe range falls back to the
//! scalar function for that group, so every row meets the scalar bounds.

use super::{kernel, same_len, BatchError, Order, LANES};
use crate::convert::euler::{Axis, EulerPlan};
use crate::{EulerSeq, Real};

/// Index of an axis in a `[w, x, y, z]` row.
const fn slot(a: Axis) -> usize {
    match a {
        Axis::X => 1,
        Axis::Y => 2,
        Axis::Z => 3,
    }
}

/// `(x + pi) mod 2 pi - pi` for `x` in `[-pi, pi]`: only `-pi` moves, to `pi`.
#[inline(always)]
fn wrap<T: Real>(x: T) -> T {
    if x <= -T::PI {
        x + T::TAU
    } else {
        x
    }
}

/// The decomposition of one row, without branches (see `Quat::try_to_euler` for the method).
#[inline(always)]
fn angles<T: Real>(p: &EulerPlan, q: [T; 4]) -> ([T; 3], bool) {
    let e = if p.positive { T::ONE } else { -T::ONE };
    let (w, qi, qj, qk) = (q[0], q[slot(p.i)], q[slot(p.j)], e * q[slot(p.k)]);
    let (a, b, c, d) = if p.proper {
        (w, qi, qj, qk)
    } else {
        (w - qj, qi + qk, qj + w, qk - qi)
    };
    let n_ab = (a * a + b * b).sqrt();
    let n_cd = (c * c + d * d).sqrt();
    let middle = if p.proper {
        T::TWO * n_cd.v_atan2(n_ab)
    } else {
        T::TWO * (n_cd - n_ab).v_atan2(n_cd + n_ab)
    };
    let tol = T::EPSILON * T::HALF;
    let lock_zero = n_cd <= tol * n_ab;
    let lock_pi = n_ab <= tol * n_cd;
    let locked = lock_zero | lock_pi;
    let (wy, wx) = if lock_zero {
        (T::TWO * a * b, (a - b) * (a + b))
    } else {
        (T::TWO * c * d, (c - d) * (c + d))
    };
    let whole = wy.v_atan2(wx);
    let whole = if lock_zero || p.intrinsic {
        whole
    } else {
        -whole
    };
    let first = (b * c - a * d).v_atan2(a * c + b * d);
    let third = (b * c + a * d).v_atan2(a * c - b * d);
    let third = if p.proper { third } else { e * third };
    let (first, third) = if locked {
        if !p.intrinsic {
            (whole, T::ZERO)
        } else if p.proper {
            (T::ZERO, whole)
        } else {
            (T::ZERO, e * whole)
        }
    } else {
        (first, third)
    };
    let (first, third) = (wrap(first), wrap(third));
    let out = if p.intrinsic {
        [third, middle, first]
    } else {
        [first, middle, third]
    };
    (out, locked)
}

/// True when the branch-free path computes this row exactly as the scalar one would: finite, and
/// `|q|^2` far from overflow and underflow (the scalar path rescales there).
#[inline(always)]
fn in_fast_range<T: Real>(q: &[T; 4]) -> bool {
    let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    n2 < T::MAX / T::from_f64(16.0) && n2 > T::MIN_POSITIVE / T::EPSILON
}

#[inline(always)]
fn wxyz<T: Real>(order: Order, q: &[T; 4]) -> [T; 4] {
    order.load(q).to_wxyz()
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
        let mut flags = [false; LANES];
        let mut locked = 0usize;
        let mut gimbal = gimbal;
        for (n, (qc, oc)) in q.chunks(LANES).zip(out.chunks_mut(LANES)).enumerate() {
            let fast = qc.len() == LANES && qc.iter().fold(true, |ok, r| ok & in_fast_range(r));
            if fast {
                for ((o, f), r) in oc.iter_mut().zip(flags.iter_mut()).zip(qc) {
                    (*o, *f) = angles(&plan, wxyz(order, r));
                }
            } else {
                for ((o, f), r) in oc.iter_mut().zip(flags.iter_mut()).zip(qc) {
                    (*o, *f) = order.load(r).to_euler(seq);
                }
            }
            let flags = &flags[..qc.len()];
            locked += flags.iter().filter(|&&f| f).count();
            if let Some(g) = gimbal.as_deref_mut() {
                g[n * LANES..n * LANES + qc.len()].copy_from_slice(flags);
            }
        }
        Ok(locked)
    }
}
