//! Shared test support: a high-precision reference number (`Hp`, 192-bit binary floats from
//! astro-float), reference quaternions, the rotation error metric, deterministic input bands and
//! the accuracy report.
#![allow(dead_code)]

pub mod batch_rows;
pub mod hmat;
// quat-testkit's source, through a link, so that the published crate's tests build (Cargo.toml);
// a test that uses none of its case grid leaves that re-export unused.
#[allow(unused_imports)]
mod testkit;

use quat_core::{Quat, Real};
pub use testkit::*;

/// Machine epsilon of `T` as `f64`.
pub fn eps<T: Real>() -> f64 {
    T::EPSILON.to_f64()
}

/// The angle (radians) of the rotation between `got` and the reference, `2 atan2(|vec(g* r)|,
/// |w(g* r)|)`, computed on the exact values; independent of the sign and the norms.
pub fn rot_angle<T: Real>(got: Quat<T>, reference: &HQ) -> f64 {
    let d = hmul(&hconj(&hq(got)), reference);
    let v = (&(&(&d[1] * &d[1]) + &(&d[2] * &d[2])) + &(&d[3] * &d[3])).sqrt();
    2.0 * v.to_f64().atan2(d[0].abs().to_f64())
}

/// [`rot_angle`] in units of `T`'s epsilon.
pub fn rot_err<T: Real>(got: Quat<T>, reference: &HQ) -> f64 {
    rot_angle(got, reference) / eps::<T>()
}

/// `| |q| - 1 |` in units of `T`'s epsilon.
pub fn norm_err<T: Real>(q: Quat<T>) -> f64 {
    (&hnorm(&hq(q)) - &hp(1.0)).abs().to_f64() / eps::<T>()
}

/// The norm error of `r` beyond its rounded inputs' own, in units of `T`'s epsilon: an
/// interpolation's `|r| - 1` is to first order a convex combination of the inputs' `|q| - 1`,
/// which reach about 1 eps after rounding.
pub fn norm_err_beyond<T: Real>(r: Quat<T>, inputs: &[Quat<T>]) -> f64 {
    let own = inputs.iter().map(|q| norm_err(*q)).fold(0.0, f64::max);
    (norm_err(r) - own).max(0.0)
}

/// Absolute error of a value against the reference, in units of `T`'s epsilon.
pub fn abs_err<T: Real>(got: T, reference: &Hp) -> f64 {
    (&hp(got.to_f64()) - reference).abs().to_f64() / eps::<T>()
}

/// Relative error of a value against the reference, in units of `T`'s epsilon.
pub fn rel_err<T: Real>(got: T, reference: &Hp) -> f64 {
    if reference.is_zero() {
        return if got == T::ZERO { 0.0 } else { f64::INFINITY };
    }
    ((&hp(got.to_f64()) - reference) / reference.clone())
        .abs()
        .to_f64()
        / eps::<T>()
}

/// Rounds an f64 quaternion `[w, x, y, z]` to `T`.
pub fn quat_t<T: Real>(q: [f64; 4]) -> Quat<T> {
    Quat::new(
        T::from_f64(q[0]),
        T::from_f64(q[1]),
        T::from_f64(q[2]),
        T::from_f64(q[3]),
    )
}

/// The named angle bands of the accuracy contract (ACCURACY.md): (name, angles). Near identity: 0 and log-uniform
/// 1e-10..1e-1; near pi: pi - (1e-9..1e-1), and exactly pi; plus uniform angles.
pub fn angle_bands(rng: &mut Rng, n: usize) -> Vec<(&'static str, Vec<f64>)> {
    let pi = std::f64::consts::PI;
    let mut near_id = vec![0.0];
    near_id.extend((0..n).map(|_| rng.log_uniform(1e-10, 1e-1)));
    let near_pi: Vec<f64> = (0..n).map(|_| pi - rng.log_uniform(1e-9, 1e-1)).collect();
    let uniform: Vec<f64> = (0..n).map(|_| rng.range(0.0, pi)).collect();
    vec![
        ("uniform", uniform),
        ("near identity", near_id),
        ("near pi", near_pi),
        ("exactly pi", vec![pi; n.min(64)]),
    ]
}

