//! Every peer adapter does the same work as ours: on well-conditioned random inputs (away from the
//! hard bands) each result agrees with quat-core's up to the type's rounding (q and -q equal).

use quat_benches::data::{
    angles, fractions, matrices, quats, resample_times, rotvecs, vecs, walk_quats,
};
use quat_benches::{Float, Named, Q};
use quat_core::batch::{self, Order};
use quat_core::EulerSeq;

const N: usize = 37; // not a multiple of the uv lane counts

/// The implementations of `list` other than `name`.
fn without<F: Copy>(list: &Named<F>, name: &str) -> Named<F> {
    list.iter().filter(|(n, _)| *n != name).copied().collect()
}

/// The implementation called `name` in `list`.
fn named<F: Copy>(list: &Named<F>, name: &str) -> F {
    list.iter().find(|(n, _)| *n == name).unwrap().1
}

fn tol<T: Float>() -> f64 {
    if T::NAME == "f32" {
        2e-4
    } else {
        1e-9
    }
}

fn close_q<T: Float>(what: &str, name: &str, a: &[Q<T>], b: &[Q<T>]) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let d = |s: f64| {
            (0..4)
                .map(|k| (x[k].to_f64() - s * y[k].to_f64()).abs())
                .fold(0.0, f64::max)
        };
        let e = d(1.0).min(d(-1.0));
        assert!(
            e < tol::<T>(),
            "{what} {} {name} row {i}: {x:?} vs {y:?}",
            T::NAME
        );
    }
}

fn close<T: Float, const K: usize>(what: &str, name: &str, a: &[[T; K]], b: &[[T; K]]) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let e = (0..K)
            .map(|k| (x[k].to_f64() - y[k].to_f64()).abs())
            .fold(0.0, f64::max);
        assert!(
            e < tol::<T>() * 10.0,
            "{what} {} {name} row {i}: {x:?} vs {y:?}",
            T::NAME
        );
    }
}

