//! Bad and extreme input for every function of src/quat.rs, src/convert/axis_angle.rs and
//! src/convert/rotvec.rs, in f32 and f64: NaN, infinities, signed zeros, zero quaternions and
//! axes, huge (1e200 / 1e30), tiny (1e-200 / 1e-30), subnormal and near-MAX components.
//!
//! The rules (lib.rs, "Bad input"): never a panic; NaN or infinity in gives NaN out for
//! the rotation functions; a zero quaternion or axis gives NaN, or `None` from the `try_*` forms;
//! any finite non-zero input whose result is representable gives a correct finite result, however
//! small or large its components. The algebraic functions (`norm`, `exp`, `ln`, products) follow
//! IEEE arithmetic instead: `norm` of an infinite quaternion is +inf, `e^(-inf) = 0`,
//! `ln 0 = -inf`, and a result too large for the type overflows to infinity.

mod common;

use common::{hnorm, hp, hq};
use quat_core::{Quat, Real, Vec3};

/// Component values: signed zeros, ordinary, huge, tiny, subnormal, extreme and non-finite.
fn specials<T: Real>() -> Vec<T> {
    let v: &[f64] = if T::EPSILON.to_f64() > 1e-10 {
        &[
            0.0, -0.0, 1.0, -1.0, 0.6, 1e30, -1e30, 1e-30, -1e-30, 1e-40, 3e38, -3e38,
        ]
    } else {
        &[
            0.0, -0.0, 1.0, -1.0, 0.6, 1e200, -1e200, 1e-200, -1e-200, 1e-310, 1.7e308, -1.7e308,
        ]
    };
    let mut out: Vec<T> = v.iter().map(|&x| T::from_f64(x)).collect();
    out.extend([T::MIN_POSITIVE, T::INFINITY, -T::INFINITY, T::NAN]);
    out
}

/// Every quaternion whose components are all drawn from [`specials`] (16^4 of them).
fn grid<T: Real>() -> Vec<Quat<T>> {
    let s = specials::<T>();
    let mut out = Vec::with_capacity(s.len().pow(4));
    for &w in &s {
        for &x in &s {
            for &y in &s {
                for &z in &s {
                    out.push(Quat::new(w, x, y, z));
                }
            }
        }
    }
    out
}

fn grid3<T: Real>() -> Vec<Vec3<T>> {
    let s = specials::<T>();
    let mut out = vec![];
    for &x in &s {
        for &y in &s {
            for &z in &s {
                out.push([x, y, z]);
            }
        }
    }
    out
}

fn eps<T: Real>() -> f64 {
    T::EPSILON.to_f64()
}

fn all_nan<T: Real>(q: Quat<T>) -> bool {
    q.to_wxyz().iter().all(|c| c.is_nan())
}

fn max_abs<T: Real>(c: &[T]) -> f64 {
    c.iter().map(|x| x.to_f64().abs()).fold(0.0, f64::max)
}

fn is_zero<T: Real>(q: Quat<T>) -> bool {
    q.to_wxyz().iter().all(|c| *c == T::ZERO)
}

/// `| |q| - 1 |` in eps, from the exact components.
fn unit_err<T: Real>(q: Quat<T>) -> f64 {
    (&hnorm(&hq(q)) - &hp(1.0)).abs().to_f64() / eps::<T>()
}

fn vunit_err<T: Real>(v: Vec3<T>) -> f64 {
    unit_err(Quat::from_parts(T::ZERO, v))
}

/// True when `|q|` itself, not only its square, is a finite float: the quaternion is a valid
/// direction for the normalising functions. Components above MAX/2 may overflow `|q|`.
fn norm_representable<T: Real>(q: Quat<T>) -> bool {
    q.is_finite() && max_abs(&q.to_wxyz()) < T::MAX.to_f64() / 2.0
}

