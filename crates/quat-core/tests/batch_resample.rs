//! Batch resample against a naive reference (a linear scan per query, then the scalar
//! interpolation), on every SIMD path this CPU supports, in f32 and f64, both quaternion orders:
//! the key search at every boundary, repeated key times, the shortest path per interval, and
//! errors that write nothing. (`batch_resample_times.rs` checks the f64-times form.)

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch::{self, BatchError, Order, ResampleMethod};
use quat_core::{Quat, Real};

/// The naive reference: a linear scan per query, then the scalar interpolation.
fn naive_resample<T: Real>(
    times: &[i64],
    q: &[Quat<T>],
    s: i64,
    method: ResampleMethod,
) -> Option<Quat<T>> {
    if times.is_empty() || s < times[0] || s > *times.last().unwrap() {
        return None;
    }
    let j = (0..times.len()).rev().find(|&j| times[j] <= s).unwrap();
    if times[j] == s {
        return Some(q[j]);
    }
    let u = T::from_f64((s - times[j]) as f64 / (times[j + 1] - times[j]) as f64);
    Some(match method {
        ResampleMethod::Slerp => q[j].slerp(q[j + 1], u),
        ResampleMethod::Nlerp => q[j].nlerp(q[j + 1], u),
        ResampleMethod::Nearest => {
            if u < T::HALF {
                q[j]
            } else {
                q[j + 1]
            }
        }
    })
}

fn resample_vs_naive<T: Real>() {
    let mut rng = Rng::new(33);
    let methods = [
        ResampleMethod::Slerp,
        ResampleMethod::Nlerp,
        ResampleMethod::Nearest,
    ];
    on_paths(|p| {
        for (ko, oo) in [
            (Order::Wxyz, Order::Wxyz),
            (Order::Xyzw, Order::Wxyz),
            (Order::Wxyz, Order::Xyzw),
        ] {
            for nk in [0usize, 1, 2, 7, 9, 300] {
                // Keyframe times with repeats (steps), 1 ms apart on average.
                let mut times = vec![];
                let mut tk = 5_000_000i64;
                for _ in 0..nk {
                    if rng.uniform() > 0.1 {
                        tk += (rng.range(1.0, 2e6)) as i64;
                    }
                    times.push(tk);
                }
                // A random walk of rotations with random signs and steps up to 2 rad.
                let mut cur: Quat<T> = quat_t(rng.uniform_quat());
                let mut keys = vec![];
                for i in 0..nk {
                    let step = if i % 50 == 7 { 2.0 } else { 0.05 };
                    cur = quat_t::<T>({
                        let ang = rng.range(0.0, step);
                        rng.quat_with_angle(ang)
                    }) * cur;
                    cur = cur.normalize();
                    keys.push(if rng.sign() < 0.0 { -cur } else { cur });
                }
                if nk >= 300 {
                    keys[150] = Quat::nan();
                }
                let q: Vec<_> = keys.iter().map(|k| row(*k, ko)).collect();
                for nq in LENGTHS {
                    // Sorted queries: some before, at keys, between, after.
                    let lo = times.first().copied().unwrap_or(0) - 1_000_000;
                    let hi = times.last().copied().unwrap_or(0) + 1_000_000;
                    let mut s: Vec<i64> = (0..nq)
                        .map(|i| {
                            if i % 4 == 0 && nk > 0 {
                                times[(rng.uniform() * nk as f64) as usize]
                            } else {
                                rng.range(lo as f64, hi as f64) as i64
                            }
                        })
                        .collect();
                    s.sort();
                    for m in methods {
                        let mut out = vec![[T::ZERO; 4]; nq];
                        let outside = batch::resample(&times, &q, ko, &s, &mut out, oo, m).unwrap();
                        let mut n_out = 0;
                        for (i, &si) in s.iter().enumerate() {
                            let got = oo.load(&out[i]);
                            match naive_resample(&times, &keys, si, m) {
                                None => {
                                    n_out += 1;
                                    assert!(is_nan_row(out[i]), "{p} {m:?} query {si}");
                                }
                                Some(w) if m == ResampleMethod::Slerp && !w.w.is_nan() => {
                                    let d = got.angle_between(w) / T::EPSILON;
                                    assert!(
                                        d.to_f64() <= 5.0
                                            && (got.norm() - T::ONE).abs() <= T::TWO * T::EPSILON,
                                        "{p} {m:?} n={nk} query {si}: {got:?} vs {w:?}"
                                    );
                                    if times.contains(&si) {
                                        assert!(same_bits(out[i], row(w, oo)));
                                    }
                                }
                                Some(w) => assert!(
                                    same_bits(out[i], row(w, oo)),
                                    "{p} {m:?} n={nk} query {si}: {got:?} vs {w:?}"
                                ),
                            }
                        }
                        assert_eq!(outside, n_out);
                    }
                }
            }
        }
    });
}

typed_tests!(resample_vs_naive_f32, resample_vs_naive_f64 => resample_vs_naive);

