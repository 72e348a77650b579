//! Batch rotation vectors and axis-angle: `Quat::to_rotvec`, `Quat::from_rotvec`,
//! `Quat::to_axis_angle` and `Quat::from_axis_angle` over rows.
//!
//! The same formulas as the scalar functions, branch-free, with the polynomial `atan2` and
//! `sin_cos` of `vmath` instead of libm calls. A group of rows in which a row is not finite, has a
//! norm whose square is not a normal float (the scalar path rescales those), or a half angle
//! beyond `TRIG_LIMIT`, is redone by the scalar function.
//!
//! quat -> rotvec reads its rows into component arrays first ([`to_soa`]) and takes the path's
//! FMA: read as rows of four f64, its body stayed scalar on every path. quat -> axis-angle, with the
//! same body, gained nothing from component arrays (its f64 rows as fast on AVX2, slower on the
//! baseline), and stays on rows.
//!
//! The row kernels take no per-path `FMA` parameter (the row-kernel trait does not carry one):
//! their polynomials use the crate's compile-time choice, `HW_FMA`. On two threads at a million
//! rows they already run at the memory floor (about 0.9x a copy of the bytes they read and write).

use super::groups::GROUP;
use super::rows::{normal_norm2, order_kernel, rows_kernel, RowKernel};
use super::soa::{row, to_soa, Soa};
use super::{kernel, same_len, BatchError, Order};
use crate::exact::HW_FMA;
use crate::vec3::{self, Vec3};
use crate::{Quat, Real};

/// `|a|^2` is a normal float, or `a` is exactly zero (where the scalar norm is 0 as well).
#[inline(always)]
fn plain_norm<T: Real>(a: Vec3<T>, aa: T) -> bool {
    let zero = (a[0] == T::ZERO) & (a[1] == T::ZERO) & (a[2] == T::ZERO);
    normal_norm2(aa) | zero
}

/// `|v|` and the angle `2 atan2(|v|, |w|)` of each row of a group in component arrays `s`, for
/// `Quat::to_rotvec`. False when a row is outside the fast range (`norm` then holds scratch):
/// `|q|^2` not normal, or `|v|^2` not normal and `v` not zero.
#[inline(always)]
fn rotvec_angles<T: Real, const FMA: bool>(
    s: &Soa<T>,
    norm: &mut [T; GROUP],
    angle: &mut [T; GROUP],
) -> bool {
    // Three loops (range test, angles, output rows): with fewer, LLVM kept the f64 body scalar
    // on one path or the other.
    let mut ok = true;
    for (l, vv) in norm.iter_mut().enumerate() {
        let q = Quat::from_wxyz(row(s, l));
        let v = q.vector();
        // |v|^2, kept for the square root below.
        *vv = vec3::dot(v, v);
        ok &= normal_norm2(q.norm_squared()) & plain_norm(v, *vv);
    }
    if !ok {
        return false;
    }
    for l in 0..GROUP {
        norm[l] = norm[l].sqrt();
        angle[l] = T::TWO * norm[l].v_atan2::<FMA, true>(s[0][l].abs());
    }
    true
}

/// Branch-free `Quat::from_rotvec` and whether the row is in its fast range.
#[inline(always)]
fn from_rotvec<T: Real>(r: Vec3<T>) -> (Quat<T>, bool) {
    let rr = vec3::dot(r, r);
    let t = rr.sqrt();
    let h = t * T::HALF;
    let (s, c) = h.v_sin_cos::<HW_FMA>();
    let k = if t == T::ZERO { T::HALF } else { s / t };
    let ok = plain_norm(r, rr) & (h <= T::TRIG_LIMIT);
    (Quat::from_parts(c, vec3::scale(r, k)), ok)
}

/// Branch-free `Quat::to_axis_angle` and whether the row is in its fast range.
#[inline(always)]
fn to_axis_angle<T: Real>(q: Quat<T>) -> ((Vec3<T>, T), bool) {
    let s = q.norm_squared();
    let q = if q.w.is_sign_negative() { -q } else { q };
    let v = q.vector();
    let vv = vec3::dot(v, v);
    let n = vv.sqrt();
    let axis = vec3::scale(v, T::ONE / n);
    let angle = T::TWO * n.v_atan2::<HW_FMA, true>(q.w);
    let zero = vv == T::ZERO;
    let axis = if zero {
        [T::ONE, T::ZERO, T::ZERO]
    } else {
        axis
    };
    let angle = if zero { T::ZERO } else { angle };
    ((axis, angle), normal_norm2(s) & plain_norm(v, vv))
}

/// Branch-free `Quat::from_axis_angle` and whether the row is in its fast range.
#[inline(always)]
fn from_axis_angle<T: Real>(axis: Vec3<T>, angle: T) -> (Quat<T>, bool) {
    let aa = vec3::dot(axis, axis);
    let n = aa.sqrt();
    let h = angle * T::HALF;
    let (s, c) = h.v_sin_cos::<HW_FMA>();
    let ok = normal_norm2(aa) & (h.abs() <= T::TRIG_LIMIT);
    (Quat::from_parts(c, vec3::scale(axis, s / n)), ok)
}

