//! `Rigid` against nalgebra's `Isometry3` (same convention: rotate, then translate).

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quat_core::{Quat, Rigid};

fn to_na(t: Rigid<f64>) -> Isometry3<f64> {
    let q = t.rotation;
    let [x, y, z] = t.translation;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn close(a: [f64; 3], b: &[f64], tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
}

fn rigid() -> impl Strategy<Value = Rigid<f64>> {
    (
        prop::array::uniform4(-1.0f64..1.0).prop_filter("not too short", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        }),
        prop::array::uniform3(-100.0f64..100.0),
    )
        .prop_map(|(q, d)| Rigid::new(Quat::from_wxyz(q).normalize(), d))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn transform_point_and_vector(t in rigid(), p in prop::array::uniform3(-100.0f64..100.0)) {
        let na = to_na(t);
        let ours = t.transform_point(p);
        let theirs = na.transform_point(&Point3::from(p));
        prop_assert!(close(ours, theirs.coords.as_slice(), 1e-12));
        let v = t.transform_vector(p);
        let tv = na.transform_vector(&Vector3::from(p));
        prop_assert!(close(v, tv.as_slice(), 1e-12));
    }

    #[test]
    fn compose_applies_the_right_one_first(a in rigid(), b in rigid(),
                                           p in prop::array::uniform3(-10.0f64..10.0)) {
        let ab = a * b;
        let theirs = to_na(a) * to_na(b);
        prop_assert!(close(ab.translation, theirs.translation.vector.as_slice(), 1e-12));
        let q = theirs.rotation.into_inner().coords;
        let tq = Quat::new(q[3], q[0], q[1], q[2]);
        prop_assert!(ab.rotation.angle_between(tq) < 1e-15);
        prop_assert!(close(ab.transform_point(p), &a.transform_point(b.transform_point(p)), 1e-12));
        let mut c = a;
        c *= b;
        prop_assert_eq!(c, ab);
    }

    #[test]
    fn inverse_matches_nalgebra(t in rigid(), p in prop::array::uniform3(-10.0f64..10.0)) {
        let inv = t.inverse();
        let theirs = to_na(t).inverse();
        prop_assert!(close(inv.translation, theirs.translation.vector.as_slice(), 1e-12));
        prop_assert!(close(inv.transform_point(t.transform_point(p)), &p, 1e-12));
        let id = t * inv;
        prop_assert!(id.rotation.angle_between(Quat::identity()) < 1e-15);
        prop_assert!(close(id.translation, &[0.0; 3], 1e-12));
    }

    #[test]
    fn homogeneous_matches_nalgebra(t in rigid()) {
        let h = t.to_homogeneous();
        let theirs = to_na(t).to_homogeneous();
        for i in 0..4 {
            for j in 0..4 {
                // nalgebra stores column-major; (i, j) indexes row i, column j in both.
                prop_assert!((h[i][j] - theirs[(i, j)]).abs() <= 4.0 * f64::EPSILON * (1.0 + h[i][j].abs()));
            }
        }
        let back = Rigid::try_from_homogeneous(&h, 1e-12).unwrap();
        prop_assert!(back.rotation.angle_between(t.rotation) < 8.0 * f64::EPSILON);
        prop_assert_eq!(back.translation, t.translation);
    }
}

#[test]
fn identity_is_neutral() {
    let t = Rigid::new(Quat::from_axis_angle([1.0, 1.0, 0.0], 0.3), [1.0, 2.0, 3.0]);
    assert_eq!(Rigid::identity() * t, t);
    assert_eq!(t * Rigid::IDENTITY, t);
    assert_eq!(Rigid::<f32>::default(), Rigid::IDENTITY);
}
