//! Batch algebra (compose, rotate, conjugate, inverse, normalize, canonical, angle) and batch Euler rows
//! against the scalar API on every SIMD path, both orders, f32 and f64, with lane remainders, NaN
//! rows inside a lane group and length errors. (The Euler accuracy bands of the batch kernels are
//! in tests/accuracy/euler.rs.)

mod common;

use common::*;
use quat_core::batch::{self, BatchError, Order};
use quat_core::{EulerSeq, Quat, Real};

/// Random unit quaternions, with a NaN row at index 3 (inside the first lane group) when `n > 3`.
fn rows<T: Real>(rng: &mut Rng, n: usize) -> Vec<Quat<T>> {
    (0..n)
        .map(|i| {
            if i == 3 {
                Quat::nan()
            } else {
                quat_t(rng.uniform_quat())
            }
        })
        .collect()
}

fn same<T: Real>(a: &[T], b: &[T]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
}

fn algebra_matches_scalar<T: Real>() {
    let mut rng = Rng::new(71);
    on_paths(|path| {
        for n in LENGTHS {
            let a = rows::<T>(&mut rng, n);
            let b = rows::<T>(&mut rng, n);
            let v: Vec<[T; 3]> = (0..n)
                .map(|_| {
                    let u = rng.unit_vec3();
                    [T::from_f64(u[0]), T::from_f64(u[1]), T::from_f64(u[2])]
                })
                .collect();
            for (oa, ob) in ORDERS.iter().flat_map(|&x| ORDERS.map(|y| (x, y))) {
                let ra: Vec<[T; 4]> = a.iter().map(|q| oa.store(*q)).collect();
                let rb: Vec<[T; 4]> = b.iter().map(|q| ob.store(*q)).collect();
                let mut out = vec![[T::ZERO; 4]; n];
                batch::compose(&ra, oa, &rb, ob, &mut out, oa).unwrap();
                for i in 0..n {
                    let want = oa.store(a[i] * b[i]);
                    assert!(same(&out[i], &want), "compose [{path}] row {i}");
                }
                let p = a.first().copied().unwrap_or(Quat::IDENTITY);
                for p_first in [false, true] {
                    batch::compose_one(p, p_first, &rb, ob, &mut out, oa).unwrap();
                    for i in 0..n {
                        let want = if p_first { b[i] * p } else { p * b[i] };
                        assert!(
                            same(&out[i], &oa.store(want)),
                            "compose_one [{path}] row {i}"
                        );
                    }
                }
            }
            for o in ORDERS {
                let ra: Vec<[T; 4]> = a.iter().map(|q| o.store(*q)).collect();
                let mut out3 = vec![[T::ZERO; 3]; n];
                batch::rotate(&ra, o, &v, &mut out3).unwrap();
                for i in 0..n {
                    assert!(
                        same(&out3[i], &a[i].rotate(v[i])),
                        "rotate [{path}] row {i}"
                    );
                }
                let one: Quat<T> = quat_t(rng.uniform_quat());
                batch::rotate_by_one(one, &v, &mut out3).unwrap();
                for i in 0..n {
                    let want = one.rotate(v[i]);
                    for k in 0..3 {
                        // The matrix form: within the rotate contract (3 eps of |v| = 1).
                        let err = (out3[i][k] - want[k]).abs().to_f64() / eps::<T>();
                        assert!(err <= 6.0, "rotate_by_one [{path}] row {i}: {err} eps");
                    }
                }
                let mut out = vec![[T::ZERO; 4]; n];
                batch::inverse(&ra, o, &mut out).unwrap();
                for i in 0..n {
                    let want = o.store(a[i].inverse());
                    let ok = out[i].iter().zip(&want).all(|(x, y)| {
                        (x.is_nan() && y.is_nan()) || (*x - *y).abs() <= T::EPSILON * T::TWO
                    });
                    assert!(ok, "inverse [{path}] row {i}");
                }
                batch::conjugate(&ra, o, &mut out).unwrap();
                for i in 0..n {
                    assert!(
                        same(&out[i], &o.store(a[i].conjugate())),
                        "conjugate [{path}]"
                    );
                }
                batch::normalize(&ra, o, &mut out).unwrap();
                for i in 0..n {
                    assert!(
                        same(&out[i], &o.store(a[i].normalize())),
                        "normalize [{path}]"
                    );
                }
                let flipped: Vec<[T; 4]> = a.iter().map(|q| o.store(-*q)).collect();
                batch::canonical(&flipped, o, &mut out).unwrap();
                for i in 0..n {
                    assert!(
                        same(&out[i], &o.store((-a[i]).canonical())),
                        "canonical [{path}]"
                    );
                }
                let mut ang = vec![T::ZERO; n];
                batch::angle(&ra, o, &mut ang).unwrap();
                for i in 0..n {
                    assert!(same(&ang[i..=i], &[a[i].angle()]), "angle [{path}] row {i}");
                }
            }
        }
    });
}

