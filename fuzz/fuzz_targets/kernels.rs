//! The batch kernels on arbitrary f64 bit patterns, beside the scalar functions they vectorise:
//! no panic, NaN exactly where the scalar gives NaN, and otherwise the same numbers within a few
//! eps of their size (the batch paths meet the scalar bounds; they may round differently).

#![no_main]

use libfuzzer_sys::fuzz_target;
use quat_core::batch::{self, Order};
use quat_core::{EulerSeq, Quat};

const TOL: f64 = 16.0 * f64::EPSILON;

fn close(a: &[f64], b: &[f64], what: &str) {
    let scale = a.iter().chain(b).filter(|v| v.is_finite()).fold(1.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.is_nan(), y.is_nan(), "{what}: batch {a:?} scalar {b:?}");
        if x.is_finite() && y.is_finite() {
            assert!((x - y).abs() <= TOL * scale, "{what}: batch {a:?} scalar {b:?}");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let vals: Vec<f64> = data.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    let q: Vec<[f64; 4]> = vals.chunks_exact(4).map(|v| [v[0], v[1], v[2], v[3]]).collect();
    let n = q.len();
    // Unit rows, the kernels' domain: scaled first so that huge or tiny rows normalise too.
    let unit: Vec<[f64; 4]> = q.iter().map(|r| Quat::from_wxyz(*r).normalize().to_wxyz()).collect();

    let mut m = vec![[0.0; 9]; n];
    batch::quat_to_matrix(&unit, Order::Wxyz, &mut m).unwrap();
    for (r, b) in unit.iter().zip(&m) {
        let s = Quat::from_wxyz(*r).to_matrix();
        close(b, &s.concat(), "quat_to_matrix");
    }

    let mut r = vec![[0.0; 3]; n];
    batch::quat_to_rotvec(&unit, Order::Wxyz, &mut r).unwrap();
    for (u, b) in unit.iter().zip(&r) {
        close(b, &Quat::from_wxyz(*u).to_rotvec(), "quat_to_rotvec");
    }

    let seq = EulerSeq::INTRINSIC_ZYX;
    let mut e = vec![[0.0; 3]; n];
    batch::quat_to_euler(&unit, Order::Wxyz, seq, &mut e, None).unwrap();
    for (u, b) in unit.iter().zip(&e) {
        let (s, _) = Quat::from_wxyz(*u).to_euler(seq);
        // Angles near +-pi may come out on either side of the cut.
        let wrapped: Vec<f64> = b.iter().zip(&s).map(|(x, y)| if (x - y).abs() > 6.0 { -x } else { *x }).collect();
        close(&wrapped, &s, "quat_to_euler");
    }

    if n >= 2 {
        let (a, b) = unit.split_at(n / 2);
        let k = a.len().min(b.len());
        let mut out = vec![[0.0; 4]; k];
        batch::slerp_scalar_t(&a[..k], Order::Wxyz, &b[..k], Order::Wxyz, 0.3, &mut out, Order::Wxyz).unwrap();
        for i in 0..k {
            let s = Quat::from_wxyz(a[i]).slerp(Quat::from_wxyz(b[i]), 0.3).to_wxyz();
            close(&out[i], &s, "slerp");
        }
    }

    let mut canon = vec![[0.0; 4]; n];
    batch::canonical(&q, Order::Wxyz, &mut canon).unwrap();
    for (c, r) in canon.iter().zip(&q) {
        let s = Quat::from_wxyz(*r).canonical().to_wxyz();
        assert!(c.iter().zip(&s).all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())), "canonical is exact");
    }
});
