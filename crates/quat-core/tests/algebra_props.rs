//! Property tests: the algebra, axis-angle and rotation-vector functions against nalgebra 0.35
//! (`Quaternion<T>`, `UnitQuaternion<T>`), in f32 and f64, with tolerances in eps of the type.
//!
//! Each property runs the same inputs in both types. Where nalgebra is known to be inaccurate
//! (its `ln` takes `acos(w/|q|)`, which loses digits near angle 0 and pi; `exp` returns the
//! identity, dropping `e^w`, when `|v| <= eps`; `angle_to` forms `b a*` first, which costs the
//! relative accuracy of tiny angles), the check goes to a high-precision reference instead: the
//! 192-bit `Hp` of tests/common, or for f32 inputs nalgebra in f64.

mod common;

use common::{hp, hq, Hp};
use nalgebra::{Quaternion, RealField, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use quat_core::{Quat, Real, Vec3};

type R = Result<(), TestCaseError>;

fn na<T: Real>(q: Quat<T>) -> Quaternion<T> {
    Quaternion::new(q.w, q.x, q.y, q.z)
}

fn ours<T: Real>(q: &Quaternion<T>) -> Quat<T> {
    let [i, j, k, w]: [T; 4] = q.coords.into();
    Quat::new(w, i, j, k)
}

fn unit_na<T: Real + RealField>(q: Quat<T>) -> UnitQuaternion<T> {
    Unit::new_unchecked(na(q))
}

fn qt<T: Real>(a: [f64; 4]) -> Quat<T> {
    Quat::new(
        T::from_f64(a[0]),
        T::from_f64(a[1]),
        T::from_f64(a[2]),
        T::from_f64(a[3]),
    )
}

fn vt<T: Real>(a: [f64; 3]) -> Vec3<T> {
    a.map(T::from_f64)
}

/// `T::from_f64` (nalgebra's `RealField` has a function of the same name).
fn tf<T: Real>(x: f64) -> T {
    T::from_f64(x)
}

fn f64s<T: Real>(q: Quat<T>) -> [f64; 4] {
    q.to_wxyz().map(Real::to_f64)
}

fn eps<T: Real>() -> f64 {
    T::EPSILON.to_f64()
}

fn norm4(a: [f64; 4]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Largest componentwise difference, in eps of `T` times `scale`.
fn diff<T: Real>(a: Quat<T>, b: Quat<T>, scale: f64) -> f64 {
    let (a, b) = (f64s(a), f64s(b));
    (0..4).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max) / (eps::<T>() * scale)
}

/// As [`diff`], but `q` and `-q` count as equal.
fn diff_pm<T: Real>(a: Quat<T>, b: Quat<T>, scale: f64) -> f64 {
    diff(a, b, scale).min(diff(a, -b, scale))
}

fn vdiff<T: Real>(a: Vec3<T>, b: Vec3<T>, scale: f64) -> f64 {
    (0..3)
        .map(|i| (a[i].to_f64() - b[i].to_f64()).abs())
        .fold(0.0, f64::max)
        / (eps::<T>() * scale)
}

fn check<T: Real>(op: &str, err: f64, bound: f64) -> R {
    let ty = ty::<T>();
    prop_assert!(
        err <= bound,
        "{op} ({ty}): {err:.3} eps exceeds the tolerance {bound} eps"
    );
    Ok(())
}

fn ty<T: Real>() -> &'static str {
    if eps::<T>() > 1e-10 {
        "f32"
    } else {
        "f64"
    }
}

/// Any quaternion with components in [-2, 2], not near zero.
fn quat() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(-2.0f64..2.0).prop_filter("not near zero", |q| norm4(*q) > 0.1)
}

/// A unit quaternion (in f64; rounding to f32 leaves it within 1 eps of unit norm).
fn unit() -> impl Strategy<Value = [f64; 4]> {
    quat().prop_map(|q| {
        let n = norm4(q);
        q.map(|x| x / n)
    })
}

fn vec3(r: f64) -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-r..r)
}

fn axis() -> impl Strategy<Value = [f64; 3]> {
    vec3(2.0).prop_filter("axis not near zero", |a| {
        a.iter().map(|x| x * x).sum::<f64>() > 1e-2
    })
}

// ---- the algebra ----------------------------------------------------------------------------