/// The key search's two ways (a count over the next keys, a walk) find the naive search's key
/// at every boundary: queries at, just before and just after keys, with runs of repeated key
/// times (up to three), at densities from ten queries per key to ten keys per query and at the
/// key times themselves, so that blocks of queries fall both inside and across the counted
/// window, and a run of equal times crosses its end. Checked through `Nearest`, which returns a
/// key's bits, and `Slerp`, whose keys must be the same interval's.
#[test]
fn resample_key_search_matches_a_linear_scan() {
    let mut rng = Rng::new(35);
    let nk = 400;
    let mut times = vec![0i64; nk];
    for k in 1..nk {
        times[k] = times[k - 1] + if k % 5 < 2 || k % 29 == 0 { 0 } else { 10 };
    }
    let keys: Vec<Quat<f64>> = (0..nk)
        .map(|_| Quat::from_wxyz(rng.uniform_quat()))
        .collect();
    let q: Vec<[f64; 4]> = keys.iter().map(|k| k.to_wxyz()).collect();
    let span = times[nk - 1] + 20;
    on_paths(|p| {
        // The densities, then the key times themselves, every one and every other one.
        let mut sets: Vec<(f64, Vec<i64>)> = [10.0, 3.0, 1.0, 0.6, 0.5, 0.45, 0.3, 0.1]
            .iter()
            .map(|&queries_per_key| {
                let nq = (nk as f64 * queries_per_key) as usize;
                let mut s: Vec<i64> = (0..nq)
                    .map(|i| (i as i64 * span) / nq as i64 - 10 + [0, 1, -1][i % 3])
                    .collect();
                s.sort();
                (queries_per_key, s)
            })
            .collect();
        sets.push((1.0, times.clone()));
        sets.push((0.5, times.iter().copied().step_by(2).collect()));
        for (queries_per_key, s) in sets {
            let nq = s.len();
            for m in [ResampleMethod::Nearest, ResampleMethod::Slerp] {
                let mut out = vec![[0.0; 4]; nq];
                let w = Order::Wxyz;
                batch::resample(&times, &q, w, &s, &mut out, w, m).unwrap();
                for (i, &si) in s.iter().enumerate() {
                    let want = naive_resample(&times, &keys, si, m).map(|r| r.to_wxyz());
                    let ok = match want {
                        None => is_nan_row(out[i]),
                        Some(r) if m == ResampleMethod::Nearest => same_bits(out[i], r),
                        Some(r) => {
                            Quat::from_wxyz(out[i]).angle_between(Quat::from_wxyz(r)) <= 1e-14
                        }
                    };
                    assert!(ok, "{p} {m:?} {queries_per_key} query {si}: {:?}", out[i]);
                }
            }
        }
    });
}

#[test]
fn resample_duplicates_take_the_later_key() {
    let a = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.2f64);
    let b = Quat::from_axis_angle([0.0, 0.0, 1.0], 1.0);
    let c = Quat::from_axis_angle([0.0, 0.0, 1.0], 1.5);
    let times = [0i64, 10, 10, 20];
    let q = [a, b, c, c].map(|k| k.to_wxyz());
    let s = [0i64, 5, 10, 15, 20];
    let mut out = [[0.0; 4]; 5];
    let w = Order::Wxyz;
    assert_eq!(
        batch::resample(&times, &q, w, &s, &mut out, w, ResampleMethod::Slerp),
        Ok(0)
    );
    assert_eq!(out[0], a.to_wxyz());
    assert_eq!(out[2], c.to_wxyz()); // the later of the two keys at 10
    assert!(Quat::from_wxyz(out[1]).angle_between(a.slerp(b, 0.5)) < 1e-15);
    assert_eq!(out[3], c.to_wxyz());
    assert_eq!(out[4], c.to_wxyz());
    assert!(out.iter().flatten().all(|x| x.is_finite()));
}

#[test]
fn resample_shortest_path_per_interval() {
    let a = Quat::from_axis_angle([1.0, 0.0, 0.0], 0.1f64);
    let b = -Quat::from_axis_angle([1.0, 0.0, 0.0], 0.3);
    let q = [a.to_xyzw(), b.to_xyzw()];
    let mut out = [[0.0; 4]; 1];
    for m in [ResampleMethod::Slerp, ResampleMethod::Nlerp] {
        batch::resample(&[0, 100], &q, Order::Xyzw, &[50], &mut out, Order::Xyzw, m).unwrap();
        let r = Quat::from_xyzw(out[0]);
        assert!(r.angle_between(Quat::from_axis_angle([1.0, 0.0, 0.0], 0.2)) < 1e-15);
        assert!(r.dot(a) > 0.0);
    }
}

#[test]
fn resample_errors_write_nothing() {
    let q = [[1.0f32, 0.0, 0.0, 0.0]; 4];
    let mut out = [[7.0f32; 4]; 3];
    let w = Order::Wxyz;
    let m = ResampleMethod::Slerp;
    let e = batch::resample(&[0, 1, 3, 2], &q, w, &[0, 1, 2], &mut out, w, m).unwrap_err();
    assert_eq!(
        e,
        BatchError::Unsorted {
            argument: "times",
            index: 3
        }
    );
    assert!(e.to_string().contains("`times` is not sorted: element 3"));
    let e = batch::resample(&[0, 1, 2, 3], &q, w, &[0, 2, 1], &mut out, w, m).unwrap_err();
    assert_eq!(
        e,
        BatchError::Unsorted {
            argument: "new_times",
            index: 2
        }
    );
    let e = batch::resample(&[0, 1, 2], &q, w, &[0, 1, 2], &mut out, w, m).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch { argument: "q", .. }
    ));
    let e = batch::resample(&[0, 1, 2, 3], &q, w, &[0, 1], &mut out, w, m).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch {
            argument: "out",
            ..
        }
    ));
    assert_eq!(out, [[7.0; 4]; 3]);
    // Extreme times: differences are exact, no overflow.
    let mut one = [[0.0f32; 4]; 1];
    let q2 = [[1.0f32, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]];
    batch::resample(&[i64::MIN, i64::MAX], &q2, w, &[0], &mut one, w, m).unwrap();
    let r = Quat::from_wxyz(one[0]);
    assert!((r.w - r.x).abs() < 1e-6 && r.w > 0.7);
}
