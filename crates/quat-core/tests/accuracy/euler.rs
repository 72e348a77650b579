//! Euler angles, all 24 conventions: from_euler against the exact product of the three axis
//! rotations, to_euler's middle angle against the exact Bernardes-Viollet value, and the round
//! trip q -> angles -> q (the honest metric near gimbal lock, where the outer angles alone are
//! ill-conditioned). One row per (operation, band, type), aggregated over the 24 conventions; the
//! assertion names the worst convention. `EULER_N` sets the cases per convention and band
//! (default 60) for longer runs that look for the tail.

use crate::common::*;
use quat_core::batch::{self, force_path, Order, SimdPath};
use quat_core::{Axis, EulerSeq, Frame, Quat, Real};

fn idx(a: Axis) -> usize {
    match a {
        Axis::X => 0,
        Axis::Y => 1,
        Axis::Z => 2,
    }
}

/// The extrinsic form of `seq`: axis indices (i, j, k), with k the third axis for proper
/// sequences, the parity e of (i, j, k), and whether the sequence is proper.
fn extrinsic_form(seq: EulerSeq) -> (usize, usize, usize, f64, bool) {
    let [a, b, c] = seq.axes();
    let (i, j, k) = match seq.frame() {
        Frame::Extrinsic => (idx(a), idx(b), idx(c)),
        Frame::Intrinsic => (idx(c), idx(b), idx(a)),
    };
    let proper = i == k;
    let k = if proper { 3 - i - j } else { k };
    let e = ((i as i64 - j as i64) * (j as i64 - k as i64) * (k as i64 - i as i64) / 2) as f64;
    (i, j, k, e, proper)
}

/// The exact rotation about a coordinate axis, in high precision.
fn h_axis(axis: Axis, angle: &Hp) -> HQ {
    let h = angle * &hp(0.5);
    let (s, c) = (h.sin(), h.cos());
    let mut q = [c, hp(0.0), hp(0.0), hp(0.0)];
    q[1 + idx(axis)] = s;
    q
}

/// The exact `from_euler` of exact angles.
fn h_from_euler(seq: EulerSeq, angles: &[Hp; 3]) -> HQ {
    let [a, b, c] = seq.axes();
    let (q1, q2, q3) = (
        h_axis(a, &angles[0]),
        h_axis(b, &angles[1]),
        h_axis(c, &angles[2]),
    );
    match seq.frame() {
        Frame::Intrinsic => hmul(&hmul(&q1, &q2), &q3),
        Frame::Extrinsic => hmul(&hmul(&q3, &q2), &q1),
    }
}

/// The exact middle angle of the rounded quaternion `q` (Bernardes-Viollet in high precision).
fn h_middle<T: Real>(q: Quat<T>, seq: EulerSeq) -> Hp {
    let h = hq(q);
    let (i, j, k, e, proper) = extrinsic_form(seq);
    let (w, qi, qj) = (&h[0], &h[1 + i], &h[1 + j]);
    let qk = &h[1 + k] * &hp(e);
    let (a, b, c, d) = if proper {
        (w.clone(), qi.clone(), qj.clone(), qk)
    } else {
        (w - qj, qi + &qk, qj + w, &qk - qi)
    };
    let m = &hp(2.0) * &c.hypot(&d).atan2(&a.hypot(&b));
    if proper {
        m
    } else {
        &m - &(&Hp::pi() * &hp(0.5))
    }
}

/// The singular values of the middle angle of `seq`.
fn singular(seq: EulerSeq) -> [f64; 2] {
    let pi = std::f64::consts::PI;
    if seq.is_proper() {
        [0.0, pi]
    } else {
        [-pi / 2.0, pi / 2.0]
    }
}

/// A quaternion exactly at gimbal lock in `T` (middle angle exactly singular): the inverse of the
/// Bernardes-Viollet permutation with (c, d) = 0 (`at_pi` false) or (a, b) = 0 (`at_pi` true).
fn exact_lock<T: Real>(rng: &mut Rng, seq: EulerSeq, at_pi: bool) -> Quat<T> {
    let (i, j, k, e, proper) = extrinsic_form(seq);
    let s = T::from_f64(rng.range(-1.0, 1.0));
    let t = T::from_f64(rng.range(-1.0, 1.0));
    let e = T::from_f64(e);
    // (w, q_i, q_j, q_k) with every relation exact.
    let (w, qi, qj, qk) = match (proper, at_pi) {
        (true, false) => (s, t, T::ZERO, T::ZERO),
        (true, true) => (T::ZERO, T::ZERO, s, e * t),
        // c = q_j + w = 0, d = e q_k - q_i = 0.
        (false, false) => (s, e * t, -s, t),
        // a = w - q_j = 0, b = q_i + e q_k = 0.
        (false, true) => (s, -(e * t), s, t),
    };
    let mut v = [T::ZERO; 3];
    v[i] = qi;
    v[j] = qj;
    v[k] = qk;
    Quat::new(w, v[0], v[1], v[2])
}

/// Collects (convention, error) pairs and reports the band.
struct Band {
    op: String,
    band: &'static str,
    bound: f64,
    errs: Vec<f64>,
    worst: (f64, String),
}

