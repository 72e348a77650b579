//! Euler angles: parsing, known values (scipy and transforms3d documentation), and property tests
//! against nalgebra for all 24 conventions.
//!
//! nalgebra's `Rotation3::euler_angles_ordered` (Shuster-Markley, acos middle angle, 1e-6 lock
//! threshold; it panics on the proper sequences, see below) loses accuracy as eps/delta at a distance delta from gimbal lock and resolves the
//! lock differently, so it is the oracle only away from lock (delta >= 1e-3 here). Near and at
//! lock the test checks what is well defined instead: the rotation rebuilt from our angles against
//! the input, and the middle angle against an f64 evaluation from the exact half angles.

use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use quat_core::{Axis, EulerSeq, Frame, Quat};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, PI};

fn na_axis(a: Axis) -> Unit<Vector3<f64>> {
    match a {
        Axis::X => Vector3::x_axis(),
        Axis::Y => Vector3::y_axis(),
        Axis::Z => Vector3::z_axis(),
    }
}

/// nalgebra's composition of the three axis rotations, in the order the frame implies.
fn na_from_euler(seq: EulerSeq, a: [f64; 3]) -> UnitQuaternion<f64> {
    let [x, y, z] = seq.axes();
    let q1 = UnitQuaternion::from_axis_angle(&na_axis(x), a[0]);
    let q2 = UnitQuaternion::from_axis_angle(&na_axis(y), a[1]);
    let q3 = UnitQuaternion::from_axis_angle(&na_axis(z), a[2]);
    match seq.frame() {
        Frame::Extrinsic => q3 * q2 * q1,
        Frame::Intrinsic => q1 * q2 * q3,
    }
}

fn from_na(q: &UnitQuaternion<f64>) -> Quat<f64> {
    // nalgebra stores [i, j, k, w]; the accessors name them.
    Quat::new(q.w, q.i, q.j, q.k)
}

