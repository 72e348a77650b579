//! The accuracy probe: max rotation error (rad) of quat-core's batch kernels and of each peer, in
//! the hard bands, through the very functions the benchmarks time (`quat_benches::Impls`).
//!
//! ```text
//! cargo run -p quat-benches --release --bin accuracy [-- OUT.jsonl]
//! ```
//!
//! Writes JSON lines (default `benches/accuracy.jsonl`) that `scripts/bench_results.py` reads, and
//! prints a summary. Error of a quaternion result = the angle of the relative rotation,
//! `2 atan2(|vec(g* r)|, |w(g* r)|)`, evaluated in 192-bit floats (astro-float) on the exact values
//! of the result and of a reference computed in 192-bit floats from the same rounded inputs (so the
//! same metric serves f32 and f64). Bands:
//! - `matrix_to_quat`: uniform; rotations by pi - d, d in {1e-1, 1e-3, 1e-5, 1e-7}; exactly pi
//!   about axis-aligned and diagonal axes (exact matrices). Reference: Shepperd (largest of
//!   tr, m00, m11, m22) on the exact entries, normalised.
//! - `slerp`: uniform pairs, random t; pairs pi - d apart (rotation angle) with t = 0.5; tiny
//!   separations 1e-3..1e-7 rad with t = 0.5; `slerp(q, q, t)` and `slerp(q, -q, t)`, random t
//!   (exactness: the reference is `q`). Reference: unit-normalised inputs, shortest arc by the
//!   exact dot, `(sin((1-t)w) a + sin(tw) b) / sin w`, `w = 2 atan2(|b-a|, |b+a|)`.
//! - `euler_zyx_roundtrip` / `euler_zyz_roundtrip`: `q -> angles -> q` within one library, the
//!   middle angle at +-(pi/2 - d) (ZYX) or at d and pi - d (ZYZ), d in {1e-1, 1e-3, 1e-5, 0}, first
//!   and last angles uniform. Reference: the input `q`.
//!
//! quat-core is measured on every SIMD path this CPU supports (one line per path).

use std::fmt::Write as _;
use std::io::Write as _;

use quat_benches::data::{row, Rng};
use quat_benches::hp::{hp, hrow, rot_angle_row, Hp, HQ};
use quat_benches::{Float, Named, M, Q, V};
use quat_core::batch::{force_path, SimdPath};
use quat_core::{EulerSeq, Quat};

const N: usize = 2000;

struct Out {
    lines: String,
}

impl Out {
    #[allow(clippy::too_many_arguments)]
    fn emit(&mut self, probe: &str, band: &str, ty: &str, imp: &str, path: &str, errs: &[f64]) {
        let nan = errs.iter().filter(|e| e.is_nan()).count();
        let max = errs
            .iter()
            .filter(|e| !e.is_nan())
            .fold(0.0f64, |a, &b| a.max(b));
        let _ = writeln!(
            self.lines,
            "{{\"kind\": \"accuracy\", \"probe\": \"{probe}\", \"band\": \"{band}\", \"type\": \"{ty}\", \
             \"impl\": \"{imp}\", \"path\": \"{path}\", \"n\": {}, \"max_err\": {max:e}, \"nan\": {nan}}}",
            errs.len()
        );
        println!("{probe:22} {band:14} {ty} {imp:9} {path:9} max {max:9.2e} rad  NaN {nan}");
    }
}

/// Runs `f` for ours on every supported path (named by path) and once for each peer.
fn each<F: Copy>(impls: &Named<F>, mut f: impl FnMut(&'static str, &'static str, F)) {
    for &(name, g) in impls {
        if name == "ours" {
            for p in SimdPath::ALL {
                if p.is_supported() {
                    force_path(Some(p)).unwrap();
                    f(name, p.name(), g);
                }
            }
            force_path(None).unwrap();
        } else {
            f(name, "", g);
        }
    }
}

fn errs_q<T: Float>(got: &[Q<T>], refs: &[HQ]) -> Vec<f64> {
    got.iter()
        .zip(refs)
        .map(|(g, r)| rot_angle_row(g, r))
        .collect()
}

fn normalize(q: &HQ) -> HQ {
    let n =
        (&(&(&(&q[0] * &q[0]) + &(&q[1] * &q[1])) + &(&q[2] * &q[2])) + &(&q[3] * &q[3])).sqrt();
    [&q[0] / &n, &q[1] / &n, &q[2] / &n, &q[3] / &n]
}