impl Band {
    fn new(op: String, band: &'static str, bound: f64) -> Self {
        Band {
            op,
            band,
            bound,
            errs: vec![],
            worst: (0.0, String::new()),
        }
    }
    fn push(&mut self, seq: EulerSeq, err: f64, what: impl FnOnce() -> String) {
        assert!(
            !err.is_nan(),
            "{} [{}] {seq}: NaN error",
            self.op,
            self.band
        );
        if err > self.worst.0 {
            self.worst = (err, format!("{seq}: {}", what()));
        }
        self.errs.push(err);
    }
    fn check<T: Real>(self) {
        assert!(
            self.worst.0 <= self.bound,
            "{} [{}, {}]: {:.3} eps > {} at {}",
            self.op,
            self.band,
            type_name::<T>(),
            self.worst.0,
            self.bound,
            self.worst.1
        );
        check_band_of::<T>(&self.op, self.band, self.errs, self.bound);
    }
}

/// The implementation measured: the scalar API, or the batch kernels on one instruction-set path
/// (the batch rows must meet the scalar bounds).
#[derive(Clone, Copy)]
enum Impl {
    Scalar,
    Batch(SimdPath),
}

impl Impl {
    /// The scalar API and every batch path this CPU supports.
    fn all() -> Vec<Impl> {
        let mut v = vec![Impl::Scalar];
        v.extend(
            SimdPath::ALL
                .into_iter()
                .filter(|p| p.is_supported())
                .map(Impl::Batch),
        );
        v
    }
    fn label(self, op: &str) -> String {
        match self {
            Impl::Scalar => op.to_string(),
            Impl::Batch(p) => format!("batch {op} [{p}]"),
        }
    }
    fn run_to_euler<T: Real>(self, seq: EulerSeq, qs: &[Quat<T>]) -> Vec<([T; 3], bool)> {
        match self {
            Impl::Scalar => qs.iter().map(|q| q.to_euler(seq)).collect(),
            Impl::Batch(p) => {
                let rows: Vec<[T; 4]> = qs.iter().map(|q| q.to_wxyz()).collect();
                let mut out = vec![[T::ZERO; 3]; rows.len()];
                let mut flags = vec![false; rows.len()];
                force_path(Some(p)).unwrap();
                let locked =
                    batch::quat_to_euler(&rows, Order::Wxyz, seq, &mut out, Some(&mut flags))
                        .unwrap();
                force_path(None).unwrap();
                assert_eq!(locked, flags.iter().filter(|&&f| f).count());
                out.into_iter().zip(flags).collect()
            }
        }
    }
    fn run_from_euler<T: Real>(self, seq: EulerSeq, angles: &[[T; 3]]) -> Vec<Quat<T>> {
        match self {
            Impl::Scalar => angles.iter().map(|a| Quat::from_euler(seq, *a)).collect(),
            Impl::Batch(p) => {
                let mut out = vec![[T::ZERO; 4]; angles.len()];
                force_path(Some(p)).unwrap();
                batch::euler_to_quat(angles, seq, &mut out, Order::Xyzw).unwrap();
                force_path(None).unwrap();
                out.into_iter().map(Quat::from_xyzw).collect()
            }
        }
    }
}

