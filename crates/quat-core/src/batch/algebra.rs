//! Batch algebra: compose, rotate, conjugate, inverse, normalise, canonical sign, angle, angle
//! between.
//!
//! These are short, branch-free loops over rows; LLVM vectorises them across rows, and at large
//! sizes the short ones run at the memory bandwidth.

use super::rows::{normal_norm2, order_kernel, rows_kernel, RowKernel};
use super::soa::{row, to_soa};
use super::{kernel, same_len, BatchError, Order};
use crate::quat::{wedge_angle, wedge_dot, wedge_norm2};
use crate::{Quat, Real};

/// `Quat::angle_between` per pair of rows: the wedge and the angle without the power-of-two
/// scaling while both squared norms are within `[eps, 1/eps]` and the wedge's squares do not
/// underflow, which is the scalar function's own arithmetic there.
struct AngleBetween {
    a_order: Order,
    b_order: Order,
}

impl<T: Real> RowKernel<T> for AngleBetween {
    type In = ([T; 4], [T; 4]);
    type Out = T;
    #[inline(always)]
    fn fast(&self, (a, b): ([T; 4], [T; 4])) -> (T, bool) {
        let (a, b) = (self.a_order.row_to_wxyz(&a), self.b_order.row_to_wxyz(&b));
        let in_range = |q: [T; 4]| {
            let s = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
            (s >= T::EPSILON) & (s <= T::ONE / T::EPSILON)
        };
        let (w, d) = wedge_dot(a, b);
        let ww = wedge_norm2(&w);
        let ok = in_range(a) & in_range(b) & (ww >= T::MIN_POSITIVE / T::EPSILON);
        (wedge_angle(ww.sqrt(), d), ok)
    }
    #[inline(always)]
    fn exact(&self, (a, b): ([T; 4], [T; 4])) -> T {
        self.a_order.load(&a).angle_between(self.b_order.load(&b))
    }
}

/// Branch-free `Quat::normalize`, the scalar formula `q / sqrt(|q|^2)`, and whether the row is in
/// its fast range (`|q|^2` a normal float).
#[inline(always)]
fn normalize_fast<T: Real>(q: Quat<T>) -> (Quat<T>, bool) {
    let s = q.norm_squared();
    (q.scale(T::ONE / s.sqrt()), normal_norm2(s))
}

/// Branch-free `Quat::angle`, `2 atan2(|v|, |w|)` with the shared polynomial `atan2`, and whether
/// the row is in its fast range (`|q|^2` needing no scaling, `|v|^2` zero or not underflowing),
/// where it is the scalar function's own arithmetic.
#[inline(always)]
fn angle_fast<T: Real>(q: Quat<T>) -> (T, bool) {
    let v = q.x * q.x + q.y * q.y + q.z * q.z;
    let s = q.w * q.w + v;
    let ok = (s >= T::EPSILON)
        & (s <= T::ONE / T::EPSILON)
        & ((v >= T::MIN_POSITIVE / T::EPSILON) | (v == T::ZERO));
    (wedge_angle(v.sqrt(), q.w), ok)
}

order_kernel! {
    /// `Quat::normalize` per row: a group with a row out of the fast range (zero, tiny, huge,
    /// non-finite) is redone by the scalar function.
    Normalize: quat -> quat, normalize_fast, Quat::normalize;
    /// `Quat::angle` per row: a group with a row out of the fast range is redone by the scalar
    /// function (the same bits either way).
    Angle: quat -> T, angle_fast, Quat::angle;
}

/// How many leading rows of `len` a kernel on quaternion rows takes in groups of 4 rows
/// transposed within 128-bit lanes (`to_soa::<T, 4>`): all whole groups for f32 on AVX2 (`avx2`:
/// the AVX2 copy, not the AVX-512 one), else none. There LLVM's own loop runs 8 rows wide and
/// de-interleaves the 16-byte rows with lane-crossing shuffles, slower than the baseline path
/// (the 4-row groups are faster than both). f64 rows fill a 256-bit
/// register and AVX-512 permutes across lanes cheaply: their own loops are the faster.
#[inline(always)]
fn in_lane_rows<T: Real>(len: usize, avx2: bool) -> usize {
    if avx2 && size_of::<T>() == 4 {
        len / 4 * 4
    } else {
        0
    }
}

kernel! {
    /// `out[i] = a[i] * b[i]` (Hamilton product; rotation `b[i]` first, then `a[i]`), each slice in
    /// its own [`Order`]. Bound as [`Quat`]'s `*`: 2 eps; the same bits on every path.
    pub fn compose<T: Real>(
        a: &[[T; 4]],
        a_order: Order,
        b: &[[T; 4]],
        b_order: Order,
        out: &mut [[T; 4]],
        out_order: Order,
    ) -> Result<(), BatchError> {
        same_len("b", a.len(), b.len())?;
        same_len("out", a.len(), out.len())?;
        let n = in_lane_rows::<T>(a.len(), FMA && !AVX512);
        let chunks = a[..n].chunks_exact(4).zip(b[..n].chunks_exact(4));
        for ((pa, pb), po) in chunks.zip(out[..n].chunks_exact_mut(4)) {
            let (mut p, mut q) = ([[T::ZERO; 4]; 4], [[T::ZERO; 4]; 4]);
            to_soa(pa, a_order, &mut p);
            to_soa(pb, b_order, &mut q);
            for (l, o) in po.iter_mut().enumerate() {
                *o = out_order.store(Quat::from_wxyz(row(&p, l)) * Quat::from_wxyz(row(&q, l)));
            }
        }
        for ((p, q), o) in a[n..].iter().zip(&b[n..]).zip(&mut out[n..]) {
            *o = out_order.store(a_order.load(p) * b_order.load(q));
        }
        Ok(())
    }
}

