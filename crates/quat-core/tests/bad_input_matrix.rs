//! Bad input to the matrix conversions, the orthonormality helpers and the mean: NaN or infinite
//! entries, zero, singular, reflected, scaled and sheared matrices, empty or mismatched slices and
//! bad weights. The documented result is NaN (or `None` from the `try_*` forms); never a panic,
//! never a hang.

use proptest::prelude::*;
use quat_core::ortho::{
    determinant, gram_schmidt, is_rotation, nearest_rotation, orthogonality_error,
    try_nearest_rotation,
};
use quat_core::stats::{mean, try_mean};
use quat_core::{rotation_matrix_from_axis_angle, rotation_matrix_from_rotvec, Mat3, Quat};

fn all_nan(q: Quat<f64>) -> bool {
    q.w.is_nan() && q.x.is_nan() && q.y.is_nan() && q.z.is_nan()
}

fn all_nan_m(m: &Mat3<f64>) -> bool {
    m.iter().flatten().all(|v| v.is_nan())
}

fn rot() -> Mat3<f64> {
    Quat::from_axis_angle([1.0, -2.0, 0.5], 2.0).to_matrix()
}

#[test]
fn non_finite_entries_give_nan_everywhere() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..3 {
            for j in 0..3 {
                let mut m = rot();
                m[i][j] = bad;
                assert!(all_nan(Quat::from_matrix(&m)), "{m:?}");
                assert!(Quat::try_from_matrix(&m, 1.0).is_none());
                assert!(all_nan(Quat::from_matrix_nearest(&m)));
                assert!(Quat::try_from_matrix_nearest(&m).is_none());
                assert!(all_nan_m(&nearest_rotation(&m)));
                assert!(try_nearest_rotation(&m).is_none());
                assert!(all_nan_m(&gram_schmidt(&m)));
                assert!(!is_rotation(&m, f64::INFINITY));
                assert!(!determinant(&m).is_finite() || bad.is_nan());
                assert!(!orthogonality_error(&m).is_finite());
            }
        }
    }
}

#[test]
fn non_finite_quaternion_gives_nan_matrix() {
    let m = Quat::new(f64::NAN, 0.0, 0.0, 0.0).to_matrix();
    assert!(m[0][0].is_nan() && m[1][1].is_nan() && m[2][2].is_nan());
    let m = Quat::new(0.0, f64::INFINITY, 0.0, 0.0).to_matrix();
    assert!(m.iter().flatten().any(|v| !v.is_finite()));
}

#[test]
fn zero_and_singular_matrices() {
    let singular: [Mat3<f64>; 4] = [
        [[0.0; 3]; 3],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],
        [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [1.0, 1.0, 1.0]],
        [[1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]],
    ];
    for m in singular {
        assert_eq!(determinant(&m), 0.0);
        assert!(all_nan(Quat::from_matrix_nearest(&m)));
        assert!(Quat::try_from_matrix_nearest(&m).is_none());
        assert!(try_nearest_rotation(&m).is_none());
        assert!(Quat::try_from_matrix(&m, 1e-3).is_none());
        assert!(!is_rotation(&m, 1e-3));
        // The unchecked conversion still gives a unit quaternion (documented: input not checked).
        assert!((Quat::from_matrix(&m).norm() - 1.0).abs() < 1e-15);
    }
    // Zero and parallel columns: Gram-Schmidt has no direction to keep.
    assert!(all_nan_m(&gram_schmidt(&[[0.0; 3]; 3])));
    assert!(all_nan_m(&gram_schmidt(&[
        [1.0, 3.0, 0.0],
        [2.0, 6.0, 0.0],
        [3.0, 9.0, 1.0]
    ])));
}

