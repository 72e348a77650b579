//! Euler angles on bad input: NaN or infinite angles give a NaN quaternion; NaN, infinite or zero
//! quaternions give NaN angles with the gimbal flag false (`try_to_euler`: None); extreme but
//! finite scales still convert; malformed sequence strings are errors. Never a panic.

use quat_core::{EulerSeq, EulerSeqError, Quat, Real};

fn bad_angles<T: Real>() {
    let specials = [T::NAN, T::INFINITY, -T::INFINITY];
    for seq in EulerSeq::ALL {
        for s in specials {
            for pos in 0..3 {
                let mut a = [T::from_f64(0.3); 3];
                a[pos] = s;
                let q = Quat::from_euler(seq, a);
                assert!(q.is_nan(), "{seq} {a:?} -> {q:?}");
            }
        }
    }
}

fn bad_quats<T: Real>() {
    let (n, i, z, o) = (T::NAN, T::INFINITY, T::ZERO, T::ONE);
    let quats = [
        Quat::new(n, z, z, z),
        Quat::new(o, n, z, z),
        Quat::new(o, z, z, n),
        Quat::new(i, z, z, z),
        Quat::new(o, -i, z, z),
        Quat::new(i, i, i, i),
        Quat::new(z, z, z, z),
        Quat::new(-z, -z, -z, -z),
    ];
    for seq in EulerSeq::ALL {
        for q in quats {
            let (a, locked) = q.to_euler(seq);
            assert!(a.iter().all(|x| x.is_nan()), "{seq} {q:?} -> {a:?}");
            assert!(!locked);
            assert!(q.try_to_euler(seq).is_none());
        }
    }
}

fn extreme_scales<T: Real>() {
    let q = Quat::from_euler(
        EulerSeq::INTRINSIC_ZYX,
        [T::from_f64(0.5), T::from_f64(-0.4), T::from_f64(1.2)],
    );
    let tiny_subnormal = T::MIN_POSITIVE * T::EPSILON * T::from_f64(8.0);
    for s in [T::MAX / T::from_f64(2.0), T::MIN_POSITIVE, tiny_subnormal] {
        let p = q.scale(s);
        for seq in EulerSeq::ALL {
            let (a, _) = p.to_euler(seq);
            let (b, _) = q.to_euler(seq);
            assert!(a.iter().all(|x| x.is_finite()), "{seq} scale {s:?}: {a:?}");
            if s >= T::MIN_POSITIVE {
                for k in 0..3 {
                    assert!(
                        (a[k] - b[k]).abs() <= T::from_f64(8.0) * T::EPSILON,
                        "{seq} {s:?}"
                    );
                }
            }
            // A subnormal input keeps only a few bits: it is rebuilt, not the unscaled angles.
            // (Scaled up exactly first: Quat::normalize overflows 1/|p| for subnormal norms.)
            let back = Quat::from_euler(seq, a);
            let up = if s < T::MIN_POSITIVE {
                p.scale(T::from_f64(2f64.powi(100)))
            } else {
                p
            };
            assert!(
                back.angle_between(up) <= T::from_f64(8.0) * T::EPSILON,
                "{seq} {s:?}: {a:?}"
            );
        }
    }
    // Huge angles are reduced by sin/cos, not an error.
    let q = Quat::from_euler(EulerSeq::EXTRINSIC_XYZ, [T::MAX, T::ZERO, T::ZERO]);
    assert!(q.is_finite());
}

#[test]
fn angles_f32() {
    bad_angles::<f32>();
}
#[test]
fn angles_f64() {
    bad_angles::<f64>();
}
#[test]
fn quats_f32() {
    bad_quats::<f32>();
    extreme_scales::<f32>();
}
#[test]
fn quats_f64() {
    bad_quats::<f64>();
    extreme_scales::<f64>();
}

#[test]
fn malformed_strings() {
    let cases = [
        ("", EulerSeqError::Length),
        ("x", EulerSeqError::Length),
        ("xy", EulerSeqError::Length),
        ("xyzxy", EulerSeqError::Length),
        ("xyzw", EulerSeqError::InvalidPrefix),
        ("XYZ ", EulerSeqError::InvalidPrefix),
        ("sXYZ", EulerSeqError::InvalidPrefix),
        ("Rxyz", EulerSeqError::InvalidPrefix),
        ("sxxy", EulerSeqError::RepeatedAxis),
        ("xxy", EulerSeqError::RepeatedAxis),
        ("XYY", EulerSeqError::RepeatedAxis),
        ("xYz", EulerSeqError::MixedCase),
        ("xyw", EulerSeqError::InvalidAxis),
        ("x z", EulerSeqError::InvalidAxis),
        ("xy\u{17c}", EulerSeqError::InvalidPrefix), // 4 bytes, not s or r first
        ("\u{17c}x", EulerSeqError::InvalidAxis),
        ("sxyw", EulerSeqError::InvalidAxis),
    ];
    for (s, e) in cases {
        assert_eq!(EulerSeq::parse(s), Err(e), "{s:?}");
        assert!(s.parse::<EulerSeq>().is_err());
        assert!(!e.to_string().is_empty());
    }
    // Every byte string of length 0..=4 over a small alphabet parses or errors, never panics.
    let alphabet = [b'x', b'y', b'z', b'X', b's', b'r', 0xff, 0];
    for len in 0..=4u32 {
        for code in 0..alphabet.len().pow(len) {
            let mut c = code;
            let bytes: Vec<u8> = (0..len)
                .map(|_| {
                    let b = alphabet[c % alphabet.len()];
                    c /= alphabet.len();
                    b
                })
                .collect();
            if let Ok(s) = std::str::from_utf8(&bytes) {
                let _ = EulerSeq::parse(s);
            }
        }
    }
}