fn product<T: Real + RealField>(p: [f64; 4], q: [f64; 4]) -> R {
    let (p, q) = (qt::<T>(p), qt::<T>(q));
    let s = p.norm().to_f64() * q.norm().to_f64();
    check::<T>("mul", diff(p * q, ours(&(na(p) * na(q))), s), 2.0)?;
    // As rotations: p * q applies q first, in both crates.
    let (pu, qu) = (p.normalize(), q.normalize());
    let v = [T::ONE, tf::<T>(-0.5), tf::<T>(0.25)];
    let both = (pu * qu).rotate(v);
    let nv = (unit_na(pu) * unit_na(qu)) * Vector3::from(v);
    check::<T>("mul order", vdiff(both, nv.into(), 1.0), 8.0)
}

fn conj_norm_dot<T: Real + RealField>(p: [f64; 4], q: [f64; 4]) -> R {
    let (p, q) = (qt::<T>(p), qt::<T>(q));
    prop_assert_eq!(p.conjugate(), ours(&na(p).conjugate()));
    let n = p.norm().to_f64();
    check::<T>("norm", (n - na(p).norm().to_f64()).abs() / n, 1.0)?;
    let sq = p.norm_squared().to_f64();
    check::<T>(
        "norm_squared",
        (sq - na(p).norm_squared().to_f64()).abs() / sq,
        2.0,
    )?;
    let s = n * q.norm().to_f64();
    check::<T>(
        "dot",
        (p.dot(q).to_f64() - na(p).dot(&na(q)).to_f64()).abs() / (eps::<T>() * s),
        2.0,
    )
}

fn normalize_inverse_div<T: Real + RealField>(p: [f64; 4], q: [f64; 4]) -> R {
    let (p, q) = (qt::<T>(p), qt::<T>(q));
    check::<T>(
        "normalize",
        diff(p.normalize(), ours(&na(p).normalize()), 1.0),
        // nalgebra divides (1 rounding); we multiply by 1/|q| (2 roundings).
        2.0,
    )?;
    let n = q.norm().to_f64();
    let inv = ours(&na(q).try_inverse().unwrap());
    // Two roundings apart: ours q* (1/|q|)(1/|q|), nalgebra's q* / |q|^2.
    check::<T>("inverse", diff(q.inverse(), inv, 1.0 / n), 5.0)?;
    let h = hq(q);
    let n2 = (0..4).fold(hp(0.0), |s, i| &s + &(&h[i] * &h[i]));
    let hinv = [
        &h[0] / &n2,
        -&(&h[1] / &n2),
        -&(&h[2] / &n2),
        -&(&h[3] / &n2),
    ];
    let got = f64s(q.inverse());
    let e = (0..4)
        .map(|i| (got[i] - hinv[i].to_f64()).abs() * n / eps::<T>())
        .fold(0.0, f64::max);
    check::<T>("inverse (vs Hp)", e, 3.0)?;
    let d = ours(&na(p).right_div(&na(q)).unwrap());
    let s = p.norm().to_f64() / n;
    check::<T>("div", diff(p / q, d, s), 5.0)
}

fn exp<T: Real + RealField>(w: f64, v: [f64; 3]) -> R {
    let q = Quat::from_parts(tf::<T>(w), vt::<T>(v));
    let e = q.w.to_f64().exp();
    let t = Real::to_f64(quat_core::vec3::norm(q.vector()));
    if t > eps::<T>() {
        check::<T>("exp", diff(q.exp(), ours(&na(q).exp()), e), 3.0)
    } else {
        // nalgebra returns the identity here, without the factor e^w: compare with e^w (1, v).
        let reference = Quat::from_parts(tf::<T>(e), vt::<T>(v.map(|x| x * e)));
        check::<T>("exp (tiny v)", diff(q.exp(), reference, e), 1.0)
    }
}

