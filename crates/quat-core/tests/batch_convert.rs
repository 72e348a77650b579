//! The batch conversion kernels (matrix, rotation vector, axis-angle, MRP) against the scalar API
//! and the high-precision reference, in f32 and f64, on every SIMD path this CPU supports.
//!
//! - Accuracy: per band (the accuracy contract, ACCURACY.md: uniform, near identity, near pi, exactly pi,
//!   axis-aligned pi, norms off by 1e-7..1e-3; noisy and scaled matrices for the nearest rotation),
//!   the batch output against an Hp reference with the scalar twin's bound.
//! - Agreement: lengths 0, 1, 7, 8, 9, 1000 (lane remainders), rows that take the scalar fallback
//!   (huge, tiny, infinite, zero, trig arguments too large) and a NaN row in the middle of a lane
//!   group: bit for bit equal to the scalar result for the kernels that use no polynomial, within
//!   the contract bound for the others, NaN exactly in the NaN row.
//! - Length mismatches: an error naming the argument, nothing written.
//!
//! `cargo test --test batch_convert -- --nocapture` prints the measured maxima.

mod common;

use common::hmat::*;
use common::*;
use quat_core::batch::{self, BatchError, Order, SimdPath};
use quat_core::{Mat3, Quat, Real};

/// [`check_band_of`] for a band of a kernel on one path and order.
fn band_check<T: Real>(path: SimdPath, band: &str, order: Order) -> impl Fn(&str, Vec<f64>, f64) {
    let name = format!("{band}, {path}, {order:?}");
    move |op, errs, bound| check_band_of::<T>(op, &name, errs, bound)
}

// ---------------------------------------------------------------------------------------------
// High-precision references (as tests/accuracy/matrix.rs).

fn hm9<T: Real>(m: &[T; 9]) -> HM {
    std::array::from_fn(|i| std::array::from_fn(|j| hp(m[3 * i + j].to_f64())))
}

fn round9<T: Real>(m: &HM) -> [T; 9] {
    std::array::from_fn(|k| T::from_f64(m[k / 3][k % 3].to_f64()))
}

// ---------------------------------------------------------------------------------------------
// Inputs.

/// The rotation bands rounded to `T`, random signs, plus a band with norms off by 1e-7..1e-3.
fn quat_bands<T: Real>(seed: u64) -> Vec<(&'static str, Vec<Quat<T>>)> {
    let mut rng = Rng::new(seed);
    let mut bands: Vec<(&'static str, Vec<Quat<T>>)> = rotation_bands(&mut rng, 200)
        .into_iter()
        .map(|(name, qs)| {
            let qs = qs
                .iter()
                .map(|&q| {
                    let q: Quat<T> = quat_t(q);
                    if rng.sign() < 0.0 {
                        -q
                    } else {
                        q
                    }
                })
                .collect();
            (name, qs)
        })
        .collect();
    let off = (0..200)
        .map(|_| {
            let k = 1.0 + rng.sign() * rng.log_uniform(1e-7, 1e-3);
            let q = rng.uniform_quat();
            quat_t([q[0] * k, q[1] * k, q[2] * k, q[3] * k])
        })
        .collect();
    bands.push(("norm off 1e-7..1e-3", off));
    bands
}

fn rows<T: Real>(qs: &[Quat<T>], order: Order) -> Vec<[T; 4]> {
    qs.iter().map(|&q| order.store(q)).collect()
}

fn flat<T: Real>(m: &Mat3<T>) -> [T; 9] {
    std::array::from_fn(|k| m[k / 3][k % 3])
}

fn mat3<T: Real>(m: &[T; 9]) -> Mat3<T> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[3 * i + j]))
}

/// 1000+ quaternions from every band, for the length and fallback checks.
fn mixed_quats<T: Real>() -> Vec<Quat<T>> {
    let mut all: Vec<Quat<T>> = quat_bands::<T>(99).into_iter().flat_map(|b| b.1).collect();
    let mut rng = Rng::new(98);
    while all.len() < 1000 {
        all.push(quat_t(rng.uniform_quat()));
    }
    // Interleave the bands so that every lane group mixes them.
    let n = all.len();
    (0..1000).map(|i| all[(i * 389) % n]).collect()
}

