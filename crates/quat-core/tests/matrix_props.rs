//! Property tests of the matrix conversions, the orthonormality helpers and the mean, cross-checked
//! against nalgebra 0.35 (q and -q accepted). nalgebra has no known faults on these operations
//! for valid input (its iterative `from_matrix` can hang, so the polar factor is taken from its SVD
//! instead).
// Matrix entries read best as m[i][j].
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion};
use proptest::prelude::*;
use quat_core::ortho::{
    determinant, gram_schmidt, is_rotation, nearest_rotation, orthogonality_error,
};
use quat_core::stats::mean;
use quat_core::{rotation_matrix_from_axis_angle, rotation_matrix_from_rotvec, Mat3, Quat};

fn na_quat(q: Quat<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z))
}

fn ours(q: &UnitQuaternion<f64>) -> Quat<f64> {
    Quat::new(q.w, q.i, q.j, q.k)
}

fn na_mat(m: &Mat3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    )
}

fn max_diff(a: &Mat3<f64>, b: &Matrix3<f64>) -> f64 {
    let mut d = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            d = d.max((a[i][j] - b[(i, j)]).abs());
        }
    }
    d
}

/// Unit quaternions: uniform-ish, plus angles near pi and near 0 about random axes.
fn unit_quat() -> impl Strategy<Value = Quat<f64>> {
    let general = prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("not too small", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|a| Quat::from_wxyz(a).normalize());
    let axis = prop::array::uniform3(-1.0f64..1.0)
        .prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.01);
    let near_pi = (axis.clone(), -10.0f64..-1.0)
        .prop_map(|(a, e)| Quat::from_axis_angle(a, std::f64::consts::PI - 10f64.powf(e)));
    let near_id = (axis, -10.0f64..-1.0).prop_map(|(a, e)| Quat::from_axis_angle(a, 10f64.powf(e)));
    prop_oneof![general, near_pi, near_id]
}

proptest! {
    #[test]
    fn to_matrix_matches_nalgebra(q in unit_quat()) {
        let r = na_quat(q).to_rotation_matrix();
        prop_assert!(max_diff(&q.to_matrix(), r.matrix()) < 1e-15);
    }

    #[test]
    fn to_matrix_f32_matches_nalgebra(q in unit_quat()) {
        let q32 = Quat::new(q.w as f32, q.x as f32, q.y as f32, q.z as f32);
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q32.w, q32.x, q32.y, q32.z))
            .to_rotation_matrix();
        let m = q32.to_matrix();
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((m[i][j] - r.matrix()[(i, j)]).abs() < 5e-7);
            }
        }
    }

    #[test]
    fn from_matrix_matches_nalgebra(q in unit_quat()) {
        let m = q.to_matrix();
        let na = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(na_mat(&m)));
        let p = Quat::from_matrix(&m);
        prop_assert!(p.angle_between(ours(&na)) < 1e-15);
        prop_assert!(p.angle_between(q) < 1e-15);
        prop_assert!(Quat::try_from_matrix(&m, 1e-12).is_some());
    }

    #[test]
    fn from_matrix_nearest_matches_svd_polar(
        q in unit_quat(),
        noise in prop::array::uniform9(-1.0f64..1.0),
        log_sigma in -9.0f64..-1.0,
        scale in 0.01f64..100.0,
    ) {
        let sigma = 10f64.powf(log_sigma);
        let r = q.to_matrix();
        let m: Mat3<f64> = std::array::from_fn(|i| {
            std::array::from_fn(|j| scale * (r[i][j] + sigma * noise[3 * i + j]))
        });
        let svd = na_mat(&m).svd(true, true);
        let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
        let polar = u * vt;
        prop_assume!(polar.determinant() > 0.0);
        prop_assert!(max_diff(&nearest_rotation(&m), &polar) < 2e-15);
        // The nearest rotation is the optimum: no closer to m than the polar factor is.
        let p = Quat::from_matrix_nearest(&m);
        prop_assert!(p.w >= 0.0);
        prop_assert!(p.angle_between(q) < 10.0 * sigma);
    }

    #[test]
    fn rodrigues_matches_quaternion(axis in prop::array::uniform3(-2.0f64..2.0), angle in -7.0f64..7.0) {
        prop_assume!(axis.iter().map(|x| x * x).sum::<f64>() > 1e-4);
        let m = rotation_matrix_from_axis_angle(axis, angle);
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis.into()), angle);
        prop_assert!(max_diff(&m, r.matrix()) < 2e-15);
        let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        let rv = rotation_matrix_from_rotvec(axis.map(|x| x / n * angle));
        let q = Quat::from_axis_angle(axis, angle).to_matrix();
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((m[i][j] - q[i][j]).abs() < 2e-15);
                prop_assert!((rv[i][j] - q[i][j]).abs() < 4e-15);
            }
        }
    }

    #[test]
    fn ortho_helpers_match_nalgebra(a in prop::array::uniform9(-3.0f64..3.0)) {
        let m: Mat3<f64> = std::array::from_fn(|i| std::array::from_fn(|j| a[3 * i + j]));
        let n = na_mat(&m);
        let d = n.determinant();
        prop_assert!((determinant(&m) - d).abs() < 1e-13);
        let e = (n.transpose() * n - Matrix3::identity()).norm();
        prop_assert!((orthogonality_error(&m) - e).abs() < 1e-13 * (1.0 + e));
        prop_assert!(!is_rotation(&m, 1e-9) || (d > 0.0 && e < 1e-9));
        let g = gram_schmidt(&m);
        prop_assume!(g[0][0].is_finite());
        prop_assert!(orthogonality_error(&g) < 1e-14);
        prop_assert!((determinant(&g) - 1.0).abs() < 1e-14);
        // The first column keeps its direction.
        let c0 = [m[0][0], m[1][0], m[2][0]];
        let l = c0.iter().map(|x| x * x).sum::<f64>().sqrt();
        for i in 0..3 {
            prop_assert!((g[i][0] - c0[i] / l).abs() < 1e-15);
        }
    }

    #[test]
    fn mean_matches_nalgebra_and_ignores_signs(
        qs in prop::collection::vec(unit_quat(), 3..20),
        signs in prop::collection::vec(any::<bool>(), 20),
    ) {
        // A cluster: every rotation within about 1 rad of the first, so the mean is well defined.
        let c = qs[0];
        let qs: Vec<Quat<f64>> = qs
            .iter()
            .map(|q| (c * Quat::from_rotvec(q.to_rotvec().map(|x| x * 0.3))).normalize())
            .collect();
        let m = mean(&qs, None);
        let na = ours(&UnitQuaternion::mean_of(qs.iter().map(|&q| na_quat(q))));
        // The chordal mean maximises sum (q_i . m)^2. nalgebra's `mean_of` sometimes returns an
        // eigenvector of a smaller eigenvalue: for n identical inputs (M = n u u^T, eigenvalues
        // n, 0, 0, 0) it returns a vector orthogonal to u. So ours must score at least as well,
        // and must agree with nalgebra wherever nalgebra reaches the optimum.
        let score = |p: Quat<f64>| qs.iter().map(|q| q.dot(p) * q.dot(p)).sum::<f64>();
        prop_assert!(score(m) >= score(na) - 1e-13);
        if score(na) >= score(m) - 1e-9 {
            prop_assert!(m.angle_between(na) < 1e-9, "{:?} vs nalgebra {:?}", m, na);
        }
        let flipped: Vec<Quat<f64>> = qs
            .iter()
            .zip(&signs)
            .map(|(&q, &s)| if s { -q } else { q })
            .collect();
        prop_assert_eq!(mean(&flipped, None), m);
        let w: Vec<f64> = (0..qs.len()).map(|i| 1.0 + i as f64).collect();
        let mw = mean(&qs, Some(&w));
        let dup: Vec<Quat<f64>> = qs
            .iter()
            .enumerate()
            .flat_map(|(i, &q)| std::iter::repeat_n(q, i + 1))
            .collect();
        prop_assert!(mw.angle_between(mean(&dup, None)) < 1e-14);
    }
}