fn ln<T: Real + RealField>(q: [f64; 4]) -> R {
    let q = qt::<T>(q);
    let l = q.ln();
    let n = q.norm().to_f64();
    let vn = Real::to_f64(quat_core::vec3::norm(q.vector()));
    // ln |q|: absolute error 1 eps of ln|q| plus the rounding of |q|.
    let lw = na(q).ln().w.to_f64();
    check::<T>("ln scalar", (l.w.to_f64() - lw).abs() / eps::<T>(), 2.0)?;
    let h = hq(q);
    let hv = (&(&(&h[1] * &h[1]) + &(&h[2] * &h[2])) + &(&h[3] * &h[3])).sqrt();
    let phi = hv.atan2(&h[0]);
    // |vector part| of our result, taken exactly (an f64 norm would add its own rounding).
    let hl = hq(l);
    let got = (&(&(&hl[1] * &hl[1]) + &(&hl[2] * &hl[2])) + &(&hl[3] * &hl[3]))
        .sqrt()
        .to_f64();
    if vn / n > 0.5 && q.w.to_f64() / n > -0.5 {
        // acos is well conditioned here: nalgebra is a fair reference.
        let nl = ours(&na(q).ln());
        let angle = phi.to_f64();
        check::<T>("ln", diff(l, nl, angle.max(1.0)), 4.0)?;
    }
    // The angle of ln, against the 192-bit reference, everywhere: 2 eps for the angle itself, plus
    // the roundings of `phi / |a|` and of the scaled components that the length of the vector
    // part adds (2.08 eps found by proptest in f32).
    let e = (got - phi.to_f64()).abs() / (phi.to_f64() * eps::<T>());
    check::<T>("ln |vector| (vs Hp)", e, 2.5)
}

fn powf<T: Real + RealField>(q: [f64; 4], s: f64) -> R {
    let q = qt::<T>(q);
    let st = tf::<T>(s);
    let n = q.norm().to_f64();
    let scale = n.powf(s) * (1.0 + s.abs() * (1.0 + n.ln().abs()));
    if Real::to_f64(quat_core::vec3::norm(q.vector())) / n > 0.5 && q.w.to_f64() / n > -0.5 {
        let nl = ours(&na(q).powf(st));
        check::<T>("powf", diff(q.powf(st), nl, scale), 8.0)?;
        // Unit: the rotation by s times the angle. nalgebra's UnitQuaternion::powf takes the
        // short way (angle in [0, pi]); ours follows the sign of q, so canonicalise first.
        let u = q.normalize().canonical();
        let up = ours(unit_na(u).powf(st).quaternion());
        check::<T>("powf unit", diff_pm(u.powf(st), up, 1.0 + s.abs()), 8.0)?;
    }
    Ok(())
}

fn rotate<T: Real + RealField>(q: [f64; 4], v: [f64; 3]) -> R {
    let (q, v) = (qt::<T>(q), vt::<T>(v));
    let nv: [T; 3] = (unit_na(q) * Vector3::from(v)).into();
    let s = Real::to_f64(quat_core::vec3::norm(v)).max(eps::<T>());
    check::<T>("rotate", vdiff(q.rotate(v), nv, s), 3.0)?;
    let ni: [T; 3] = unit_na(q)
        .inverse_transform_vector(&Vector3::from(v))
        .into();
    check::<T>("rotate_inverse", vdiff(q.rotate_inverse(v), ni, s), 3.0)
}

fn angle_between<T: Real + RealField>(a: [f64; 4], b: [f64; 4]) -> R {
    let (a, b) = (qt::<T>(a), qt::<T>(b));
    let ours_angle = a.angle_between(b).to_f64();
    let (au, bu) = (a.normalize(), b.normalize());
    let na_angle = unit_na(au).angle_to(&unit_na(bu)).to_f64();
    // nalgebra's product b a* carries about 2 eps of absolute error into the angle.
    let e = (ours_angle - na_angle).abs() / eps::<T>();
    check::<T>("angle_between vs angle_to", e, 4.0 + 2.0 * ours_angle)?;
    // q and -q are one rotation.
    prop_assert_eq!(a.angle_between(-b), a.angle_between(b));
    prop_assert!(a.angle_between(a) == T::ZERO);
    Ok(())
}

