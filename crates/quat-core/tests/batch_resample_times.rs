//! `batch::resample_f64_times`: float times in any unit, interpolated in f64; the same walk and
//! rules as the integer-time `batch::resample`, on every SIMD path.

mod common;

use common::*;
use quat_core::batch::{self, BatchError, Order, ResampleMethod};
use quat_core::{Quat, Real};

const METHODS: [ResampleMethod; 3] = [
    ResampleMethod::Slerp,
    ResampleMethod::Nlerp,
    ResampleMethod::Nearest,
];

fn bits<T: Real>(r: &[[T; 4]]) -> Vec<u64> {
    r.iter().flatten().map(|x| x.to_f64().to_bits()).collect()
}

/// Integer times given as floats (all exact below 2^53) give bit for bit the integer result: the
/// fraction is the same division of the same exact differences.
fn same_as_integer_times<T: Real>() {
    let mut rng = Rng::new(41);
    on_paths(|p| {
        for n in LENGTHS {
            let nk = 40;
            let mut t = 0i64;
            let times: Vec<i64> = (0..nk)
                .map(|i| {
                    t += if i % 9 == 4 {
                        0
                    } else {
                        rng.range(1.0, 1e6) as i64
                    };
                    t
                })
                .collect();
            let q: Vec<[T; 4]> = (0..nk)
                .map(|_| quat_t::<T>(rng.uniform_quat()).to_wxyz())
                .collect();
            let mut s: Vec<i64> = (0..n)
                .map(|_| rng.range(-1e5, t as f64 + 1e5) as i64)
                .collect();
            s.sort();
            let (tf, sf): (Vec<f64>, Vec<f64>) = (
                times.iter().map(|&x| x as f64).collect(),
                s.iter().map(|&x| x as f64).collect(),
            );
            for o in ORDERS {
                for m in METHODS {
                    let mut a = vec![[T::ZERO; 4]; n];
                    let mut b = vec![[T::ONE; 4]; n];
                    let na = batch::resample(&times, &q, Order::Wxyz, &s, &mut a, o, m).unwrap();
                    let nb =
                        batch::resample_f64_times(&tf, &q, Order::Wxyz, &sf, &mut b, o, m).unwrap();
                    assert_eq!(na, nb, "{p} {m:?} n={n}");
                    assert_eq!(bits(&a), bits(&b), "{p} {m:?} n={n}");
                }
            }
        }
    });
}

#[test]
fn integer_valued_float_times_match_integer_times() {
    same_as_integer_times::<f32>();
    same_as_integer_times::<f64>();
}

/// Float seconds with sub-nanosecond spacing (and hours with microsecond spacing) keep their
/// fractions: the result is the scalar slerp at the f64 fraction.
#[test]
fn fine_float_times_interpolate_in_f64() {
    let a = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.1f64);
    let b = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.9);
    let q = [a.to_wxyz(), b.to_wxyz()];
    let w = Order::Wxyz;
    for (t0, dt) in [(1e3, 1e-10), (12.0, 1e-10 / 3600.0), (0.0, 3e-300)] {
        let times = [t0, t0 + dt];
        let s: Vec<f64> = (0..=8).map(|k| t0 + dt * k as f64 / 8.0).collect();
        let mut out = vec![[0.0; 4]; s.len()];
        on_paths(|p| {
            let outside =
                batch::resample_f64_times(&times, &q, w, &s, &mut out, w, ResampleMethod::Slerp)
                    .unwrap();
            assert_eq!(outside, 0);
            for (si, r) in s.iter().zip(&out) {
                let u = (si - times[0]) / (times[1] - times[0]);
                let want = a.slerp(b, u);
                let got = Quat::from_wxyz(*r);
                assert!(
                    got.angle_between(want) <= 4.0 * f64::EPSILON,
                    "{p} {t0} {u}"
                );
                // The angle is linear in time: 0.1 + 0.8 u rad about z.
                assert!(
                    (got.angle_between(a) - 0.8 * u).abs() < 1e-14,
                    "{p} {t0} {u}"
                );
            }
        });
    }
}

#[test]
fn non_finite_and_unsorted_times_are_refused_and_write_nothing() {
    let q = [[1.0f64, 0.0, 0.0, 0.0]; 3];
    let mut out = [[7.0; 4]; 2];
    let (w, m) = (Order::Wxyz, ResampleMethod::Slerp);
    let e = batch::resample_f64_times(&[0.0, f64::NAN, 2.0], &q, w, &[0.5, 1.0], &mut out, w, m);
    assert_eq!(
        e,
        Err(BatchError::NotFinite {
            argument: "times",
            index: 1
        })
    );
    let e = batch::resample_f64_times(
        &[0.0, 1.0, 2.0],
        &q,
        w,
        &[0.5, f64::INFINITY],
        &mut out,
        w,
        m,
    );
    assert_eq!(
        e,
        Err(BatchError::NotFinite {
            argument: "new_times",
            index: 1
        })
    );
    assert!(e
        .unwrap_err()
        .to_string()
        .contains("`new_times` is not finite at element 1"));
    let e = batch::resample_f64_times(&[0.0, 2.0, 1.0], &q, w, &[0.5, 1.0], &mut out, w, m);
    assert_eq!(
        e,
        Err(BatchError::Unsorted {
            argument: "times",
            index: 2
        })
    );
    assert_eq!(out, [[7.0; 4]; 2]);
    // Outside the key range: NaN rows, counted.
    let n = batch::resample_f64_times(&[0.0, 1.0, 2.0], &q, w, &[-0.5, 2.5], &mut out, w, m);
    assert_eq!(n, Ok(2));
    assert!(out.iter().flatten().all(|x| x.is_nan()));
}
