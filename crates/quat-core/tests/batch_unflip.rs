//! Batch unflip against its serial definition, on every SIMD path this CPU supports, in f32 and
//! f64, both quaternion orders: any split into chunks gives the bits of one whole call, and the
//! carried state and the errors.

mod common;

use common::batch_rows::*;
use common::*;
use quat_core::batch::{self, BatchError, Order, UnflipState};
use quat_core::{Quat, Real};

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
