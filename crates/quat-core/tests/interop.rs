//! The optional interop features: exact round trips and matching rotation semantics with
//! nalgebra, glam, mint, serde and bytemuck. Each part runs only with its feature
//! (`cargo test -p quat-core --all-features`).
// The shared helpers below serve whichever features are on; with some off, some go unused.
#![cfg_attr(
    not(all(
        feature = "nalgebra",
        feature = "glam",
        feature = "mint",
        feature = "serde",
        feature = "bytemuck"
    )),
    allow(dead_code, unused_imports)
)]

use proptest::prelude::*;
use quat_core::vec3::{self, Mat3};
use quat_core::Quat;

/// Bits of each component, so that NaN payloads and signed zeros count in "exact".
fn bits64(q: Quat<f64>) -> [u64; 4] {
    q.to_wxyz().map(f64::to_bits)
}

fn bits32(q: Quat<f32>) -> [u32; 4] {
    q.to_wxyz().map(f32::to_bits)
}

/// Any f64 bit pattern: NaN, infinities, subnormals and signed zeros included.
fn any_quat64() -> impl Strategy<Value = Quat<f64>> {
    any::<[u64; 4]>().prop_map(|b| Quat::from_wxyz(b.map(f64::from_bits)))
}

fn any_quat32() -> impl Strategy<Value = Quat<f32>> {
    any::<[u32; 4]>().prop_map(|b| Quat::from_wxyz(b.map(f32::from_bits)))
}

fn any_mat64() -> impl Strategy<Value = Mat3<f64>> {
    any::<[[u64; 3]; 3]>().prop_map(|m| m.map(|r| r.map(f64::from_bits)))
}

fn any_mat32() -> impl Strategy<Value = Mat3<f32>> {
    any::<[[u32; 3]; 3]>().prop_map(|m| m.map(|r| r.map(f32::from_bits)))
}

fn mat_bits64(m: Mat3<f64>) -> [[u64; 3]; 3] {
    m.map(|r| r.map(f64::to_bits))
}

fn mat_bits32(m: Mat3<f32>) -> [[u32; 3]; 3] {
    m.map(|r| r.map(f32::to_bits))
}

/// A unit rotation from a random axis-angle.
fn unit_quat64() -> impl Strategy<Value = Quat<f64>> {
    (prop::array::uniform3(-1.0f64..1.0), -7.0f64..7.0)
        .prop_filter("axis not too short", |(a, _)| vec3::norm(*a) > 1e-3)
        .prop_map(|(a, t)| Quat::from_axis_angle(a, t))
}

fn unit_quat32() -> impl Strategy<Value = Quat<f32>> {
    unit_quat64().prop_map(|q| Quat::new(q.w as f32, q.x as f32, q.y as f32, q.z as f32))
}

fn vec64() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-10.0f64..10.0)
}

/// Max absolute difference of two vectors, in units of `eps * max(|v|, 1)`.
fn vdiff(a: [f64; 3], b: [f64; 3], scale: f64, eps: f64) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max) / (eps * scale.max(1.0))
}

#[cfg(feature = "nalgebra")]
mod with_nalgebra {
    use super::*;
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    use quat_core::interop::nalgebra::{from_matrix3, to_matrix3};

