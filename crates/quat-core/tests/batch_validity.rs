//! Batch validity (the norm and orthogonality checks of quaternion and matrix rows) against the
//! scalar checks, on every SIMD path this CPU supports, in f32 and f64, both quaternion orders.

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch::{self, BatchError, Order};
use quat_core::ortho::is_rotation;
use quat_core::Real;

fn validity_rows<T: Real>() {
    let mut rng = Rng::new(35);
    let tol = T::from_f64(1e-3);
    let one = T::ONE;
    let z = T::ZERO;
    let crafted: Vec<[T; 4]> = vec![
        [one, z, z, z],
        [z, z, z, -one],
        [T::from_f64(1.0009), z, z, z],
        [T::from_f64(1.0011), z, z, z],
        [T::from_f64(0.9989), z, z, z],
        [z; 4],
        [T::NAN, z, z, z],
        [one, T::INFINITY, z, z],
        [T::MAX, z, z, z],
        [T::from_f64(0.6), T::from_f64(0.8), z, z],
    ];
    on_paths(|p| {
        for o in ORDERS {
            for n in LENGTHS {
                let q: Vec<[T; 4]> = (0..n)
                    .map(|i| {
                        if i % 3 == 0 {
                            crafted[(i / 3) % crafted.len()]
                        } else {
                            let s = T::from_f64(1.0 + rng.range(-2e-3, 2e-3));
                            row(quat_t::<T>(rng.uniform_quat()).scale(s), o)
                        }
                    })
                    .collect();
                let mut mask = vec![true; n];
                let bad = batch::validity(&q, o, tol, &mut mask).unwrap();
                let want: Vec<bool> = q
                    .iter()
                    .map(|r| {
                        let qq = o.load(r);
                        qq.is_finite() && qq.is_unit(tol)
                    })
                    .collect();
                assert_eq!(mask, want, "{p} n={n}");
                assert_eq!(bad, want.iter().filter(|&&v| !v).count());
            }
        }
        let m: Vec<[T; 9]> = (0..1000)
            .map(|i| {
                let r = quat_t::<T>(rng.uniform_quat()).to_matrix();
                let mut f = [
                    r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
                ];
                match i % 8 {
                    1 => f.iter_mut().for_each(|x| *x = -*x), // reflection
                    2 => f[4] = T::NAN,
                    3 => f[0] *= T::from_f64(1.01), // not orthogonal
                    4 => f = [z; 9],                // singular
                    5 => f[8] = T::INFINITY,
                    6 => f[1] += T::from_f64(1e-5), // within tol
                    _ => {}
                }
                f
            })
            .collect();
        for n in LENGTHS {
            let mut mask = vec![true; n];
            let bad = batch::matrix_validity(&m[..n], tol, &mut mask).unwrap();
            let want: Vec<bool> = m[..n]
                .iter()
                .map(|f| {
                    is_rotation(
                        &[[f[0], f[1], f[2]], [f[3], f[4], f[5]], [f[6], f[7], f[8]]],
                        tol,
                    )
                })
                .collect();
            assert_eq!(mask, want, "{p} n={n}");
            assert_eq!(bad, want.iter().filter(|&&v| !v).count());
        }
    });
}

typed_tests!(validity_f32, validity_f64 => validity_rows);

#[test]
fn validity_length_mismatch() {
    let mut mask = [true; 2];
    let e =
        batch::validity(&[[1.0f64, 0.0, 0.0, 0.0]; 3], Order::Wxyz, 1e-9, &mut mask).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch {
            argument: "out",
            ..
        }
    ));
    let e = batch::matrix_validity(&[[1.0f32; 9]; 1], 1e-5, &mut mask).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch {
            argument: "out",
            ..
        }
    ));
    assert_eq!(mask, [true; 2]);
}
