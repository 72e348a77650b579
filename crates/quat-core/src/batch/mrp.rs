//! Batch modified Rodrigues parameters: `Quat::to_mrp` and `Quat::from_mrp` over rows.
//!
//! Both are a few multiplications and divisions, branch-free; a lane group holding a row that the
//! scalar function treats apart (zero, non-finite, or a squared norm outside the normal range) is
//! redone by the scalar function, so each row equals the scalar result exactly.

use super::rows::{normal_norm2, order_kernel, rows_kernel};
use super::Order;
use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

/// Branch-free `Quat::to_mrp` and whether the row is in its fast range.
#[inline(always)]
fn to_mrp<T: Real>(q: Quat<T>) -> (Vec3<T>, bool) {
    let s = q.norm_squared();
    let d = s.sqrt() + q.w.abs();
    let v = q.vector();
    let v = if q.w < T::ZERO {
        vec3::scale(v, -T::ONE)
    } else {
        v
    };
    ([v[0] / d, v[1] / d, v[2] / d], normal_norm2(s))
}

/// Branch-free `Quat::from_mrp` and whether the row is in its fast range.
#[inline(always)]
fn from_mrp<T: Real>(p: Vec3<T>) -> (Quat<T>, bool) {
    let s = vec3::dot(p, p);
    let k = T::ONE / (T::ONE + s);
    let q = Quat::from_parts((T::ONE - s) * k, vec3::scale(p, T::TWO * k));
    (q, s <= T::MAX)
}

order_kernel! {
    /// `Quat::to_mrp` per row, in the given storage order.
    ToMrp: quat -> Vec3<T>, to_mrp, Quat::to_mrp;

    /// `Quat::from_mrp` per row, in the given storage order.
    FromMrp: Vec3<T> => quat, from_mrp, Quat::from_mrp;
}

rows_kernel! {
    /// `out[i]` = the modified Rodrigues parameters of `q[i]` ([`Quat::to_mrp`]:
    /// `p = v / (|q| + |w|)` with the sign of `q` chosen so that `w >= 0`; `|p| = tan(angle/4) <= 1`;
    /// independent of `|q|`; each component within 2 eps of `|p|`). Zero or non-finite rows give
    /// NaN. Each row equals the scalar result exactly.
    pub fn quat_to_mrp(q: &[[T; 4]], order: Order, out: &mut [[T; 3]]);
    lanes (q) -> (out) { ToMrp(order) }

    /// `out[i]` = the unit quaternion of the modified Rodrigues parameters `p[i]` (any length,
    /// shadow sets included), as [`Quat::from_mrp`]: `q = ((1 - |p|^2), 2 p) / (1 + |p|^2)`;
    /// rotation error within 2 eps, `|q|` within 2 eps of 1; `|p|^2` beyond the float range is
    /// handled by scaling. NaN rows give NaN. Each row equals the scalar result exactly.
    pub fn mrp_to_quat(p: &[[T; 3]], out: &mut [[T; 4]], order: Order);
    lanes (p) -> (out) { FromMrp(order) }
}