order_kernel! {
    /// `Quat::from_rotvec` per row, in the given storage order.
    FromRotvec: Vec3<T> => quat, from_rotvec, Quat::from_rotvec;

    /// `Quat::to_axis_angle` per row, in the given storage order.
    ToAxisAngle: quat -> (Vec3<T>, T), to_axis_angle, Quat::to_axis_angle;
}

/// `Quat::from_axis_angle` per row, in the given storage order.
struct FromAxisAngle(Order);

impl<T: Real> RowKernel<T> for FromAxisAngle {
    type In = (Vec3<T>, T);
    type Out = [T; 4];
    #[inline(always)]
    fn fast(&self, (axis, angle): (Vec3<T>, T)) -> ([T; 4], bool) {
        let (q, ok) = from_axis_angle(axis, angle);
        (self.0.store(q), ok)
    }
    #[inline(always)]
    fn exact(&self, (axis, angle): (Vec3<T>, T)) -> [T; 4] {
        self.0.store(Quat::from_axis_angle(axis, angle))
    }
}

rows_kernel! {
    /// `out[i]` = the rotation by `|r[i]|` radians about `r[i]` ([`Quat::from_rotvec`]:
    /// `q = (cos(t/2), r sin(t/2)/t)`, `t = |r|`, the identity at `r = 0`; relative error within
    /// 2 eps). NaN rows give NaN.
    pub fn rotvec_to_quat(r: &[[T; 3]], out: &mut [[T; 4]], order: Order);
    lanes (r) -> (out) { FromRotvec(order) }

    /// `axis_out[i]`, `angle_out[i]` = the unit axis and the angle in `[0, pi]` of `q[i]`
    /// ([`Quat::to_axis_angle`]: `w >= 0` chosen, `angle = 2 atan2(|v|, w)`, relative error within
    /// 2 eps; the identity gives axis `[1, 0, 0]` and angle 0). Zero or non-finite rows give NaN.
    pub fn quat_to_axis_angle(
        q: &[[T; 4]],
        order: Order,
        axis_out: &mut [[T; 3]],
        angle_out: &mut [T],
    );
    lanes (q) -> (axis_out, angle_out) { ToAxisAngle(order) }

    /// `out[i]` = the rotation by `angle[i]` radians about `axis[i]` (right-hand rule; the axis
    /// need not be unit), as [`Quat::from_axis_angle`]: `q = (cos(a/2), sin(a/2) axis/|axis|)`.
    /// Rotation error relative to the angle within 2 eps (the bound of `exp`); in absolute terms
    /// within 3 eps (the polynomial `sin_cos` costs up to 1.5 eps of it; the scalar function, with
    /// libm, stays near 1.7). A zero or non-finite axis, or a NaN angle, gives a NaN row.
    pub fn axis_angle_to_quat(axis: &[[T; 3]], angle: &[T], out: &mut [[T; 4]], order: Order);
    lanes (axis, angle) -> (out) { FromAxisAngle(order) }
}

kernel! {
    /// `out[i]` = the rotation vector `angle * axis` of `q[i]`, angle in `[0, pi]`
    /// ([`Quat::to_rotvec`]: `w >= 0` chosen, `r = v (2 atan2(|v|, w) / |v|)`, the limit `2/w` at
    /// `v = 0`; relative error within 2 eps for every angle). The input need not be unit. Zero or
    /// non-finite rows give NaN.
    pub fn quat_to_rotvec<T: Real>(
        q: &[[T; 4]],
        order: Order,
        out: &mut [[T; 3]],
    ) -> Result<(), BatchError> {
        same_len("out", q.len(), out.len())?;
        // Made at the first full group and kept (fresh arrays per group cost memsets).
        let mut work: Option<(Soa<T>, [[T; GROUP]; 2])> = None;
        for (qc, oc) in q.chunks(GROUP).zip(out.chunks_mut(GROUP)) {
            if qc.len() == GROUP {
                let (s, [norm, angle]) = work.get_or_insert_with(Default::default);
                to_soa(qc, order, s);
                if rotvec_angles::<T, FMA>(s, norm, angle) {
                    for (l, o) in oc.iter_mut().enumerate() {
                        // The scalar function's `k` for `w >= 0`; it negates `q` for `w < 0`,
                        // here the sign goes into `k` (exact).
                        let n = norm[l];
                        let k = if n == T::ZERO {
                            T::TWO / s[0][l].abs()
                        } else {
                            angle[l] / n
                        };
                        let k = if s[0][l].is_sign_negative() { -k } else { k };
                        *o = [s[1][l] * k, s[2][l] * k, s[3][l] * k];
                    }
                    continue;
                }
            }
            for (o, r) in oc.iter_mut().zip(qc) {
                *o = order.load(r).to_rotvec();
            }
        }
        Ok(())
    }
}
