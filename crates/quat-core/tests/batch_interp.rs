//! Batch slerp, resample, unflip and validity against the scalar API and a 192-bit reference, on
//! every SIMD path this CPU supports, in f32 and f64, both quaternion orders.

mod common;

use common::*;
use quat_core::batch::{self, BatchError, Order, ResampleMethod, UnflipState};
use quat_core::ortho::is_rotation;
use quat_core::{Quat, Real};

fn row<T: Real>(q: Quat<T>, o: Order) -> [T; 4] {
    o.store(q)
}

fn same_bits<T: Real>(a: [T; 4], b: [T; 4]) -> bool {
    a.iter()
        .zip(&b)
        .all(|(x, y)| x.to_f64().to_bits() == y.to_f64().to_bits() || (x.is_nan() && y.is_nan()))
}

fn is_nan_row<T: Real>(r: [T; 4]) -> bool {
    r.iter().all(|x| x.is_nan())
}

// ---------------------------------------------------------------------------------------------
// Slerp bands against the reference slerp of tests/common.

/// Slerp bands: (name, pairs, t, reference).
type Band<T> = (String, Vec<(Quat<T>, Quat<T>, T)>, Vec<HQ>);

fn slerp_bands<T: Real>() -> Vec<Band<T>> {
    let mut rng = Rng::new(31);
    let spans = SLERP_SPANS;
    // The last band extrapolates: `t` in [-1, 2], so its groups take the kernel's general
    // sine (the others, with `t` in [0, 1], the short-range one).
    let extrapolated = ("t -1..2, theta 1e-4..2", 1e-4, 2.0);
    let ts = |i: usize, wide: bool, rng: &mut Rng| match i % 5 {
        0 => 0.0,
        1 => 0.5,
        2 => 1.0,
        _ if wide => 3.0 * rng.uniform() - 1.0,
        _ => rng.uniform(),
    };
    let mut out = vec![];
    for (name, lo, hi) in spans.into_iter().chain([extrapolated]) {
        let wide = name == extrapolated.0;
        let rows: Vec<_> = (0..250)
            .map(|i| {
                let a = rng.uniform_quat();
                let d = {
                    let ang = rng.log_uniform(lo, hi);
                    rng.quat_with_angle(ang)
                };
                let b = hmul(&hq(Quat::from_wxyz(a)), &hq(Quat::from_wxyz(d)));
                let b: Quat<T> =
                    quat_t([b[0].to_f64(), b[1].to_f64(), b[2].to_f64(), b[3].to_f64()]);
                let b = if rng.sign() < 0.0 { -b } else { b };
                (quat_t(a), b, T::from_f64(ts(i, wide, &mut rng)))
            })
            .collect();
        out.push((name.to_string(), rows));
    }
    let rows: Vec<_> = (0..120)
        .map(|i| {
            let a: Quat<T> = quat_t(rng.uniform_quat());
            (
                a,
                if rng.sign() < 0.0 { -a } else { a },
                T::from_f64(ts(i, false, &mut rng)),
            )
        })
        .collect();
    out.push(("b = +-a".to_string(), rows));
    out.into_iter()
        .map(|(name, rows)| {
            let refs = rows
                .iter()
                .map(|(a, b, t)| hslerp(&hq(*a), &hq(*b), t.to_f64()))
                .collect();
            (name, rows, refs)
        })
        .collect()
}