/// Rows that the fast paths hand to the scalar functions: `|q|^2` over- or underflows, zero,
/// infinite, and a tiny vector part beside a normal `w`.
fn odd_quats<T: Real>() -> Vec<Quat<T>> {
    let big = T::MAX.sqrt() * T::from_f64(4.0);
    let tiny = T::MIN_POSITIVE.sqrt() * T::from_f64(0.25);
    let q: Quat<T> = quat_t([0.5, -0.5, 0.5, 0.5]);
    vec![
        q.scale(big),
        q.scale(tiny),
        q.scale(T::MIN_POSITIVE),
        Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO),
        Quat::new(T::ONE, T::INFINITY, T::ZERO, T::ZERO),
        Quat::new(T::ONE, tiny, T::ZERO, tiny),
        Quat::new(-T::ONE, T::ZERO, -tiny, T::ZERO),
        Quat::new(T::ONE, T::ZERO, T::ZERO, T::ZERO),
        Quat::new(-T::ZERO, T::ZERO, T::ONE, T::ZERO),
    ]
}

fn nan3<T: Real>() -> [T; 3] {
    [T::ONE, T::NAN, T::ZERO]
}

// ---------------------------------------------------------------------------------------------
// Agreement with the scalar functions.

/// A batch kernel with its other arguments bound.
type BatchFn<'a, I, O> = &'a dyn Fn(&[I], &mut [O]) -> Result<(), BatchError>;

/// Same bits, or both NaN.
fn same<T: Real>(a: T, b: T) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_f64().to_bits() == b.to_f64().to_bits()
}

fn all_same<T: Real>(a: &[T], b: &[T]) -> bool {
    a.iter().zip(b).all(|(&x, &y)| same(x, y))
}

/// Within `tol` eps of `scale`, or both NaN.
fn close<T: Real>(a: &[T], b: &[T], scale: f64, tol: f64) -> bool {
    a.iter().zip(b).all(|(&x, &y)| {
        (x.is_nan() && y.is_nan())
            || (x.to_f64() - y.to_f64()).abs() <= tol * eps::<T>() * scale.max(f64::MIN_POSITIVE)
    })
}

/// For each length of `LENGTHS` (on `input[..n]`), then on `input` with the `odd` rows spread
/// through it and one NaN row in the middle of a lane group: `batch` against `scalar` row by row
/// with `agree`; the NaN row must give NaN everywhere.
fn check_rows<I: Copy, O: OutRow>(
    what: &str,
    (input, odd, nan_row): (&[I], &[I], I),
    batch: BatchFn<I, O>,
    scalar: &dyn Fn(&I) -> O,
    agree: &dyn Fn(&O, &O) -> bool,
) {
    let run = |inp: &[I]| {
        let mut out = vec![O::fill(); inp.len()];
        batch(inp, &mut out).unwrap();
        out
    };
    for n in LENGTHS {
        let inp = &input[..n];
        for (i, (g, r)) in run(inp).iter().zip(inp).enumerate() {
            let s = scalar(r);
            assert!(
                agree(g, &s),
                "{what}, length {n}, row {i}: {g:?} vs scalar {s:?}"
            );
        }
    }
    let mut inp = input.to_vec();
    for (k, &o) in odd.iter().enumerate() {
        inp[40 + 17 * k] = o;
    }
    for nan_at in [4usize, 13, 999] {
        let mut inp = inp.clone();
        inp[nan_at] = nan_row;
        let out = run(&inp);
        for (i, (g, r)) in out.iter().zip(&inp).enumerate() {
            let s = scalar(r);
            assert!(
                agree(g, &s),
                "{what}, NaN at {nan_at}, row {i}: {g:?} vs {s:?}"
            );
        }
        assert!(
            out[nan_at].all_nan(),
            "{what}: NaN row gave {:?}",
            out[nan_at]
        );
    }
}

/// The mixed quaternion rows and the odd ones, in `order`.
fn quat_rows<T: Real>(order: Order) -> (Vec<[T; 4]>, Vec<[T; 4]>) {
    (
        rows(&mixed_quats::<T>(), order),
        rows(&odd_quats::<T>(), order),
    )
}

fn is_all_nan<T: Real>(a: &[T]) -> bool {
    a.iter().all(|x| x.is_nan())
}

/// An output row of a kernel under test: what the output starts as, and whether it is all NaN.
trait OutRow: Copy + std::fmt::Debug {
    fn fill() -> Self;
    fn all_nan(&self) -> bool;
}

impl<T: Real, const N: usize> OutRow for [T; N] {
    fn fill() -> Self {
        [T::ZERO; N]
    }
    fn all_nan(&self) -> bool {
        is_all_nan(self)
    }
}

