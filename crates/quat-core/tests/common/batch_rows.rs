//! The batch kernels' test inputs and their agreement with the scalar functions: the rotation
//! bands rounded to the type, rows that take the scalar fallback, the row-by-row comparison over
//! the lane remainders, and the length-mismatch check.
#![allow(dead_code)]

use super::*;
use quat_core::batch::{BatchError, Order, SimdPath};
use quat_core::{Quat, Real};

/// [`check_band_of`] for a band of a kernel on one path and order.
pub fn band_check<T: Real>(
    path: SimdPath,
    band: &str,
    order: Order,
) -> impl Fn(&str, Vec<f64>, f64) {
    let name = format!("{band}, {path}, {order:?}");
    move |op, errs, bound| check_band_of::<T>(op, &name, errs, bound)
}

// ---------------------------------------------------------------------------------------------
// Inputs.

/// The rotation bands rounded to `T`, random signs, plus a band with norms off by 1e-7..1e-3.
pub fn quat_bands<T: Real>(seed: u64) -> Vec<(&'static str, Vec<Quat<T>>)> {
    let mut rng = Rng::new(seed);
    let mut bands: Vec<(&'static str, Vec<Quat<T>>)> = rotation_bands(&mut rng, 200)
        .into_iter()
        .map(|(name, qs)| {
            let qs = qs
                .iter()
                .map(|&q| {
                    let q: Quat<T> = quat_t(q);
                    if rng.sign() < 0.0 {
                        -q
                    } else {
                        q
                    }
                })
                .collect();
            (name, qs)
        })
        .collect();
    let off = (0..200)
        .map(|_| {
            let k = 1.0 + rng.sign() * rng.log_uniform(1e-7, 1e-3);
            let q = rng.uniform_quat();
            quat_t([q[0] * k, q[1] * k, q[2] * k, q[3] * k])
        })
        .collect();
    bands.push(("norm off 1e-7..1e-3", off));
    bands
}

pub fn rows<T: Real>(qs: &[Quat<T>], order: Order) -> Vec<[T; 4]> {
    qs.iter().map(|&q| order.store(q)).collect()
}
/// 1000+ quaternions from every band, for the length and fallback checks.
pub fn mixed_quats<T: Real>() -> Vec<Quat<T>> {
    let mut all: Vec<Quat<T>> = quat_bands::<T>(99).into_iter().flat_map(|b| b.1).collect();
    let mut rng = Rng::new(98);
    while all.len() < 1000 {
        all.push(quat_t(rng.uniform_quat()));
    }
    // Interleave the bands so that every lane group mixes them.
    let n = all.len();
    (0..1000).map(|i| all[(i * 389) % n]).collect()
}

/// Rows that the fast paths hand to the scalar functions: `|q|^2` over- or underflows, zero,
/// infinite, and a tiny vector part beside a normal `w`.
pub fn odd_quats<T: Real>() -> Vec<Quat<T>> {
    let big = T::MAX.sqrt() * T::from_f64(4.0);
    let tiny = T::MIN_POSITIVE.sqrt() * T::from_f64(0.25);
    let q: Quat<T> = quat_t([0.5, -0.5, 0.5, 0.5]);
    vec![
        q.scale(big),
        q.scale(tiny),
        q.scale(T::MIN_POSITIVE),
        Quat::new(T::ZERO, T::ZERO, T::ZERO, T::ZERO),
        Quat::new(T::ONE, T::INFINITY, T::ZERO, T::ZERO),
        Quat::new(T::ONE, tiny, T::ZERO, tiny),
        Quat::new(-T::ONE, T::ZERO, -tiny, T::ZERO),
        Quat::new(T::ONE, T::ZERO, T::ZERO, T::ZERO),
        Quat::new(-T::ZERO, T::ZERO, T::ONE, T::ZERO),
    ]
}

pub fn nan3<T: Real>() -> [T; 3] {
    [T::ONE, T::NAN, T::ZERO]
}

// ---------------------------------------------------------------------------------------------
// Agreement with the scalar functions.

/// A batch kernel with its other arguments bound.
pub type BatchFn<'a, I, O> = &'a dyn Fn(&[I], &mut [O]) -> Result<(), BatchError>;

/// Same bits, or both NaN.
pub fn same<T: Real>(a: T, b: T) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_f64().to_bits() == b.to_f64().to_bits()
}

pub fn all_same<T: Real>(a: &[T], b: &[T]) -> bool {
    a.iter().zip(b).all(|(&x, &y)| same(x, y))
}

/// Within `tol` eps of `scale`, or both NaN.
pub fn close<T: Real>(a: &[T], b: &[T], scale: f64, tol: f64) -> bool {
    a.iter().zip(b).all(|(&x, &y)| {
        (x.is_nan() && y.is_nan())
            || (x.to_f64() - y.to_f64()).abs() <= tol * eps::<T>() * scale.max(f64::MIN_POSITIVE)
    })
}