/// Axis-aligned and diagonal unit axes: exact zeros in the inputs.
pub fn special_axes() -> Vec<[f64; 3]> {
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let t = 1.0 / 3f64.sqrt();
    vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0],
        [r, r, 0.0],
        [0.0, -r, r],
        [r, 0.0, r],
        [t, t, t],
        [-t, t, -t],
    ]
}

/// [`check_band`] for the float type `T`.
pub fn check_band_of<T: Real>(
    op: &str,
    band: &str,
    errors: impl IntoIterator<Item = f64>,
    bound: f64,
) {
    check_band(op, band, type_name::<T>(), errors, bound)
}

/// Records the maximum error of one operation in one band and asserts it against the bound.
/// Prints a row of the accuracy table (`--nocapture` shows it).
pub fn check_band(
    op: &str,
    band: &str,
    ty: &str,
    errors: impl IntoIterator<Item = f64>,
    bound: f64,
) {
    let mut max = 0.0f64;
    let mut count = 0usize;
    for e in errors {
        assert!(!e.is_nan(), "{op} [{band}, {ty}]: NaN error");
        max = max.max(e);
        count += 1;
    }
    // Tab-separated so that scripts/accuracy_table.py can read names that contain `|`.
    println!("ACCURACY\t{op}\t{band}\t{ty}\t{count}\t{max:.2}\t{bound}");
    assert!(
        max <= bound,
        "{op} [{band}, {ty}]: max error {max:.3} eps exceeds the bound {bound} eps"
    );
}

/// The type name for reports.
pub fn type_name<T: Real>() -> &'static str {
    if T::EPSILON.to_f64() > 1e-10 {
        "f32"
    } else {
        "f64"
    }
}

/// Quaternion arithmetic and slerp in `Hp` (the interpolation references).
pub fn hadd(a: &HQ, b: &HQ) -> HQ {
    [&a[0] + &b[0], &a[1] + &b[1], &a[2] + &b[2], &a[3] + &b[3]]
}

pub fn hsub(a: &HQ, b: &HQ) -> HQ {
    [&a[0] - &b[0], &a[1] - &b[1], &a[2] - &b[2], &a[3] - &b[3]]
}

pub fn hscale(a: &HQ, s: &Hp) -> HQ {
    [&a[0] * s, &a[1] * s, &a[2] * s, &a[3] * s]
}

pub fn hdot(a: &HQ, b: &HQ) -> Hp {
    &(&(&(&a[0] * &b[0]) + &(&a[1] * &b[1])) + &(&a[2] * &b[2])) + &(&a[3] * &b[3])
}

pub fn hunit(a: &HQ) -> HQ {
    hscale(a, &(&hp(1.0) / &hnorm(a)))
}

/// `#[test]` functions that run a generic check at f32 and at f64:
/// `typed_tests!(name_f32, name_f64 => check);`. A test that has no such pair leaves it and its
/// re-export unused.
#[allow(unused_macros)]
macro_rules! typed_tests {
    ($f32:ident, $f64:ident => $check:ident) => {
        #[test]
        fn $f32() {
            $check::<f32>();
        }

        #[test]
        fn $f64() {
            $check::<f64>();
        }
    };
}
#[allow(unused_imports)]
pub(crate) use typed_tests;

/// `axis * a` rounded to `T`: a rotation vector of angle `a` (for a unit `axis`).
pub fn scaled_t<T: Real>(axis: [f64; 3], a: f64) -> [T; 3] {
    axis.map(|x| T::from_f64(x * a))
}

/// The Hp `exp` of a rounded rotation vector.
pub fn h_from_rotvec<T: Real>(r: [T; 3]) -> (HQ, f64) {
    let hr = hv(r);
    let t = vnorm(&hr);
    let half = &t * &hp(0.5);
    let k = if t.is_zero() {
        hp(0.5)
    } else {
        &half.sin() / &t
    };
    (
        [half.cos(), &hr[0] * &k, &hr[1] * &k, &hr[2] * &k],
        t.to_f64(),
    )
}

/// `h v h*` in high precision, `v` as a pure quaternion: the rotation of `v` by `h` scaled by
/// `|h|^2`.
pub fn hsandwich<T: Real>(h: &HQ, v: [T; 3]) -> HQ {
    let hv = [
        hp(0.0),
        hp(v[0].to_f64()),
        hp(v[1].to_f64()),
        hp(v[2].to_f64()),
    ];
    hmul(&hmul(h, &hv), &hconj(h))
}