#[test]
fn reflections_are_rejected() {
    let r = rot();
    let reflections: [Mat3<f64>; 4] = [
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
        [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
        [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        r.map(|row| row.map(|v| -v)),
    ];
    for m in reflections {
        assert!(determinant(&m) < 0.0);
        assert!(orthogonality_error(&m) < 1e-15); // orthogonal, yet not a rotation
        assert!(!is_rotation(&m, 1e-6));
        assert!(Quat::try_from_matrix(&m, 1e-6).is_none());
        assert!(all_nan(Quat::from_matrix_nearest(&m)));
        assert!(Quat::try_from_matrix_nearest(&m).is_none());
        assert!(all_nan_m(&nearest_rotation(&m)));
    }
}

#[test]
fn non_orthonormal_matrices() {
    let q = Quat::from_axis_angle([1.0, -2.0, 0.5], 2.0);
    let r = rot();
    let scaled = r.map(|row| row.map(|v| 2.0 * v));
    let mut sheared = r;
    sheared[0][1] += 0.3;
    for m in [scaled, sheared] {
        assert!(!is_rotation(&m, 1e-6));
        assert!(Quat::try_from_matrix(&m, 1e-6).is_none());
        assert!(Quat::try_from_matrix_nearest(&m).is_some());
    }
    assert!(Quat::from_matrix_nearest(&scaled).angle_between(q) < 1e-15);
    // Extreme scales are brought back to unit size before the solve: no overflow, no underflow.
    for s in [1e300, 1e-300, 1e-306, f64::MAX] {
        let m = r.map(|row| row.map(|v| v * s));
        let p = Quat::from_matrix_nearest(&m);
        assert!(p.angle_between(q) < 1e-6, "scale {s}: {p:?}");
    }
    let m = [
        [f32::MAX, 0.0, 0.0],
        [0.0, f32::MAX, 0.0],
        [0.0, 0.0, f32::MAX],
    ];
    assert_eq!(Quat::from_matrix_nearest(&m), Quat::identity());
}

#[test]
fn rodrigues_bad_input() {
    for axis in [[0.0; 3], [f64::NAN, 0.0, 0.0], [f64::INFINITY, 0.0, 0.0]] {
        assert!(all_nan_m(&rotation_matrix_from_axis_angle(axis, 1.0)));
    }
    for angle in [f64::NAN, f64::INFINITY] {
        assert!(rotation_matrix_from_axis_angle([1.0, 0.0, 0.0], angle)[1][1].is_nan());
    }
    assert_eq!(
        rotation_matrix_from_rotvec([0.0f64; 3]),
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    );
    for r in [[f64::NAN, 0.0, 0.0], [0.0, f64::INFINITY, 0.0]] {
        assert!(all_nan_m(&rotation_matrix_from_rotvec(r)));
    }
}

#[test]
fn mean_bad_input() {
    let q = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.5);
    assert!(try_mean::<f64>(&[], None).is_none());
    assert!(all_nan(mean::<f64>(&[], None)));
    assert!(try_mean(&[q, q], Some(&[1.0])).is_none());
    assert!(try_mean(&[q], Some(&[1.0, 2.0])).is_none());
    for w in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(try_mean(&[q], Some(&[w])).is_none(), "weight {w}");
        assert!(all_nan(mean(&[q], Some(&[w]))));
    }
    assert!(try_mean(&[q, q], Some(&[2.0, -1.0])).is_none());
    assert!(try_mean(&[q, q], Some(&[0.0, 0.0])).is_none());
    assert!(try_mean(&[q, q], Some(&[0.0, 1.0])).is_some());
    for bad in [
        Quat::new(0.0, 0.0, 0.0, 0.0),
        Quat::new(f64::NAN, 0.0, 0.0, 0.0),
        Quat::new(f64::INFINITY, 0.0, 0.0, 0.0),
    ] {
        assert!(try_mean(&[q, bad], None).is_none());
    }
    // Huge and tiny (but valid) quaternions are normalised without overflow.
    let m = mean(&[q.scale(1e300), q.scale(1e-300)], None);
    assert!(m.angle_between(q) < 1e-15);
    let m = mean(&[Quat::<f32>::new(f32::MAX, f32::MAX, 0.0, 0.0)], None);
    assert!((m.w - m.x).abs() < 1e-7 && m.y == 0.0);
}

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        Just(-1.0),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e-200),
        Just(1e200),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::NAN),
        -2.0f64..2.0,
    ]
}

proptest! {
    /// Any entries at all: a unit quaternion or all NaN, never a panic, never a hang.
    #[test]
    fn any_matrix_gives_unit_or_nan(a in prop::array::uniform9(special())) {
        let m: Mat3<f64> = std::array::from_fn(|i| std::array::from_fn(|j| a[3 * i + j]));
        for q in [Quat::from_matrix(&m), Quat::from_matrix_nearest(&m)] {
            prop_assert!(all_nan(q) || (q.norm() - 1.0).abs() < 1e-14, "{:?} -> {:?}", m, q);
        }
        let q = Quat::from_matrix_nearest(&m);
        prop_assert!(q.is_nan() || q.w >= 0.0);
        let g = gram_schmidt(&m);
        prop_assert!(all_nan_m(&g) || orthogonality_error(&g) < 1e-14);
        let _ = (is_rotation(&m, 1e-6), determinant(&m), orthogonality_error(&m));
        let m32: Mat3<f32> = m.map(|row| row.map(|v| v as f32));
        let q32 = Quat::from_matrix_nearest(&m32);
        prop_assert!(q32.is_nan() || (q32.norm() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn any_quaternions_mean_is_unit_or_nan(
        qs in prop::collection::vec(prop::array::uniform4(special()), 0..6),
        w in prop::collection::vec(special(), 0..6),
    ) {
        let qs: Vec<Quat<f64>> = qs.into_iter().map(Quat::from_wxyz).collect();
        for m in [mean(&qs, None), mean(&qs, Some(&w))] {
            prop_assert!(all_nan(m) || (m.norm() - 1.0).abs() < 1e-14);
        }
    }
}