/// Tiny relative angles, where `angle_to` is only absolutely accurate: check against `Hp`.
fn angle_between_tiny<T: Real + RealField>(a: [f64; 4], axis: [f64; 3], log_t: f64) -> R {
    let a = qt::<T>(a).normalize();
    let t = 10f64.powf(log_t);
    let d = Quat::<T>::from_axis_angle(vt(axis), tf::<T>(t));
    let b = (d * a).normalize();
    let (ha, hb) = (hq(a), hq(b));
    let na_ = common::hnorm(&ha);
    let nb = common::hnorm(&hb);
    let ua: Vec<Hp> = ha.iter().map(|x| x / &na_).collect();
    let ub: Vec<Hp> = hb.iter().map(|x| x / &nb).collect();
    let dot = (0..4).fold(hp(0.0), |s, i| &s + &(&ua[i] * &ub[i]));
    let sgn = if dot.is_neg() { hp(-1.0) } else { hp(1.0) };
    let (mut dm, mut dp) = (hp(0.0), hp(0.0));
    for i in 0..4 {
        let bi = &ub[i] * &sgn;
        let m = &bi - &ua[i];
        let p = &bi + &ua[i];
        dm = &dm + &(&m * &m);
        dp = &dp + &(&p * &p);
    }
    let reference = (&hp(4.0) * &dm.sqrt().atan2(&dp.sqrt())).to_f64();
    let got = a.angle_between(b).to_f64();
    // Relative at every angle: the wedge terms are exact differences of products of the inputs
    // as given (no normalisation in T), so the error is a few ulps of the angle itself.
    let e = (got - reference).abs() / reference.max(f64::MIN_POSITIVE) / eps::<T>();
    check::<T>("angle_between tiny (vs Hp, relative)", e, 4.0)
}

fn canonical<T: Real + RealField>(q: [f64; 4], zero_mask: u8) -> R {
    let mut a = qt::<T>(q).to_wxyz();
    for (i, c) in a.iter_mut().enumerate() {
        if zero_mask & (1 << i) != 0 {
            *c = T::ZERO;
        }
    }
    let q = Quat::from_wxyz(a);
    let c = q.canonical();
    prop_assert!(c == q || c == -q);
    let lead = c.to_wxyz().into_iter().find(|x| *x != T::ZERO);
    prop_assert!(lead.is_none_or(|x| x > T::ZERO), "{:?}", c);
    // The same rotation in nalgebra's eyes.
    if q.norm() > T::ZERO {
        let (u, cu) = (q.normalize(), c.normalize());
        prop_assert!(unit_na(u).angle_to(&unit_na(cu)).to_f64() <= 4.0 * eps::<T>());
    }
    Ok(())
}

// ---- axis-angle and rotation vectors ----------------------------------------------------------

fn from_axis_angle<T: Real + RealField>(axis: [f64; 3], angle: f64) -> R {
    let (a, t) = (vt::<T>(axis), tf::<T>(angle));
    let q = Quat::from_axis_angle(a, t);
    let nq = UnitQuaternion::from_axis_angle(&Unit::new_normalize(Vector3::from(a)), t);
    check::<T>(
        "from_axis_angle",
        diff_pm(q, ours(nq.quaternion()), 1.0),
        2.0,
    )
}

fn to_axis_angle<T: Real + RealField>(q: [f64; 4]) -> R {
    let q = qt::<T>(q);
    let (axis, angle) = q.to_axis_angle();
    let u = unit_na(q.normalize());
    let (na_axis, na_angle) = u.axis_angle().unwrap();
    let na_axis: [T; 3] = na_axis.into_inner().into();
    let (angle, na_angle) = (angle.to_f64(), na_angle.to_f64());
    check::<T>(
        "to_axis_angle angle",
        (angle - na_angle).abs() / (angle * eps::<T>()),
        2.0,
    )?;
    // At w = 0 exactly the axis sign is a free choice (-0.0 against +0.0): accept both.
    let e = if q.w == T::ZERO {
        vdiff(axis, na_axis, 1.0).min(vdiff(axis, na_axis.map(|x| -x), 1.0))
    } else {
        vdiff(axis, na_axis, 1.0)
    };
    check::<T>("to_axis_angle axis", e, 2.0)?;
    // Round trip.
    let back = Quat::from_axis_angle(axis, tf::<T>(angle));
    check::<T>(
        "axis-angle round trip",
        diff_pm(back, q.normalize(), 1.0),
        4.0,
    )
}

fn from_rotvec<T: Real + RealField>(r: [f64; 3]) -> R {
    let r = vt::<T>(r);
    let q = Quat::from_rotvec(r);
    let nq = UnitQuaternion::from_scaled_axis(Vector3::from(r));
    check::<T>("from_rotvec", diff(q, ours(nq.quaternion()), 1.0), 2.0)
}

