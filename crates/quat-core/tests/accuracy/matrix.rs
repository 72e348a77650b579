//! Quaternion to matrix, matrix to quaternion (exact and nearest rotation), Rodrigues.
//!
//! References, computed in Hp on the exact values of the rounded inputs:
//! - `to_matrix`: the non-reduced polynomial of the rounded `q` (what the function documents:
//!   `|q|^2 R(q/|q|)`), and separately `R(q/|q|)`, the rotation itself.
//! - `from_matrix`: a rounded rotation matrix is not exactly orthogonal, so "the" exact quaternion
//!   is that of its nearest rotation: the polar factor, by Newton's iteration `(X + X^-T)/2` in Hp
//!   to convergence, then its quaternion (Shepperd/Markley in Hp, exact for an exact rotation).
//! - `from_matrix_nearest`: the same Hp polar factor of the noisy or scaled rounded matrix.

use crate::common::hmat::*;
use crate::common::*;
use quat_core::{rotation_matrix_from_axis_angle, rotation_matrix_from_rotvec, Mat3, Quat, Real};

fn hm<T: Real>(m: &Mat3<T>) -> HM {
    std::array::from_fn(|i| std::array::from_fn(|j| hp(m[i][j].to_f64())))
}

fn round_m<T: Real>(m: &HM) -> Mat3<T> {
    std::array::from_fn(|i| std::array::from_fn(|j| T::from_f64(m[i][j].to_f64())))
}

/// The exact rotation `R(q/|q|)`.
fn h_rot(q: &HQ) -> HM {
    let n = hnorm(q);
    let u: HQ = std::array::from_fn(|i| &q[i] / &n);
    h_poly(&u)
}

fn h_quat(q: [f64; 4]) -> HQ {
    let h = [hp(q[0]), hp(q[1]), hp(q[2]), hp(q[3])];
    let n = hnorm(&h);
    std::array::from_fn(|i| &h[i] / &n)
}

fn to_matrix_band<T: Real>() {
    let mut rng = Rng::new(21);
    for (band, qs) in rotation_bands(&mut rng, 300) {
        let (mut errs, mut rot_errs) = (vec![], vec![]);
        for &q0 in &qs {
            let q: Quat<T> = quat_t(q0);
            let m = q.to_matrix();
            let (poly, rot) = (h_poly(&hq(q)), h_rot(&hq(q)));
            for i in 0..3 {
                for j in 0..3 {
                    errs.push(abs_err(m[i][j], &poly[i][j]));
                    rot_errs.push(abs_err(m[i][j], &rot[i][j]));
                }
            }
        }
        let ty = type_name::<T>();
        check_band("to_matrix (per element)", band, ty, errs, 2.0);
        check_band(
            "to_matrix vs R(q/|q|) (per element)",
            band,
            ty,
            rot_errs,
            2.0,
        );
    }
}

fn from_matrix_band<T: Real>() {
    let mut rng = Rng::new(22);
    for (band, qs) in rotation_bands(&mut rng, 300) {
        let (mut errs, mut norms, mut nearest, mut refined) = (vec![], vec![], vec![], vec![]);
        for &q0 in &qs {
            let m: Mat3<T> = round_m(&h_rot(&h_quat(q0)));
            let reference = h_quat_of(&h_polar(&hm(&m)));
            let q = Quat::from_matrix(&m);
            errs.push(rot_err(q, &reference));
            norms.push(norm_err(q));
            nearest.push(rot_err(Quat::from_matrix_nearest(&m), &reference));
            refined.push(rot_err(Quat::from_matrix_refined(&m), &reference));
        }
        let ty = type_name::<T>();
        check_band("from_matrix", band, ty, errs, 2.0);
        check_band("from_matrix |norm - 1|", band, ty, norms, 2.0);
        check_band("from_matrix_refined", band, ty, refined, 2.5);
        check_band("from_matrix_nearest (orthonormal)", band, ty, nearest, 10.0);
    }
}

/// A standard normal deviate (Box-Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = 1.0 - rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.uniform()).cos()
}