/// The same direction: where `a` has a zero, `b` does (`b` may also have zeros where `a_i / |a|`
/// underflows); signs agree; the largest component matches in place.
fn same_direction<T: Real>(q: Quat<T>, u: Quat<T>) -> bool {
    let (a, b) = (q.to_wxyz(), u.to_wxyz());
    let big = (0..4)
        .max_by(|&i, &j| a[i].abs().partial_cmp(&a[j].abs()).unwrap())
        .unwrap();
    (0..4).all(|i| a[i] != T::ZERO || b[i] == T::ZERO)
        && (0..4).all(|i| b[i] == T::ZERO || b[i].is_sign_negative() == a[i].is_sign_negative())
        && b[big].is_sign_negative() == a[big].is_sign_negative()
        && b[big].abs() >= T::HALF
}

fn normalize_inverse<T: Real>() {
    for q in grid::<T>() {
        let n = q.normalize();
        let t = q.try_normalize();
        let inv = q.inverse();
        let ti = q.try_inverse();
        if !q.is_finite() || is_zero(q) {
            assert!(all_nan(n), "normalize {q:?} = {n:?}");
            assert!(t.is_none() && ti.is_none(), "try_* {q:?}");
            assert!(all_nan(inv), "inverse {q:?} = {inv:?}");
            continue;
        }
        // Every finite non-zero quaternion has a direction, whatever its scale.
        assert_eq!(t, Some(n));
        assert!(unit_err(n) <= 2.0, "normalize {q:?} = {n:?}");
        assert!(same_direction(q, n), "normalize {q:?} = {n:?}");
        // Where 1/|q| is a normal float, q^-1 = q* / |q|^2 exactly to a few eps: direction
        // q*, length 1/|q|.
        let m = max_abs(&q.to_wxyz());
        let tiny = T::MIN_POSITIVE.to_f64() / eps::<T>();
        if m >= tiny && m <= 1.0 / tiny {
            assert_eq!(ti, Some(inv), "try_inverse {q:?}");
            let len = (&hnorm(&hq(inv)) * &hnorm(&hq(q))).to_f64();
            assert!(
                (len - 1.0).abs() <= 4.0 * eps::<T>(),
                "|q^-1| |q| for {q:?}: {len}"
            );
            let d = inv.normalize().angle_between(q.conjugate());
            assert!(
                d.to_f64() <= 4.0 * eps::<T>(),
                "direction of q^-1 for {q:?}"
            );
        }
    }
}

fn norm_dot_conjugate<T: Real>() {
    for q in grid::<T>() {
        let n = q.norm();
        if q.is_nan() {
            assert!(n.is_nan() && q.norm_squared().is_nan() && q.dot(q).is_nan());
        } else if !q.is_finite() {
            assert_eq!(n, T::INFINITY);
        } else if is_zero(q) {
            assert_eq!(n, T::ZERO);
        } else if norm_representable(q) {
            // Scaled internally: exact to about 1 eps for tiny and huge components alike.
            // Relative 1 eps, or half the subnormal spacing where |q| is subnormal.
            let r = hnorm(&hq(q));
            let err = (&hp(n.to_f64()) - &r).abs().to_f64();
            let tol = r.to_f64() * eps::<T>() + (T::MIN_POSITIVE * T::EPSILON).to_f64() / 2.0;
            assert!(err <= tol, "norm {q:?} = {n:?}");
        }
        let c = q.conjugate();
        assert_eq!(c.w.to_f64().to_bits(), q.w.to_f64().to_bits());
        assert_eq!((-c.x).to_f64().to_bits(), q.x.to_f64().to_bits());
        assert_eq!(q.is_nan(), q.to_wxyz().iter().any(|c| c.is_nan()));
        assert!(!q.is_unit(T::from_f64(0.5)) || n.to_f64() > 0.4);
    }
}

