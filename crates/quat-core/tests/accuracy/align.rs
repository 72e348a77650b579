//! Alignment (Horn, Umeyama, yaw) on noise-free data: `dst` is the exact similarity of `src`
//! computed in Hp and rounded to `T`. The errors are in units of the data's own rounding against
//! its extent, `eps * max|coordinate| / extent` (1 for a cloud near the origin, the offset's
//! ratio for a cloud far from it: the rounding of the input that no method can undo), times the
//! conditioning `1 + l1/l2` of the source scatter (2 to 4 for a cube, about 100 for a 10:1:1 box). The sums'
//! shift and compensation keep the fit within a few of those units at any offset. The translation
//! is measured against `eps` times the largest of `|dst|`, `|t|` and `s |src|`, in the same units.

use crate::common::*;
use nalgebra::{Matrix3, Vector3};
use quat_core::align::{align, Model};
use quat_core::{Quat, Real};

/// 20 points in a box of half-sides `sides` about `centre`, rounded to `T`.
fn cloud<T: Real>(rng: &mut Rng, sides: [f64; 3], centre: [f64; 3]) -> Vec<[T; 3]> {
    (0..20)
        .map(|_| std::array::from_fn(|i| T::from_f64(centre[i] + sides[i] * rng.range(-1.0, 1.0))))
        .collect()
}

/// `1 + l1 / l2` of the centred scatter of `src` (its two largest eigenvalues): the eigenvector of
/// Horn's matrix moves by about `eps l1 / l2` per rounding of the sums.
fn conditioning<T: Real>(src: &[[T; 3]]) -> f64 {
    let n = src.len() as f64;
    let p: Vec<Vector3<f64>> = src
        .iter()
        .map(|p| Vector3::from(p.map(T::to_f64)))
        .collect();
    let m = p.iter().sum::<Vector3<f64>>() / n;
    let c: Matrix3<f64> = p.iter().map(|x| (x - m) * (x - m).transpose()).sum();
    let mut l: Vec<f64> = c.symmetric_eigenvalues().iter().copied().collect();
    l.sort_by(|a, b| b.total_cmp(a));
    1.0 + l[0] / l[1]
}

fn max_abs<T: Real>(pts: &[[T; 3]]) -> f64 {
    pts.iter()
        .flatten()
        .fold(0.0, |m, v| m.max(v.to_f64().abs()))
}

fn run<T: Real>(model: Model, name: &str) {
    let mut rng = Rng::new(77);
    for (band, sides, offset) in [
        ("cube", [1.0, 1.0, 1.0], 1.0),
        ("flat 10:10:1", [10.0, 10.0, 1.0], 10.0),
        ("elongated 10:1:1", [10.0, 1.0, 1.0], 10.0),
        ("offset 1e3 x extent", [1.0, 1.0, 1.0], 1e3),
    ] {
        let (mut rot, mut scale, mut trans) = (vec![], vec![], vec![]);
        for _ in 0..100 {
            let centre = std::array::from_fn(|_| offset * rng.range(-1.0, 1.0));
            let src = cloud::<T>(&mut rng, sides, centre);
            let q: Quat<T> = match model {
                Model::Yaw => {
                    let half = rng.range(-1.55, 1.55);
                    quat_t([half.cos(), 0.0, 0.0, half.sin()])
                }
                _ => quat_t(rng.uniform_quat()),
            };
            let s = T::from_f64(if model == Model::Sim3 {
                rng.log_uniform(0.1, 10.0)
            } else {
                1.0
            });
            let t: [T; 3] = std::array::from_fn(|_| T::from_f64(offset * rng.range(-1.0, 1.0)));
            let h = hunit(&hq(q));
            let dst: Vec<[T; 3]> = src
                .iter()
                .map(|&p| {
                    let r = hsandwich(&h, p);
                    std::array::from_fn(|i| {
                        (&(&r[i + 1] * &hp(s.to_f64())) + &hp(t[i].to_f64())).to_f64()
                    })
                    .map(T::from_f64)
                })
                .collect();
            let extent = sides.iter().fold(0.0f64, |m, v| m.max(*v));
            let scale_dst = s.to_f64() * extent;
            let unit = (max_abs(&src) / extent).max(max_abs(&dst) / scale_dst) * conditioning(&src);
            let fit = align(model, &src, &dst).unwrap();
            rot.push(rot_err(fit.rigid.rotation, &h) / unit);
            scale.push((fit.scale.to_f64() - s.to_f64()).abs() / s.to_f64() / eps::<T>() / unit);
            let te = (0..3)
                .map(|i| (fit.rigid.translation[i].to_f64() - t[i].to_f64()).abs())
                .fold(0.0, f64::max);
            // t = mean(dst) - s R mean(src) carries the rotation's error times |mean(src)|.
            let tsize = max_abs(&dst)
                .max(max_abs(&[t]))
                .max(s.to_f64() * max_abs(&src));
            trans.push(te / (eps::<T>() * tsize * unit));
        }
        check_band_of::<T>(&format!("align {name} rotation"), band, rot, 2.0);
        if model == Model::Sim3 {
            check_band_of::<T>(&format!("align {name} scale (relative)"), band, scale, 2.0);
        }
        check_band_of::<T>(
            &format!("align {name} translation (abs, per size)"),
            band,
            trans,
            16.0,
        );
    }
}

#[test]
fn align_noise_free() {
    for (model, name) in [
        (Model::Se3, "se3"),
        (Model::Sim3, "sim3"),
        (Model::Yaw, "yaw"),
    ] {
        run::<f32>(model, name);
        run::<f64>(model, name);
    }
}