fn slerp_accuracy<T: Real>() {
    let ty = type_name::<T>();
    let bands = slerp_bands::<T>();
    on_paths(|p| {
        for (ao, bo, oo) in [
            (Order::Wxyz, Order::Wxyz, Order::Wxyz),
            (Order::Xyzw, Order::Xyzw, Order::Xyzw),
            (Order::Wxyz, Order::Xyzw, Order::Xyzw),
            (Order::Xyzw, Order::Wxyz, Order::Wxyz),
        ] {
            for (band, rows, refs) in &bands {
                let a: Vec<_> = rows.iter().map(|r| row(r.0, ao)).collect();
                let b: Vec<_> = rows.iter().map(|r| row(r.1, bo)).collect();
                let t: Vec<_> = rows.iter().map(|r| r.2).collect();
                let mut out = vec![[T::ZERO; 4]; rows.len()];
                batch::slerp(&a, ao, &b, bo, &t, &mut out, oo).unwrap();
                let got: Vec<Quat<T>> = out.iter().map(|r| oo.load(r)).collect();
                let mut exact = true;
                for ((g, (qa, qb, tt)), _) in got.iter().zip(rows).zip(refs) {
                    let flipped = if qa.dot(*qb) < T::ZERO { -*qb } else { *qb };
                    if *tt == T::ZERO {
                        exact &= same_bits(g.to_wxyz(), qa.to_wxyz());
                    }
                    if *tt == T::ONE {
                        exact &= *g == flipped;
                    }
                }
                assert!(exact, "slerp {p} {band} {ty}: not exact at t = 0 or 1");
                let bound = if band == "theta 2..pi" { 2.5 } else { 2.0 };
                let tag = format!("batch slerp [{p}]");
                check_band(
                    &tag,
                    band,
                    ty,
                    got.iter().zip(refs).map(|(g, r)| rot_err(*g, r)),
                    bound,
                );
                check_band(
                    &format!("{tag} |norm - 1| beyond the inputs'"),
                    band,
                    ty,
                    got.iter()
                        .zip(rows)
                        .map(|(g, (qa, qb, _))| norm_err_beyond(*g, &[*qa, *qb])),
                    2.0,
                );
                // One t for all rows: the same as a constant t slice, bit for bit.
                let tc = vec![T::from_f64(0.3); rows.len()];
                let mut o1 = vec![[T::ZERO; 4]; rows.len()];
                let mut o2 = vec![[T::ZERO; 4]; rows.len()];
                batch::slerp(&a, ao, &b, bo, &tc, &mut o1, oo).unwrap();
                batch::slerp_scalar_t(&a, ao, &b, bo, tc[0], &mut o2, oo).unwrap();
                assert!(o1.iter().zip(&o2).all(|(x, y)| same_bits(*x, *y)));
            }
        }
    });
}

typed_tests!(slerp_accuracy_f32, slerp_accuracy_f64 => slerp_accuracy);

/// Lengths with lane remainders, NaN / zero / infinite rows and huge `t` in the middle of a group:
/// only those rows are NaN (or extrapolated as the scalar does), the rest as the scalar.
fn slerp_edges<T: Real>() {
    let mut rng = Rng::new(32);
    on_paths(|p| {
        for o in ORDERS {
            for n in LENGTHS {
                let qa: Vec<Quat<T>> = (0..n).map(|_| quat_t(rng.uniform_quat())).collect();
                let qb: Vec<Quat<T>> = (0..n).map(|_| quat_t(rng.uniform_quat())).collect();
                let mut t: Vec<T> = (0..n).map(|_| T::from_f64(rng.range(-0.5, 1.5))).collect();
                let mut a: Vec<_> = qa.iter().map(|q| row(*q, o)).collect();
                let b: Vec<_> = qb.iter().map(|q| row(*q, o)).collect();
                let mut bad = vec![false; n];
                if n >= 8 {
                    a[3] = [T::NAN, T::ONE, T::ZERO, T::ZERO];
                    bad[3] = true;
                }
                if n >= 1000 {
                    a[500] = [T::ZERO; 4];
                    a[501][2] = T::INFINITY;
                    t[502] = T::NAN;
                    t[503] = T::from_f64(1e7); // beyond the trig range: the scalar path
                    t[504] = T::from_f64(-40.0);
                    bad[500] = true;
                    bad[501] = true;
                    bad[502] = true;
                }
                let mut out = vec![[T::ZERO; 4]; n];
                batch::slerp(&a, o, &b, o, &t, &mut out, o).unwrap();
                for i in 0..n {
                    let want = o.load(&a[i]).slerp(o.load(&b[i]), t[i]);
                    let got = o.load(&out[i]);
                    if bad[i] {
                        assert!(is_nan_row(out[i]), "{p} n={n} row {i}: {got:?}");
                        continue;
                    }
                    let d = got.angle_between(want) / T::EPSILON;
                    let lim = 4.0 * (1.0 + t[i].abs().to_f64());
                    assert!(
                        d.to_f64() <= lim,
                        "{p} n={n} row {i}: {got:?} vs {want:?} ({d:?} eps)"
                    );
                }
            }
        }
    });
}

typed_tests!(slerp_edges_f32, slerp_edges_f64 => slerp_edges);

#[test]
fn slerp_length_mismatch() {
    let a = [[1.0f64, 0.0, 0.0, 0.0]; 3];
    let t = [0.5; 3];
    let mut out = [[7.0; 4]; 3];
    let w = Order::Wxyz;
    let e = batch::slerp(&a, w, &a[..2], w, &t, &mut out, w).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch { argument: "b", .. }
    ));
    let e = batch::slerp(&a, w, &a, w, &t[..1], &mut out, w).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch { argument: "t", .. }
    ));
    let e = batch::slerp(&a, w, &a, w, &t, &mut out[..2], w).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch {
            argument: "out",
            ..
        }
    ));
    let e = batch::slerp_scalar_t(&a, w, &a[..1], w, 0.5, &mut out, w).unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch { argument: "b", .. }
    ));
    assert_eq!(out, [[7.0; 4]; 3]);
}