#[test]
fn mean_of_identical_rotations_is_that_rotation() {
    let q = Quat::from_axis_angle([0.0, 0.0, 1.0], 1.3 * std::f64::consts::PI);
    let m = mean(&[q, -q, q], None);
    assert!(m.angle_between(q) < 1e-15 && m.w >= 0.0);
    // nalgebra 0.35 gets this wrong (see mean_matches_nalgebra_and_ignores_signs).
    let na = ours(&UnitQuaternion::mean_of([na_quat(q); 3]));
    assert!(na.angle_between(q) > 1.0, "{na:?}");
}

#[test]
fn mean_of_two_matches_markley_closed_form() {
    // Markley et al. 2007, eq. (19): the weighted mean of two rotations in closed form.
    let q1 = Quat::from_axis_angle([1.0, 2.0, 3.0], 0.7f64);
    let q2 = Quat::from_axis_angle([-1.0, 0.5, 2.0], 1.9f64);
    let (w1, w2) = (0.3, 0.7);
    let d = q1.dot(q2);
    let z = ((w1 - w2) * (w1 - w2) + 4.0 * w1 * w2 * d * d).sqrt();
    let a = (w1 * (w1 - w2 + z) / (z * (w1 + w2 + z))).sqrt();
    let b = d.signum() * (w2 * (w2 - w1 + z) / (z * (w1 + w2 + z))).sqrt();
    let expected = q1.scale(a) + q2.scale(b);
    let got = mean(&[q1, q2], Some(&[w1, w2]));
    assert!(
        got.angle_between(expected) < 1e-14,
        "{got:?} vs {expected:?}"
    );
}

#[test]
fn non_unit_quaternion_gives_scaled_matrix() {
    let q = Quat::from_axis_angle([0.3, -1.0, 0.2], 2.5f64);
    let (m, m3) = (q.to_matrix(), q.scale(3.0).to_matrix());
    for i in 0..3 {
        for j in 0..3 {
            assert!((m3[i][j] - 9.0 * m[i][j]).abs() < 1e-14);
        }
    }
    assert!(Quat::from_matrix_nearest(&m3).angle_between(q) < 1e-15);
}

#[test]
fn exact_half_turns() {
    for (m, q) in [
        (
            [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
            Quat::new(0.0, 1.0, 0.0, 0.0),
        ),
        (
            [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            Quat::new(0.0, 0.0, 1.0, 0.0),
        ),
        (
            [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
            Quat::new(0.0, 0.0, 0.0, 1.0),
        ),
    ] {
        assert_eq!(Quat::from_matrix(&m), q);
        assert!(Quat::from_matrix_nearest(&m).angle_between(q) < 1e-16);
        assert_eq!(q.to_matrix(), m);
    }
}
