//! The implementations: quat-core's batch kernels and loops over each peer's scalar (or wide) API.

use crate::Q;
use quat_core::Real;

/// The merge walk of a hand-written resampling loop: for each query time, the keyframe interval
/// `[j, j + 1]` that holds it and the fraction `u` in it, then `f(j, u)`. Queries are assumed to
/// lie within the keyframe range and key times to be strictly increasing (the benchmark inputs
/// are); no NaN rows for outside queries, no repeated-time handling.
#[inline(always)]
fn walk<T: Real>(
    times: &[i64],
    new_times: &[i64],
    out: &mut [Q<T>],
    mut f: impl FnMut(usize, T) -> Q<T>,
) {
    let mut j = 0usize;
    let last = times.len().saturating_sub(2);
    for (o, &s) in out.iter_mut().zip(new_times) {
        while j < last && times[j + 1] <= s {
            j += 1;
        }
        let u = (s - times[j]) as f64 / (times[j + 1] - times[j]) as f64;
        *o = f(j, T::from_f64(u));
    }
}

/// `out[i] = f(&input[i])`: the loop of a one-in, one-out operation over a peer's scalar API.
#[inline(always)]
fn each<I, O>(input: &[I], out: &mut [O], f: impl Fn(&I) -> O) {
    for (o, x) in out.iter_mut().zip(input) {
        *o = f(x);
    }
}

/// `out[i] = f(&a[i], &b[i])`: [`each`] over two inputs read in step.
#[inline(always)]
fn each2<A, B, O>(a: &[A], b: &[B], out: &mut [O], f: impl Fn(&A, &B) -> O) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = f(x, y);
    }
}

/// The hand-written sign continuity loop of the peers (none has `unflip`): a row whose `dot`
/// with the previous output row is negative is negated.
#[inline(always)]
fn unflip_rows<T: Real, P: Copy>(
    q: &[Q<T>],
    out: &mut [Q<T>],
    load: impl Fn(&Q<T>) -> P,
    dot: impl Fn(P, P) -> T,
    neg: impl Fn(P) -> P,
    store: impl Fn(P) -> Q<T>,
) {
    let Some(first) = q.first() else { return };
    let mut prev = load(first);
    for (o, r) in out.iter_mut().zip(q) {
        let mut x = load(r);
        if dot(prev, x) < T::ZERO {
            x = neg(x);
        }
        *o = store(x);
        prev = x;
    }
}

/// quat-core's batch kernels (run-time dispatched SIMD path), quaternions in `Order::Xyzw`.
pub mod ours {
    use crate::{M, Q, V};
    use quat_core::batch::{self, Order, ResampleMethod, UnflipState};
    use quat_core::{EulerSeq, Real};

    const X: Order = Order::Xyzw;