// ---------------------------------------------------------------------------------------------
// Resample.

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

// ---------------------------------------------------------------------------------------------
// Unflip.

/// The definition, serially: flip when the dot with the last reference output is negative.
fn naive_unflip<T: Real>(q: &[[T; 4]], last: &mut Option<[T; 4]>) -> (Vec<[T; 4]>, usize) {
    let mut flips = 0;
    let out = q
        .iter()
        .map(|r| {
            let usable = r.iter().all(|x| x.is_finite()) && r.iter().any(|&x| x != T::ZERO);
            if !usable {
                return *r;
            }
            let mut o = *r;
            if let Some(p) = last {
                let d = p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3];
                if d < T::ZERO {
                    o = r.map(|x| -x);
                    flips += 1;
                }
            }
            *last = Some(o);
            o
        })
        .collect();
    (out, flips)
}

fn unflip_chunks<T: Real>() {
    let mut rng = Rng::new(34);
    on_paths(|p| {
        for o in ORDERS {
            for n in LENGTHS.into_iter().chain([5000]) {
                let mut cur: Quat<T> = quat_t(rng.uniform_quat());
                let mut q: Vec<[T; 4]> = (0..n)
                    .map(|i| {
                        // Mostly small steps, sometimes near 90 degrees apart (dot near 0).
                        let step = if i % 97 == 5 { 3.1 } else { 0.1 };
                        cur = (quat_t::<T>({
                            let ang = rng.range(0.0, step);
                            rng.quat_with_angle(ang)
                        }) * cur)
                            .normalize();
                        row(if rng.sign() < 0.0 { -cur } else { cur }, o)
                    })
                    .collect();
                if n >= 8 {
                    q[4] = [T::NAN; 4];
                }
                if n >= 1000 {
                    q[300] = [T::ZERO; 4];
                    q[301][1] = T::INFINITY;
                    q[302] = [T::ONE, T::ZERO, T::ZERO, T::ZERO];
                    q[303] = [T::ZERO, T::ONE, T::ZERO, T::ZERO]; // dot 0 with the previous
                }
                let (want, want_flips) = naive_unflip(&q, &mut None);
                let mut whole = vec![[T::ZERO; 4]; n];
                let mut st = UnflipState::new();
                let flips = batch::unflip(&q, o, &mut whole, &mut st).unwrap();
                assert_eq!(flips, want_flips, "{p} n={n}");
                assert!(
                    whole.iter().zip(&want).all(|(a, b)| same_bits(*a, *b)),
                    "{p} n={n}"
                );
                for chunk in [1usize, 3, 7, 8, 13, 1000] {
                    let mut out = vec![[T::ZERO; 4]; n];
                    let mut st = UnflipState::new();
                    let mut total = 0;
                    for (qc, oc) in q.chunks(chunk).zip(out.chunks_mut(chunk)) {
                        total += batch::unflip(qc, o, oc, &mut st).unwrap();
                    }
                    assert_eq!(total, flips, "{p} n={n} chunk={chunk}");
                    assert!(
                        out.iter().zip(&whole).all(|(a, b)| same_bits(*a, *b)),
                        "{p} n={n} chunk={chunk}"
                    );
                }
            }
        }
    });
}

typed_tests!(unflip_chunked_equals_whole_f32, unflip_chunked_equals_whole_f64 => unflip_chunks);

#[test]
fn unflip_state_and_errors() {
    let q = [[0.0f64, 0.0, 0.0, -1.0]]; // xyzw: w = -1
    let mut out = [[0.0; 4]; 1];
    let mut st = UnflipState {
        last: Some(Quat::identity()),
    };
    assert_eq!(batch::unflip(&q, Order::Xyzw, &mut out, &mut st), Ok(1));
    assert_eq!(out[0], [-0.0, -0.0, -0.0, 1.0]);
    assert_eq!(st.last, Some(Quat::identity()));
    let mut nan_only = [[0.0; 4]; 1];
    let mut st2 = UnflipState::new();
    batch::unflip(&[[f64::NAN; 4]], Order::Wxyz, &mut nan_only, &mut st2).unwrap();
    assert_eq!(st2.last, None);
    let e = batch::unflip(
        &[[1.0f64, 0.0, 0.0, 0.0]; 2],
        Order::Wxyz,
        &mut out,
        &mut st,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        BatchError::LengthMismatch {
            argument: "out",
            ..
        }
    ));
}

// ---------------------------------------------------------------------------------------------
// Validity.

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