/// For each length of `LENGTHS` (on `input[..n]`), then on `input` with the `odd` rows spread
/// through it and one NaN row in the middle of a lane group: `batch` against `scalar` row by row
/// with `agree`; the NaN row must give NaN everywhere.
pub fn check_rows<I: Copy, O: OutRow>(
    what: &str,
    (input, odd, nan_row): (&[I], &[I], I),
    batch: BatchFn<I, O>,
    scalar: &dyn Fn(&I) -> O,
    agree: &dyn Fn(&O, &O) -> bool,
) {
    let run = |inp: &[I]| {
        let mut out = vec![O::fill(); inp.len()];
        batch(inp, &mut out).unwrap();
        out
    };
    for n in LENGTHS {
        let inp = &input[..n];
        for (i, (g, r)) in run(inp).iter().zip(inp).enumerate() {
            let s = scalar(r);
            assert!(
                agree(g, &s),
                "{what}, length {n}, row {i}: {g:?} vs scalar {s:?}"
            );
        }
    }
    let mut inp = input.to_vec();
    for (k, &o) in odd.iter().enumerate() {
        inp[40 + 17 * k] = o;
    }
    for nan_at in [4usize, 13, 999] {
        let mut inp = inp.clone();
        inp[nan_at] = nan_row;
        let out = run(&inp);
        for (i, (g, r)) in out.iter().zip(&inp).enumerate() {
            let s = scalar(r);
            assert!(
                agree(g, &s),
                "{what}, NaN at {nan_at}, row {i}: {g:?} vs {s:?}"
            );
        }
        assert!(
            out[nan_at].all_nan(),
            "{what}: NaN row gave {:?}",
            out[nan_at]
        );
    }
}

/// The mixed quaternion rows and the odd ones, in `order`.
pub fn quat_rows<T: Real>(order: Order) -> (Vec<[T; 4]>, Vec<[T; 4]>) {
    (
        rows(&mixed_quats::<T>(), order),
        rows(&odd_quats::<T>(), order),
    )
}

pub fn is_all_nan<T: Real>(a: &[T]) -> bool {
    a.iter().all(|x| x.is_nan())
}

/// An output row of a kernel under test: what the output starts as, and whether it is all NaN.
pub trait OutRow: Copy + std::fmt::Debug {
    fn fill() -> Self;
    fn all_nan(&self) -> bool;
}

impl<T: Real, const N: usize> OutRow for [T; N] {
    fn fill() -> Self {
        [T::ZERO; N]
    }
    fn all_nan(&self) -> bool {
        is_all_nan(self)
    }
}

/// An axis and an angle.
impl<T: Real> OutRow for ([T; 3], T) {
    fn fill() -> Self {
        ([T::ZERO; 3], T::ZERO)
    }
    fn all_nan(&self) -> bool {
        is_all_nan(&self.0) && self.1.is_nan()
    }
}

/// A length mismatch is refused and nothing is written.
pub fn check_mismatch<O: Copy + PartialEq + std::fmt::Debug>(
    what: &str,
    fill: O,
    argument: &'static str,
    call: &dyn Fn(&mut [O]) -> Result<(), BatchError>,
) {
    for n in [0usize, 8, 10] {
        let mut out = vec![fill; n];
        let err = call(&mut out).unwrap_err();
        assert_eq!(
            err,
            BatchError::LengthMismatch {
                argument,
                expected: 9,
                found: n
            },
            "{what}"
        );
        assert!(out.iter().all(|o| *o == fill), "{what}: wrote on error");
        assert!(!err.to_string().is_empty());
    }
}

/// [`check_mismatch`] of a kernel pair, quaternions to 3-vectors (`to`) and back (`from`), on 9
/// input rows: each refuses an `out` of another length.
pub fn check_pair_mismatch<T: Real>(
    (to, to_vecs): (&str, BatchFn<[T; 4], [T; 3]>),
    (from, from_vecs): (&str, BatchFn<[T; 3], [T; 4]>),
) {
    let (nine4, nine3) = (vec![[T::ONE; 4]; 9], vec![[T::ONE; 3]; 9]);
    check_mismatch(to, [T::ZERO; 3], "out", &|o| to_vecs(&nine4, o));
    check_mismatch(from, [T::ZERO; 4], "out", &|o| from_vecs(&nine3, o));
}

/// `q` as a row in `o`.
pub fn row<T: Real>(q: Quat<T>, o: Order) -> [T; 4] {
    o.store(q)
}

/// Same bits in every component, or both NaN.
pub fn same_bits<T: Real, const N: usize>(a: [T; N], b: [T; N]) -> bool {
    all_same(&a, &b)
}

/// Every component NaN.
pub fn is_nan_row<T: Real, const N: usize>(r: [T; N]) -> bool {
    is_all_nan(&r)
}
