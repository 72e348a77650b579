//! Algebra, axis-angle and rotation vectors.

use crate::common::*;
use quat_core::{Quat, Real};

fn from_rotvec_band<T: Real>() {
    let mut rng = Rng::new(11);
    for (band, angles) in angle_bands(&mut rng, 300) {
        let mut errs = vec![];
        let mut norms = vec![];
        for &a in &angles {
            let axis = rng.unit_vec3();
            let r = scaled_t::<T>(axis, a);
            let (reference, t) = h_from_rotvec(r);
            let q = Quat::from_rotvec(r);
            // Relative to the angle, as the contract states; the angle 0 must give the identity.
            errs.push(rot_angle(q, &reference) / t.max(f64::MIN_POSITIVE) / eps::<T>());
            norms.push(norm_err(q));
        }
        check_band_of::<T>("from_rotvec (relative)", band, errs, 2.0);
        check_band_of::<T>("from_rotvec |norm - 1|", band, norms, 2.0);
    }
}

fn to_rotvec_band<T: Real>() {
    let mut rng = Rng::new(12);
    for (band, angles) in angle_bands(&mut rng, 300) {
        let mut errs = vec![];
        for &a in &angles {
            let q: Quat<T> = quat_t(rng.quat_with_angle(a));
            let h = hq(q);
            let (h, q) = if h[0].is_neg() { (hq(-q), -q) } else { (h, q) };
            let vn = (&(&(&h[1] * &h[1]) + &(&h[2] * &h[2])) + &(&h[3] * &h[3])).sqrt();
            let r = q.to_rotvec();
            if vn.is_zero() {
                errs.push(if r == [T::ZERO; 3] {
                    0.0
                } else {
                    f64::INFINITY
                });
                continue;
            }
            let k = &(&hp(2.0) * &vn.atan2(&h[0])) / &vn;
            for i in 0..3 {
                let reference = &h[i + 1] * &k;
                // Relative to the vector's length: the angle's relative error.
                let err = (&hp(r[i].to_f64()) - &reference).abs().to_f64()
                    / (&vn * &k).to_f64()
                    / eps::<T>();
                errs.push(err);
            }
        }
        check_band_of::<T>("to_rotvec (relative)", band, errs, 2.0);
    }
}

fn compose_band<T: Real>() {
    let mut rng = Rng::new(13);
    let mut errs = vec![];
    let mut norms = vec![];
    for _ in 0..2000 {
        let p: Quat<T> = quat_t(rng.uniform_quat());
        let q: Quat<T> = quat_t(rng.uniform_quat());
        let reference = hmul(&hq(p), &hq(q));
        let r = p * q;
        errs.push(rot_err(r, &reference));
        norms.push((&hnorm(&hq(r)) - &hnorm(&reference)).abs().to_f64() / eps::<T>());
    }
    check_band_of::<T>("compose", "uniform", errs, 2.0);
    check_band_of::<T>("compose |norm| change", "uniform", norms, 2.0);
}

fn rotate_band<T: Real>() {
    let mut rng = Rng::new(14);
    let mut errs = vec![];
    for _ in 0..2000 {
        let q: Quat<T> = quat_t::<T>(rng.uniform_quat());
        let v0 = rng.unit_vec3();
        let v = [T::from_f64(v0[0]), T::from_f64(v0[1]), T::from_f64(v0[2])];
        let h = hq(q);
        let n2 = &(&(&(&h[0] * &h[0]) + &(&h[1] * &h[1])) + &(&h[2] * &h[2])) + &(&h[3] * &h[3]);
        // Reference: R(q/|q|) v = q v q* / |q|^2, exact on the rounded q.
        let r = hsandwich(&h, v);
        let got = q.rotate(v);
        for i in 0..3 {
            errs.push(abs_err(got[i], &(&r[i + 1] / &n2)));
        }
    }
    check_band_of::<T>("rotate vector (abs, |v| = 1)", "uniform", errs, 3.0);
}

fn angle_between_band<T: Real>() {
    let mut rng = Rng::new(15);
    for (band, angles) in angle_bands(&mut rng, 300) {
        let (mut errs, mut angle_errs) = (vec![], vec![]);
        for &a in &angles {
            let p: Quat<T> = quat_t(rng.uniform_quat());
            let d: Quat<T> = quat_t(rng.quat_with_angle(a));
            let q = (p * d).normalize();
            let q = if rng.sign() < 0.0 { -q } else { q };
            let reference = h_angle(&hmul(&hconj(&hq(p)), &hq(q)));
            let got = p.angle_between(q);
            // Relative at every angle (the exact angle 0 must give 0 exactly).
            errs.push(rel_err(got, &reference));
            angle_errs.push(rel_err(d.angle(), &h_angle(&hq(d))));
        }
        let ty = type_name::<T>();
        check_band("angle_between (relative)", band, ty, errs, 2.5);
        check_band("angle (relative)", band, ty, angle_errs, 2.0);
    }
}

/// The rotation angle `2 atan2(|v|, |w|)` of a quaternion, exactly.
fn h_angle(d: &HQ) -> Hp {
    let vn = (&(&(&d[1] * &d[1]) + &(&d[2] * &d[2])) + &(&d[3] * &d[3])).sqrt();
    &hp(2.0) * &vn.atan2(&d[0].abs())
}

#[test]
fn rotvec_f32() {
    from_rotvec_band::<f32>();
    to_rotvec_band::<f32>();
}
#[test]
fn rotvec_f64() {
    from_rotvec_band::<f64>();
    to_rotvec_band::<f64>();
}
/// One rotation applied to many vectors goes through the matrix (`batch::rotate_by_one`).
fn rotate_by_one_band<T: Real>() {
    let mut rng = Rng::new(16);
    let mut errs = vec![];
    for _ in 0..200 {
        let q: Quat<T> = quat_t::<T>(rng.uniform_quat());
        let h = hq(q);
        let n2 = &(&(&(&h[0] * &h[0]) + &(&h[1] * &h[1])) + &(&h[2] * &h[2])) + &(&h[3] * &h[3]);
        let v: Vec<[T; 3]> = (0..16)
            .map(|_| {
                let u = rng.unit_vec3();
                [T::from_f64(u[0]), T::from_f64(u[1]), T::from_f64(u[2])]
            })
            .collect();
        let mut out = vec![[T::ZERO; 3]; v.len()];
        quat_core::batch::rotate_by_one(q, &v, &mut out).unwrap();
        for (v, got) in v.iter().zip(&out) {
            let r = hsandwich(&h, *v);
            for i in 0..3 {
                errs.push(abs_err(got[i], &(&r[i + 1] / &n2)));
            }
        }
    }
    check_band_of::<T>("batch rotate_by_one (abs, |v| = 1)", "uniform", errs, 3.0);
}

#[test]
fn rotate_by_one() {
    rotate_by_one_band::<f32>();
    rotate_by_one_band::<f64>();
}

#[test]
fn compose_and_rotate() {
    compose_band::<f32>();
    compose_band::<f64>();
    rotate_band::<f32>();
    rotate_band::<f64>();
}
#[test]
fn angle_between() {
    angle_between_band::<f32>();
    angle_between_band::<f64>();
}