fn nearest_noise_band<T: Real>() {
    let mut rng = Rng::new(23);
    let ty = type_name::<T>();
    for (band, lo, hi) in [
        ("noise 1e-9..1e-7", 1e-9, 1e-7),
        ("noise 1e-7..1e-5", 1e-7, 1e-5),
        ("noise 1e-5..1e-3", 1e-5, 1e-3),
        ("noise 1e-3..1e-1", 1e-3, 1e-1),
        ("noise 1e-1", 1e-1, 1e-1),
    ] {
        let mut errs = vec![];
        for _ in 0..300 {
            let sigma = rng.log_uniform(lo, hi);
            let r = h_rot(&h_quat(rng.uniform_quat()));
            let noisy: HM = std::array::from_fn(|i| {
                std::array::from_fn(|j| &r[i][j] + &hp(sigma * normal(&mut rng)))
            });
            let m: Mat3<T> = round_m(&noisy);
            if h_det(&hm(&m)).to_f64() <= 0.0 {
                continue;
            }
            let reference = h_quat_of(&h_polar(&hm(&m)));
            errs.push(rot_err(Quat::from_matrix_nearest(&m), &reference));
        }
        check_band("from_matrix_nearest", band, ty, errs, 10.0);
    }
    // Matrices that pass as rotations (`|M^T M - I|` within the usual tolerance, 1e-12 in f64,
    // 1e-5 in f32): from_matrix_refined must give their nearest rotation.
    let (lo, hi, tol) = if ty == "f32" {
        (1e-9, 1e-5, 1e-5)
    } else {
        (1e-17, 1e-12, 1e-12)
    };
    let mut errs = vec![];
    while errs.len() < 300 {
        let sigma = rng.log_uniform(lo, hi);
        let r = h_rot(&h_quat(rng.uniform_quat()));
        let noisy: HM = std::array::from_fn(|i| {
            std::array::from_fn(|j| &r[i][j] + &hp(sigma * normal(&mut rng)))
        });
        let m: Mat3<T> = round_m(&noisy);
        if quat_core::ortho::orthogonality_error(&m).to_f64() > tol {
            continue;
        }
        let reference = h_quat_of(&h_polar(&hm(&m)));
        errs.push(rot_err(Quat::from_matrix_refined(&m), &reference));
    }
    check_band(
        "from_matrix_refined vs nearest rotation",
        "passes as a rotation",
        ty,
        errs,
        2.5,
    );
    // Uniform scales, including nalgebra's hang case (#1529) and scales that need the prescaling.
    let big = 1.0 / eps::<T>();
    for (band, s) in [
        ("scale 2", 2.0),
        ("scale 0.11823407", 0.11823407),
        ("scale 1e-3 eps", 1e-3 * eps::<T>()),
        ("scale 1e3/eps", 1e3 * big),
    ] {
        let mut errs = vec![];
        for _ in 0..300 {
            let r = h_rot(&h_quat(rng.uniform_quat()));
            let scaled: HM = std::array::from_fn(|i| std::array::from_fn(|j| &r[i][j] * &hp(s)));
            let m: Mat3<T> = round_m(&scaled);
            let reference = h_quat_of(&h_polar(&hm(&m)));
            errs.push(rot_err(Quat::from_matrix_nearest(&m), &reference));
        }
        check_band("from_matrix_nearest", band, ty, errs, 10.0);
    }
}

/// Rodrigues against the exact formula on the rounded axis and angle (and rotation vector).
fn rodrigues_band<T: Real>() {
    let mut rng = Rng::new(24);
    for (band, angles) in angle_bands(&mut rng, 300) {
        let (mut errs, mut rv_errs) = (vec![], vec![]);
        for &a in &angles {
            let u = rng.unit_vec3();
            let axis: [T; 3] = [T::from_f64(u[0]), T::from_f64(u[1]), T::from_f64(u[2])];
            let angle = T::from_f64(a);
            let ha = hv(axis);
            let n = (&(&(&ha[0] * &ha[0]) + &(&ha[1] * &ha[1])) + &(&ha[2] * &ha[2])).sqrt();
            let half = &hp(angle.to_f64()) * &hp(0.5);
            let hq0 = [
                half.cos(),
                &(&ha[0] / &n) * &half.sin(),
                &(&ha[1] / &n) * &half.sin(),
                &(&ha[2] / &n) * &half.sin(),
            ];
            let exact = h_rot(&hq0);
            let m = rotation_matrix_from_axis_angle(axis, angle);
            let r = scaled_t::<T>(u, a);
            let hr = hv(r);
            let t = vnorm(&hr);
            let exact_rv = if t.is_zero() {
                h_rot(&[hp(1.0), hp(0.0), hp(0.0), hp(0.0)])
            } else {
                let h2 = &t * &hp(0.5);
                let k = &h2.sin() / &t;
                h_rot(&[h2.cos(), &hr[0] * &k, &hr[1] * &k, &hr[2] * &k])
            };
            let mr = rotation_matrix_from_rotvec(r);
            for i in 0..3 {
                for j in 0..3 {
                    errs.push(abs_err(m[i][j], &exact[i][j]));
                    rv_errs.push(abs_err(mr[i][j], &exact_rv[i][j]));
                }
            }
        }
        let ty = type_name::<T>();
        check_band(
            "rotation_matrix_from_axis_angle (per element)",
            band,
            ty,
            errs,
            5.0,
        );
        check_band(
            "rotation_matrix_from_rotvec (per element)",
            band,
            ty,
            rv_errs,
            5.0,
        );
    }
}

typed_tests!(to_matrix_f32, to_matrix_f64 => to_matrix_band);
typed_tests!(from_matrix_f32, from_matrix_f64 => from_matrix_band);
typed_tests!(from_matrix_nearest_f32, from_matrix_nearest_f64 => nearest_noise_band);
#[test]
fn rodrigues() {
    rodrigues_band::<f32>();
    rodrigues_band::<f64>();
}