/// Rows per band: `EULER_N` from the environment, 60 by default.
fn euler_n() -> usize {
    std::env::var("EULER_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60)
}

fn round3<T: Real>(a: [f64; 3]) -> [T; 3] {
    [T::from_f64(a[0]), T::from_f64(a[1]), T::from_f64(a[2])]
}

fn from_euler_bands<T: Real>(imp: Impl) {
    let mut rng = Rng::new(31);
    let pi = std::f64::consts::PI;
    let n = euler_n();
    let op = imp.label("from_euler");
    // 2.5, not the contract's 2: the f64 tail (see ACCURACY.md); f32 works in f64 (near 0.7).
    let bound = 2.5;
    let mut bands = vec![
        Band::new(op.clone(), "uniform", bound),
        Band::new(op.clone(), "near identity", bound),
        Band::new(op.clone(), "near pi", bound),
        Band::new(op.clone(), "gimbal +-1e-9..1e-1", bound),
        Band::new(op, "large angles (|a| <= 100)", bound),
    ];
    for seq in EulerSeq::ALL {
        let mut columns: [Vec<[T; 3]>; 5] = Default::default();
        for _ in 0..n {
            let s = singular(seq)[(rng.next_u64() & 1) as usize];
            let cases: [[f64; 3]; 5] = [
                [rng.range(-pi, pi), rng.range(-pi, pi), rng.range(-pi, pi)],
                [
                    rng.sign() * rng.log_uniform(1e-10, 1e-1),
                    rng.sign() * rng.log_uniform(1e-10, 1e-1),
                    rng.sign() * rng.log_uniform(1e-10, 1e-1),
                ],
                [
                    rng.sign() * (pi - rng.log_uniform(1e-9, 1e-1)),
                    rng.sign() * (pi - rng.log_uniform(1e-9, 1e-1)),
                    rng.sign() * (pi - rng.log_uniform(1e-9, 1e-1)),
                ],
                [
                    rng.range(-pi, pi),
                    s + rng.sign() * rng.log_uniform(1e-9, 1e-1),
                    rng.range(-pi, pi),
                ],
                [
                    rng.range(-100.0, 100.0),
                    rng.range(-100.0, 100.0),
                    rng.range(-100.0, 100.0),
                ],
            ];
            for (column, a) in columns.iter_mut().zip(cases) {
                column.push(round3(a));
            }
        }
        for (band, column) in bands.iter_mut().zip(&columns) {
            for (a, q) in column.iter().zip(imp.run_from_euler(seq, column)) {
                let reference = h_from_euler(seq, &hv(*a));
                band.push(seq, rot_err(q, &reference), || format!("{a:?}"));
            }
        }
    }
    for b in bands {
        b.check::<T>();
    }
}

/// Checks the documented ranges.
fn assert_ranges<T: Real>(a: [T; 3], seq: EulerSeq) {
    let pi = T::PI;
    assert!(a[0] > -pi && a[0] <= pi, "{seq}: first {a:?}");
    assert!(a[2] > -pi && a[2] <= pi, "{seq}: third {a:?}");
    if seq.is_proper() {
        assert!(a[1] >= T::ZERO && a[1] <= pi, "{seq}: middle {a:?}");
    } else {
        assert!(
            a[1] >= -T::FRAC_PI_2 && a[1] <= T::FRAC_PI_2,
            "{seq}: middle {a:?}"
        );
    }
}

fn to_euler_bands<T: Real>(imp: Impl) {
    let mut rng = Rng::new(32);
    let pi = std::f64::consts::PI;
    let n = euler_n();
    let names = [
        "uniform",
        "near identity",
        "near pi",
        "gimbal exact",
        "gimbal +-1e-9..1e-1",
        "norm 1 +- 1e-7..1e-3",
    ];
    let mut middle: Vec<Band> = names
        .iter()
        .map(|b| Band::new(imp.label("to_euler middle angle (abs)"), b, 2.0))
        .collect();
    let mut trip: Vec<Band> = names
        .iter()
        .map(|b| Band::new(imp.label("to_euler round trip"), b, 5.0))
        .collect();
    for seq in EulerSeq::ALL {
        let mut columns: [Vec<Quat<T>>; 6] = Default::default();
        for _ in 0..n {
            let s = singular(seq)[(rng.next_u64() & 1) as usize];
            let delta = if rng.next_u64().is_multiple_of(8) {
                0.0
            } else {
                rng.sign() * rng.log_uniform(1e-9, 1e-1)
            };
            let g = [
                hp(rng.range(-pi, pi)),
                hp(s + delta),
                hp(rng.range(-pi, pi)),
            ];
            let gq = h_from_euler(seq, &g);
            let scale = 1.0 + rng.sign() * rng.log_uniform(1e-7, 1e-3);
            let u = rng.uniform_quat();
            let at_pi = rng.next_u64() & 1 == 1;
            let small = rng.log_uniform(1e-10, 1e-1);
            let near_pi = pi - rng.log_uniform(1e-9, 1e-1);
            let inputs: [Quat<T>; 6] = [
                quat_t(rng.uniform_quat()),
                quat_t(rng.quat_with_angle(small)),
                quat_t(rng.quat_with_angle(near_pi)),
                exact_lock(&mut rng, seq, at_pi),
                quat_t([
                    gq[0].to_f64(),
                    gq[1].to_f64(),
                    gq[2].to_f64(),
                    gq[3].to_f64(),
                ]),
                quat_t([u[0] * scale, u[1] * scale, u[2] * scale, u[3] * scale]),
            ];
            for (column, q) in columns.iter_mut().zip(inputs) {
                column.push(q);
            }
        }
        for (b, column) in columns.iter().enumerate() {
            let out = imp.run_to_euler(seq, column);
            let angles: Vec<[T; 3]> = out.iter().map(|o| o.0).collect();
            let back = imp.run_from_euler(seq, &angles);
            for ((q, (a, locked)), r) in column.iter().zip(&out).zip(back) {
                assert_ranges(*a, seq);
                if b == 3 {
                    assert!(*locked, "{seq}: exact lock not flagged for {q:?}");
                }
                middle[b].push(seq, abs_err(a[1], &h_middle(*q, seq)), || format!("{q:?}"));
                trip[b].push(seq, rot_err(r, &hq(*q)), || format!("{q:?} -> {a:?}"));
            }
        }
    }
    for b in middle.into_iter().chain(trip) {
        b.check::<T>();
    }
}

/// [`from_euler_bands`] of every implementation.
fn from_euler_all<T: Real>() {
    Impl::all().into_iter().for_each(from_euler_bands::<T>);
}

/// [`to_euler_bands`] of every implementation.
fn to_euler_all<T: Real>() {
    Impl::all().into_iter().for_each(to_euler_bands::<T>);
}

typed_tests!(euler_from_f32, euler_from_f64 => from_euler_all);
typed_tests!(euler_to_f32, euler_to_f64 => to_euler_all);
