//! The chordal L2 mean (Markley et al. 2007). Contract (ACCURACY.md): the f32 mean is
//! within 1e-6 rad of the f64 mean of the same inputs, whatever their signs. Also measured against
//! the Hp eigenvector of the Hp sum of the exact rounded inputs.

use crate::common::*;
use quat_core::stats::mean;
use quat_core::{Quat, Real};

/// 1e-6 rad in f32 eps.
const F32_BOUND: f64 = 1e-6 / f32::EPSILON as f64;

/// The dominant unit eigenvector of `M = sum w q q^T / sum w` (each q normalised), in Hp, by
/// repeated squaring of M: after 40 squarings the other eigenvalues weigh `(l2/l1)^(2^40)`.
fn h_mean<T: Real>(qs: &[Quat<T>], ws: Option<&[f64]>) -> HQ {
    let mut m: Vec<Vec<Hp>> = (0..4).map(|_| (0..4).map(|_| hp(0.0)).collect()).collect();
    let mut total = hp(0.0);
    for (k, q) in qs.iter().enumerate() {
        let h = hq(*q);
        let n2 = &hnorm(&h) * &hnorm(&h);
        let w = hp(ws.map_or(1.0, |w| w[k]));
        let f = &w / &n2;
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] = &m[i][j] + &(&f * &(&h[i] * &h[j]));
            }
        }
        total = &total + &w;
    }
    for _ in 0..40 {
        let mut s: Vec<Vec<Hp>> = (0..4).map(|_| (0..4).map(|_| hp(0.0)).collect()).collect();
        let mut tr = hp(0.0);
        for i in 0..4 {
            for j in 0..4 {
                for (k, mk) in m.iter().enumerate() {
                    s[i][j] = &s[i][j] + &(&m[i][k] * &mk[j]);
                }
            }
            tr = &tr + &s[i][i];
        }
        m = s
            .into_iter()
            .map(|row| row.into_iter().map(|v| &v / &tr).collect())
            .collect();
    }
    let k = (0..4).fold(0, |k, i| {
        if m[i][i].to_f64() > m[k][k].to_f64() {
            i
        } else {
            k
        }
    });
    let col: HQ = std::array::from_fn(|i| m[i][k].clone());
    let n = hnorm(&col);
    std::array::from_fn(|i| &col[i] / &n)
}

/// A standard normal deviate (Box-Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = 1.0 - rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.uniform()).cos()
}

/// 100 rotations scattered about a random centre by rotation vectors of spread `sigma` (or
/// uniform when `sigma` is infinite), with random signs, rounded to f32.
fn cluster(rng: &mut Rng, sigma: f64) -> Vec<Quat<f32>> {
    let c: Quat<f64> = quat_t(rng.uniform_quat());
    (0..100)
        .map(|_| {
            let q: Quat<f64> = if sigma.is_finite() {
                let r = [
                    sigma * normal(rng),
                    sigma * normal(rng),
                    sigma * normal(rng),
                ];
                c * Quat::from_rotvec(r)
            } else {
                quat_t(rng.uniform_quat())
            };
            let q = q.scale(rng.sign());
            Quat::new(q.w as f32, q.x as f32, q.y as f32, q.z as f32)
        })
        .collect()
}

#[test]
fn mean_f32_vs_f64_and_hp() {
    let mut rng = Rng::new(31);
    for (band, sigma) in [
        ("spread 0.01 rad", 0.01),
        ("spread 0.1 rad", 0.1),
        ("spread 0.5 rad", 0.5),
        ("spread 1 rad", 1.0),
        ("uniform", f64::INFINITY),
    ] {
        let (mut vs64, mut hp32, mut hp64) = (vec![], vec![], vec![]);
        for trial in 0..40 {
            let qs = cluster(&mut rng, sigma);
            let q64: Vec<Quat<f64>> = qs
                .iter()
                .map(|q| Quat::new(q.w as f64, q.x as f64, q.y as f64, q.z as f64))
                .collect();
            let wf: Vec<f64> = (0..qs.len()).map(|_| rng.range(0.1, 1.0)).collect();
            let weights = (trial % 2 == 1).then_some(wf);
            let w32: Option<Vec<f32>> = weights
                .as_ref()
                .map(|w| w.iter().map(|&x| x as f32).collect());
            // The Hp reference uses the f32-rounded weights, the exact inputs of both calls.
            let w64: Option<Vec<f64>> = w32.as_ref().map(|w| w.iter().map(|&x| x as f64).collect());
            let m32 = mean(&qs, w32.as_deref());
            let m64 = mean(&q64, w64.as_deref());
            let reference = h_mean(&qs, w64.as_deref());
            vs64.push(rot_angle(m32, &hq(m64)) / eps::<f32>());
            hp32.push(rot_err(m32, &reference));
            hp64.push(rot_err(m64, &reference));
        }
        check_band("mean f32 vs f64 (1e-6 rad)", band, "f32", vs64, F32_BOUND);
        check_band("mean vs Hp (1e-6 rad)", band, "f32", hp32, F32_BOUND);
        // Not a contract bound: our own guard. The eigenvector moves by about eps / (l1 - l2), so
        // a tight cluster (gap near 1) stays within a few eps while 100 uniform rotations (gap of
        // a few percent) reach tens of eps.
        let bound = if sigma.is_finite() { 10.0 } else { 100.0 };
        check_band("mean vs Hp", band, "f64", hp64, bound);
    }
}
