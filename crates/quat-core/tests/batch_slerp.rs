//! Batch slerp against the scalar `Quat::slerp` and a 192-bit reference, on every SIMD path this
//! CPU supports, in f32 and f64, both quaternion orders: accuracy per band, the rows that take
//! the scalar fallback, and length mismatches.

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch::{self, BatchError, Order};
use quat_core::{Quat, Real};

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