fn euler_rows_match_scalar<T: Real>() {
    let mut rng = Rng::new(72);
    on_paths(|path| {
        for seq in EulerSeq::ALL {
            for n in LENGTHS {
                let q = rows::<T>(&mut rng, n);
                for o in ORDERS {
                    let r: Vec<[T; 4]> = q.iter().map(|x| o.store(*x)).collect();
                    let mut out = vec![[T::ZERO; 3]; n];
                    let mut flags = vec![true; n];
                    let locked =
                        batch::quat_to_euler(&r, o, seq, &mut out, Some(&mut flags)).unwrap();
                    assert_eq!(locked, flags.iter().filter(|&&f| f).count());
                    for i in 0..n {
                        let (want, wlock) = q[i].to_euler(seq);
                        if q[i].is_nan() {
                            assert!(out[i].iter().all(|x| x.is_nan()) && !flags[i]);
                            continue;
                        }
                        assert_eq!(flags[i], wlock, "{seq} [{path}] row {i}");
                        // Same rotation as the scalar answer, within the round-trip bound.
                        let back = Quat::from_euler(seq, out[i]);
                        let err = back.angle_between(q[i]).to_f64() / eps::<T>();
                        assert!(err <= 8.0, "{seq} [{path}] row {i}: {err} eps ({want:?})");
                    }
                    let mut back = vec![[T::ZERO; 4]; n];
                    batch::euler_to_quat(&out, seq, &mut back, o).unwrap();
                    for i in 0..n {
                        let want = o.store(Quat::from_euler(seq, out[i]));
                        let b = o.load(&back[i]);
                        let w = o.load(&want);
                        if w.is_nan() {
                            assert!(b.is_nan(), "{seq} [{path}] row {i}: NaN expected");
                        } else {
                            let err = b.angle_between(w).to_f64() / eps::<T>();
                            assert!(err <= 5.0, "euler_to_quat {seq} [{path}] row {i}: {err}");
                        }
                    }
                }
            }
        }
    });
}

typed_tests!(algebra_f32, algebra_f64 => algebra_matches_scalar);

typed_tests!(euler_rows_f32, euler_rows_f64 => euler_rows_match_scalar);

#[test]
fn length_mismatch_is_an_error_and_writes_nothing() {
    let a = [[1.0f64, 0.0, 0.0, 0.0]; 3];
    let mut out = [[7.0; 4]; 2];
    let err = batch::compose(&a, Order::Wxyz, &a, Order::Wxyz, &mut out, Order::Wxyz);
    assert_eq!(
        err,
        Err(BatchError::LengthMismatch {
            argument: "out",
            expected: 3,
            found: 2
        })
    );
    assert_eq!(out, [[7.0; 4]; 2]);
    let mut e = [[7.0; 3]; 3];
    let mut g = [true; 2];
    let err = batch::quat_to_euler(
        &a,
        Order::Wxyz,
        EulerSeq::EXTRINSIC_XYZ,
        &mut e,
        Some(&mut g),
    );
    assert!(matches!(
        err,
        Err(BatchError::LengthMismatch {
            argument: "gimbal",
            ..
        })
    ));
    assert_eq!(e, [[7.0; 3]; 3]);
    assert_eq!(
        format!("{}", err.unwrap_err()),
        "`gimbal` has 2 rows, expected 3"
    );
}

#[test]
fn huge_and_tiny_rows_take_the_scalar_path_and_stay_accurate() {
    let seq = EulerSeq::INTRINSIC_ZYX;
    let q = Quat::from_euler(seq, [0.3f64, 0.2, 0.1]);
    for scale in [1e-200, 1e200, 1e-300, 1.0] {
        let rows = vec![q.scale(scale).to_wxyz(); 9];
        let mut out = vec![[0.0; 3]; 9];
        batch::quat_to_euler(&rows, Order::Wxyz, seq, &mut out, None).unwrap();
        for a in out {
            assert!(
                (a[0] - 0.3).abs() < 1e-15 && (a[2] - 0.1).abs() < 1e-15,
                "{scale}: {a:?}"
            );
        }
    }
}