fn exp_ln_powf<T: Real>() {
    let s = [T::HALF, T::TWO, -T::ONE, T::ZERO];
    for q in grid::<T>() {
        let e = q.exp();
        let l = q.ln();
        if q.is_nan() {
            assert!(e.is_nan() && l.is_nan(), "exp/ln {q:?}: {e:?} {l:?}");
            for &p in &s {
                assert!(q.powf(p).is_nan());
            }
            continue;
        }
        if is_zero(q) {
            // e^0 = 1; ln 0 = -inf (documented); 0^s = 0 for s > 0, NaN otherwise.
            assert_eq!(e, Quat::identity());
            assert_eq!(l.w, -T::INFINITY);
            assert!(l.vector().iter().all(|c| c.is_finite()));
            assert_eq!(
                q.powf(T::HALF),
                Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO)
            );
            assert!(all_nan(q.powf(T::ZERO)) && all_nan(q.powf(-T::ONE)));
            continue;
        }
        if !q.is_finite() {
            assert!(!l.is_finite(), "ln {q:?} = {l:?}");
            continue;
        }
        // Finite non-zero q: ln has |vector| = the angle in [0, pi] and scalar ln|q|.
        if norm_representable(q) {
            assert!(l.is_finite(), "ln {q:?} = {l:?}");
            let phi = common::hnorm(&hq(Quat::from_parts(T::ZERO, l.vector()))).to_f64();
            assert!(
                phi <= core::f64::consts::PI * (1.0 + 2.0 * eps::<T>()),
                "ln {q:?}"
            );
            let h = hq(q);
            let hv = hnorm(&[hp(0.0), h[1].clone(), h[2].clone(), h[3].clone()]);
            let reference = hv.atan2(&h[0]).to_f64();
            if reference > 0.0 && reference >= T::MIN_POSITIVE.to_f64() {
                let rel = (phi - reference).abs() / (reference * eps::<T>());
                assert!(rel <= 2.0, "ln {q:?} = {l:?}: angle {phi} vs {reference}");
            }
        }
        // exp of a finite q is finite while e^w and the magnitudes stay in range.
        if q.w.to_f64() < 80.0 && max_abs(&q.vector()) < 1e30 {
            assert!(e.is_finite(), "exp {q:?} = {e:?}");
        }
        for &p in &s {
            let _ = q.powf(p);
        }
    }
    // exp(-inf) = 0 (IEEE, as for reals).
    let z = Quat::new(-T::INFINITY, T::ZERO, T::ZERO, T::ZERO).exp();
    assert_eq!(z, Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO));
}

fn rotate_and_products<T: Real>() {
    let g = grid::<T>();
    let vs = [
        [T::ONE, T::from_f64(-2.0), T::HALF],
        [T::NAN, T::ZERO, T::ZERO],
        [T::INFINITY, T::ZERO, T::ZERO],
        [T::ZERO; 3],
        [T::from_f64(1e20), T::ZERO, -T::from_f64(1e20)],
    ];
    let ps = [
        Quat::identity(),
        Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO),
        Quat::nan(),
        Quat::new(T::HALF, -T::HALF, T::HALF, T::HALF),
        Quat::new(T::INFINITY, T::ZERO, T::ZERO, T::ZERO),
    ];
    for &q in &g {
        let u = q.normalize();
        for v in vs {
            let r = u.rotate(v);
            let ri = u.rotate_inverse(v);
            let bad = u.is_nan() || v.iter().any(|c| !c.is_finite());
            if bad {
                assert!(r.iter().any(|c| !c.is_finite()), "rotate {q:?} {v:?}");
            } else {
                let vn = max_abs(&v);
                assert!(
                    max_abs(&r) <= 1.8 * vn.max(1e-300) && max_abs(&ri) <= 1.8 * vn.max(1e-300)
                );
                let back = u.rotate_inverse(r);
                for i in 0..3 {
                    assert!((back[i].to_f64() - v[i].to_f64()).abs() <= 12.0 * eps::<T>() * vn);
                }
            }
        }
        for p in ps {
            let prod = q * p;
            let quot = q / p;
            let _ = (
                q + p,
                q - p,
                -q,
                q * T::TWO,
                q / T::ZERO,
                q.dot(p),
                p.scale(T::NAN),
            );
            if q.is_nan() || p.is_nan() {
                assert!(all_nan(prod), "{q:?} * {p:?} = {prod:?}");
            }
            if is_zero(p) || !p.is_finite() || q.is_nan() {
                assert!(all_nan(quot), "{q:?} / {p:?} = {quot:?}");
            }
            let mut m = q;
            m *= p;
            m += p;
            m -= p;
        }
        let _: [T; 4] = q.into();
        let _ = Quat::from(q.to_wxyz());
        assert_eq!(
            Quat::from_xyzw(q.to_xyzw())
                .to_wxyz()
                .map(|c| c.to_f64().to_bits()),
            q.to_wxyz().map(|c| c.to_f64().to_bits())
        );
    }
}