    #[test]
    fn component_order_is_w_first() {
        let n: Quaternion<f64> = Quat::new(1.0, 2.0, 3.0, 4.0).into();
        assert_eq!((n.w, n.i, n.j, n.k), (1.0, 2.0, 3.0, 4.0));
        let m = to_matrix3(&[[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]);
        assert_eq!((m[(0, 1)], m[(1, 0)], m[(2, 2)]), (2.0, 4.0, 9.0));
    }

    #[test]
    fn unit_quaternion_is_not_normalised() {
        let q = Quat::new(2.0f64, 0.0, 0.0, 0.0);
        let u: UnitQuaternion<f64> = q.into();
        assert_eq!(u.w, 2.0);
        assert_eq!(Quat::from(u), q);
    }

    proptest! {
        #[test]
        fn quaternion_round_trip_is_exact(q in any_quat64(), p in any_quat32()) {
            prop_assert_eq!(bits64(Quaternion::from(q).into()), bits64(q));
            prop_assert_eq!(bits64(UnitQuaternion::from(q).into()), bits64(q));
            prop_assert_eq!(bits32(Quaternion::from(p).into()), bits32(p));
            prop_assert_eq!(bits32(UnitQuaternion::from(p).into()), bits32(p));
        }

        #[test]
        fn matrix_round_trip_is_exact(m in any_mat64(), n in any_mat32()) {
            prop_assert_eq!(mat_bits64(from_matrix3(&to_matrix3(&m))), mat_bits64(m));
            prop_assert_eq!(mat_bits32(from_matrix3(&to_matrix3(&n))), mat_bits32(n));
        }

        #[test]
        fn same_rotation(q in unit_quat64(), v in vec64(), m in any_mat64()) {
            let u: UnitQuaternion<f64> = q.into();
            // nalgebra rotates with the same 15-multiply form: the results agree to 3 eps.
            let nv = u * Vector3::from(v);
            let s = vec3::norm(v);
            prop_assert!(vdiff([nv.x, nv.y, nv.z], q.rotate(v), s, f64::EPSILON) <= 3.0);
            // Its rotation matrix, brought back row-major, acts on column vectors like q.
            let r = from_matrix3(&u.to_rotation_matrix().into_inner());
            prop_assert!(vdiff(vec3::mat_vec(&r, v), q.rotate(v), s, f64::EPSILON) <= 8.0);
            // Matrix products agree element by element.
            let fin = m.map(|r| r.map(|x| if x.is_finite() { x % 1e3 } else { 0.0 }));
            let prod = to_matrix3(&fin) * Vector3::from(v);
            let ours = vec3::mat_vec(&fin, v);
            prop_assert_eq!([prod.x, prod.y, prod.z], ours);
        }

        #[test]
        fn same_rotation_f32(q in unit_quat32(), v in prop::array::uniform3(-10.0f32..10.0)) {
            let u: UnitQuaternion<f32> = q.into();
            let nv = u * Vector3::from(v);
            let ours = q.rotate(v).map(f64::from);
            let s = f64::from(vec3::norm(v));
            prop_assert!(vdiff([nv.x, nv.y, nv.z].map(f64::from), ours, s, f32::EPSILON.into()) <= 3.0);
        }
    }
}

#[cfg(feature = "glam")]
mod with_glam {
    use super::*;
    use quat_core::interop::glam::{from_dmat3, from_mat3, to_dmat3, to_mat3};

    #[test]
    fn component_order_is_xyzw_in_glam() {
        let g: glam::Quat = Quat::new(1.0f32, 2.0, 3.0, 4.0).into();
        assert_eq!(g.to_array(), [2.0, 3.0, 4.0, 1.0]);
        let d: glam::DQuat = Quat::new(1.0f64, 2.0, 3.0, 4.0).into();
        assert_eq!(d.to_array(), [2.0, 3.0, 4.0, 1.0]);
    }

    #[test]
    fn matrices_keep_rows_and_columns() {
        let m = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let g = to_mat3(&m);
        for (i, row) in m.iter().enumerate() {
            assert_eq!(&g.row(i).to_array(), row);
        }
        let v = glam::Vec3::new(1.0, -2.0, 0.5);
        assert_eq!((g * v).to_array(), vec3::mat_vec(&m, v.to_array()));
        let d = to_dmat3(&m.map(|r| r.map(f64::from)));
        assert_eq!(d.col(0).to_array(), [1.0, 4.0, 7.0]);
    }