    pub fn compose<T: Real>(a: &[Q<T>], b: &[Q<T>], out: &mut [Q<T>]) {
        batch::compose(a, X, b, X, out, X).unwrap();
    }
    pub fn rotate<T: Real>(q: &[Q<T>], v: &[V<T>], out: &mut [V<T>]) {
        batch::rotate(q, X, v, out).unwrap();
    }
    pub fn rotate_by_one<T: Real>(q: Q<T>, v: &[V<T>], out: &mut [V<T>]) {
        batch::rotate_by_one(X.load(&q), v, out).unwrap();
    }
    pub fn quat_to_matrix<T: Real>(q: &[Q<T>], out: &mut [M<T>]) {
        batch::quat_to_matrix(q, X, out).unwrap();
    }
    pub fn matrix_to_quat<T: Real>(m: &[M<T>], out: &mut [Q<T>]) {
        batch::matrix_to_quat(m, out, X).unwrap();
    }
    pub fn quat_to_euler_zyx<T: Real>(q: &[Q<T>], out: &mut [V<T>]) {
        batch::quat_to_euler(q, X, EulerSeq::INTRINSIC_ZYX, out, None).unwrap();
    }
    pub fn quat_to_euler_zyz<T: Real>(q: &[Q<T>], out: &mut [V<T>]) {
        batch::quat_to_euler(q, X, EulerSeq::INTRINSIC_ZYZ, out, None).unwrap();
    }
    pub fn euler_to_quat_zyx<T: Real>(a: &[V<T>], out: &mut [Q<T>]) {
        batch::euler_to_quat(a, EulerSeq::INTRINSIC_ZYX, out, X).unwrap();
    }
    pub fn euler_to_quat_zyz<T: Real>(a: &[V<T>], out: &mut [Q<T>]) {
        batch::euler_to_quat(a, EulerSeq::INTRINSIC_ZYZ, out, X).unwrap();
    }
    pub fn quat_to_rotvec<T: Real>(q: &[Q<T>], out: &mut [V<T>]) {
        batch::quat_to_rotvec(q, X, out).unwrap();
    }
    pub fn rotvec_to_quat<T: Real>(r: &[V<T>], out: &mut [Q<T>]) {
        batch::rotvec_to_quat(r, out, X).unwrap();
    }
    pub fn slerp<T: Real>(a: &[Q<T>], b: &[Q<T>], t: &[T], out: &mut [Q<T>]) {
        batch::slerp(a, X, b, X, t, out, X).unwrap();
    }
    pub fn resample<T: Real>(times: &[i64], q: &[Q<T>], new_times: &[i64], out: &mut [Q<T>]) {
        batch::resample(times, q, X, new_times, out, X, ResampleMethod::Slerp).unwrap();
    }
    pub fn unflip<T: Real>(q: &[Q<T>], out: &mut [Q<T>]) {
        let mut state = UnflipState::new();
        batch::unflip(q, X, out, &mut state).unwrap();
    }
    pub fn normalize<T: Real>(q: &[Q<T>], out: &mut [Q<T>]) {
        batch::normalize(q, X, out).unwrap();
    }
}

macro_rules! glam_mod {
    ($m:ident, $t:ident, $Q:ident, $V:ident, $M:ident) => {
        /// Loops over glam's scalar (SSE2 for `Quat`, plain for `DQuat`) API.
        pub mod $m {
            use crate::{M, Q, V};
            use glam::{$M, $Q, $V, EulerRot};
            type T = $t;

            #[inline(always)]
            fn ld(r: &Q<T>) -> $Q {
                $Q::from_array(*r)
            }
            #[inline(always)]
            fn lv(r: &V<T>) -> $V {
                $V::from_array(*r)
            }
            #[inline(always)]
            fn mat(m: &M<T>) -> $M {
                $M::from_cols(
                    $V::new(m[0], m[3], m[6]),
                    $V::new(m[1], m[4], m[7]),
                    $V::new(m[2], m[5], m[8]),
                )
            }
            #[inline(always)]
            fn rows(m: $M) -> M<T> {
                let c = m.to_cols_array();
                [c[0], c[3], c[6], c[1], c[4], c[7], c[2], c[5], c[8]]
            }

            pub fn compose(a: &[Q<T>], b: &[Q<T>], out: &mut [Q<T>]) {
                super::super::each2(a, b, out, |p, q| (ld(p) * ld(q)).to_array());
            }
            pub fn rotate(q: &[Q<T>], v: &[V<T>], out: &mut [V<T>]) {
                super::super::each2(q, v, out, |q, v| (ld(q) * lv(v)).to_array());
            }
            pub fn rotate_by_one(q: Q<T>, v: &[V<T>], out: &mut [V<T>]) {
                let m = $M::from_quat(ld(&q));
                super::super::each(v, out, |v| (m * lv(v)).to_array());
            }
            pub fn quat_to_matrix(q: &[Q<T>], out: &mut [M<T>]) {
                super::super::each(q, out, |q| rows($M::from_quat(ld(q))));
            }
            pub fn matrix_to_quat(m: &[M<T>], out: &mut [Q<T>]) {
                super::super::each(m, out, |m| $Q::from_mat3(&mat(m)).to_array());
            }
            fn to_euler(q: &[Q<T>], out: &mut [V<T>], e: EulerRot) {
                for (o, q) in out.iter_mut().zip(q) {
                    let (a, b, c) = ld(q).to_euler(e);
                    *o = [a, b, c];
                }
            }
            fn from_euler(a: &[V<T>], out: &mut [Q<T>], e: EulerRot) {
                super::super::each(a, out, |a| $Q::from_euler(e, a[0], a[1], a[2]).to_array());
            }
            pub fn quat_to_euler_zyx(q: &[Q<T>], out: &mut [V<T>]) {
                to_euler(q, out, EulerRot::ZYX)
            }
            pub fn quat_to_euler_zyz(q: &[Q<T>], out: &mut [V<T>]) {
                to_euler(q, out, EulerRot::ZYZ)
            }
            pub fn euler_to_quat_zyx(a: &[V<T>], out: &mut [Q<T>]) {
                from_euler(a, out, EulerRot::ZYX)
            }
            pub fn euler_to_quat_zyz(a: &[V<T>], out: &mut [Q<T>]) {
                from_euler(a, out, EulerRot::ZYZ)
            }
            pub fn quat_to_rotvec(q: &[Q<T>], out: &mut [V<T>]) {
                super::super::each(q, out, |q| ld(q).to_scaled_axis().to_array());
            }
            pub fn rotvec_to_quat(r: &[V<T>], out: &mut [Q<T>]) {
                super::super::each(r, out, |r| $Q::from_scaled_axis(lv(r)).to_array());
            }
            pub fn slerp(a: &[Q<T>], b: &[Q<T>], t: &[T], out: &mut [Q<T>]) {
                for (((o, p), q), &t) in out.iter_mut().zip(a).zip(b).zip(t) {
                    *o = ld(p).slerp(ld(q), t).to_array();
                }
            }
            pub fn resample(times: &[i64], q: &[Q<T>], new_times: &[i64], out: &mut [Q<T>]) {
                super::super::walk(times, new_times, out, |j, u| {
                    ld(&q[j]).slerp(ld(&q[j + 1]), u).to_array()
                });
            }
            pub fn unflip(q: &[Q<T>], out: &mut [Q<T>]) {
                super::super::unflip_rows(q, out, ld, |a, b| a.dot(b), |x| -x, |x| x.to_array());
            }
            pub fn normalize(q: &[Q<T>], out: &mut [Q<T>]) {
                super::super::each(q, out, |q| ld(q).normalize().to_array());
            }
        }
    };
}