/// `|v|` of a high-precision vector.
pub fn vnorm(v: &[Hp; 3]) -> Hp {
    (&(&(&v[0] * &v[0]) + &(&v[1] * &v[1])) + &(&v[2] * &v[2])).sqrt()
}

/// Reference `Quat::from_mrp`: `((1 - |p|^2), 2 p) / (1 + |p|^2)`, in high precision.
pub fn hmrp_to_quat(p: &[Hp; 3]) -> HQ {
    let s = &(&(&p[0] * &p[0]) + &(&p[1] * &p[1])) + &(&p[2] * &p[2]);
    let k = &hp(1.0) / &(&hp(1.0) + &s);
    let two_k = &hp(2.0) * &k;
    [
        &(&hp(1.0) - &s) * &k,
        &p[0] * &two_k,
        &p[1] * &two_k,
        &p[2] * &two_k,
    ]
}

/// Reference slerp on the normalised exact inputs, shortest path.
pub fn hslerp(a: &HQ, b: &HQ, t: f64) -> HQ {
    hslerp_h(a, b, &hp(t))
}

/// [`hslerp`] with a high-precision `t`.
pub fn hslerp_h(a: &HQ, b: &HQ, t: &Hp) -> HQ {
    let a = hunit(a);
    let mut b = hunit(b);
    if hdot(&a, &b).is_neg() {
        b = hscale(&b, &hp(-1.0));
    }
    let alpha = &hp(2.0) * &hnorm(&hsub(&b, &a)).atan2(&hnorm(&hadd(&b, &a)));
    if alpha.is_zero() {
        return a;
    }
    let s = alpha.sin();
    let wa = &(&(&hp(1.0) - t) * &alpha).sin() / &s;
    let wb = &(t * &alpha).sin() / &s;
    hadd(&hscale(&a, &wa), &hscale(&b, &wb))
}

/// The slerp bands of the angle between the two rotations: (name, lowest, highest angle).
pub const SLERP_SPANS: [(&str, f64, f64); 6] = [
    ("theta 1e-9..1e-8", 1e-9, 1e-8),
    ("theta 1e-8..1e-7", 1e-8, 1e-7),
    ("theta 1e-4..1e-3", 1e-4, 1e-3),
    ("theta 1e-2..1e-1", 1e-2, 1e-1),
    ("theta 0.1..2", 0.1, 2.0),
    ("theta 2..pi", 2.0, std::f64::consts::PI),
];

/// The rotation bands of the accuracy contract (ACCURACY.md) as f64 quaternions: uniform, near identity, near pi,
/// exactly pi (random axes), axis-aligned and diagonal pi (with `w = 0` exactly and `w =
/// cos(pi/2)` rounded).
pub fn rotation_bands(rng: &mut Rng, n: usize) -> Vec<(&'static str, Vec<[f64; 4]>)> {
    let mut bands: Vec<(&'static str, Vec<[f64; 4]>)> = angle_bands(rng, n)
        .into_iter()
        .map(|(name, angles)| {
            let qs = angles.iter().map(|&a| rng.quat_with_angle(a)).collect();
            (name, qs)
        })
        .collect();
    bands[0].1 = (0..n).map(|_| rng.uniform_quat()).collect();
    let c = (std::f64::consts::PI / 2.0).cos();
    let mut axis_pi = vec![];
    for a in special_axes() {
        axis_pi.push([0.0, a[0], a[1], a[2]]);
        axis_pi.push([c, a[0], a[1], a[2]]);
    }
    bands.push(("axis-aligned pi", axis_pi));
    bands
}

/// The error of one component of a vector result against its reference, relative to the
/// reference vector's length `norm`, in units of `T`'s epsilon (0 when both are exactly zero).
pub fn rel_to_norm<T: Real>(got: T, reference: &Hp, norm: &Hp) -> f64 {
    let e = &hp(got.to_f64()) - reference;
    if norm.is_zero() {
        if e.is_zero() {
            0.0
        } else {
            f64::INFINITY
        }
    } else {
        (&e / norm).abs().to_f64() / eps::<T>()
    }
}