/// An axis and an angle.
impl<T: Real> OutRow for ([T; 3], T) {
    fn fill() -> Self {
        ([T::ZERO; 3], T::ZERO)
    }
    fn all_nan(&self) -> bool {
        is_all_nan(&self.0) && self.1.is_nan()
    }
}

/// A length mismatch is refused and nothing is written.
fn check_mismatch<O: Copy + PartialEq + std::fmt::Debug>(
    what: &str,
    fill: O,
    argument: &'static str,
    call: &dyn Fn(&mut [O]) -> Result<(), BatchError>,
) {
    for n in [0usize, 8, 10] {
        let mut out = vec![fill; n];
        let err = call(&mut out).unwrap_err();
        assert_eq!(
            err,
            BatchError::LengthMismatch {
                argument,
                expected: 9,
                found: n
            },
            "{what}"
        );
        assert!(out.iter().all(|o| *o == fill), "{what}: wrote on error");
        assert!(!err.to_string().is_empty());
    }
}

// ---------------------------------------------------------------------------------------------
// quat -> matrix, matrix -> quat, nearest.

fn quat_to_matrix_suite<T: Real>() {
    let bands = quat_bands::<T>(1);
    on_paths(|path| {
        for order in ORDERS {
            for (band, qs) in &bands {
                let mut out = vec![[T::ZERO; 9]; qs.len()];
                batch::quat_to_matrix(&rows(qs, order), order, &mut out).unwrap();
                let mut errs = vec![];
                for (m, q) in out.iter().zip(qs) {
                    assert!(all_same(m, &flat(&q.to_matrix())), "{q:?}");
                    let poly = h_poly(&hq(*q));
                    for k in 0..9 {
                        errs.push(abs_err(m[k], &poly[k / 3][k % 3]));
                    }
                }
                let check = band_check::<T>(path, band, order);
                check("batch quat_to_matrix (per element)", errs, 2.0);
            }
            let (q, odd) = quat_rows::<T>(order);
            check_rows(
                "quat_to_matrix",
                (&q, &odd, [T::NAN, T::ONE, T::ZERO, T::ZERO]),
                &|i, o| batch::quat_to_matrix(i, order, o),
                &|r| flat(&order.load(r).to_matrix()),
                &|a, b| all_same(a, b),
            );
            let nine = vec![[T::ONE; 4]; 9];
            check_mismatch("quat_to_matrix", [T::ZERO; 9], "out", &|o| {
                batch::quat_to_matrix(&nine, order, o)
            });
        }
    });
}

/// Rounded rotation matrices of the rotation bands and their Hp reference quaternions.
type MatrixBand<T> = (&'static str, Vec<[T; 9]>, Vec<HQ>);

fn matrix_bands<T: Real>(seed: u64) -> Vec<MatrixBand<T>> {
    let mut rng = Rng::new(seed);
    rotation_bands(&mut rng, 150)
        .into_iter()
        .map(|(name, qs)| {
            let ms: Vec<[T; 9]> = qs
                .iter()
                .map(|q| round9(&h_poly(&h_unit(&[hp(q[0]), hp(q[1]), hp(q[2]), hp(q[3])]))))
                .collect();
            let refs = ms.iter().map(|m| h_quat_of(&h_polar(&hm9(m)))).collect();
            (name, ms, refs)
        })
        .collect()
}

/// A standard normal deviate (Box-Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = 1.0 - rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.uniform()).cos()
}

/// Noisy and scaled matrices (det > 0) and the quaternions of their Hp polar factors.
fn noisy_bands<T: Real>(seed: u64) -> Vec<(String, Vec<[T; 9]>, Vec<HQ>)> {
    let mut rng = Rng::new(seed);
    let mut bands = vec![];
    for (sigma, scale) in [
        (1e-6, 1.0),
        (1e-3, 1.0),
        (1e-1, 1.0),
        (0.0, 3.0),
        (1e-4, 1e-3),
    ] {
        let (mut ms, mut refs) = (vec![], vec![]);
        while ms.len() < 60 {
            let q = rng.uniform_quat();
            let r = h_poly(&h_unit(&[hp(q[0]), hp(q[1]), hp(q[2]), hp(q[3])]));
            let noisy: HM = std::array::from_fn(|i| {
                std::array::from_fn(|j| &(&r[i][j] + &hp(sigma * normal(&mut rng))) * &hp(scale))
            });
            let m: [T; 9] = round9(&noisy);
            if h_det(&hm9(&m)).to_f64() <= 0.0 {
                continue;
            }
            refs.push(h_quat_of(&h_polar(&hm9(&m))));
            ms.push(m);
        }
        bands.push((format!("noise {sigma:e}, scale {scale}"), ms, refs));
    }
    bands
}