    proptest! {
        #[test]
        fn quat_round_trip_is_exact(q in any_quat64(), p in any_quat32()) {
            prop_assert_eq!(bits64(glam::DQuat::from(q).into()), bits64(q));
            prop_assert_eq!(bits32(glam::Quat::from(p).into()), bits32(p));
        }

        #[test]
        fn matrix_round_trip_is_exact(m in any_mat64(), n in any_mat32()) {
            prop_assert_eq!(mat_bits64(from_dmat3(&to_dmat3(&m))), mat_bits64(m));
            prop_assert_eq!(mat_bits32(from_mat3(&to_mat3(&n))), mat_bits32(n));
        }

        #[test]
        fn same_rotation(q in unit_quat64(), v in vec64()) {
            let g: glam::DQuat = q.into();
            let s = vec3::norm(v);
            // glam rotates by another formula (v(w^2 - |u|^2) + 2u(u.v) + 2w(u x v)).
            let gv = (g * glam::DVec3::from(v)).to_array();
            prop_assert!(vdiff(gv, q.rotate(v), s, f64::EPSILON) <= 6.0);
            // glam's matrix is column-major; ours, taken from it, acts on column vectors like q.
            let gm = glam::DMat3::from_quat(g);
            let m = from_dmat3(&gm);
            prop_assert!(vdiff(vec3::mat_vec(&m, v), q.rotate(v), s, f64::EPSILON) <= 8.0);
            prop_assert_eq!((gm * glam::DVec3::from(v)).to_array(), vec3::mat_vec(&m, v));
            // The converted quaternion of glam's matrix is our q or -q.
            let back = Quat::from(glam::DQuat::from_mat3(&to_dmat3(&m)));
            prop_assert!(back.angle_between(q) <= 8.0 * f64::EPSILON);
        }

        #[test]
        fn same_rotation_f32(q in unit_quat32(), v in prop::array::uniform3(-10.0f32..10.0)) {
            let g: glam::Quat = q.into();
            let s = f64::from(vec3::norm(v));
            let gv = (g * glam::Vec3::from(v)).to_array().map(f64::from);
            let ours = q.rotate(v).map(f64::from);
            prop_assert!(vdiff(gv, ours, s, f32::EPSILON.into()) <= 6.0);
            let m = from_mat3(&glam::Mat3::from_quat(g));
            let mv = vec3::mat_vec(&m, v).map(f64::from);
            prop_assert!(vdiff(mv, ours, s, f32::EPSILON.into()) <= 8.0);
        }
    }
}

#[cfg(feature = "mint")]
mod with_mint {
    use super::*;
    use quat_core::interop::mint::{
        from_column_matrix3, from_row_matrix3, to_column_matrix3, to_row_matrix3,
    };

    #[test]
    fn fields_mean_what_mint_says() {
        let m: mint::Quaternion<f64> = Quat::new(1.0, 2.0, 3.0, 4.0).into();
        assert_eq!((m.s, m.v.x, m.v.y, m.v.z), (1.0, 2.0, 3.0, 4.0));
        let a = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let r = to_row_matrix3(&a);
        assert_eq!((r.x.y, r.y.x), (2.0, 4.0));
        let c = to_column_matrix3(&a);
        assert_eq!((c.x.y, c.y.x), (4.0, 2.0));
        // mint's own transposition agrees.
        assert_eq!(mint::ColumnMatrix3::from(r), c);
    }

    fn via_into_mint<Q: mint::IntoMint<MintType = mint::Quaternion<f32>>>(q: Q) -> [f32; 4] {
        let m: mint::Quaternion<f32> = q.into();
        m.into() // mint's array order is [x, y, z, s]
    }

    #[test]
    fn into_mint_is_implemented() {
        assert_eq!(
            via_into_mint(Quat::new(1.0, 2.0, 3.0, 4.0)),
            [2.0, 3.0, 4.0, 1.0]
        );
    }

    proptest! {
        #[test]
        fn round_trips_are_exact(q in any_quat64(), p in any_quat32(), m in any_mat64(), n in any_mat32()) {
            prop_assert_eq!(bits64(mint::Quaternion::from(q).into()), bits64(q));
            prop_assert_eq!(bits32(mint::Quaternion::from(p).into()), bits32(p));
            prop_assert_eq!(mat_bits64(from_row_matrix3(&to_row_matrix3(&m))), mat_bits64(m));
            prop_assert_eq!(mat_bits64(from_column_matrix3(&to_column_matrix3(&m))), mat_bits64(m));
            prop_assert_eq!(mat_bits32(from_row_matrix3(&to_row_matrix3(&n))), mat_bits32(n));
            prop_assert_eq!(mat_bits32(from_column_matrix3(&to_column_matrix3(&n))), mat_bits32(n));
        }
    }

    /// glam's own mint conversions (column-major `Mat3`, `[x, y, z, w]` quaternion) meet ours.
    #[cfg(feature = "glam")]
    #[test]
    fn agree_with_glam_through_mint() {
        use quat_core::interop::glam::from_mat3;
        let q = Quat::from_axis_angle([1.0f32, 2.0, -0.5], 0.7);
        let g: glam::Quat = q.into();
        let gm: mint::Quaternion<f32> = g.into();
        assert_eq!(Quat::from(gm), q);
        let mat = glam::Mat3::from_quat(g);
        let cm: mint::ColumnMatrix3<f32> = mat.into();
        assert_eq!(from_column_matrix3(&cm), from_mat3(&mat));
    }
}

#[cfg(feature = "serde")]
mod with_serde {
    use super::*;

