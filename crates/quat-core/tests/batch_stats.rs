//! The batch `mean` and `angle_between` kernels against the scalar API (`stats::try_mean`,
//! `Quat::angle_between`), f32 and f64, both orders, every supported SIMD path: lengths 0, 1, 7, 8,
//! 9, 1000, the small-angle band, NaN rows in the middle of a lane group, length mismatches.

mod common;

use common::*;
use quat_core::batch::{self, BatchError, Order};
use quat_core::{stats, Quat, Real};

fn quats<T: Real>(rng: &mut Rng, n: usize) -> Vec<Quat<T>> {
    (0..n)
        .map(|_| {
            let q = rng.uniform_quat();
            let s = rng.sign();
            Quat::new(
                T::from_f64(s * q[0]),
                T::from_f64(s * q[1]),
                T::from_f64(s * q[2]),
                T::from_f64(s * q[3]),
            )
        })
        .collect()
}

fn rows<T: Real>(q: &[Quat<T>], o: Order) -> Vec<[T; 4]> {
    q.iter().map(|&q| o.store(q)).collect()
}

fn same_bits<T: Real>(a: T, b: T) -> bool {
    (a.is_nan() && b.is_nan()) || a == b
}

fn check_mean<T: Real>() {
    on_paths(|path| {
        for o in ORDERS {
            for (k, &n) in LENGTHS.iter().enumerate() {
                let mut rng = Rng::new(11 + k as u64);
                // Clustered rotations (a meaningful mean) with random signs.
                let c = rng.uniform_quat();
                let c = Quat::new(c[0], c[1], c[2], c[3]);
                let q: Vec<Quat<T>> = (0..n)
                    .map(|_| {
                        let t = rng.range(0.0, 0.5);
                        let d = rng.quat_with_angle(t);
                        let r = c * Quat::new(d[0], d[1], d[2], d[3]);
                        let s = rng.sign();
                        Quat::new(
                            T::from_f64(s * r.w),
                            T::from_f64(s * r.x),
                            T::from_f64(s * r.y),
                            T::from_f64(s * r.z),
                        )
                    })
                    .collect();
                let w: Vec<T> = (0..n).map(|_| T::from_f64(rng.range(0.0, 2.0))).collect();
                let r = rows(&q, o);
                for weights in [None, Some(w.as_slice())] {
                    let mut out = [T::ZERO; 4];
                    let ok = batch::mean(&r, o, weights, &mut out, Order::Wxyz).unwrap();
                    let want = stats::try_mean(&q, weights);
                    assert_eq!(ok, want.is_some(), "{path} {o:?} n={n}");
                    let want = want.unwrap_or(Quat::nan()).to_wxyz();
                    for i in 0..4 {
                        assert!(
                            same_bits(out[i], want[i]),
                            "{path} {o:?} n={n}: {out:?} {want:?}"
                        );
                    }
                    // Output order.
                    let mut out2 = [T::ZERO; 4];
                    batch::mean(&r, o, weights, &mut out2, Order::Xyzw).unwrap();
                    let m = Order::Xyzw.load(&out2).to_wxyz();
                    for i in 0..4 {
                        assert!(same_bits(m[i], want[i]));
                    }
                }
                // A NaN row in the middle: no mean.
                if n >= 8 {
                    let mut bad = r.clone();
                    bad[n / 2 + 1][2] = T::NAN;
                    let mut out = [T::ZERO; 4];
                    assert!(!batch::mean(&bad, o, None, &mut out, o).unwrap());
                    assert!(out.iter().all(|v| v.is_nan()));
                    let mut wbad = w.clone();
                    wbad[3] = T::from_f64(-1.0);
                    assert!(!batch::mean(&r, o, Some(&wbad), &mut out, o).unwrap());
                }
            }
            // Mismatched weights.
            let r = vec![[T::ONE, T::ZERO, T::ZERO, T::ZERO]; 3];
            let mut out = [T::from_f64(7.0); 4];
            let e = batch::mean(&r, o, Some(&[T::ONE; 2]), &mut out, o).unwrap_err();
            assert!(matches!(
                e,
                BatchError::LengthMismatch {
                    argument: "weights",
                    ..
                }
            ));
            assert_eq!(out, [T::from_f64(7.0); 4]);
        }
    });
}

fn check_angle_between<T: Real>() {
    on_paths(|path| {
        for oa in ORDERS {
            for ob in ORDERS {
                for (k, &n) in LENGTHS.iter().enumerate() {
                    let mut rng = Rng::new(100 + k as u64);
                    let a = quats::<T>(&mut rng, n);
                    // b: a small or large rotation away from a, random sign.
                    let b: Vec<Quat<T>> = a
                        .iter()
                        .enumerate()
                        .map(|(i, &p)| {
                            let t = if i % 2 == 0 {
                                rng.log_uniform(1e-9, 1e-1)
                            } else {
                                rng.range(0.0, std::f64::consts::PI)
                            };
                            let d = rng.quat_with_angle(t);
                            let d = Quat::new(
                                T::from_f64(d[0]),
                                T::from_f64(d[1]),
                                T::from_f64(d[2]),
                                T::from_f64(d[3]),
                            );
                            let r = p * d;
                            if rng.sign() < 0.0 {
                                -r
                            } else {
                                r
                            }
                        })
                        .collect();
                    let (mut ra, rb) = (rows(&a, oa), rows(&b, ob));
                    if n >= 9 {
                        ra[5][1] = T::NAN;
                    }
                    let mut out = vec![T::ZERO; n];
                    batch::angle_between(&ra, oa, &rb, ob, &mut out).unwrap();
                    for i in 0..n {
                        let want = oa.load(&ra[i]).angle_between(b[i]);
                        assert!(
                            same_bits(out[i], want),
                            "{path} row {i}: {:?} {:?}",
                            out[i],
                            want
                        );
                        if n >= 9 && i == 5 {
                            assert!(out[i].is_nan());
                        }
                    }
                }
                let r = vec![[T::ONE, T::ZERO, T::ZERO, T::ZERO]; 3];
                let mut out = vec![T::ZERO; 2];
                let e = batch::angle_between(&r, oa, &r, ob, &mut out).unwrap_err();
                assert!(matches!(
                    e,
                    BatchError::LengthMismatch {
                        argument: "out",
                        ..
                    }
                ));
                let e = batch::angle_between(&r, oa, &r[..2], ob, &mut out).unwrap_err();
                assert!(matches!(
                    e,
                    BatchError::LengthMismatch { argument: "b", .. }
                ));
            }
        }
    });
}

typed_tests!(mean_matches_scalar_f32, mean_matches_scalar_f64 => check_mean);

typed_tests!(angle_between_matches_scalar_f32, angle_between_matches_scalar_f64 => check_angle_between);
