//! The batch rotation-vector and axis-angle kernels against the scalar API and the
//! high-precision reference, in f32 and f64, on every SIMD path this CPU supports: accuracy per
//! band with the scalar twin's bound; agreement over the lane remainders, the fallback rows and a
//! NaN row (within the contract bound: these kernels use the polynomial `atan2` and `sin_cos`);
//! length mismatches refused with nothing written.
//!
//! `cargo test --test batch_rotvec -- --nocapture` prints the measured maxima.

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch::{self, BatchError};
use quat_core::{Quat, Real};

/// Relative error of a rotation vector against `h` (the exact rounded input, any sign): as
/// tests/accuracy/algebra.rs, relative to the vector's length.
fn rotvec_err<T: Real>(r: [T; 3], q: Quat<T>) -> f64 {
    // The sign the function documents: `w >= 0`, -0 included (at exactly pi, r and -r are the
    // same rotation, and the function flips on the sign bit).
    let h = hq(if q.w.is_sign_negative() { -q } else { q });
    let vn = vnorm(&[h[1].clone(), h[2].clone(), h[3].clone()]);
    if vn.is_zero() {
        return if r == [T::ZERO; 3] {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let k = &(&hp(2.0) * &vn.atan2(&h[0])) / &vn;
    let len = (&vn * &k).to_f64();
    (0..3)
        .map(|i| (&hp(r[i].to_f64()) - &(&h[i + 1] * &k)).abs().to_f64() / len / eps::<T>())
        .fold(0.0, f64::max)
}

/// Rotation vectors of the angle bands (and the angle 0 exactly), rounded to `T`.
fn rotvec_bands<T: Real>(seed: u64) -> Vec<(&'static str, Vec<[T; 3]>)> {
    let mut rng = Rng::new(seed);
    angle_bands(&mut rng, 200)
        .into_iter()
        .map(|(name, angles)| {
            let rs = angles
                .iter()
                .map(|&a| rng.unit_vec3().map(|u| T::from_f64(u * a)))
                .collect();
            (name, rs)
        })
        .collect()
}

fn rotvec_suite<T: Real>() {
    let ty = type_name::<T>();
    let qbands = quat_bands::<T>(4);
    let rbands = rotvec_bands::<T>(5);
    let limit = if ty == "f32" { 6000.0 } else { 1e6 };
    on_paths(|path| {
        for order in ORDERS {
            for (band, qs) in &qbands {
                let mut out = vec![[T::ZERO; 3]; qs.len()];
                batch::quat_to_rotvec(&rows(qs, order), order, &mut out).unwrap();
                let errs = out.iter().zip(qs).map(|(r, q)| rotvec_err(*r, *q));
                let check = band_check::<T>(path, band, order);
                check("batch quat_to_rotvec (relative)", errs.collect(), 2.0);
            }
            for (band, rs) in &rbands {
                let mut out = vec![[T::ZERO; 4]; rs.len()];
                batch::rotvec_to_quat(rs, &mut out, order).unwrap();
                let (mut errs, mut norms) = (vec![], vec![]);
                for (o, r) in out.iter().zip(rs) {
                    let q = order.load(o);
                    let (reference, t) = h_from_rotvec(*r);
                    errs.push(rot_angle(q, &reference) / t.max(f64::MIN_POSITIVE) / eps::<T>());
                    norms.push(norm_err(q));
                }
                let check = band_check::<T>(path, band, order);
                check("batch rotvec_to_quat (relative)", errs, 2.0);
                check("batch rotvec_to_quat |norm - 1|", norms, 2.0);
            }

            // Agreement with the scalar: within 2 + 2 eps relative to the vector's length.
            let (q, odd) = quat_rows::<T>(order);
            let agree_rv = |a: &[T; 3], b: &[T; 3]| {
                let len = b
                    .iter()
                    .map(|x| x.to_f64() * x.to_f64())
                    .sum::<f64>()
                    .sqrt();
                close(a, b, len, 4.0)
            };
            check_rows(
                "quat_to_rotvec",
                (&q, &odd, [T::ONE, T::ZERO, T::NAN, T::ZERO]),
                &|i, o| batch::quat_to_rotvec(i, order, o),
                &|r| order.load(r).to_rotvec(),
                &agree_rv,
            );
            let rs: Vec<[T; 3]> = q
                .iter()
                .map(|r| order.load(r).normalize().to_rotvec())
                .collect();
            let big = T::MAX.sqrt() * T::from_f64(4.0);
            let tiny = T::MIN_POSITIVE.sqrt() * T::from_f64(0.25);
            let beyond = T::from_f64(2.5 * limit);
            let odd_r = vec![
                [big, T::ZERO, T::ZERO],
                [tiny, -tiny, T::ZERO],
                [beyond, T::ONE, T::ZERO],
                [T::ZERO, T::INFINITY, T::ZERO],
                [T::ZERO; 3],
                [-T::ZERO, T::ZERO, -T::ZERO],
            ];
            check_rows(
                "rotvec_to_quat",
                (&rs, &odd_r, nan3()),
                &|i, o| batch::rotvec_to_quat(i, o, order),
                &|r| order.store(Quat::from_rotvec(*r)),
                &|a, b| close(a, b, 1.0, 4.0),
            );
            check_pair_mismatch::<T>(
                ("quat_to_rotvec", &|q, o| batch::quat_to_rotvec(q, order, o)),
                ("rotvec_to_quat", &|r, o| batch::rotvec_to_quat(r, o, order)),
            );
        }
    });
}

fn axis_angle_suite<T: Real>() {
    let ty = type_name::<T>();
    let qbands = quat_bands::<T>(6);
    let mut rng = Rng::new(7);
    type AxisAngleBand<T> = (&'static str, Vec<[T; 3]>, Vec<T>);
    let abands: Vec<AxisAngleBand<T>> = angle_bands(&mut rng, 200)
        .into_iter()
        .map(|(name, angles)| {
            let axes = angles
                .iter()
                .map(|_| {
                    rng.unit_vec3()
                        .map(|u| T::from_f64(u * rng.range(0.5, 2.0)))
                })
                .collect();
            let angles = angles
                .iter()
                .map(|&a| T::from_f64(a * rng.sign()))
                .collect();
            (name, axes, angles)
        })
        .collect();
    let limit = if ty == "f32" { 6000.0 } else { 1e6 };
    on_paths(|path| {
        for order in ORDERS {
            for (band, qs) in &qbands {
                let n = qs.len();
                let (mut axes, mut angles) = (vec![[T::ZERO; 3]; n], vec![T::ZERO; n]);
                batch::quat_to_axis_angle(&rows(qs, order), order, &mut axes, &mut angles).unwrap();
                let mut errs = vec![];
                for ((a, t), q) in axes.iter().zip(&angles).zip(qs) {
                    // The axis uses no polynomial: the scalar bits.
                    assert!(all_same(a, &q.to_axis_angle().0), "{q:?}");
                    let h = hq(if q.w.is_sign_negative() { -*q } else { *q });
                    let vn = vnorm(&[h[1].clone(), h[2].clone(), h[3].clone()]);
                    errs.push(if vn.is_zero() {
                        if *t == T::ZERO {
                            0.0
                        } else {
                            f64::INFINITY
                        }
                    } else {
                        rel_err(*t, &(&hp(2.0) * &vn.atan2(&h[0])))
                    });
                }
                let check = band_check::<T>(path, band, order);
                check("batch quat_to_axis_angle angle (relative)", errs, 2.0);
            }
            for (band, axes, angles) in &abands {
                let mut out = vec![[T::ZERO; 4]; axes.len()];
                batch::axis_angle_to_quat(axes, angles, &mut out, order).unwrap();
                let (mut errs, mut abs, mut norms, mut scalar) = (vec![], vec![], vec![], vec![]);
                for ((o, a), t) in out.iter().zip(axes).zip(angles) {
                    let q = order.load(o);
                    let qs = Quat::from_axis_angle(*a, *t);
                    let ha = hv(*a);
                    let n = vnorm(&ha);
                    let half = &hp(t.to_f64()) * &hp(0.5);
                    let s = &half.sin() / &n;
                    let reference = [half.cos(), &ha[0] * &s, &ha[1] * &s, &ha[2] * &s];
                    // Relative to the angle, DESIGN's bound for exp / from_rotvec (the same
                    // map). The absolute rotation error is printed beside it: the polynomial
                    // sin_cos (1 eps) gives up to about 1.5 eps of it alone, where libm gives 0.7.
                    let rel = t.to_f64().abs().max(f64::MIN_POSITIVE) * eps::<T>();
                    errs.push(rot_angle(q, &reference) / rel);
                    abs.push(rot_err(q, &reference));
                    norms.push(norm_err(q));
                    scalar.push(rot_angle(qs, &reference) / rel);
                }
                let check = band_check::<T>(path, band, order);
                check("batch axis_angle_to_quat (relative)", errs, 2.0);
                check("batch axis_angle_to_quat (absolute)", abs, 3.0);
                check(
                    "scalar from_axis_angle (relative, same inputs)",
                    scalar,
                    2.0,
                );
                check("batch axis_angle_to_quat |norm - 1|", norms, 2.0);
            }

            let (q, odd) = quat_rows::<T>(order);
            check_rows(
                "quat_to_axis_angle",
                (&q, &odd, [T::ONE, T::ZERO, T::ZERO, T::NAN]),
                &|i, o| {
                    let (mut a, mut t) = (vec![[T::ZERO; 3]; i.len()], vec![T::ZERO; i.len()]);
                    let r = batch::quat_to_axis_angle(i, order, &mut a, &mut t);
                    for (k, o) in o.iter_mut().enumerate() {
                        *o = (a[k], t[k]);
                    }
                    r
                },
                &|r| order.load(r).to_axis_angle(),
                &|a, b| all_same(&a.0, &b.0) && close(&[a.1], &[b.1], b.1.to_f64().abs(), 4.0),
            );
            let aa: Vec<([T; 3], T)> = q.iter().map(|r| order.load(r).to_axis_angle()).collect();
            let big = T::MAX.sqrt() * T::from_f64(4.0);
            let tiny = T::MIN_POSITIVE.sqrt() * T::from_f64(0.25);
            let one = [T::ONE, T::ZERO, T::ZERO];
            let odd_aa = vec![
                ([big, T::ZERO, big], T::ONE),
                ([tiny, tiny, T::ZERO], T::ONE),
                ([T::ZERO; 3], T::ONE),
                ([T::INFINITY, T::ZERO, T::ZERO], T::ONE),
                (one, T::from_f64(2.5 * limit)),
                (one, T::INFINITY),
                (one, T::from_f64(-1.9 * limit)),
            ];
            check_rows(
                "axis_angle_to_quat",
                (&aa, &odd_aa, (one, T::NAN)),
                &|i, o| {
                    let (a, t): (Vec<[T; 3]>, Vec<T>) = i.iter().copied().unzip();
                    batch::axis_angle_to_quat(&a, &t, o, order)
                },
                &|(a, t)| order.store(Quat::from_axis_angle(*a, *t)),
                &|a, b| close(a, b, 1.0, 3.0),
            );
            let nine4 = vec![[T::ONE; 4]; 9];
            let nine3 = vec![[T::ONE; 3]; 9];
            let nine1 = vec![T::ONE; 9];
            check_mismatch("quat_to_axis_angle", [T::ZERO; 3], "axis_out", &|o| {
                batch::quat_to_axis_angle(&nine4, order, o, &mut [T::ZERO; 9])
            });
            check_mismatch("quat_to_axis_angle", T::ZERO, "angle_out", &|o| {
                let mut axes = [[T::ZERO; 3]; 9];
                let r = batch::quat_to_axis_angle(&nine4, order, &mut axes, o);
                assert!(axes.iter().all(|a| *a == [T::ZERO; 3]));
                r
            });
            check_mismatch("axis_angle_to_quat", [T::ZERO; 4], "out", &|o| {
                batch::axis_angle_to_quat(&nine3, &nine1, o, order)
            });
            let mut out = [[T::ZERO; 4]; 9];
            assert_eq!(
                batch::axis_angle_to_quat(&nine3, &nine1[..8], &mut out, order),
                Err(BatchError::LengthMismatch {
                    argument: "angle",
                    expected: 9,
                    found: 8
                })
            );
        }
    });
}

typed_tests!(rotvec_f32, rotvec_f64 => rotvec_suite);
typed_tests!(axis_angle_f32, axis_angle_f64 => axis_angle_suite);