/// glam 0.33: `Quat` / `Vec3` / `Mat3` (f32), `DQuat` / `DVec3` / `DMat3` (f64).
pub mod glam_impl {
    glam_mod!(f32, f32, Quat, Vec3, Mat3);
    glam_mod!(f64, f64, DQuat, DVec3, DMat3);
}

/// Loops over nalgebra 0.35's `UnitQuaternion` (generic: one body for f32 and f64).
pub mod nalgebra_impl {
    use crate::{M, Q, V};
    use nalgebra::{Matrix3, Quaternion, RealField, Rotation3, UnitQuaternion, Vector3};
    use quat_core::Real;

    /// The float types nalgebra and quat-core share.
    pub trait F: RealField + Copy + Real {}
    impl<T: RealField + Copy + Real> F for T {}

    #[inline(always)]
    fn raw<T: F>(r: &Q<T>) -> Quaternion<T> {
        Quaternion::new(r[3], r[0], r[1], r[2])
    }
    #[inline(always)]
    fn ld<T: F>(r: &Q<T>) -> UnitQuaternion<T> {
        UnitQuaternion::new_unchecked(raw(r))
    }
    #[inline(always)]
    fn st<T: F>(q: &Quaternion<T>) -> Q<T> {
        let c = &q.coords;
        [c[0], c[1], c[2], c[3]]
    }
    #[inline(always)]
    fn lv<T: F>(v: &V<T>) -> Vector3<T> {
        Vector3::new(v[0], v[1], v[2])
    }
    #[inline(always)]
    fn sv<T: F>(v: &Vector3<T>) -> V<T> {
        [v[0], v[1], v[2]]
    }