/// `q* / |q|^2`, inlined into each instruction-set copy (a closure would be compiled apart).
#[inline(always)]
fn inverse_of<T: Real>(q: Quat<T>) -> Quat<T> {
    q.conjugate().scale(T::ONE / q.norm_squared())
}

kernel! {
    /// `out[i] = q[i]^-1 = q[i]* / |q[i]|^2` (NaN rows for zero quaternions).
    pub fn inverse<T: Real>(
        q: &[[T; 4]],
        order: Order,
        out: &mut [[T; 4]],
    ) -> Result<(), BatchError> {
        same_len("out", q.len(), out.len())?;
        let n = in_lane_rows::<T>(q.len(), FMA && !AVX512);
        for (pq, po) in q[..n].chunks_exact(4).zip(out[..n].chunks_exact_mut(4)) {
            let mut p = [[T::ZERO; 4]; 4];
            to_soa(pq, order, &mut p);
            for (l, o) in po.iter_mut().enumerate() {
                *o = order.store(inverse_of(Quat::from_wxyz(row(&p, l))));
            }
        }
        for (r, o) in q[n..].iter().zip(&mut out[n..]) {
            *o = order.store(inverse_of(order.load(r)));
        }
        Ok(())
    }
}

kernel! {
    /// `out[i] = p * b[i]` for one rotation `p` (`p_first = false`) or `out[i] = b[i] * p`
    /// (`p_first = true`: `p` applied first). 2 eps.
    pub fn compose_one<T: Real>(
        p: Quat<T>,
        p_first: bool,
        b: &[[T; 4]],
        b_order: Order,
        out: &mut [[T; 4]],
        out_order: Order,
    ) -> Result<(), BatchError> {
        same_len("out", b.len(), out.len())?;
        if p_first {
            for (o, q) in out.iter_mut().zip(b) {
                *o = out_order.store(b_order.load(q) * p);
            }
        } else {
            for (o, q) in out.iter_mut().zip(b) {
                *o = out_order.store(p * b_order.load(q));
            }
        }
        Ok(())
    }
}

kernel! {
    /// `out[i] = R v[i]` for one rotation: the quaternion becomes a matrix once (fewer operations
    /// per vector than the quaternion form from two vectors on). 3 eps of `|v|`.
    pub fn rotate_by_one<T: Real>(
        q: Quat<T>,
        v: &[[T; 3]],
        out: &mut [[T; 3]],
    ) -> Result<(), BatchError> {
        same_len("out", v.len(), out.len())?;
        let m = q.to_matrix();
        for (o, v) in out.iter_mut().zip(v) {
            *o = crate::vec3::mat_vec(&m, *v);
        }
        Ok(())
    }
}

rows_kernel! {
    /// `out[i] = q[i] v[i] q[i]*` for unit quaternions ([`Quat::rotate`]; 3 eps of `|v|`).
    pub fn rotate(q: &[[T; 4]], order: Order, v: &[[T; 3]], out: &mut [[T; 3]]);
    each (q, v) -> (out) { |(q, v)| order.load(&q).rotate(v) }

    /// `out[i]` = the conjugate of `q[i]`, `(w, -x, -y, -z)`: the inverse rotation of a unit
    /// quaternion. Exact.
    pub fn conjugate(q: &[[T; 4]], order: Order, out: &mut [[T; 4]]);
    each (q) -> (out) { |r| order.store(order.load(&r).conjugate()) }

    /// `out[i] = q[i] / |q[i]|` (NaN rows for zero or non-finite quaternions).
    pub fn normalize(q: &[[T; 4]], order: Order, out: &mut [[T; 4]]);
    lanes (q) -> (out) { Normalize(order) }

    /// `out[i]` = the canonical sign of `q[i]` ([`Quat::canonical`]: `w > 0`, or the first non-zero
    /// of `x, y, z` positive). Exact.
    pub fn canonical(q: &[[T; 4]], order: Order, out: &mut [[T; 4]]);
    each (q) -> (out) { |r| order.store(order.load(&r).canonical()) }

    /// `out[i]` = the rotation angle of `q[i]` in `[0, pi]` ([`Quat::angle`]; relative 2 eps;
    /// the same bits).
    pub fn angle(q: &[[T; 4]], order: Order, out: &mut [T]);
    lanes (q) -> (out) { Angle(order) }

    /// `out[i]` = the angle of the rotation taking `a[i]` to `b[i]`, in `[0, pi]`, with `q` and
    /// `-q` one rotation ([`Quat::angle_between`]: `2 atan2(|a ^ b|, |a . b|)` with the wedge
    /// terms as exact differences of products, no normalisation; 2.5 eps relative at every angle;
    /// the same bits). Branch-free across rows; a lane group with a row far from unit size, zero,
    /// non-finite, or with an angle so small that the wedge's squares underflow is redone by the
    /// scalar function. Zero or non-finite rows give NaN. Each slice has its own [`Order`].
    pub fn angle_between(
        a: &[[T; 4]],
        a_order: Order,
        b: &[[T; 4]],
        b_order: Order,
        out: &mut [T],
    );
    lanes (a, b) -> (out) { AngleBetween { a_order, b_order } }
}
