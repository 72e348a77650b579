//! Slerp and friends, MRP, spherical angles and the rotation arc.

use crate::common::*;
use quat_core::batch::{self, force_path, Order, SimdPath};
use quat_core::{Quat, Real};

fn vt<T: Real>(v: [f64; 3]) -> [T; 3] {
    [T::from_f64(v[0]), T::from_f64(v[1]), T::from_f64(v[2])]
}

/// Pairs per slerp band: `SLERP_N` from the environment, 300 by default (five `t` each).
fn slerp_n() -> usize {
    std::env::var("SLERP_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300)
}

/// Slerp per band, the scalar function and the batch kernel on every path this CPU supports,
/// over the same rows: five `t` per pair (0, 1/2, 1 and two uniform).
fn slerp_bands<T: Real>() {
    let mut rng = Rng::new(21);
    let ty = type_name::<T>();
    let n = slerp_n();
    let mut all_exact = true;
    let mut run = |band: &str, pairs: Vec<(Quat<T>, Quat<T>)>, rng: &mut Rng| {
        let mut rows = vec![];
        for (a, b) in pairs {
            for t in [0.0, 0.5, 1.0, rng.uniform(), rng.uniform()] {
                rows.push((a, b, T::from_f64(t)));
            }
        }
        let refs: Vec<HQ> = rows
            .iter()
            .map(|(a, b, t)| hslerp(&hq(*a), &hq(*b), t.to_f64()))
            .collect();
        let mut results = vec![(
            "slerp".to_string(),
            rows.iter()
                .map(|(a, b, t)| a.slerp(*b, *t))
                .collect::<Vec<_>>(),
        )];
        let a: Vec<_> = rows.iter().map(|r| r.0.to_wxyz()).collect();
        let b: Vec<_> = rows.iter().map(|r| r.1.to_wxyz()).collect();
        let t: Vec<_> = rows.iter().map(|r| r.2).collect();
        for p in SimdPath::ALL.into_iter().filter(|p| p.is_supported()) {
            let mut out = vec![[T::ZERO; 4]; rows.len()];
            force_path(Some(p)).unwrap();
            batch::slerp(&a, Order::Wxyz, &b, Order::Wxyz, &t, &mut out, Order::Wxyz).unwrap();
            force_path(None).unwrap();
            let got = out.into_iter().map(Quat::from_wxyz).collect();
            results.push((format!("batch slerp [{p}]"), got));
        }
        for (op, got) in results {
            for (r, (a, b, t)) in got.iter().zip(&rows) {
                let flipped = if a.dot(*b) < T::ZERO { -*b } else { *b };
                if *t == T::ZERO {
                    all_exact &= *r == *a;
                }
                if *t == T::ONE {
                    all_exact &= *r == flipped;
                }
            }
            // 2.5, not the contract's 2, for theta in [2, pi]: see ACCURACY.md.
            let bound = if band == "theta 2..pi" { 2.5 } else { 2.0 };
            let errs = got.iter().zip(&refs).map(|(r, h)| rot_err(*r, h));
            check_band(&op, band, ty, errs, bound);
            let norms = got
                .iter()
                .zip(&rows)
                .map(|(r, (a, b, _))| norm_err_beyond(*r, &[*a, *b]));
            check_band(
                &format!("{op} |norm - 1| beyond the inputs'"),
                band,
                ty,
                norms,
                2.0,
            );
        }
    };
    for (band, lo, hi) in SLERP_SPANS {
        let pairs = (0..n)
            .map(|_| {
                let a = rng.uniform_quat();
                let theta = rng.log_uniform(lo, hi);
                let d = rng.quat_with_angle(theta);
                let b = hmul(&hq(Quat::from_wxyz(a)), &hq(Quat::from_wxyz(d)));
                let b = [b[0].to_f64(), b[1].to_f64(), b[2].to_f64(), b[3].to_f64()];
                let b: Quat<T> = quat_t(b);
                (quat_t(a), if rng.sign() < 0.0 { -b } else { b })
            })
            .collect();
        run(band, pairs, &mut rng);
    }
    let pairs = (0..n * 2 / 3)
        .map(|_| {
            let a: Quat<T> = quat_t(rng.uniform_quat());
            (a, if rng.sign() < 0.0 { -a } else { a })
        })
        .collect();
    run("b = +-a", pairs, &mut rng);
    check_band(
        "slerp exact at t = 0 and 1 (0 = yes)",
        "all",
        ty,
        [if all_exact { 0.0 } else { 1.0 }],
        0.0,
    );
}

/// The long arc against the exact long arc, with its conditioning factor `1/sin(alpha)` divided
/// out: uniform pairs with `a.b < 0`, and pairs close to `b = -a` (the perpendicular branch).
fn slerp_long_band<T: Real>() {
    let mut rng = Rng::new(22);
    let ty = type_name::<T>();
    for band in ["long arc, uniform", "long arc, b near -a"] {
        let (mut errs, mut norms) = (vec![], vec![]);
        for _ in 0..300 {
            let a: Quat<T> = quat_t(rng.uniform_quat());
            let b: Quat<T> = if band == "long arc, uniform" {
                quat_t(rng.uniform_quat())
            } else {
                let theta = rng.log_uniform(1e-8, 1.0);
                let d = Quat::from_wxyz(rng.quat_with_angle(theta));
                let a64 = Quat::new(a.w.to_f64(), a.x.to_f64(), a.y.to_f64(), a.z.to_f64());
                quat_t((a64 * d).to_wxyz())
            };
            let b = if a.dot(b) > T::ZERO { -b } else { b };
            for t in [0.0, 0.5, 1.0, rng.uniform()] {
                let t = T::from_f64(t);
                let r = a.slerp_long(b, t);
                // Reference: the direct great circle from a to b (alpha > pi/2), sin form.
                let ha = hunit(&hq(a));
                let hb = hunit(&hq(b));
                let alpha = &hp(2.0) * &hnorm(&hsub(&hb, &ha)).atan2(&hnorm(&hadd(&hb, &ha)));
                let s = alpha.sin();
                let ht = hp(t.to_f64());
                let wa = &(&(&hp(1.0) - &ht) * &alpha).sin() / &s;
                let wb = &(&ht * &alpha).sin() / &s;
                let reference = hadd(&hscale(&ha, &wa), &hscale(&hb, &wb));
                errs.push(rot_err(r, &reference) * s.to_f64());
                norms.push(norm_err(r));
            }
        }
        check_band("slerp_long x sin(alpha)", band, ty, errs, 3.0);
        check_band("slerp_long |norm - 1|", band, ty, norms, 4.0);
    }
}

/// Squad against nested high-precision slerps of the same (rounded) keys and control points; the
/// control points against the f64 computation on the same f32 inputs (f32 only: its own error,
/// ~1e-16, is negligible there).
fn squad_band<T: Real>() {
    let mut rng = Rng::new(26);
    let ty = type_name::<T>();
    let (mut errs, mut norms, mut ctrl) = (vec![], vec![], vec![]);
    for _ in 0..300 {
        let q0 = Quat::from_wxyz(rng.uniform_quat());
        let mut keys = vec![q0];
        for _ in 0..3 {
            let step = rng.range(0.05, 1.5);
            let d = Quat::from_wxyz(rng.quat_with_angle(step));
            let last = keys[keys.len() - 1];
            keys.push(last * d);
        }
        let k: Vec<Quat<T>> = keys.iter().map(|q| quat_t(q.to_wxyz())).collect();
        let s1 = Quat::squad_control(k[0], k[1], k[2]);
        let s2 = Quat::squad_control(k[1], k[2], k[3]);
        if type_name::<T>() == "f32" {
            let wide =
                |q: Quat<T>| Quat::new(q.w.to_f64(), q.x.to_f64(), q.y.to_f64(), q.z.to_f64());
            let r1 = Quat::squad_control(wide(k[0]), wide(k[1]), wide(k[2]));
            ctrl.push(rot_err(s1, &hq(r1)).max(norm_err(s1)));
        }
        for t in [0.0, 0.5, 1.0, rng.uniform()] {
            let t = T::from_f64(t);
            let r = k[1].squad(k[2], s1, s2, t);
            let tf = t.to_f64();
            let hk = &(&hp(2.0) * &hp(tf)) * &(&hp(1.0) - &hp(tf));
            let p = hslerp(&hq(k[1]), &hq(k[2]), tf);
            let c = hslerp(&hq(s1), &hq(s2), tf);
            let reference = hslerp_h(&p, &c, &hk);
            errs.push(rot_err(r, &reference));
            norms.push(norm_err(r));
        }
    }
    check_band("squad", "keys 0.05..1.5 apart", ty, errs, 6.0);
    check_band("squad |norm - 1|", "keys 0.05..1.5 apart", ty, norms, 3.0);
    if !ctrl.is_empty() {
        check_band(
            "squad_control (vs f64)",
            "keys 0.05..1.5 apart",
            ty,
            ctrl,
            4.0,
        );
    }
}

fn hmrp(q: &HQ) -> [Hp; 3] {
    let q = if q[0].is_neg() {
        hscale(q, &hp(-1.0))
    } else {
        q.clone()
    };
    let d = &hnorm(&q) + &q[0];
    [&q[1] / &d, &q[2] / &d, &q[3] / &d]
}

fn mrp_bands<T: Real>() {
    let mut rng = Rng::new(23);
    let ty = type_name::<T>();
    let mut bands = angle_bands(&mut rng, 300);
    bands.push(("axis-aligned pi", vec![]));
    for (band, angles) in bands {
        let mut qs: Vec<Quat<T>> = angles
            .iter()
            .map(|&a| quat_t(rng.quat_with_angle(a)))
            .collect();
        if band == "axis-aligned pi" {
            qs = special_axes()
                .iter()
                .map(|v| quat_t([0.0, v[0], v[1], v[2]]))
                .collect();
        }
        let (mut to_errs, mut from_errs, mut shadow_errs) = (vec![], vec![], vec![]);
        for q in qs {
            let q = if rng.sign() < 0.0 { -q } else { q };
            let p = q.to_mrp();
            let r = hmrp(&hq(q));
            let rn = vnorm(&r);
            for i in 0..3 {
                to_errs.push(rel_to_norm(p[i], &r[i], &rn));
            }
            // The shadow set -p/|p|^2, relative to its length.
            if !rn.is_zero() {
                let ps = q.to_mrp_shadow();
                let rn2 = &rn * &rn;
                for i in 0..3 {
                    let reference = -(&r[i] / &rn2);
                    let e = &(&hp(ps[i].to_f64()) - &reference) * &rn;
                    shadow_errs.push(e.abs().to_f64() / eps::<T>());
                }
            }
            // from_mrp on the rounded p.
            let hpv = hv(p);
            let reference = hmrp_to_quat(&hpv);
            let g = Quat::from_mrp(p);
            from_errs.push(rot_err(g, &reference).max(norm_err(g)));
        }
        check_band("to_mrp (relative to |p|)", band, ty, to_errs, 2.0);
        check_band("from_mrp", band, ty, from_errs, 2.0);
        check_band("to_mrp_shadow (relative)", band, ty, shadow_errs, 3.0);
    }
}

fn spherical_bands<T: Real>() {
    let mut rng = Rng::new(24);
    let ty = type_name::<T>();
    for (band, angles) in angle_bands(&mut rng, 300) {
        let (mut ang, mut dirs, mut from) = (vec![], vec![], vec![]);
        for &a in &angles {
            let q: Quat<T> = quat_t(rng.quat_with_angle(a));
            let q = if rng.sign() < 0.0 { -q } else { q };
            let (angle, az, el) = q.to_spherical();
            let h = hq(if q.w.is_sign_negative() { -q } else { q });
            let vn = vnorm(&[h[1].clone(), h[2].clone(), h[3].clone()]);
            if vn.is_zero() {
                ang.push(if (angle, az, el) == (T::ZERO, T::ZERO, T::ZERO) {
                    0.0
                } else {
                    f64::INFINITY
                });
            } else {
                ang.push(rel_err(angle, &(&hp(2.0) * &vn.atan2(&h[0]))));
                dirs.push(abs_err(az, &h[2].atan2(&h[1])));
                dirs.push(abs_err(el, &h[3].atan2(&h[1].hypot(&h[2]))));
            }
            // from_spherical on the rounded outputs.
            let (ha, hz, he) = (
                &hp(angle.to_f64()) * &hp(0.5),
                hp(az.to_f64()),
                hp(el.to_f64()),
            );
            let (s, ce) = (ha.sin(), he.cos());
            let reference = [
                ha.cos(),
                &(&s * &ce) * &hz.cos(),
                &(&s * &ce) * &hz.sin(),
                &s * &he.sin(),
            ];
            let g = Quat::from_spherical(angle, az, el);
            from.push(rot_err(g, &reference).max(norm_err(g)));
        }
        check_band("to_spherical angle (relative)", band, ty, ang, 2.0);
        check_band("to_spherical azimuth, elevation", band, ty, dirs, 2.0);
        check_band("from_spherical", band, ty, from, 2.0);
    }
}

/// Reference shortest arc on the exact inputs (half-way vector, normalised in high precision).
fn harc(a: &[Hp; 3], b: &[Hp; 3]) -> HQ {
    let (na, nb) = (vnorm(a), vnorm(b));
    let a: Vec<Hp> = a.iter().map(|x| x / &na).collect();
    let b: Vec<Hp> = b.iter().map(|x| x / &nb).collect();
    let h: Vec<Hp> = (0..3).map(|i| &a[i] + &b[i]).collect();
    let w = &(&(&a[0] * &h[0]) + &(&a[1] * &h[1])) + &(&a[2] * &h[2]);
    hunit(&[
        w,
        &(&a[1] * &h[2]) - &(&a[2] * &h[1]),
        &(&a[2] * &h[0]) - &(&a[0] * &h[2]),
        &(&a[0] * &h[1]) - &(&a[1] * &h[0]),
    ])
}

fn arc_bands<T: Real>() {
    let mut rng = Rng::new(25);
    let ty = type_name::<T>();
    for (band, angles) in angle_bands(&mut rng, 300) {
        let mut errs = vec![];
        for &theta in &angles {
            let from = rng.unit_vec3();
            let q = Quat::from_wxyz(rng.quat_with_angle(1.0));
            // An axis perpendicular to `from`, then `to` = from turned by theta about it.
            let axis = quat_core::vec3::cross(from, q.rotate(from));
            let to = Quat::from_axis_angle(axis, theta).rotate(from);
            let (sa, sb) = (rng.log_uniform(0.1, 10.0), rng.log_uniform(0.1, 10.0));
            let a: [T; 3] = vt(quat_core::vec3::scale(from, sa));
            let b: [T; 3] = vt(quat_core::vec3::scale(to, sb));
            let g = Quat::from_rotation_arc(a, b);
            errs.push(rot_err(g, &harc(&hv(a), &hv(b))).max(norm_err(g)));
        }
        check_band("from_rotation_arc", band, ty, errs, 2.0);
    }
    // Exactly opposite directions: a half turn that maps `from` onto `to`.
    let mut errs = vec![];
    for _ in 0..300 {
        let a: [T; 3] = vt(rng.unit_vec3());
        let b = [-a[0] * T::TWO, -a[1] * T::TWO, -a[2] * T::TWO];
        let g = Quat::from_rotation_arc(a, b);
        // In high precision: R(g) a = g a g* / |g|^2 must be -a, and w exactly 0.
        let h = hq(g);
        let r = hsandwich(&h, a);
        let n2 = &hnorm(&h) * &hnorm(&h);
        let d = (1..4)
            .map(|i| (&(&r[i] / &n2) + &hp(a[i - 1].to_f64())).abs().to_f64())
            .fold(0.0, f64::max);
        let w_err = if g.w == T::ZERO { 0.0 } else { f64::INFINITY };
        errs.push((d / eps::<T>()).max(w_err));
    }
    check_band(
        "from_rotation_arc (maps, w = 0)",
        "antiparallel",
        ty,
        errs,
        2.0,
    );
}

#[test]
fn slerp_f32() {
    slerp_bands::<f32>();
    slerp_long_band::<f32>();
}
#[test]
fn slerp_f64() {
    slerp_bands::<f64>();
    slerp_long_band::<f64>();
}
#[test]
fn squad() {
    squad_band::<f32>();
    squad_band::<f64>();
}
#[test]
fn mrp() {
    mrp_bands::<f32>();
    mrp_bands::<f64>();
}
#[test]
fn spherical() {
    spherical_bands::<f32>();
    spherical_bands::<f64>();
}
#[test]
fn rotation_arc() {
    arc_bands::<f32>();
    arc_bands::<f64>();
}
