//! The batch MRP kernels against the scalar API and the high-precision reference, in f32 and f64,
//! on every SIMD path this CPU supports: accuracy per band, agreement with the scalar functions
//! over the lane remainders, the fallback rows and a NaN row, and length mismatches.

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch;
use quat_core::{Quat, Real};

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
            check_pair_mismatch::<T>(
                ("quat_to_mrp", &|q, o| batch::quat_to_mrp(q, order, o)),
                ("mrp_to_quat", &|p, o| batch::mrp_to_quat(p, o, order)),
            );
        }
    });
}

typed_tests!(mrp_f32, mrp_f64 => mrp_suite);