    pub fn compose<T: F>(a: &[Q<T>], b: &[Q<T>], out: &mut [Q<T>]) {
        super::each2(a, b, out, |p, q| st(&(ld(p) * ld(q))));
    }
    pub fn rotate<T: F>(q: &[Q<T>], v: &[V<T>], out: &mut [V<T>]) {
        super::each2(q, v, out, |q, v| sv(&(ld(q) * lv(v))));
    }
    pub fn rotate_by_one<T: F>(q: Q<T>, v: &[V<T>], out: &mut [V<T>]) {
        let m = ld(&q).to_rotation_matrix();
        super::each(v, out, |v| sv(&(m * lv(v))));
    }
    pub fn quat_to_matrix<T: F>(q: &[Q<T>], out: &mut [M<T>]) {
        for (o, q) in out.iter_mut().zip(q) {
            let r = ld(q).to_rotation_matrix();
            let m = r.matrix();
            *o = [
                m[(0, 0)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 0)],
                m[(1, 1)],
                m[(1, 2)],
                m[(2, 0)],
                m[(2, 1)],
                m[(2, 2)],
            ];
        }
    }
    pub fn matrix_to_quat<T: F>(m: &[M<T>], out: &mut [Q<T>]) {
        for (o, m) in out.iter_mut().zip(m) {
            let r = Rotation3::from_matrix_unchecked(Matrix3::new(
                m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8],
            ));
            *o = st(&UnitQuaternion::from_rotation_matrix(&r));
        }
    }
    pub fn quat_to_euler_zyx<T: F>(q: &[Q<T>], out: &mut [V<T>]) {
        for (o, q) in out.iter_mut().zip(q) {
            let (roll, pitch, yaw) = ld(q).euler_angles();
            *o = [yaw, pitch, roll];
        }
    }
    pub fn euler_to_quat_zyx<T: F>(a: &[V<T>], out: &mut [Q<T>]) {
        super::each(a, out, |a| {
            st(&UnitQuaternion::from_euler_angles(a[2], a[1], a[0]))
        });
    }
    pub fn quat_to_rotvec<T: F>(q: &[Q<T>], out: &mut [V<T>]) {
        super::each(q, out, |q| sv(&ld(q).scaled_axis()));
    }
    pub fn rotvec_to_quat<T: F>(r: &[V<T>], out: &mut [Q<T>]) {
        super::each(r, out, |r| st(&UnitQuaternion::from_scaled_axis(lv(r))));
    }
    pub fn slerp<T: F>(a: &[Q<T>], b: &[Q<T>], t: &[T], out: &mut [Q<T>]) {
        for (((o, p), q), &t) in out.iter_mut().zip(a).zip(b).zip(t) {
            *o = st(&ld(p).slerp(&ld(q), t));
        }
    }
    pub fn resample<T: F>(times: &[i64], q: &[Q<T>], new_times: &[i64], out: &mut [Q<T>]) {
        super::walk(times, new_times, out, |j, u| {
            st(&ld(&q[j]).slerp(&ld(&q[j + 1]), u))
        });
    }
    pub fn unflip<T: F>(q: &[Q<T>], out: &mut [Q<T>]) {
        super::unflip_rows(q, out, raw, |a, b| a.dot(&b), |x| -x, |x| st(&x));
    }
    pub fn normalize<T: F>(q: &[Q<T>], out: &mut [Q<T>]) {
        super::each(q, out, |q| st(&raw(q).normalize()));
    }
}

/// Loops over quaternion-core 0.6's free functions (generic: one body for f32 and f64).
pub mod qcore_impl {
    use crate::{M, Q, V};
    use num_traits::{Float, FloatConst};
    use quat_core::Real;
    use quaternion_core as qc;
    use quaternion_core::{Quaternion, RotationSequence as S, RotationType::Intrinsic};

    /// The float types quaternion-core and quat-core share.
    pub trait F: Float + FloatConst + Real {}
    impl<T: Float + FloatConst + Real> F for T {}

    #[inline(always)]
    fn ld<T: F>(r: &Q<T>) -> Quaternion<T> {
        (r[3], [r[0], r[1], r[2]])
    }
    #[inline(always)]
    fn st<T: F>(q: Quaternion<T>) -> Q<T> {
        [q.1[0], q.1[1], q.1[2], q.0]
    }