/// Shepperd's method on the exact entries of a row-major matrix, normalised: `[w, x, y, z]`.
fn shepperd_ref<T: Float>(m: &M<T>) -> HQ {
    let e: Vec<Hp> = m.iter().map(|x| hp(x.to_f64())).collect();
    let at = |i: usize, j: usize| &e[3 * i + j];
    let one = hp(1.0);
    let tr = &(at(0, 0) + at(1, 1)) + at(2, 2);
    let cands = [
        tr.clone(),
        at(0, 0).clone(),
        at(1, 1).clone(),
        at(2, 2).clone(),
    ];
    // The first of the largest.
    let mut k = 0;
    for (i, c) in cands.iter().enumerate().skip(1) {
        let d = c - &cands[k];
        if !d.is_neg() && !d.is_zero() {
            k = i;
        }
    }
    let (w, x, y, z);
    match k {
        0 => {
            w = &one + &tr;
            x = at(2, 1) - at(1, 2);
            y = at(0, 2) - at(2, 0);
            z = at(1, 0) - at(0, 1);
        }
        1 => {
            w = at(2, 1) - at(1, 2);
            x = &(&(&one + at(0, 0)) - at(1, 1)) - at(2, 2);
            y = at(0, 1) + at(1, 0);
            z = at(0, 2) + at(2, 0);
        }
        2 => {
            w = at(0, 2) - at(2, 0);
            x = at(0, 1) + at(1, 0);
            y = &(&(&one - at(0, 0)) + at(1, 1)) - at(2, 2);
            z = at(1, 2) + at(2, 1);
        }
        _ => {
            w = at(1, 0) - at(0, 1);
            x = at(0, 2) + at(2, 0);
            y = at(1, 2) + at(2, 1);
            z = &(&(&one - at(0, 0)) - at(1, 1)) + at(2, 2);
        }
    }
    normalize(&[w, x, y, z])
}

fn slerp_ref<T: Float>(a: &Q<T>, b: &Q<T>, t: T) -> HQ {
    let a = normalize(&hrow(a));
    let mut b = normalize(&hrow(b));
    let dot = &(&(&(&a[0] * &b[0]) + &(&a[1] * &b[1])) + &(&a[2] * &b[2])) + &(&a[3] * &b[3]);
    if dot.is_neg() {
        b = [-&b[0], -&b[1], -&b[2], -&b[3]];
    }
    let norm = |v: [Hp; 4]| {
        (&(&(&(&v[0] * &v[0]) + &(&v[1] * &v[1])) + &(&v[2] * &v[2])) + &(&v[3] * &v[3])).sqrt()
    };
    let d = norm([&b[0] - &a[0], &b[1] - &a[1], &b[2] - &a[2], &b[3] - &a[3]]);
    let s = norm([&b[0] + &a[0], &b[1] + &a[1], &b[2] + &a[2], &b[3] + &a[3]]);
    if d.is_zero() {
        return a;
    }
    let w = &hp(2.0) * &d.atan2(&s);
    let t = hp(t.to_f64());
    let sw = w.sin();
    let ka = &(&(&hp(1.0) - &t) * &w).sin() / &sw;
    let kb = &(&t * &w).sin() / &sw;
    [0, 1, 2, 3].map(|i| &(&ka * &a[i]) + &(&kb * &b[i]))
}

fn matrix_probe<T: Float>(out: &mut Out) {
    let mut rng = Rng::new(11);
    let pi = std::f64::consts::PI;
    let mut bands: Vec<(String, Vec<M<T>>)> = Vec::new();
    let to_m = |q: Quat<f64>| {
        let [a, b, c] = q.to_matrix();
        [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]].map(T::from_f64)
    };
    bands.push((
        "uniform".into(),
        (0..N).map(|_| to_m(rng.uniform_rotation())).collect(),
    ));
    for d in [1e-1, 1e-3, 1e-5, 1e-7] {
        let ms = (0..N)
            .map(|_| to_m(rng.rotation_with_angle(pi - d)))
            .collect();
        bands.push((format!("pi-{d:.0e}"), ms));
    }
    // Exactly pi: R = 2 a a^T - I, exact for these axes.
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let axes = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [r, r, 0.0],
        [r, 0.0, -r],
        [0.0, -r, r],
    ];
    let exact: Vec<M<T>> = axes
        .iter()
        .map(|a| {
            let mut m = [0.0; 9];
            for i in 0..3 {
                for j in 0..3 {
                    let p = 2.0 * a[i] * a[j];
                    // 2 r^2 = 1 + tiny: round the products to the exact 0 / 1.
                    m[3 * i + j] = p.round() - if i == j { 1.0 } else { 0.0 };
                }
            }
            m.map(T::from_f64)
        })
        .collect();
    bands.push(("pi exact, axis-aligned/diagonal".into(), exact));
    for (band, ms) in &bands {
        let refs: Vec<HQ> = ms.iter().map(shepperd_ref).collect();
        each(&T::impls().matrix_to_quat, |name, path, f| {
            let mut o = vec![[T::ZERO; 4]; ms.len()];
            f(ms, &mut o);
            out.emit(
                "matrix_to_quat",
                band,
                T::NAME,
                name,
                path,
                &errs_q(&o, &refs),
            );
        });
    }
}

