//! Alignment against nalgebra's SVD-based Kabsch/Umeyama, and recovery of random se3, sim3 and yaw
//! transforms from noise-free and noisy paired points.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use quat_core::align::{align, Model, Similarity};
use quat_core::{vec3, Quat};

/// Umeyama (1991) by nalgebra's SVD: `H = sum y x^T` over centred points, `H = U S V^T`,
/// `R = U D V^T` with `D = diag(1, 1, det(U V^T))`, `s = trace(S D) / sum |x|^2` (or 1).
fn umeyama(
    src: &[[f64; 3]],
    dst: &[[f64; 3]],
    with_scale: bool,
) -> (Matrix3<f64>, Vector3<f64>, f64) {
    let n = src.len() as f64;
    let mx = src.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / n;
    let my = dst.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    let mut var = 0.0;
    for (p, q) in src.iter().zip(dst) {
        let x = Vector3::from(*p) - mx;
        let y = Vector3::from(*q) - my;
        h += y * x.transpose();
        var += x.norm_squared();
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut d = Matrix3::identity();
    if (u * v_t).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = u * d * v_t;
    let s = if with_scale {
        (Matrix3::from_diagonal(&svd.singular_values) * d).trace() / var
    } else {
        1.0
    };
    (r, my - s * r * mx, s)
}

fn quat() -> impl Strategy<Value = Quat<f64>> {
    prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("not too short", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|q| Quat::from_wxyz(q).normalize())
}

/// 4 to 40 points in a box of side up to 100 about a centre up to 1e4 away.
fn cloud() -> impl Strategy<Value = Vec<[f64; 3]>> {
    (
        prop::array::uniform3(-1e4f64..1e4),
        1.0f64..100.0,
        4usize..40,
    )
        .prop_flat_map(|(c, side, n)| {
            prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), n).prop_map(move |v| {
                v.into_iter()
                    .map(|p| vec3::add(c, vec3::scale(p, side)))
                    .collect()
            })
        })
}

fn extent(pts: &[[f64; 3]]) -> f64 {
    let c = pts[0];
    pts.iter()
        .map(|p| vec3::norm(vec3::sub(*p, c)))
        .fold(0.0, f64::max)
}

fn apply(t: Similarity<f64>, pts: &[[f64; 3]]) -> Vec<[f64; 3]> {
    pts.iter().map(|&p| t.transform_point(p)).collect()
}

fn yaw(a: f64) -> Quat<f64> {
    Quat::new((a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn noise_free_se3_sim3_yaw_are_recovered(src in cloud(), q in quat(), a in -3.1f64..3.1,
                                              s in 0.1f64..10.0, t in prop::array::uniform3(-1e3f64..1e3)) {
        for (model, rot, scale) in [(Model::Se3, q, 1.0), (Model::Sim3, q, s), (Model::Yaw, yaw(a), 1.0)] {
            let truth = Similarity { rigid: quat_core::Rigid::new(rot, t), scale };
            let dst = apply(truth, &src);
            let fit = align(model, &src, &dst).unwrap();
            // The data's rounding relative to its extent: 1e4 offset over >= 1 extent.
            let unit = f64::EPSILON * (1.0 + 1e4 / extent(&src));
            prop_assert!(fit.rigid.rotation.angle_between(rot) < 64.0 * unit, "{model:?}");
            prop_assert!((fit.scale - scale).abs() < 64.0 * unit * scale);
            let moved = apply(fit, &src);
            for (m, d) in moved.iter().zip(&dst) {
                prop_assert!(vec3::norm(vec3::sub(*m, *d)) < 256.0 * unit * (extent(&dst) + vec3::norm(*d)));
            }
        }
    }

    #[test]
    fn noisy_se3_and_sim3_match_nalgebra(src in cloud(), q in quat(), s in 0.1f64..10.0,
                                         t in prop::array::uniform3(-1e3f64..1e3),
                                         noise in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 40),
                                         sigma in 0.0f64..0.3) {
        let truth = Similarity { rigid: quat_core::Rigid::new(q, t), scale: s };
        let size = extent(&src) * s;
        let dst: Vec<[f64; 3]> = apply(truth, &src).iter().zip(&noise)
            .map(|(p, e)| vec3::add(*p, vec3::scale(*e, sigma * size))).collect();
        for (model, with_scale) in [(Model::Se3, false), (Model::Sim3, true)] {
            let fit = align(model, &src, &dst).unwrap();
            let (r, tt, ss) = umeyama(&src, &dst, with_scale);
            let ours = fit.rigid.rotation.to_matrix();
            for i in 0..3 {
                for j in 0..3 {
                    prop_assert!((ours[i][j] - r[(i, j)]).abs() < 1e-9, "{model:?} R {ours:?} {r}");
                }
                prop_assert!((fit.rigid.translation[i] - tt[i]).abs() < 1e-9 * (1.0 + tt.norm()));
            }
            prop_assert!((fit.scale - ss).abs() < 1e-9 * ss);
            if sigma < 0.01 {
                prop_assert!(fit.rigid.rotation.angle_between(q) < 0.1);
            }
        }
    }

    #[test]
    fn noisy_yaw_is_a_minimum_and_near_the_truth(src in cloud(), a in -3.1f64..3.1,
                                                 t in prop::array::uniform3(-1e3f64..1e3),
                                                 noise in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 40),
                                                 sigma in 0.0f64..0.05) {
        let truth = Similarity { rigid: quat_core::Rigid::new(yaw(a), t), scale: 1.0 };
        let size = extent(&src);
        let dst: Vec<[f64; 3]> = apply(truth, &src).iter().zip(&noise)
            .map(|(p, e)| vec3::add(*p, vec3::scale(*e, sigma * size))).collect();
        let fit = align(Model::Yaw, &src, &dst).unwrap();
        let r = fit.rigid.rotation;
        prop_assert!(r.x == 0.0 && r.y == 0.0);
        let cost = |f: Similarity<f64>| -> f64 {
            apply(f, &src).iter().zip(&dst).map(|(m, d)| {
                let e = vec3::sub(*m, *d);
                vec3::dot(e, e)
            }).sum()
        };
        // Any other yaw, with its best translation, costs more.
        let best = cost(fit);
        let ang = 2.0 * r.z.atan2(r.w);
        for da in [-1e-3, 1e-3, -0.1, 0.1] {
            let other = yaw(ang + da);
            let mut tr = [0.0; 3];
            for (p, d) in src.iter().zip(&dst) {
                tr = vec3::add(tr, vec3::sub(*d, other.rotate(*p)));
            }
            let f = Similarity { rigid: quat_core::Rigid::new(other, vec3::scale(tr, 1.0 / src.len() as f64)), scale: 1.0 };
            prop_assert!(cost(f) >= best * (1.0 - 1e-12));
        }
        prop_assert!(r.angle_between(yaw(a)) < 0.2);
    }
}