    pub fn compose<T: F>(a: &[Q<T>], b: &[Q<T>], out: &mut [Q<T>]) {
        super::each2(a, b, out, |p, q| st(qc::mul(ld(p), ld(q))));
    }
    pub fn rotate<T: F>(q: &[Q<T>], v: &[V<T>], out: &mut [V<T>]) {
        super::each2(q, v, out, |q, v| qc::point_rotation(ld(q), *v));
    }
    pub fn rotate_by_one<T: F>(q: Q<T>, v: &[V<T>], out: &mut [V<T>]) {
        let m = qc::to_dcm(ld(&q));
        super::each(v, out, |v| qc::matrix_product(m, *v));
    }
    pub fn quat_to_matrix<T: F>(q: &[Q<T>], out: &mut [M<T>]) {
        for (o, q) in out.iter_mut().zip(q) {
            let [a, b, c] = qc::to_dcm(ld(q));
            *o = [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]];
        }
    }
    pub fn matrix_to_quat<T: F>(m: &[M<T>], out: &mut [Q<T>]) {
        for (o, m) in out.iter_mut().zip(m) {
            let d = [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]];
            *o = st(qc::from_dcm(d));
        }
    }
    pub fn quat_to_euler_zyx<T: F>(q: &[Q<T>], out: &mut [V<T>]) {
        super::each(q, out, |q| qc::to_euler_angles(Intrinsic, S::ZYX, ld(q)));
    }
    pub fn quat_to_euler_zyz<T: F>(q: &[Q<T>], out: &mut [V<T>]) {
        super::each(q, out, |q| qc::to_euler_angles(Intrinsic, S::ZYZ, ld(q)));
    }
    pub fn euler_to_quat_zyx<T: F>(a: &[V<T>], out: &mut [Q<T>]) {
        super::each(a, out, |a| st(qc::from_euler_angles(Intrinsic, S::ZYX, *a)));
    }
    pub fn euler_to_quat_zyz<T: F>(a: &[V<T>], out: &mut [Q<T>]) {
        super::each(a, out, |a| st(qc::from_euler_angles(Intrinsic, S::ZYZ, *a)));
    }
    pub fn quat_to_rotvec<T: F>(q: &[Q<T>], out: &mut [V<T>]) {
        super::each(q, out, |q| qc::to_rotation_vector(ld(q)));
    }
    pub fn rotvec_to_quat<T: F>(r: &[V<T>], out: &mut [Q<T>]) {
        super::each(r, out, |r| st(qc::from_rotation_vector(*r)));
    }
    pub fn slerp<T: F>(a: &[Q<T>], b: &[Q<T>], t: &[T], out: &mut [Q<T>]) {
        for (((o, p), q), &t) in out.iter_mut().zip(a).zip(b).zip(t) {
            *o = st(qc::slerp(ld(p), ld(q), t));
        }
    }
    pub fn resample<T: F>(times: &[i64], q: &[Q<T>], new_times: &[i64], out: &mut [Q<T>]) {
        super::walk(times, new_times, out, |j, u| {
            st(qc::slerp(ld(&q[j]), ld(&q[j + 1]), u))
        });
    }
    pub fn unflip<T: F>(q: &[Q<T>], out: &mut [Q<T>]) {
        super::unflip_rows(q, out, ld, qc::dot, qc::negate, st);
    }
    pub fn normalize<T: F>(q: &[Q<T>], out: &mut [Q<T>]) {
        super::each(q, out, |q| st(qc::normalize(ld(q))));
    }
}

