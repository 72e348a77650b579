//! Bad input for interpolation, MRP, spherical angles, the rotation arc and `Rigid`: documented
//! NaN or None, never a panic, and finite results where the documentation promises them.

use quat_core::{Quat, Rigid};

fn bad_quats() -> Vec<Quat<f64>> {
    let (n, i) = (f64::NAN, f64::INFINITY);
    vec![
        Quat::new(n, 0.0, 0.0, 0.0),
        Quat::new(1.0, n, 0.0, 0.0),
        Quat::new(i, 0.0, 0.0, 0.0),
        Quat::new(0.0, 0.0, -i, 0.0),
        Quat::new(0.0, 0.0, 0.0, 0.0),
        Quat::new(-0.0, 0.0, -0.0, 0.0),
    ]
}

fn all_nan(q: Quat<f64>) -> bool {
    q.w.is_nan() && q.x.is_nan() && q.y.is_nan() && q.z.is_nan()
}

#[test]
fn interpolators_give_nan_for_bad_quaternions() {
    let q = Quat::from_axis_angle([0.0, 1.0, 0.0], 0.4);
    for b in bad_quats() {
        for t in [0.0, 0.3, 1.0] {
            assert!(all_nan(q.slerp(b, t)), "slerp {b:?}");
            assert!(all_nan(b.slerp(q, t)), "slerp {b:?}");
            assert!(all_nan(q.slerp_long(b, t)), "slerp_long {b:?}");
            assert!(all_nan(b.squad(q, q, q, t)), "squad {b:?}");
        }
        assert!(all_nan(Quat::squad_control(q, b, q)));
        assert!(all_nan(Quat::squad_control(b, q, q)));
        assert!(all_nan(Quat::squad_control(q, q, b)));
        if b.w.is_nan() || b.x.is_nan() {
            assert!(q.nlerp(b, 0.5).is_nan());
        }
    }
    assert!(all_nan(q.nlerp(Quat::new(0.0, 0.0, 0.0, 0.0), 1.0)));
    assert!(q.slerp(q, f64::NAN).is_nan());
    assert!(q.slerp(q.conjugate(), f64::INFINITY).is_nan());
}

#[test]
fn opposite_quaternions_stay_finite() {
    for q in [
        Quat::from_axis_angle([1.0, 2.0, 3.0], 0.7f64),
        Quat::identity(),
        Quat::new(0.0, 0.0, 0.0, 1.0),
    ] {
        for t in [0.0, 0.25, 0.5, 0.75, 1.0, 1.5] {
            assert_eq!(q.slerp(-q, t), q);
            assert_eq!(q.slerp(q, t), q);
            let r = q.slerp_long(-q, t);
            assert!(
                r.is_finite() && (r.norm() - 1.0).abs() < 1e-15,
                "{q:?} {t} {r:?}"
            );
            assert!(q.nlerp(-q, t).is_finite());
        }
        // Half way round the long arc is perpendicular to q in 4D: 180 degrees from it.
        assert!(q.slerp_long(-q, 0.5).dot(q).abs() < 1e-15);
        assert_eq!(q.slerp_long(-q, 1.0), -q);
    }
    let q = Quat::from_axis_angle([0.0, 0.0, 1.0], 1.0f32);
    let r = q.slerp_long(-q, 0.5);
    assert!(r.is_finite() && (r.norm() - 1.0).abs() < 1e-6);
}

#[test]
fn mrp_bad_input() {
    for b in bad_quats() {
        assert!(b.to_mrp().iter().all(|x| x.is_nan()), "{b:?}");
        assert!(b.to_mrp_shadow().iter().all(|x| x.is_nan()));
    }
    // The identity has no finite shadow set.
    assert!(Quat::<f64>::identity()
        .to_mrp_shadow()
        .iter()
        .all(|x| x.is_nan()));
    assert!(Quat::from_mrp([f64::NAN, 0.0, 0.0]).is_nan());
    assert!(Quat::from_mrp([f64::INFINITY, 0.0, 0.0]).is_nan());
    // Huge but finite p: its square overflows, the result does not.
    for p in [[1e30f32, 0.0, 0.0], [3e38, -3e38, 1.0]] {
        let q = Quat::from_mrp(p);
        assert!(q.is_finite() && (q.norm() - 1.0).abs() < 1e-6, "{q:?}");
        assert!(q.w < -0.99);
    }
    let q = Quat::from_mrp([1e200f64, 0.0, 0.0]);
    assert_eq!((q.w, q.x), (-1.0, 2e-200));
}

#[test]
fn spherical_bad_input() {
    for b in bad_quats() {
        let (a, z, e) = b.to_spherical();
        assert!(a.is_nan() && z.is_nan() && e.is_nan(), "{b:?}");
    }
    assert_eq!(
        Quat::new(1.0, -0.0, 0.0, -0.0).to_spherical(),
        (0.0, 0.0, 0.0)
    );
    // atan2(-0, -1) = -pi: folded onto pi.
    let (_, az, _) = Quat::new(0.5, -0.5, -0.0, 0.0).to_spherical();
    assert_eq!(az, core::f64::consts::PI);
    assert!(Quat::from_spherical(f64::NAN, 0.0, 0.0).is_nan());
    assert!(Quat::from_spherical(1.0, f64::INFINITY, 0.0).is_nan());
}

#[test]
fn rotation_arc_bad_input() {
    let v = [1.0, 2.0, 3.0];
    for bad in [
        [0.0; 3],
        [f64::NAN, 0.0, 0.0],
        [0.0, f64::INFINITY, 0.0],
        [-0.0, 0.0, -0.0],
    ] {
        assert!(Quat::try_from_rotation_arc(bad, v).is_none());
        assert!(Quat::try_from_rotation_arc(v, bad).is_none());
        assert!(all_nan(Quat::from_rotation_arc(bad, v)));
    }
    // Tiny, huge and subnormal vectors, parallel and antiparallel ones: finite unit rotations.
    for s in [1e-310, 1e-300, 1.0, 1e300, f64::MAX / 4.0] {
        for to in [[1.0, 2.0, 3.0], [-1.0, -2.0, -3.0], [3.0, -1.0, 0.0]] {
            let q = Quat::from_rotation_arc([s, 2.0 * s, 3.0 * s], to);
            assert!(
                q.is_finite() && (q.norm() - 1.0).abs() < 1e-15,
                "{s} {to:?} {q:?}"
            );
        }
    }
    assert_eq!(Quat::from_rotation_arc(v, v), Quat::identity());
    let h = Quat::from_rotation_arc([0.0, 0.0, 2.0f32], [0.0, 0.0, -1.0]);
    assert_eq!(h.w, 0.0);
    assert!((h.rotate([0.0, 0.0, 1.0])[2] + 1.0).abs() < 1e-6);
}

#[test]
fn rigid_bad_input() {
    let t = Rigid::new(Quat::new(f64::NAN, 0.0, 0.0, 0.0), [1.0, 2.0, 3.0]);
    assert!(t
        .transform_point([1.0, 0.0, 0.0])
        .iter()
        .all(|x| x.is_nan()));
    assert!(t.inverse().translation.iter().all(|x| x.is_nan()));
    let u = Rigid::new(Quat::identity(), [f64::INFINITY, 0.0, 0.0]);
    assert!(!(u * u).translation[0].is_finite());
    assert!(!u.inverse().translation[0].is_finite());
}
