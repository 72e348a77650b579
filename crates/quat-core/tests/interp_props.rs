//! Property tests for interpolation, MRP, spherical angles and the rotation arc, cross-checked
//! against nalgebra 0.35 where it is right, and against the high-precision reference where it is
//! not (f32 slerp of tiny angles, see below).

mod common;

use common::*;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quat_core::Quat;

fn to_na(q: Quat<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z))
}
fn from_na(q: UnitQuaternion<f64>) -> Quat<f64> {
    let c = q.into_inner().coords;
    Quat::new(c[3], c[0], c[1], c[2])
}

/// A unit quaternion from four uniform numbers (rejecting short vectors keeps it well defined).
fn unit_quat() -> impl Strategy<Value = Quat<f64>> {
    prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("not too short", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|a| Quat::from_wxyz(a).normalize())
}

fn unit_vec() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0f64..1.0)
        .prop_filter("not too short", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|a| quat_core::vec3::scale(a, 1.0 / quat_core::vec3::norm(a)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// f64 slerp agrees with nalgebra wherever nalgebra's acos form is accurate: away from
    /// angles below ~1e-6 rad, where it returns `self` once the dot rounds to 1 (an error up to
    /// the angle itself).
    #[test]
    fn slerp_matches_nalgebra(a in unit_quat(), b in unit_quat(), t in 0.0f64..1.0, flip: bool) {
        prop_assume!(a.angle_between(b) > 1e-6);
        let b = if flip { -b } else { b };
        let ours = a.slerp(b, t);
        let theirs = from_na(to_na(a).slerp(&to_na(b), t));
        prop_assert!(ours.angle_between(theirs) < 1e-13, "{ours:?} vs {theirs:?}");
        prop_assert!((ours.norm() - 1.0).abs() < 5e-16);
    }

    /// nalgebra's nlerp does not flip to the shortest path: give it the flipped b.
    #[test]
    fn nlerp_matches_nalgebra(a in unit_quat(), b in unit_quat(), t in 0.0f64..1.0) {
        let ours = a.nlerp(b, t);
        let bb = if a.dot(b) < 0.0 { -b } else { b };
        let theirs = from_na(to_na(a).nlerp(&to_na(bb), t));
        prop_assert!(ours.angle_between(theirs) < 1e-14);
    }

    /// f32 slerp of tiny angles: nalgebra snaps to `self` for angles below ~5e-4 rad in f32, so
    /// the check is against the high-precision slerp of the same rounded inputs instead.
    #[test]
    fn slerp_f32_tiny_angles_vs_reference(a in unit_quat(), axis in unit_vec(),
                                          theta in 1e-9f64..1e-3, t in 0.0f64..1.0) {
        let b = a * Quat::from_axis_angle(axis, theta);
        let (a32, b32) = (quat_t::<f32>(a.to_wxyz()), quat_t::<f32>(b.to_wxyz()));
        let t32 = t as f32;
        let r = a32.slerp(b32, t32);
        // Reference: slerp of the exact f32 inputs in f64 (its 2 eps_f64 error is negligible here).
        let exact = a32.to_wxyz().map(|x| x as f64);
        let exact_b = b32.to_wxyz().map(|x| x as f64);
        let r64 = Quat::from_wxyz(exact).slerp(Quat::from_wxyz(exact_b), t32 as f64);
        prop_assert!(rot_err(r, &hq(r64)) < 2.0);
    }

    #[test]
    fn slerp_extrapolates_on_the_same_circle(a in unit_quat(), axis in unit_vec(),
                                            theta in 0.01f64..2.0, t in -1.0f64..2.0) {
        let b = a * Quat::from_axis_angle(axis, theta);
        let r = a.slerp(b, t);
        let expected = a * Quat::from_axis_angle(axis, t * theta);
        prop_assert!(r.angle_between(expected) < 1e-14);
    }

    #[test]
    fn slerp_long_goes_the_other_way(a in unit_quat(), axis in unit_vec(),
                                     theta in 0.1f64..3.0, t in 0.0f64..1.0) {
        // b = -(a r(theta)): the long arc from a turns by t (theta - 2 pi) about the axis.
        let b = -(a * Quat::from_axis_angle(axis, theta));
        let r = a.slerp_long(b, t);
        let expected = a * Quat::from_axis_angle(axis, t * (theta - 2.0 * core::f64::consts::PI));
        prop_assert!(r.angle_between(expected) < 1e-13);
        let short = a.slerp(b, t);
        prop_assert!(short.angle_between(a * Quat::from_axis_angle(axis, t * theta)) < 1e-14);
    }

    /// Squad passes through the keys and is C1 at them: the angular velocity at the end of one
    /// segment equals the one at the start of the next.
    #[test]
    fn squad_is_c1_at_keys(q0 in unit_quat(), d in prop::array::uniform3(unit_vec()),
                           steps in prop::array::uniform3(0.1f64..0.8), signs: [bool; 4]) {
        let q1 = q0 * Quat::from_axis_angle(d[0], steps[0]);
        let q2 = q1 * Quat::from_axis_angle(d[1], steps[1]);
        let q3 = q2 * Quat::from_axis_angle(d[2], steps[2]);
        let s = |q: Quat<f64>, f: bool| if f { -q } else { q };
        let (q0, q1, q2, q3) = (s(q0, signs[0]), s(q1, signs[1]), s(q2, signs[2]), s(q3, signs[3]));
        let s1 = Quat::squad_control(q0, q1, q2);
        let s2 = Quat::squad_control(q1, q2, q3);
        let c0 = Quat::squad_control(q0, q0, q1);
        prop_assert!(s1.dot(q1) > 0.0);
        prop_assert_eq!(q1.squad(q2, s1, s2, 0.0), q1);
        let end_key = q1.squad(q2, s1, s2, 1.0);
        prop_assert!(end_key == q2 || end_key == -q2);
        let h = 1e-5;
        // World-frame angular velocity w = 2 dq/dt q*, from a central difference.
        let omega = |a: Quat<f64>, b: Quat<f64>| {
            let b = if a.dot(b) < 0.0 { -b } else { b };
            let r = (b * a.conjugate()).to_rotvec();
            quat_core::vec3::scale(r, 1.0 / h)
        };
        let end = omega(q0.squad(q1, c0, s1, 1.0 - h), q1.squad(q2, s1, s2, 0.0));
        let start = omega(q1.squad(q2, s1, s2, 0.0), q1.squad(q2, s1, s2, h));
        let diff = quat_core::vec3::norm(quat_core::vec3::sub(end, start));
        prop_assert!(diff < 1e-3 * (1.0 + quat_core::vec3::norm(start)), "{end:?} vs {start:?}");
    }

    #[test]
    fn mrp_round_trip(q in unit_quat()) {
        let p = q.to_mrp();
        prop_assert!(quat_core::vec3::norm(p) <= 1.0 + 1e-15);
        prop_assert!(Quat::from_mrp(p).angle_between(q) < 1e-15);
        prop_assert!(Quat::from_mrp(q.to_mrp_shadow()).angle_between(q) < 1e-14);
        prop_assert!(q.to_mrp() == (-q).to_mrp() || q.w == 0.0);
        // MRP = axis tan(angle/4), with nalgebra's axis and angle.
        let na = to_na(q);
        if let Some(axis) = na.axis() {
            let k = (na.angle() / 4.0).tan();
            for i in 0..3 {
                prop_assert!((p[i] - axis[i] * k).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn spherical_round_trip(q in unit_quat()) {
        let (angle, az, el) = q.to_spherical();
        let pi = core::f64::consts::PI;
        prop_assert!((0.0..=pi).contains(&angle));
        prop_assert!(az > -pi && az <= pi);
        prop_assert!((-pi / 2.0..=pi / 2.0).contains(&el));
        prop_assert!(Quat::from_spherical(angle, az, el).angle_between(q) < 1e-15);
        let na = to_na(q);
        prop_assert!((angle - na.angle()).abs() < 1e-15);
    }

    /// nalgebra's rotation_between uses acos of the dot and returns None when antiparallel; it is
    /// accurate away from 180 degrees.
    #[test]
    fn rotation_arc_matches_nalgebra(a in unit_vec(), b in unit_vec(),
                                     sa in 0.1f64..10.0, sb in 0.1f64..10.0) {
        let (a, b) = (quat_core::vec3::scale(a, sa), quat_core::vec3::scale(b, sb));
        let ours = Quat::from_rotation_arc(a, b);
        let r = ours.rotate(quat_core::vec3::scale(a, 1.0 / sa));
        for i in 0..3 {
            prop_assert!((r[i] - b[i] / sb).abs() < 1e-15 * 4.0);
        }
        let dot = quat_core::vec3::dot(a, b) / (sa * sb);
        if dot > -0.99 {
            let theirs = UnitQuaternion::rotation_between(&Vector3::from(a), &Vector3::from(b));
            if let Some(theirs) = theirs {
                prop_assert!(ours.angle_between(from_na(theirs)) < 1e-7);
            }
        }
    }
}

#[test]
fn rotation_arc_f32_scales_exactly() {
    // The power-of-two prescaling: scaled vectors (exact powers of two) give the same rotation.
    let a = [0.3f32, -0.4, 0.5];
    let b = [-0.1f32, 0.7, 0.2];
    let q = Quat::from_rotation_arc(a, b);
    for k in [-120i32, -60, 60, 120] {
        let s = 2f32.powi(k);
        let g = Quat::from_rotation_arc([a[0] * s, a[1] * s, a[2] * s], b);
        assert_eq!(g, q, "2^{k}");
    }
    // Subnormal components lose bits of their own, but the result stays a unit rotation.
    let g = Quat::from_rotation_arc([a[0] * 1e-44, a[1] * 1e-44, a[2] * 1e-44], b);
    assert!((g.norm() - 1.0).abs() < 2.0 * f32::EPSILON);
}