fn to_rotvec<T: Real + RealField>(q: [f64; 4]) -> R {
    let q = qt::<T>(q);
    let r = q.to_rotvec();
    let nr: [T; 3] = unit_na(q.normalize()).scaled_axis().into();
    let s = Real::to_f64(quat_core::vec3::norm(nr)).max(eps::<T>());
    let e = if q.w == T::ZERO {
        vdiff(r, nr, s).min(vdiff(r, nr.map(|x| -x), s))
    } else {
        vdiff(r, nr, s)
    };
    check::<T>("to_rotvec", e, 3.0)?;
    let back = Quat::from_rotvec(r);
    check::<T>("rotvec round trip", diff_pm(back, q.normalize(), 1.0), 4.0)
}

/// Small rotation vectors. nalgebra's `from_scaled_axis` goes through `exp`, which returns the
/// identity for `|r| / 2 <= eps`: check against the 192-bit reference instead.
fn rotvec_tiny<T: Real + RealField>(axis: [f64; 3], log_t: f64) -> R {
    let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    let t = 10f64.powf(log_t);
    let r = vt::<T>(axis.map(|x| x / n * t));
    let q = Quat::from_rotvec(r);
    let hr = r.map(|x| hp(x.to_f64()));
    let ht = (&(&(&hr[0] * &hr[0]) + &(&hr[1] * &hr[1])) + &(&hr[2] * &hr[2])).sqrt();
    let half = &ht * &hp(0.5);
    let k = &half.sin() / &ht;
    let reference = [half.cos(), &hr[0] * &k, &hr[1] * &k, &hr[2] * &k].map(|x| x.to_f64());
    let got = f64s(q);
    let e = (0..4)
        .map(|i| (got[i] - reference[i]).abs() / (reference[i].abs() * eps::<T>()))
        .filter(|e| !e.is_nan())
        .fold(0.0, f64::max);
    check::<T>("from_rotvec tiny (vs Hp, relative)", e, 2.0)?;
    let back = q.to_rotvec();
    check::<T>("to_rotvec tiny", vdiff(back, r, t), 3.0)
}

/// Checks a property, a generic function returning a `TestCaseResult`, at f64 and at f32.
macro_rules! both {
    ($check:ident($($arg:expr),*)) => {
        $check::<f64>($($arg),*)?;
        $check::<f32>($($arg),*)?;
    };
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn two_quaternions(p in quat(), q in quat()) {
        both!(product(p, q));
        both!(conj_norm_dot(p, q));
        both!(normalize_inverse_div(p, q));
        both!(angle_between(p, q));
    }

    #[test]
    fn one_quaternion(q in quat(), mask in 0u8..16) {
        both!(ln(q));
        both!(to_axis_angle(q));
        both!(to_rotvec(q));
        both!(canonical(q, mask));
    }

    #[test]
    fn exponential(w in -3.0f64..3.0, v in vec3(4.0), tiny in any::<bool>()) {
        let v = if tiny { v.map(|x| x * 1e-17) } else { v };
        both!(exp(w, v));
    }

    #[test]
    fn power(q in quat(), s in -3.0f64..3.0) {
        both!(powf(q, s));
    }

    #[test]
    fn rotate_vector(q in unit(), v in vec3(10.0)) {
        both!(rotate(q, v));
    }

    #[test]
    fn angle_between_tiny_angles(a in unit(), axis in axis(), log_t in -8.0f64..-1.0) {
        angle_between_tiny::<f64>(a, axis, log_t)?;
        angle_between_tiny::<f32>(a, axis, log_t.max(-3.0))?;
    }

    #[test]
    fn axis_angle_from(axis in axis(), angle in -7.0f64..7.0) {
        both!(from_axis_angle(axis, angle));
    }

    #[test]
    fn rotvec_from(r in vec3(4.0)) {
        both!(from_rotvec(r));
    }

    #[test]
    fn rotvec_small_angles(axis in axis(), log_t in -12.0f64..-1.0) {
        both!(rotvec_tiny(axis, log_t));
    }
}

/// Exactly pi about each coordinate axis: `w = 0`, where the axis sign is a free choice.
#[test]
fn half_turns_agree_with_nalgebra() {
    for a in [[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
        let q = Quat::new(0.0, a[0], a[1], a[2]);
        let r = q.to_rotvec();
        let nr = UnitQuaternion::new_unchecked(na(q)).scaled_axis();
        for i in 0..3 {
            assert_eq!(r[i].abs(), nr[i].abs());
        }
        assert_eq!(q.to_axis_angle().1, core::f64::consts::PI);
        assert_eq!(q.angle(), core::f64::consts::PI);
    }
}
