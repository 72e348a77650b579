//! Deterministic benchmark inputs (SplitMix64), all in the layouts of the crate docs.

use crate::{M, Q, V};
use quat_core::{Quat, Real};
pub use quat_testkit::Rng;

/// An f64 quaternion rounded to a `T` row `[x, y, z, w]`.
pub fn row<T: Real>(q: Quat<f64>) -> Q<T> {
    [q.x, q.y, q.z, q.w].map(T::from_f64)
}

/// The quaternion of a row `[x, y, z, w]`, exactly, in f64.
pub fn quat64<T: Real>(r: &Q<T>) -> Quat<f64> {
    Quat::new(r[3].to_f64(), r[0].to_f64(), r[1].to_f64(), r[2].to_f64())
}

/// `n` uniform unit quaternions.
pub fn quats<T: Real>(n: usize, seed: u64) -> Vec<Q<T>> {
    let mut r = Rng::new(seed);
    (0..n).map(|_| row(r.uniform_rotation())).collect()
}

/// `n` vectors with components uniform in [-1, 1).
pub fn vecs<T: Real>(n: usize, seed: u64) -> Vec<V<T>> {
    let mut r = Rng::new(seed);
    (0..n)
        .map(|_| [0; 3].map(|_| T::from_f64(r.range(-1.0, 1.0))))
        .collect()
}

/// `n` rotation matrices (row-major) of uniform rotations, computed in f64 and rounded.
pub fn matrices<T: Real>(n: usize, seed: u64) -> Vec<M<T>> {
    let mut r = Rng::new(seed);
    (0..n)
        .map(|_| {
            let [a, b, c] = r.uniform_rotation().to_matrix();
            [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]].map(T::from_f64)
        })
        .collect()
}

/// `n` angle triples: first and last uniform in (-pi, pi), middle in (-pi/2, pi/2).
pub fn angles<T: Real>(n: usize, seed: u64) -> Vec<V<T>> {
    let mut r = Rng::new(seed);
    let (pi, h) = (std::f64::consts::PI, std::f64::consts::FRAC_PI_2);
    (0..n)
        .map(|_| [r.range(-pi, pi), r.range(-h, h), r.range(-pi, pi)].map(T::from_f64))
        .collect()
}

/// `n` rotation vectors of uniform rotations (angles in [0, pi]).
pub fn rotvecs<T: Real>(n: usize, seed: u64) -> Vec<V<T>> {
    let mut r = Rng::new(seed);
    (0..n)
        .map(|_| r.uniform_rotation().to_rotvec().map(T::from_f64))
        .collect()
}

/// `n` fractions uniform in [0, 1).
pub fn fractions<T: Real>(n: usize, seed: u64) -> Vec<T> {
    let mut r = Rng::new(seed);
    (0..n).map(|_| T::from_f64(r.uniform())).collect()
}

/// A smooth orientation log for `resample` and `unflip`: `n` rows, each a small random step
/// (about 0.05 rad) from the one before, with the sign of about half the rows flipped (as logs
/// from a sensor that does not keep the hemisphere come).
pub fn walk_quats<T: Real>(n: usize, seed: u64) -> Vec<Q<T>> {
    let mut r = Rng::new(seed);
    let mut q = r.uniform_rotation();
    (0..n)
        .map(|_| {
            q = (q * r.rotation_with_angle(0.05)).normalize();
            let s = r.sign();
            row(Quat::new(q.w * s, q.x * s, q.y * s, q.z * s))
        })
        .collect()
}

/// Keyframe times (ns) for `resample`: `n` keys about 10 ms apart with jitter, strictly
/// increasing; and `m` query times on a regular grid strictly inside the key range.
pub fn resample_times(n: usize, m: usize, seed: u64) -> (Vec<i64>, Vec<i64>) {
    let mut r = Rng::new(seed);
    let mut t = 1_700_000_000_000_000_000i64;
    let keys: Vec<i64> = (0..n)
        .map(|_| {
            t += 10_000_000 + (r.range(-2e6, 2e6) as i64);
            t
        })
        .collect();
    let (a, b) = (keys[0], keys[n - 1]);
    let step = (b - a) as f64 / (m + 1) as f64;
    let queries = (1..=m).map(|i| a + (step * i as f64) as i64).collect();
    (keys, queries)
}
