//! The batch matrix kernels (quat -> matrix, matrix -> quat, nearest rotation) against the scalar
//! API and the high-precision reference, in f32 and f64, on every SIMD path this CPU supports.
//!
//! - Accuracy: per band (the accuracy contract, ACCURACY.md: uniform, near identity, near pi,
//!   exactly pi, axis-aligned pi, norms off by 1e-7..1e-3; noisy and scaled matrices for the
//!   nearest rotation), the batch output against an Hp reference with the scalar twin's bound.
//! - Agreement: the lengths of `LENGTHS` (lane remainders), rows that take the scalar fallback and
//!   a NaN row in the middle of a lane group (`common/batch_rows.rs`): bit for bit equal to the
//!   scalar result, NaN exactly in the NaN row.
//! - Length mismatches: an error naming the argument, nothing written.
//!
//! `cargo test --test batch_matrix -- --nocapture` prints the measured maxima.

mod common;

use common::batch_rows::*;
use common::hmat::*;
use common::*;
use quat_core::batch::{self, BatchError, Order};
use quat_core::{Mat3, Quat, Real};

// ---------------------------------------------------------------------------------------------
// High-precision references (as tests/accuracy/matrix.rs).

fn hm9<T: Real>(m: &[T; 9]) -> HM {
    std::array::from_fn(|i| std::array::from_fn(|j| hp(m[3 * i + j].to_f64())))
}

fn round9<T: Real>(m: &HM) -> [T; 9] {
    std::array::from_fn(|k| T::from_f64(m[k / 3][k % 3].to_f64()))
}

fn flat<T: Real>(m: &Mat3<T>) -> [T; 9] {
    std::array::from_fn(|k| m[k / 3][k % 3])
}

fn mat3<T: Real>(m: &[T; 9]) -> Mat3<T> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[3 * i + j]))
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

/// `matrix_to_quat` or `matrix_to_quat_nearest`.
type MatrixKernel<T> = fn(&[[T; 9]], &mut [[T; 4]], Order) -> Result<(), BatchError>;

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
            let nine = vec![[T::ONE; 9]; 9];
            for (what, kernel, scalar) in [
                (
                    "matrix_to_quat",
                    batch::matrix_to_quat::<T> as MatrixKernel<T>,
                    Quat::from_matrix as fn(&Mat3<T>) -> Quat<T>,
                ),
                (
                    "matrix_to_quat_nearest",
                    batch::matrix_to_quat_nearest::<T>,
                    Quat::from_matrix_nearest,
                ),
            ] {
                check_rows(
                    what,
                    (&ms, &odd, nan_m),
                    &|i, o| kernel(i, o, order),
                    &|m| order.store(scalar(&mat3(m))),
                    &|a, b| all_same(a, b),
                );
                check_mismatch(what, [T::ZERO; 4], "out", &|o| kernel(&nine, o, order));
            }
        }
    });
}

typed_tests!(quat_to_matrix_f32, quat_to_matrix_f64 => quat_to_matrix_suite);
typed_tests!(matrix_to_quat_f32, matrix_to_quat_f64 => matrix_to_quat_suite);