fn angles_and_canonical<T: Real>() {
    let g = grid::<T>();
    let ps = [
        Quat::identity(),
        Quat::new(T::HALF, -T::HALF, T::HALF, T::HALF),
        Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO),
        Quat::nan(),
    ];
    let pi = core::f64::consts::PI * (1.0 + 2.0 * eps::<T>());
    for &q in &g {
        let a = q.angle();
        let valid = q.is_finite() && !is_zero(q);
        if valid {
            assert!(a.to_f64() >= 0.0 && a.to_f64() <= pi, "angle {q:?} = {a:?}");
            // The angle depends on the direction of q only.
            let an = q.normalize().angle();
            assert!(
                (a.to_f64() - an.to_f64()).abs() <= 4.0 * eps::<T>() * (1.0 + a.to_f64()),
                "angle {q:?} = {a:?}, normalised {an:?}"
            );
        } else {
            assert!(a.is_nan(), "angle {q:?} = {a:?}");
        }
        for p in ps {
            let b = q.angle_between(p);
            let pv = p.is_finite() && !is_zero(p);
            if valid && pv {
                assert!(
                    b.to_f64() >= 0.0 && b.to_f64() <= pi,
                    "angle_between {q:?} = {b:?}"
                );
            } else {
                assert!(b.is_nan(), "angle_between {q:?} {p:?} = {b:?}");
                assert!(!q.approx_eq_rotation(p, T::ONE));
            }
        }
        if valid {
            assert_eq!(q.angle_between(-q), T::ZERO, "{q:?}");
        }
        // A sign flip at most; NaN components stay NaN.
        let c = q.canonical();
        let bits = |q: Quat<T>| q.to_wxyz().map(|x| x.to_f64().to_bits());
        assert!(
            bits(c) == bits(q) || bits(c) == bits(-q),
            "canonical {q:?} = {c:?}"
        );
        if !q.is_nan() {
            if let Some(lead) = c.to_wxyz().into_iter().find(|x| *x != T::ZERO) {
                assert!(lead > T::ZERO, "canonical {q:?} = {c:?}");
            }
        }
    }
}

fn axis_angle_out<T: Real>() {
    for q in grid::<T>() {
        let (axis, angle) = q.to_axis_angle();
        let r = q.to_rotvec();
        if !q.is_finite() || is_zero(q) {
            assert!(
                axis.iter().all(|c| c.is_nan()) && angle.is_nan(),
                "to_axis_angle {q:?}: {axis:?} {angle:?}"
            );
            assert!(r.iter().all(|c| c.is_nan()), "to_rotvec {q:?} = {r:?}");
            continue;
        }
        let pi = core::f64::consts::PI * (1.0 + 2.0 * eps::<T>());
        assert!(
            angle.to_f64() >= 0.0 && angle.to_f64() <= pi,
            "to_axis_angle {q:?}: {angle:?}"
        );
        assert!(vunit_err(axis) <= 2.0, "to_axis_angle {q:?}: axis {axis:?}");
        assert!(r.iter().all(|c| c.is_finite()), "to_rotvec {q:?} = {r:?}");
        let rn = common::hnorm(&hq(Quat::from_parts(T::ZERO, r))).to_f64();
        assert!(rn <= pi, "to_rotvec {q:?} = {r:?}");
        // Both come back to the same rotation.
        let u = q.normalize();
        let qa = Quat::from_axis_angle(axis, angle);
        let qr = Quat::from_rotvec(r);
        assert!(
            qa.angle_between(u).to_f64() <= 8.0 * eps::<T>(),
            "axis-angle of {q:?}: {qa:?}"
        );
        assert!(
            qr.angle_between(u).to_f64() <= 8.0 * eps::<T>(),
            "rotvec of {q:?}: {qr:?}"
        );
    }
}