/// Angle between rotations, accepting q and -q.
fn dist(a: Quat<f64>, b: Quat<f64>) -> f64 {
    a.angle_between(b)
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn seq_strategy() -> impl Strategy<Value = EulerSeq> {
    (0usize..24).prop_map(|i| EulerSeq::ALL[i])
}

fn singular(seq: EulerSeq) -> [f64; 2] {
    if seq.is_proper() {
        [0.0, PI]
    } else {
        [-FRAC_PI_2, FRAC_PI_2]
    }
}

/// A middle angle at least `margin` inside its range's singular ends.
fn middle_in(seq: EulerSeq, u: f64, margin: f64) -> f64 {
    let [lo, hi] = singular(seq);
    lo + margin + u * (hi - lo - 2.0 * margin)
}

#[test]
fn parse_all_strings() {
    for seq in EulerSeq::ALL {
        let s = seq.to_string();
        assert_eq!(EulerSeq::parse(&s), Ok(seq));
        assert_eq!(s.parse::<EulerSeq>(), Ok(seq));
        let lower = s.to_lowercase();
        let alias = match seq.frame() {
            Frame::Extrinsic => format!("s{lower}"),
            Frame::Intrinsic => format!("r{lower}"),
        };
        assert_eq!(EulerSeq::parse(&alias), Ok(seq), "{alias}");
        assert_eq!(EulerSeq::new(seq.axes(), seq.frame()), Some(seq));
        assert_eq!(seq.reversed().reversed(), seq);
    }
    // Every 3-character string over x, y, z in either case: exactly the 24 conventions parse.
    let chars = ['x', 'y', 'z', 'X', 'Y', 'Z', 'w', '1'];
    let mut valid = 0;
    for a in chars {
        for b in chars {
            for c in chars {
                if EulerSeq::parse(&format!("{a}{b}{c}")).is_ok() {
                    valid += 1;
                }
            }
        }
    }
    assert_eq!(valid, 24);
}

#[test]
fn transforms3d_alias_semantics() {
    // transforms3d: 'rzyx' has 'sxyz''s axis tuple with the frame bit, i.e. the rotation
    // R_z(a) R_y(b) R_x(c): scipy 'ZYX', and the same as 'sxyz' with the angles reversed.
    let a = [0.3, -0.7, 1.1];
    let r = Quat::from_euler(EulerSeq::parse("rzyx").unwrap(), a);
    let s = Quat::from_euler(EulerSeq::parse("sxyz").unwrap(), [a[2], a[1], a[0]]);
    assert!(dist(r, s) < 1e-15);
    // transforms3d docstring: euler2quat(1, 2, 3, 'ryxz') = [0.435953, 0.310622, -0.718287,
    // 0.444435] (w, x, y, z).
    let q = Quat::from_euler(EulerSeq::parse("ryxz").unwrap(), [1.0, 2.0, 3.0]);
    let expect = Quat::new(0.435953, 0.310622, -0.718287, 0.444435);
    assert!(dist(q, expect) < 1e-5, "{q:?}");
}

#[test]
fn scipy_documented_values() {
    // scipy as_euler docs: from_rotvec rows -> as_euler('zxy', degrees=True)
    // [[90, 0, 0], [0, 0, -60], [0, 45, 0]].
    let seq = EulerSeq::parse("zxy").unwrap();
    let cases = [
        ([0.0, 0.0, FRAC_PI_2], [FRAC_PI_2, 0.0, 0.0]),
        ([0.0, -FRAC_PI_3, 0.0], [0.0, 0.0, -FRAC_PI_3]),
        ([FRAC_PI_4, 0.0, 0.0], [0.0, FRAC_PI_4, 0.0]),
    ];
    for (rotvec, expect) in cases {
        let (a, locked) = Quat::from_rotvec(rotvec).to_euler(seq);
        assert!(!locked);
        for i in 0..3 {
            assert!((a[i] - expect[i]).abs() < 1e-15, "{rotvec:?} -> {a:?}");
        }
    }
    // scipy from_euler docs: from_euler('z', 90 deg).as_quat() = [0, 0, 0.7071, 0.7071].
    let q = Quat::from_euler(EulerSeq::EXTRINSIC_ZYX, [FRAC_PI_2, 0.0, 0.0]);
    assert!((q.z - 0.5f64.sqrt()).abs() < 2e-16 && (q.w - 0.5f64.sqrt()).abs() < 2e-16);
}

#[test]
fn gimbal_lock_resolution() {
    // Proper sequence, middle angle exactly 0: only a1 + a3 is defined; third set to 0.
    let q = Quat::from_euler(EulerSeq::INTRINSIC_ZXZ, [0.4f64, 0.0, 0.5]);
    let (a, locked) = q.to_euler(EulerSeq::INTRINSIC_ZXZ);
    assert!(locked);
    assert_eq!(a[2], 0.0);
    assert_eq!(a[1], 0.0);
    assert!((a[0] - 0.9).abs() < 1e-15);
    // Just outside the lock threshold nothing is set to zero and the angles come back.
    let q = Quat::from_euler(EulerSeq::EXTRINSIC_XYX, [0.4f64, 1e-12, 0.5]);
    let (a, locked) = q.to_euler(EulerSeq::EXTRINSIC_XYX);
    assert!(!locked);
    assert!((a[1] - 1e-12).abs() < 1e-27);
    assert!(dist(Quat::from_euler(EulerSeq::EXTRINSIC_XYX, a), q) < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn from_euler_matches_nalgebra(
        seq in seq_strategy(),
        a in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let ours = Quat::from_euler(seq, a);
        let theirs = from_na(&na_from_euler(seq, a));
        prop_assert!(dist(ours, theirs) < 1e-14, "{seq} {a:?}: {ours:?} vs {theirs:?}");
        prop_assert!((ours.norm() - 1.0).abs() < 1e-15);
        // f32: within a few f32 eps of the f64 result.
        let a32 = [a[0] as f32, a[1] as f32, a[2] as f32];
        let q32 = Quat::from_euler(seq, a32);
        let q64 = Quat::from_euler(seq, [a32[0] as f64, a32[1] as f64, a32[2] as f64]);
        let q32w = Quat::new(q32.w as f64, q32.x as f64, q32.y as f64, q32.z as f64);
        prop_assert!(dist(q32w, q64) < 3.0 * f32::EPSILON as f64);
    }

    #[test]
    fn to_euler_matches_nalgebra_away_from_lock(
        seq in seq_strategy(),
        a1 in -PI..PI,
        u in 0.0f64..1.0,
        a3 in -PI..PI,
        scale in 0.5f64..4.0,
    ) {
        let a = [a1, middle_in(seq, u, 1e-3), a3];
        let q = Quat::from_euler(seq, a).scale(scale);
        let (ours, locked) = q.to_euler(seq);
        prop_assert!(!locked);
        for i in 0..3 {
            prop_assert!(angle_diff(ours[i], a[i]) < 1e-12, "{seq} {a:?}: {ours:?}");
        }
        // nalgebra 0.35's euler_angles_ordered asserts n3 . n1 = 0, so it rejects the proper
        // sequences (n3 = n1) with a panic; it is the oracle for the 12 Tait-Bryan conventions.
        if !seq.is_proper() {
            let rot: Rotation3<f64> = na_from_euler(seq, a).to_rotation_matrix();
            let [x, y, z] = seq.axes();
            let (theirs, observable) = rot.euler_angles_ordered(
                [na_axis(x), na_axis(y), na_axis(z)],
                seq.frame() == Frame::Extrinsic,
            );
            prop_assert!(observable);
            for i in 0..3 {
                prop_assert!(
                    angle_diff(ours[i], theirs[i]) < 1e-10,
                    "{seq} {a:?}: ours {ours:?} nalgebra {theirs:?}"
                );
            }
        }
    }

    #[test]
    fn to_euler_round_trip_near_lock(
        seq in seq_strategy(),
        a1 in -PI..PI,
        a3 in -PI..PI,
        which in 0usize..2,
        log_delta in -12.0f64..-1.0,
        exact in any::<bool>(),
    ) {
        // nalgebra is not the oracle here (see the file comment).
        let delta = if exact { 0.0 } else { 10f64.powf(log_delta) };
        let s = singular(seq)[which];
        let inward = if which == 0 { 1.0 } else { -1.0 };
        let a = [a1, s + inward * delta, a3];
        for q in [Quat::from_euler(seq, a), -Quat::from_euler(seq, a).scale(3.0)] {
            let (b, locked) = q.to_euler(seq);
            let back = Quat::from_euler(seq, b);
            prop_assert!(dist(back, q) <= 5.0 * f64::EPSILON, "{seq} {a:?} -> {b:?}");
            prop_assert!((b[1] - a[1]).abs() <= 4.0 * f64::EPSILON, "{seq} {a:?} -> {b:?}");
            if locked {
                prop_assert_eq!(b[2], 0.0);
            }
            // f32 too, against the f64 rotation of the same f32 input.
            let q32 = Quat::new(q.w as f32, q.x as f32, q.y as f32, q.z as f32);
            let (b32, _) = q32.to_euler(seq);
            let back32 = Quat::from_euler(seq, b32);
            let w = |p: Quat<f32>| Quat::new(p.w as f64, p.x as f64, p.y as f64, p.z as f64);
            prop_assert!(dist(w(back32), w(q32)) <= 6.0 * f32::EPSILON as f64);
        }
    }

    #[test]
    fn intrinsic_is_reversed_extrinsic(
        seq in seq_strategy(),
        a in prop::array::uniform3(-PI..PI),
    ) {
        let q = Quat::from_euler(seq, a);
        let r = Quat::from_euler(seq.reversed(), [a[2], a[1], a[0]]);
        prop_assert!(dist(q, r) < 1e-15);
        let (x, lx) = q.to_euler(seq);
        let (y, ly) = q.to_euler(seq.reversed());
        prop_assert_eq!(lx, ly);
        if !lx {
            for i in 0..3 {
                prop_assert!(angle_diff(x[i], y[2 - i]) < 1e-13, "{seq}: {x:?} vs {y:?}");
            }
        }
    }

    #[test]
    fn to_euler_is_scale_invariant(
        seq in seq_strategy(),
        w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        k in -300i32..300,
    ) {
        let q = Quat::new(w, x, y, z);
        prop_assume!(q.norm() > 1e-3);
        let (a, la) = q.to_euler(seq);
        let (b, lb) = q.scale(2f64.powi(k)).to_euler(seq);
        prop_assert_eq!(la, lb);
        for i in 0..3 {
            prop_assert!(angle_diff(a[i], b[i]) <= 4.0 * f64::EPSILON, "{seq} 2^{k}: {a:?} {b:?}");
        }
    }
}