macro_rules! uv_mod {
    ($m:ident, $t:ident, $W:expr, $R:ident, $V:ident, $M:ident, $w:ident) => {
        /// ultraviolet's wide SoA types: rows are gathered into lanes (padded with the identity
        /// or zeros), computed, and scattered back. The gather/scatter is timed.
        pub mod $m {
            use crate::{M, Q, V};
            use ultraviolet::interp::Slerp;
            use ultraviolet::{$M, $R, $V, $w};
            type T = $t;
            const W: usize = $W;
            const QPAD: Q<T> = [0.0, 0.0, 0.0, 1.0];
            const VPAD: V<T> = [0.0; 3];
            const MPAD: M<T> = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

            #[inline(always)]
            fn gather<const K: usize>(rows: &[[T; K]], pad: [T; K]) -> [$w; K] {
                let mut c = pad.map(|p| [p; W]);
                for (i, r) in rows.iter().enumerate() {
                    for (ck, &x) in c.iter_mut().zip(r) {
                        ck[i] = x;
                    }
                }
                c.map($w::new)
            }
            #[inline(always)]
            fn scatter<const K: usize>(v: [$w; K], out: &mut [[T; K]]) {
                let a = v.map(|x| x.to_array());
                for (i, o) in out.iter_mut().enumerate() {
                    for (x, ak) in o.iter_mut().zip(&a) {
                        *x = ak[i];
                    }
                }
            }
            #[inline(always)]
            fn rot(rows: &[Q<T>]) -> $R {
                $R::from_quaternion_array(gather(rows, QPAD))
            }
            #[inline(always)]
            fn vec3(rows: &[V<T>]) -> $V {
                let [x, y, z] = gather(rows, VPAD);
                $V::new(x, y, z)
            }
            #[inline(always)]
            fn put_v(v: $V, out: &mut [V<T>]) {
                scatter([v.x, v.y, v.z], out)
            }
            #[inline(always)]
            fn put_q(r: $R, out: &mut [Q<T>]) {
                scatter(r.into_quaternion_array(), out)
            }

            pub fn compose(a: &[Q<T>], b: &[Q<T>], out: &mut [Q<T>]) {
                for ((o, p), q) in out.chunks_mut(W).zip(a.chunks(W)).zip(b.chunks(W)) {
                    put_q(rot(p) * rot(q), o);
                }
            }
            pub fn rotate(q: &[Q<T>], v: &[V<T>], out: &mut [V<T>]) {
                for ((o, q), v) in out.chunks_mut(W).zip(q.chunks(W)).zip(v.chunks(W)) {
                    put_v(rot(q) * vec3(v), o);
                }
            }
            /// The rotor is splatted and turned into a wide matrix once (uv's advice for one
            /// rotation applied to many vectors).
            pub fn rotate_by_one(q: Q<T>, v: &[V<T>], out: &mut [V<T>]) {
                let m = $R::from_quaternion_array(q.map($w::splat)).into_matrix();
                for (o, v) in out.chunks_mut(W).zip(v.chunks(W)) {
                    put_v(m * vec3(v), o);
                }
            }
            pub fn quat_to_matrix(q: &[Q<T>], out: &mut [M<T>]) {
                for (o, q) in out.chunks_mut(W).zip(q.chunks(W)) {
                    let m = rot(q).into_matrix();
                    let [c0, c1, c2] = m.cols;
                    scatter([c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z], o);
                }
            }
            pub fn matrix_to_quat(m: &[M<T>], out: &mut [Q<T>]) {
                for (o, m) in out.chunks_mut(W).zip(m.chunks(W)) {
                    let c = gather(m, MPAD);
                    let mat = $M::new(
                        $V::new(c[0], c[3], c[6]),
                        $V::new(c[1], c[4], c[7]),
                        $V::new(c[2], c[5], c[8]),
                    );
                    put_q(mat.into_rotor3(), o);
                }
            }
            /// uv's only Euler convention: `from_euler_angles(roll, pitch, yaw)`, fed with
            /// `[a, b, c]` as `yaw = a, pitch = b, roll = c`. As a quaternion this is intrinsic
            /// `YXZ` with angles `[-a, b, c]` (checked in the tests).
            pub fn euler_to_quat_yxz(a: &[V<T>], out: &mut [Q<T>]) {
                for (o, a) in out.chunks_mut(W).zip(a.chunks(W)) {
                    let [yaw, pitch, roll] = gather(a, VPAD);
                    put_q($R::from_euler_angles(roll, pitch, yaw), o);
                }
            }
            pub fn slerp(a: &[Q<T>], b: &[Q<T>], t: &[T], out: &mut [Q<T>]) {
                for (((o, p), q), t) in out
                    .chunks_mut(W)
                    .zip(a.chunks(W))
                    .zip(b.chunks(W))
                    .zip(t.chunks(W))
                {
                    let mut tl = [0.0 as T; W];
                    tl[..t.len()].copy_from_slice(t);
                    put_q(rot(p).slerp(rot(q), $w::new(tl)), o);
                }
            }
            pub fn normalize(q: &[Q<T>], out: &mut [Q<T>]) {
                for (o, q) in out.chunks_mut(W).zip(q.chunks(W)) {
                    put_q(rot(q).normalized(), o);
                }
            }
        }
    };
}

/// ultraviolet 0.10: `Rotor3x8` / `Vec3x8` / `Mat3x8` over `f32x8`, `DRotor3x4` / `DVec3x4` /
/// `DMat3x4` over `f64x4` (feature `f64`).
pub mod uv_impl {
    uv_mod!(f32, f32, 8, Rotor3x8, Vec3x8, Mat3x8, f32x8);
    uv_mod!(f64, f64, 4, DRotor3x4, DVec3x4, DMat3x4, f64x4);
}