fn agree<T: Float>() {
    let im = T::impls();
    let (qa, qb, v, m) = (
        quats::<T>(N, 1),
        quats::<T>(N, 2),
        vecs::<T>(N, 3),
        matrices::<T>(N, 4),
    );
    macro_rules! check_q {
        ($list:expr, $what:expr, |$f:ident, $o:ident| $call:expr) => {{
            let mut want = vec![[T::ZERO; 4]; N];
            {
                let $f = $list[0].1;
                let $o = &mut want;
                $call;
            }
            for &(name, $f) in &$list[1..] {
                let mut got = vec![[T::ZERO; 4]; N];
                let $o = &mut got;
                $call;
                close_q($what, name, &got, &want);
            }
        }};
    }
    macro_rules! check {
        ($list:expr, $what:expr, $k:expr, |$f:ident, $o:ident| $call:expr) => {{
            let mut want = vec![[T::ZERO; $k]; N];
            {
                let $f = $list[0].1;
                let $o = &mut want;
                $call;
            }
            for &(name, $f) in &$list[1..] {
                let mut got = vec![[T::ZERO; $k]; N];
                let $o = &mut got;
                $call;
                close($what, name, &got, &want);
            }
        }};
    }
    check_q!(im.compose, "compose", |f, o| f(&qa, &qb, o));
    check!(im.rotate, "rotate", 3, |f, o| f(&qa, &v, o));
    check!(im.rotate_by_one, "rotate_by_one", 3, |f, o| f(qa[3], &v, o));
    check!(im.quat_to_matrix, "quat_to_matrix", 9, |f, o| f(&qa, o));
    check_q!(im.matrix_to_quat, "matrix_to_quat", |f, o| f(&m, o));
    // Euler angles: compare the rotations they give (through ours), not the triples.
    for (list, seq, what) in [
        (
            &im.quat_to_euler_zyx,
            EulerSeq::INTRINSIC_ZYX,
            "quat_to_euler_zyx",
        ),
        (
            &im.quat_to_euler_zyz,
            EulerSeq::INTRINSIC_ZYZ,
            "quat_to_euler_zyz",
        ),
    ] {
        for &(name, f) in list.iter() {
            let mut a = vec![[T::ZERO; 3]; N];
            f(&qa, &mut a);
            let mut back = vec![[T::ZERO; 4]; N];
            batch::euler_to_quat(&a, seq, &mut back, Order::Xyzw).unwrap();
            close_q(what, name, &back, &qa);
        }
    }
    let ang = angles::<T>(N, 5);
    let zyx = without(&im.euler_to_quat_zyx, "uv");
    check_q!(zyx, "euler_to_quat_zyx", |f, o| f(&ang, o));
    check_q!(im.euler_to_quat_zyz, "euler_to_quat_zyz", |f, o| f(&ang, o));
    // uv: yaw = a, pitch = b, roll = c is intrinsic YXZ with [-a, b, c].
    {
        let uv = named(&im.euler_to_quat_zyx, "uv");
        let mut got = vec![[T::ZERO; 4]; N];
        uv(&ang, &mut got);
        let flipped: Vec<_> = ang.iter().map(|a| [-a[0], a[1], a[2]]).collect();
        let mut want = vec![[T::ZERO; 4]; N];
        batch::euler_to_quat(&flipped, EulerSeq::INTRINSIC_YXZ, &mut want, Order::Xyzw).unwrap();
        close_q("euler_to_quat uv", "uv", &got, &want);
    }
    // Rotation vectors: glam returns angles in (pi, 2 pi) for w < 0 (the same rotation), so
    // compare the rotations.
    for &(name, f) in &im.quat_to_rotvec {
        let mut r = vec![[T::ZERO; 3]; N];
        f(&qa, &mut r);
        let mut back = vec![[T::ZERO; 4]; N];
        batch::rotvec_to_quat(&r, &mut back, Order::Xyzw).unwrap();
        close_q("quat_to_rotvec", name, &back, &qa);
    }
    let rv = rotvecs::<T>(N, 6);
    check_q!(im.rotvec_to_quat, "rotvec_to_quat", |f, o| f(&rv, o));
    // Slerp: uv's wide slerp takes no shortest path; give it pairs in one hemisphere.
    let t = fractions::<T>(N, 7);
    let qb_near: Vec<Q<T>> = qa
        .iter()
        .zip(&qb)
        .map(|(a, b)| {
            let d: f64 = (0..4).map(|k| a[k].to_f64() * b[k].to_f64()).sum();
            if d < 0.0 {
                b.map(|x| -x)
            } else {
                *b
            }
        })
        .collect();
    check_q!(im.slerp, "slerp", |f, o| f(&qa, &qb_near, &t, o));
    let keys = walk_quats::<T>(N + 1, 8);
    let (times, queries) = resample_times(N + 1, N, 9);
    // quaternion-core's slerp falls back to an unnormalised lerp for dot > 0.9995 (steps of these
    // keys are 0.05 rad): up to 2e-5 off, so it is checked apart with that tolerance.
    let no_qcore = without(&im.resample, "qcore");
    check_q!(no_qcore, "resample", |f, o| f(&times, &keys, &queries, o));
    {
        let (mut want, mut got) = (vec![[T::ZERO; 4]; N], vec![[T::ZERO; 4]; N]);
        (im.resample[0].1)(&times, &keys, &queries, &mut want);
        let qc = named(&im.resample, "qcore");
        qc(&times, &keys, &queries, &mut got);
        for (x, y) in got.iter().zip(&want) {
            let e = (0..4)
                .map(|k| (x[k].to_f64() - y[k].to_f64()).abs())
                .fold(0.0, f64::max);
            assert!(e < 1e-4, "resample qcore {x:?} vs {y:?}");
        }
    }
    // unflip: exact sign copies, so compare without the sign freedom.
    {
        let mut want = vec![[T::ZERO; 4]; N];
        (im.unflip[0].1)(&keys[..N], &mut want);
        for &(name, f) in &im.unflip[1..] {
            let mut got = vec![[T::ZERO; 4]; N];
            f(&keys[..N], &mut got);
            assert_eq!(got, want, "unflip {} {name}", T::NAME);
        }
    }
    check_q!(im.normalize, "normalize", |f, o| f(&qa, o));
}

#[test]
fn peers_agree() {
    agree::<f32>();
    agree::<f64>();
}