    #[test]
    fn json_is_a_struct_with_named_fields() {
        let q = Quat::new(1.0f64, -2.5, 0.0, 4.0);
        let s = serde_json::to_string(&q).unwrap();
        assert_eq!(s, r#"{"w":1.0,"x":-2.5,"y":0.0,"z":4.0}"#);
        assert_eq!(serde_json::from_str::<Quat<f64>>(&s).unwrap(), q);
    }

    #[test]
    fn bad_json_is_an_error_not_a_panic() {
        assert!(serde_json::from_str::<Quat<f64>>(r#"{"w":1.0,"x":2.0}"#).is_err());
        assert!(serde_json::from_str::<Quat<f64>>(r#"{"w":null,"x":0,"y":0,"z":0}"#).is_err());
        assert!(serde_json::from_str::<Quat<f32>>("[1, 2, 3]").is_err());
        // serde_json writes non-finite floats as null; reading that back is an error.
        let s = serde_json::to_string(&Quat::<f64>::nan()).unwrap();
        assert!(serde_json::from_str::<Quat<f64>>(&s).is_err());
    }

    proptest! {
        #[test]
        fn json_round_trip_is_exact(
            q in prop::array::uniform4(prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO),
            p in prop::array::uniform4(prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO),
        ) {
            let q = Quat::from_wxyz(q);
            let back: Quat<f64> = serde_json::from_str(&serde_json::to_string(&q).unwrap()).unwrap();
            prop_assert_eq!(bits64(back), bits64(q));
            let p = Quat::from_wxyz(p);
            let back: Quat<f32> = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
            prop_assert_eq!(bits32(back), bits32(p));
        }
    }
}

#[cfg(feature = "bytemuck")]
mod with_bytemuck {
    use super::*;

    #[test]
    fn cast_slice_is_scalar_first_and_back() {
        let qs = [
            Quat::new(1.0f64, 2.0, 3.0, 4.0),
            Quat::new(5.0, 6.0, 7.0, 8.0),
        ];
        let flat: &[f64] = bytemuck::cast_slice(&qs);
        assert_eq!(flat, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        let back: &[Quat<f64>] = bytemuck::cast_slice(flat);
        assert_eq!(back, &qs);
        let fs = [Quat::new(1.0f32, 2.0, 3.0, 4.0)];
        assert_eq!(
            bytemuck::cast_slice::<Quat<f32>, f32>(&fs),
            &[1.0, 2.0, 3.0, 4.0]
        );
        assert_eq!(bytemuck::bytes_of(&fs[0]).len(), 16);
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let five = [0.0f64; 5];
        assert!(bytemuck::try_cast_slice::<f64, Quat<f64>>(&five).is_err());
        assert_eq!(
            bytemuck::try_cast_slice::<f64, Quat<f64>>(&five[..4])
                .unwrap()
                .len(),
            1
        );
    }

    #[test]
    fn zeroed_is_the_zero_quaternion() {
        let z: Quat<f64> = bytemuck::Zeroable::zeroed();
        assert_eq!(z, Quat::new(0.0, 0.0, 0.0, 0.0));
        let z: Quat<f32> = bytemuck::Zeroable::zeroed();
        assert_eq!(z, Quat::new(0.0, 0.0, 0.0, 0.0));
    }

    proptest! {
        #[test]
        fn cast_round_trip_is_exact(q in any_quat64(), p in any_quat32()) {
            let qs = [q, q.conjugate()];
            let flat: &[f64] = bytemuck::cast_slice(&qs);
            prop_assert_eq!(flat[0].to_bits(), q.w.to_bits());
            let back: &[Quat<f64>] = bytemuck::cast_slice(flat);
            prop_assert_eq!(bits64(back[0]), bits64(q));
            let flat: [f32; 4] = bytemuck::cast(p);
            prop_assert_eq!(bits32(bytemuck::cast(flat)), bits32(p));
        }
    }
}