fn odd_matrices<T: Real>() -> Vec<[T; 9]> {
    let r: [T; 9] = flat(&quat_t::<T>([0.5, 0.5, 0.5, 0.5]).to_matrix());
    let big = T::MAX.sqrt() * T::from_f64(4.0);
    vec![
        r.map(|x| x * big),
        r.map(|x| x * T::MIN_POSITIVE),
        [T::ZERO; 9],
        {
            let mut m = r;
            m[4] = T::INFINITY;
            m
        },
        [T::MAX; 9],
    ]
}

fn mixed_matrices<T: Real>() -> Vec<[T; 9]> {
    let qs = mixed_quats::<T>();
    let mut rng = Rng::new(5);
    qs.iter()
        .map(|q| {
            let m = flat(&q.normalize().to_matrix());
            // Some noise, so that rows also differ from exact rotations.
            if rng.uniform() < 0.3 {
                m.map(|x| x + T::from_f64(1e-3 * rng.range(-1.0, 1.0)))
            } else {
                m
            }
        })
        .collect()
}

fn matrix_to_quat_suite<T: Real>() {
    let bands = matrix_bands::<T>(2);
    let noisy = noisy_bands::<T>(3);
    on_paths(|path| {
        for order in ORDERS {
            for (band, ms, refs) in &bands {
                let mut out = vec![[T::ZERO; 4]; ms.len()];
                let mut near = out.clone();
                batch::matrix_to_quat(ms, &mut out, order).unwrap();
                batch::matrix_to_quat_nearest(ms, &mut near, order).unwrap();
                let (mut errs, mut norms, mut nerrs) = (vec![], vec![], vec![]);
                for ((o, n), (m, r)) in out.iter().zip(&near).zip(ms.iter().zip(refs)) {
                    let q = order.load(o);
                    assert!(all_same(o, &order.store(Quat::from_matrix(&mat3(m)))));
                    let qn = order.load(n);
                    assert!(all_same(
                        n,
                        &order.store(Quat::from_matrix_nearest(&mat3(m)))
                    ));
                    errs.push(rot_err(q, r));
                    norms.push(norm_err(q));
                    nerrs.push(rot_err(qn, r));
                }
                let check = band_check::<T>(path, band, order);
                check("batch matrix_to_quat", errs, 2.0);
                check("batch matrix_to_quat |norm - 1|", norms, 2.0);
                check("batch matrix_to_quat_nearest", nerrs, 10.0);
            }
            for (band, ms, refs) in &noisy {
                let mut near = vec![[T::ZERO; 4]; ms.len()];
                batch::matrix_to_quat_nearest(ms, &mut near, order).unwrap();
                let errs = near
                    .iter()
                    .zip(refs)
                    .map(|(n, r)| rot_err(order.load(n), r));
                let check = band_check::<T>(path, band, order);
                check("batch matrix_to_quat_nearest", errs.collect(), 10.0);
            }
            let ms = mixed_matrices::<T>();
            let odd = odd_matrices::<T>();
            let mut nan_m = ms[0];
            nan_m[5] = T::NAN;
            check_rows(
                "matrix_to_quat",
                (&ms, &odd, nan_m),
                &|i, o| batch::matrix_to_quat(i, o, order),
                &|m| order.store(Quat::from_matrix(&mat3(m))),
                &|a, b| all_same(a, b),
            );
            check_rows(
                "matrix_to_quat_nearest",
                (&ms, &odd, nan_m),
                &|i, o| batch::matrix_to_quat_nearest(i, o, order),
                &|m| order.store(Quat::from_matrix_nearest(&mat3(m))),
                &|a, b| all_same(a, b),
            );
            let nine = vec![[T::ONE; 9]; 9];
            check_mismatch("matrix_to_quat", [T::ZERO; 4], "out", &|o| {
                batch::matrix_to_quat(&nine, o, order)
            });
            check_mismatch("matrix_to_quat_nearest", [T::ZERO; 4], "out", &|o| {
                batch::matrix_to_quat_nearest(&nine, o, order)
            });
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Rotation vectors and axis-angle.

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
            let nine4 = vec![[T::ONE; 4]; 9];
            let nine3 = vec![[T::ONE; 3]; 9];
            check_mismatch("quat_to_rotvec", [T::ZERO; 3], "out", &|o| {
                batch::quat_to_rotvec(&nine4, order, o)
            });
            check_mismatch("rotvec_to_quat", [T::ZERO; 4], "out", &|o| {
                batch::rotvec_to_quat(&nine3, o, order)
            });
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

// ---------------------------------------------------------------------------------------------
// MRP.

fn mrp_suite<T: Real>() {
    let qbands = quat_bands::<T>(8);
    on_paths(|path| {
        for order in ORDERS {
            for (band, qs) in &qbands {
                let mut p = vec![[T::ZERO; 3]; qs.len()];
                batch::quat_to_mrp(&rows(qs, order), order, &mut p).unwrap();
                let mut back = vec![[T::ZERO; 4]; qs.len()];
                batch::mrp_to_quat(&p, &mut back, order).unwrap();
                let (mut to_errs, mut from_errs) = (vec![], vec![]);
                for ((p, b), q) in p.iter().zip(&back).zip(qs) {
                    assert!(all_same(p, &q.to_mrp()), "{q:?}");
                    let g = order.load(b);
                    assert!(all_same(&g.to_wxyz(), &Quat::from_mrp(*p).to_wxyz()));
                    // Reference MRP of the exact input: v / (|q| + |w|), w >= 0.
                    let h = hq(if q.w < T::ZERO { -*q } else { *q });
                    let d = &hnorm(&h) + &h[0];
                    let r = [&h[1] / &d, &h[2] / &d, &h[3] / &d];
                    let rn = vnorm(&r);
                    for i in 0..3 {
                        to_errs.push(rel_to_norm(p[i], &r[i], &rn));
                    }
                    let hpv = hv(*p);
                    let reference = hmrp_to_quat(&hpv);
                    from_errs.push(rot_err(g, &reference).max(norm_err(g)));
                }
                let check = band_check::<T>(path, band, order);
                check("batch quat_to_mrp (relative to |p|)", to_errs, 2.0);
                check("batch mrp_to_quat", from_errs, 2.0);
            }
            let (q, odd) = quat_rows::<T>(order);
            check_rows(
                "quat_to_mrp",
                (&q, &odd, [T::NAN, T::ZERO, T::ZERO, T::ZERO]),
                &|i, o| batch::quat_to_mrp(i, order, o),
                &|r| order.load(r).to_mrp(),
                &|a, b| all_same(a, b),
            );
            // MRP sets and their shadows (|p| >= 1), and rows for the scaled path.
            let ps: Vec<[T; 3]> = q
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let q = order.load(r);
                    if i % 3 == 0 {
                        q.to_mrp_shadow()
                    } else {
                        q.to_mrp()
                    }
                })
                .collect();
            let big = T::MAX.sqrt() * T::from_f64(4.0);
            let odd_p = vec![
                [big, T::ZERO, T::ZERO],
                [T::MAX, T::MAX, T::ZERO],
                [T::INFINITY, T::ZERO, T::ZERO],
                [T::ZERO; 3],
                [T::MIN_POSITIVE, T::ZERO, T::ZERO],
            ];
            check_rows(
                "mrp_to_quat",
                (&ps, &odd_p, nan3()),
                &|i, o| batch::mrp_to_quat(i, o, order),
                &|p| order.store(Quat::from_mrp(*p)),
                &|a, b| all_same(a, b),
            );
            let nine4 = vec![[T::ONE; 4]; 9];
            let nine3 = vec![[T::ONE; 3]; 9];
            check_mismatch("quat_to_mrp", [T::ZERO; 3], "out", &|o| {
                batch::quat_to_mrp(&nine4, order, o)
            });
            check_mismatch("mrp_to_quat", [T::ZERO; 4], "out", &|o| {
                batch::mrp_to_quat(&nine3, o, order)
            });
        }
    });
}

typed_tests!(quat_to_matrix_f32, quat_to_matrix_f64 => quat_to_matrix_suite);
typed_tests!(matrix_to_quat_f32, matrix_to_quat_f64 => matrix_to_quat_suite);
typed_tests!(rotvec_f32, rotvec_f64 => rotvec_suite);
typed_tests!(axis_angle_f32, axis_angle_f64 => axis_angle_suite);
typed_tests!(mrp_f32, mrp_f64 => mrp_suite);