fn axis_angle_in<T: Real>() {
    let angles = {
        let mut a = specials::<T>();
        a.push(T::PI);
        a
    };
    for axis in grid3::<T>() {
        let finite_axis = axis.iter().all(|c| c.is_finite());
        let zero_axis = axis.iter().all(|c| *c == T::ZERO);
        for &t in &angles {
            let q = Quat::from_axis_angle(axis, t);
            let tq = Quat::try_from_axis_angle(axis, t);
            if !finite_axis || zero_axis {
                assert!(
                    all_nan(q) && tq.is_none(),
                    "from_axis_angle {axis:?} {t:?} = {q:?}"
                );
            } else if !t.is_finite() {
                assert!(all_nan(q), "from_axis_angle {axis:?} {t:?} = {q:?}");
            } else {
                assert_eq!(tq, Some(q));
                assert!(unit_err(q) <= 2.0, "from_axis_angle {axis:?} {t:?} = {q:?}");
                // The vector part lies along the axis: zeros where the axis has zeros.
                for (a, c) in axis.iter().zip(q.vector()) {
                    assert!(*a != T::ZERO || c == T::ZERO);
                }
            }
        }
        // Rotation vectors: finite in, unit out (while |r| is a finite float); NaN/inf in, NaN out.
        let q = Quat::from_rotvec(axis);
        if !finite_axis {
            assert!(all_nan(q), "from_rotvec {axis:?} = {q:?}");
        } else if max_abs(&axis) < T::MAX.to_f64() / 2.0 {
            assert!(unit_err(q) <= 2.0, "from_rotvec {axis:?} = {q:?}");
        }
    }
}

#[test]
fn normalize_and_inverse() {
    normalize_inverse::<f64>();
    normalize_inverse::<f32>();
}

#[test]
fn norm_dot_and_conjugate() {
    norm_dot_conjugate::<f64>();
    norm_dot_conjugate::<f32>();
}

#[test]
fn exp_ln_and_powf() {
    exp_ln_powf::<f64>();
    exp_ln_powf::<f32>();
}

#[test]
fn rotate_and_operators() {
    rotate_and_products::<f64>();
    rotate_and_products::<f32>();
}

#[test]
fn angle_angle_between_canonical() {
    angles_and_canonical::<f64>();
    angles_and_canonical::<f32>();
}

#[test]
fn to_axis_angle_and_rotvec() {
    axis_angle_out::<f64>();
    axis_angle_out::<f32>();
}

#[test]
fn from_axis_angle_and_rotvec() {
    axis_angle_in::<f64>();
    axis_angle_in::<f32>();
}

/// Signed zeros: `w = -0.0` is a half turn like `w = +0.0`; the sign bit must not leak NaN or
/// a wrong angle.
#[test]
fn negative_zero_w() {
    let q = Quat::new(-0.0f64, 0.0, 0.0, 1.0);
    assert_eq!(q.angle(), core::f64::consts::PI);
    let (axis, angle) = q.to_axis_angle();
    assert_eq!(angle, core::f64::consts::PI);
    assert_eq!(axis[2].abs(), 1.0);
    assert_eq!(q.to_rotvec()[2].abs(), core::f64::consts::PI);
    assert_eq!(q.canonical(), Quat::new(-0.0, 0.0, 0.0, 1.0));
    assert_eq!(
        Quat::new(-0.0f64, 0.0, -1.0, 0.0).canonical(),
        Quat::new(0.0, -0.0, 1.0, -0.0)
    );
    let l = q.ln();
    assert_eq!(l.w, 0.0);
    assert!((l.z - core::f64::consts::FRAC_PI_2).abs() <= 1e-16);
    // -0 as the whole quaternion is still zero.
    assert!(Quat::new(-0.0f32, -0.0, -0.0, -0.0).to_rotvec()[0].is_nan());
    assert!(Quat::new(-0.0f32, -0.0, -0.0, -0.0).angle().is_nan());
    assert_eq!(
        Quat::new(1.0f64, -0.0, 0.0, 0.0).to_rotvec()[0].to_bits(),
        (-0.0f64).to_bits()
    );
}
