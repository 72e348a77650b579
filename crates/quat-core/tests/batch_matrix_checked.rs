//! `batch::matrix_to_quat_checked`: rotations within the tolerance through
//! `Quat::from_matrix_refined`, the other matrices through `Quat::from_matrix_nearest`, row for
//! row equal to those scalar functions on every SIMD path, with the validity mask and count.

mod common;

use common::*;
use quat_core::batch::{self, BatchError};
use quat_core::ortho::is_rotation;
use quat_core::{Mat3, Quat, Real};

fn mat3<T: Real>(m: &[T; 9]) -> Mat3<T> {
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

fn bits<T: Real>(r: &[T; 4]) -> [u64; 4] {
    r.map(|x| {
        if x.is_nan() {
            u64::MAX
        } else {
            x.to_f64().to_bits()
        }
    })
}

/// Rotations, rotations with noise below and above the tolerance, scaled matrices, reflections
/// and a NaN entry, mixed so that some lane groups hold only rotations and others do not.
fn matrices<T: Real>(rng: &mut Rng, n: usize, all_good: bool) -> Vec<[T; 9]> {
    (0..n)
        .map(|i| {
            let r = quat_t::<T>(rng.uniform_quat()).to_matrix();
            let mut m = [
                r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
            ];
            let kind = if all_good { i % 2 } else { i % 7 };
            let sigma = match kind {
                1 => 10.0 * T::EPSILON.to_f64(),
                4 => 1e-3,
                _ => 0.0,
            };
            for v in m.iter_mut() {
                *v += T::from_f64(sigma * rng.range(-1.0, 1.0));
            }
            match kind {
                2 => m.iter_mut().for_each(|v| *v *= T::TWO),
                3 => m[0..3].iter_mut().for_each(|v| *v = -*v),
                5 => m[4] = T::NAN,
                _ => {}
            }
            m
        })
        .collect()
}

fn checked_suite<T: Real>() {
    let mut rng = Rng::new(57);
    let tol = T::from_f64(if type_name::<T>() == "f32" {
        1e-5
    } else {
        1e-12
    });
    on_paths(|p| {
        for n in LENGTHS {
            for all_good in [true, false] {
                let ms = matrices::<T>(&mut rng, n, all_good);
                for order in ORDERS {
                    let mut out = vec![[T::ZERO; 4]; n];
                    let mut valid = vec![false; n];
                    let bad = batch::matrix_to_quat_checked(&ms, tol, &mut out, order, &mut valid)
                        .unwrap();
                    let mut want_bad = 0;
                    for ((m, o), v) in ms.iter().zip(&out).zip(&valid) {
                        let a = mat3(m);
                        let good = is_rotation(&a, tol);
                        want_bad += !good as usize;
                        let want = if good {
                            Quat::from_matrix_refined(&a)
                        } else {
                            Quat::from_matrix_nearest(&a)
                        };
                        assert_eq!(*v, good, "{p} n={n}");
                        assert_eq!(bits(o), bits(&order.store(want)), "{p} n={n} {m:?}");
                    }
                    assert_eq!(bad, want_bad, "{p} n={n}");
                    // The all-rotation slices take the vectorised path.
                    assert!(!all_good || bad == 0, "{p} n={n}");
                }
            }
        }
    });
}

typed_tests!(checked_rows_equal_the_scalar_functions_f32, checked_rows_equal_the_scalar_functions_f64 => checked_suite);

#[test]
fn checked_length_mismatch_writes_nothing() {
    let m = [[1.0f64, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 3];
    let mut out = [[7.0; 4]; 3];
    let mut valid = [false; 2];
    let e = batch::matrix_to_quat_checked(&m, 1e-12, &mut out, batch::Order::Wxyz, &mut valid);
    assert!(matches!(
        e,
        Err(BatchError::LengthMismatch {
            argument: "valid",
            ..
        })
    ));
    assert_eq!(out, [[7.0; 4]; 3]);
}