fn slerp_probe<T: Float>(out: &mut Out) {
    let mut rng = Rng::new(12);
    let pi = std::f64::consts::PI;
    type Case<T> = (Q<T>, Q<T>, T);
    let mut bands: Vec<(String, Vec<Case<T>>)> = Vec::new();
    let pair = |rng: &mut Rng, angle: Option<f64>, t: Option<f64>| {
        let a = rng.uniform_rotation();
        let b = match angle {
            Some(th) => a * rng.rotation_with_angle(th),
            None => rng.uniform_rotation(),
        };
        let s = rng.sign();
        let b = Quat::new(b.w * s, b.x * s, b.y * s, b.z * s);
        let t = t.unwrap_or_else(|| rng.uniform());
        (row::<T>(a), row::<T>(b), T::from_f64(t))
    };
    bands.push((
        "uniform".into(),
        (0..N).map(|_| pair(&mut rng, None, None)).collect(),
    ));
    for d in [1e-1, 1e-3, 1e-5] {
        let cs = (0..N)
            .map(|_| pair(&mut rng, Some(pi - d), Some(0.5)))
            .collect();
        bands.push((format!("pi-{d:.0e}, t=.5"), cs));
    }
    for th in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        let cs = (0..N)
            .map(|_| pair(&mut rng, Some(th), Some(0.5)))
            .collect();
        bands.push((format!("{th:.0e}, t=.5"), cs));
    }
    for (band, sign) in [("q1 = q0", 1.0), ("q1 = -q0", -1.0)] {
        let cs = (0..N)
            .map(|_| {
                let a = row::<T>(rng.uniform_rotation());
                let b = a.map(|x| x * T::from_f64(sign));
                (a, b, T::from_f64(rng.uniform()))
            })
            .collect();
        bands.push((band.into(), cs));
    }
    for (band, cs) in &bands {
        let a: Vec<Q<T>> = cs.iter().map(|c| c.0).collect();
        let b: Vec<Q<T>> = cs.iter().map(|c| c.1).collect();
        let t: Vec<T> = cs.iter().map(|c| c.2).collect();
        let refs: Vec<HQ> = cs.iter().map(|(a, b, t)| slerp_ref(a, b, *t)).collect();
        each(&T::impls().slerp, |name, path, f| {
            let mut o = vec![[T::ZERO; 4]; a.len()];
            f(&a, &b, &t, &mut o);
            out.emit("slerp", band, T::NAME, name, path, &errs_q(&o, &refs));
        });
    }
}

fn euler_probe<T: Float>(out: &mut Out, zyz: bool) {
    let mut rng = Rng::new(if zyz { 14 } else { 13 });
    let pi = std::f64::consts::PI;
    let h = std::f64::consts::FRAC_PI_2;
    let (seq, probe) = if zyz {
        (EulerSeq::INTRINSIC_ZYZ, "euler_zyz_roundtrip")
    } else {
        (EulerSeq::INTRINSIC_ZYX, "euler_zyx_roundtrip")
    };
    let impls = T::impls();
    let (to, from) = if zyz {
        (impls.quat_to_euler_zyz, impls.euler_to_quat_zyz)
    } else {
        (impls.quat_to_euler_zyx, impls.euler_to_quat_zyx)
    };
    for d in [1e-1, 1e-3, 1e-5, 0.0] {
        let qs: Vec<Q<T>> = (0..N)
            .map(|i| {
                let b = if zyz {
                    if i % 2 == 0 {
                        d
                    } else {
                        pi - d
                    }
                } else {
                    (if i % 2 == 0 { 1.0 } else { -1.0 }) * (h - d)
                };
                let ang = [rng.range(-pi, pi), b, rng.range(-pi, pi)];
                row::<T>(Quat::from_euler(seq, ang))
            })
            .collect();
        let refs: Vec<HQ> = qs.iter().map(hrow).collect();
        let band = match (zyz, d == 0.0) {
            (true, true) => "b = 0, pi (lock)".to_string(),
            (true, false) => format!("b = {d:.0e}, pi-{d:.0e}"),
            (false, true) => "b = +-pi/2 (lock)".to_string(),
            (false, false) => format!("b = +-(pi/2-{d:.0e})"),
        };
        each(&to, |name, path, f| {
            let Some(&(_, g)) = from.iter().find(|(n, _)| *n == name) else {
                return;
            };
            let mut angles: Vec<V<T>> = vec![[T::ZERO; 3]; N];
            let mut back: Vec<Q<T>> = vec![[T::ZERO; 4]; N];
            f(&qs, &mut angles);
            g(&angles, &mut back);
            out.emit(probe, &band, T::NAME, name, path, &errs_q(&back, &refs));
        });
    }
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/accuracy.jsonl").to_string());
    let mut out = Out {
        lines: format!(
            "{{\"kind\": \"machine\", \"active_path\": \"{}\", \"cases_per_band\": {N}}}\n",
            quat_core::batch::active_path().name()
        ),
    };
    matrix_probe::<f32>(&mut out);
    matrix_probe::<f64>(&mut out);
    slerp_probe::<f32>(&mut out);
    slerp_probe::<f64>(&mut out);
    for zyz in [false, true] {
        euler_probe::<f32>(&mut out, zyz);
        euler_probe::<f64>(&mut out, zyz);
    }
    let mut f = std::fs::File::create(&path).expect("create the output file");
    f.write_all(out.lines.as_bytes())
        .expect("write the output file");
    eprintln!("wrote {path}");
}
