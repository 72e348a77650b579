//! quat-io's compare: association rules, alignment, APE/RPE against direct transcriptions of
//! evo's definitions, the KITTI devkit's calcSequenceErrors, the offset estimate, bad input.

use quat_core::align::Similarity;
use quat_core::{Quat, Rigid, Vocab};
use quat_io::compare::{
    self, associate, compare, estimate_offset, rpe_pairs, segments, Align, AlignOn, CompareOptions,
    DeltaUnit, RpeOptions, Sync, Trajectory,
};

/// A smooth 3D drive: about `n` poses at `hz`, a wavy loop of a few hundred metres turning
/// about all three axes.
fn drive(n: usize, hz: f64) -> Trajectory {
    let step = (1e9 / hz) as i64;
    let t: Vec<i64> = (0..n as i64).map(|k| 1_000_000_000 + k * step).collect();
    let mut p = vec![];
    let mut q = vec![];
    for k in 0..n {
        let s = k as f64 / hz;
        p.push([
            40.0 * (0.05 * s).sin() + 3.0 * s,
            25.0 * (0.07 * s).cos(),
            2.0 * (0.3 * s).sin(),
        ]);
        let r = Quat::from_rotvec([
            0.2 * (0.9 * s).sin(),
            0.15 * (1.3 * s).cos(),
            0.05 * s + 0.4 * (0.5 * s).sin(),
        ]);
        q.push(r.to_wxyz());
    }
    Trajectory::new("reference", t, p, q).unwrap()
}

/// `traj` moved by `t` with a small deterministic wobble of `noise` metres / radians.
fn moved(traj: &Trajectory, t: Similarity<f64>, noise: f64, name: &str) -> Trajectory {
    let (mut p, mut q) = (vec![], vec![]);
    for i in 0..traj.len() {
        let w = (i as f64 * 1.7).sin() * noise;
        let pose = t.transform_pose(traj.pose(i));
        let wob = Quat::from_rotvec([w, -0.5 * w, 0.3 * w]);
        q.push((pose.rotation * wob).to_wxyz());
        p.push([
            pose.translation[0] + w,
            pose.translation[1] - w,
            pose.translation[2] + 0.5 * w,
        ]);
    }
    Trajectory::new(name, traj.t.clone(), p, q).unwrap()
}

fn sim(axis: [f64; 3], angle: f64, t: [f64; 3], s: f64) -> Similarity<f64> {
    Similarity {
        rigid: Rigid::new(Quat::from_axis_angle(axis, angle), t),
        scale: s,
    }
}

#[test]
fn se3_and_sim3_undo_a_known_transform() {
    let r = drive(2000, 10.0);
    let truth = sim([0.3, -1.0, 0.5], 1.2, [100.0, -50.0, 3.0], 1.0);
    let e = moved(&r, truth, 0.0, "estimate");
    let c = compare(
        &r,
        &e,
        &CompareOptions {
            sync: Sync::Index,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(c.pairs.len(), 2000);
    assert!(c.ape_trans.max < 1e-9, "{:?}", c.ape_trans);
    assert!(c.ape_rot.max < 1e-9);
    // The alignment is the inverse of the truth.
    let back = c.alignment.rigid * truth.rigid;
    assert!(back.rotation.angle() < 1e-12);
    let scaled = moved(
        &r,
        sim([1.0, 0.0, 0.0], -0.4, [1e5, 2e5, -10.0], 0.37),
        0.0,
        "est",
    );
    let opts = CompareOptions {
        sync: Sync::Index,
        align: Align::Sim3,
        ..Default::default()
    };
    let c = compare(&r, &scaled, &opts).unwrap();
    assert!((c.alignment.scale * 0.37 - 1.0).abs() < 1e-12);
    assert!(c.ape_trans.max < 1e-8, "{:?}", c.ape_trans);
}

#[test]
fn yaw_alignment_and_align_on_a_part() {
    let r = drive(1000, 10.0);
    let e = moved(
        &r,
        sim([0.0, 0.0, 1.0], 2.5, [4.0, 5.0, 6.0], 1.0),
        0.0,
        "estimate",
    );
    let opts = CompareOptions {
        sync: Sync::Index,
        align: Align::Yaw,
        ..Default::default()
    };
    let c = compare(&r, &e, &opts).unwrap();
    assert!(c.ape_trans.max < 1e-9);
    // A window of pairs: the fit uses only those.
    let opts = CompareOptions {
        sync: Sync::Index,
        align_on: AlignOn::Window(100, 200),
        ..Default::default()
    };
    let c = compare(&r, &e, &opts).unwrap();
    assert_eq!(c.aligned_on, 100);
    assert!(c.ape_trans.max < 1e-8);
    let opts = CompareOptions {
        sync: Sync::Index,
        align: Align::Origin,
        ..Default::default()
    };
    let c = compare(&r, &e, &opts).unwrap();
    assert!(c.ape_trans.max < 1e-9 && c.ape.trans[0] < 1e-12);
}

#[test]
fn nearest_follows_evo_rules() {
    let r = drive(10, 10.0);
    // Reference every 100 ms from 1 s; estimate stamps between them.
    let et = vec![
        1_050_000_000,
        1_120_000_000,
        1_200_000_001,
        1_400_000_000,
        2_000_000_000,
    ];
    let n = et.len();
    let e = Trajectory::new("estimate", et, r.p[..n].to_vec(), r.q[..n].to_vec()).unwrap();
    let a = associate(&r, &e, Sync::Nearest, 50_000_000, None, 0).unwrap();
    // 1.05: tie between 1.0 and 1.1 -> the earlier; 1.12 -> 1.1; 1.200000001 -> 1.2; 1.4 -> 1.4;
    // 2.0: 0.1 s from the last reference stamp (1.9), left out.
    assert_eq!(a.est_index, vec![0, 1, 2, 3]);
    assert_eq!(
        a.reference.t,
        vec![1_000_000_000, 1_100_000_000, 1_200_000_000, 1_400_000_000]
    );
    assert_eq!(a.max_abs_dt_ns, 50_000_000);
    assert_eq!(a.unmatched, 1);
    // The shorter log is walked: with a longer estimate, every reference stamp finds one.
    let long = drive(40, 40.0);
    let a = associate(&r, &long, Sync::Nearest, 1_000_000, None, 0).unwrap();
    assert_eq!(a.len(), 10);
    assert_eq!(a.est_index, (0..10).map(|k| 4 * k).collect::<Vec<_>>());
}

#[test]
fn interpolation_counts_gaps_and_outside_stamps() {
    let mut r = drive(20, 10.0);
    // A 1 s hole after row 9.
    for k in 10..20 {
        r.t[k] += 1_000_000_000;
    }
    let et: Vec<i64> = (0..30).map(|k| 950_000_000 + k * 100_000_000).collect();
    let e = Trajectory::new(
        "estimate",
        et.clone(),
        vec![[0.0; 3]; 30],
        vec![[1.0, 0.0, 0.0, 0.0]; 30],
    )
    .unwrap();
    let a = associate(&r, &e, Sync::Interpolate, 0, Some(200_000_000), 0).unwrap();
    // 0.95 is before the reference; 1.95 .. 2.95 lie in the hole.
    assert_eq!(a.unmatched, 1);
    assert_eq!(a.in_gaps, 11);
    assert_eq!(a.len(), 18);
    // Halfway between two keys: the mean of the positions, the slerp midpoint.
    let k = a.est_index.iter().position(|&i| i == 1).unwrap();
    let mid = |i: usize| (r.p[0][i] + r.p[1][i]) / 2.0;
    assert!((0..3).all(|i| (a.reference.p[k][i] - mid(i)).abs() < 1e-12));
    let half = Quat::from_wxyz(r.q[0]).slerp(Quat::from_wxyz(r.q[1]), 0.5);
    assert!(Quat::from_wxyz(a.reference.q[k]).angle_between(half) < 1e-15);
}

/// evo 1.38's `filter_pairs_by_path`, transcribed loop for loop.
fn evo_path_pairs(p: &[[f64; 3]], delta: f64, tol: f64, all: bool) -> Vec<(usize, usize)> {
    let norm = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    if all {
        let mut d = vec![0.0];
        for i in 1..p.len() {
            d.push(d[i - 1] + norm(p[i], p[i - 1]));
        }
        let mut out = vec![];
        for i in 0..d.len() - 1 {
            let here: Vec<f64> = d[i + 1..]
                .iter()
                .map(|x| (x - d[i] - delta).abs())
                .collect();
            let mut c = 0;
            for (k, v) in here.iter().enumerate() {
                if *v < here[c] {
                    c = k;
                }
            }
            if here[c] <= tol {
                out.push((i, c + i + 1));
            }
        }
        out
    } else {
        let (mut ids, mut prev, mut path) = (vec![0], p[0], 0.0);
        for (i, &cur) in p.iter().enumerate().skip(1) {
            path += norm(cur, prev);
            prev = cur;
            if path >= delta {
                ids.push(i);
                path = 0.0;
            }
        }
        ids.windows(2).map(|w| (w[0], w[1])).collect()
    }
}

#[test]
fn rpe_pairs_match_evo_filters() {
    let r = drive(600, 10.0);
    for all in [false, true] {
        let opts = RpeOptions {
            delta: 5.0,
            unit: DeltaUnit::Metres,
            all_pairs: all,
            rel_tol: 0.1,
        };
        assert_eq!(
            rpe_pairs(&r, &opts).unwrap(),
            evo_path_pairs(&r.p, 5.0, 0.5, all),
            "all={all}"
        );
    }
    let f = RpeOptions {
        delta: 7.0,
        ..Default::default()
    };
    let pairs = rpe_pairs(&r, &f).unwrap();
    assert_eq!(pairs[0], (0, 7));
    assert_eq!(pairs.len(), 599 / 7);
    let f = RpeOptions {
        all_pairs: true,
        ..f
    };
    assert_eq!(rpe_pairs(&r, &f).unwrap().len(), 593);
    // Degrees: evo 1.38's filter_pairs_by_angle, the relative angles of consecutive poses
    // summed, in radians.
    let q: Vec<Quat<f64>> = r.q.iter().map(|&q| Quat::from_wxyz(q)).collect();
    let (mut want, mut start, mut acc) = (vec![], 0, 0.0);
    for (i, w) in q.windows(2).enumerate() {
        acc += (w[0].conjugate() * w[1]).angle();
        if acc >= 10f64.to_radians() {
            want.push((start, i + 1));
            acc = 0.0;
            start = i + 1;
        }
    }
    assert!(want.len() > 2);
    let d = RpeOptions {
        delta: 10.0,
        unit: DeltaUnit::Degrees,
        ..Default::default()
    };
    assert_eq!(rpe_pairs(&r, &d).unwrap(), want);
    let none = RpeOptions {
        delta: 1e6,
        unit: DeltaUnit::Metres,
        ..Default::default()
    };
    let msg = rpe_pairs(&r, &none).unwrap_err().to_string();
    assert!(msg.contains("gives no pairs"), "{msg}");
    let wide = RpeOptions {
        delta: 200.0,
        unit: DeltaUnit::Degrees,
        ..Default::default()
    };
    let msg = rpe_pairs(&r, &wide).unwrap_err().to_string();
    assert!(msg.contains("between 0 and 180"), "{msg}");
}

/// 4x4 homogeneous matrices, the devkit's arithmetic.
type M4 = [[f64; 4]; 4];

fn mat(p: Rigid<f64>) -> M4 {
    p.to_homogeneous()
}

fn mul(a: &M4, b: &M4) -> M4 {
    let mut r = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            r[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

fn inv(a: &M4) -> M4 {
    // Rigid inverse: [R^T, -R^T t].
    let mut r = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
        r[i][3] = -(0..3).map(|k| a[k][i] * a[k][3]).sum::<f64>();
    }
    r[3][3] = 1.0;
    r
}

/// The devkit's calcSequenceErrors, transcribed: (first, len, r_err, t_err).
fn devkit(gt: &[M4], res: &[M4]) -> Vec<(usize, f64, f64, f64)> {
    let mut dist: Vec<f32> = vec![0.0];
    for i in 1..gt.len() {
        let (a, b) = (&gt[i - 1], &gt[i]);
        let (dx, dy, dz) = (a[0][3] - b[0][3], a[1][3] - b[1][3], a[2][3] - b[2][3]);
        dist.push((dist[i - 1] as f64 + (dx * dx + dy * dy + dz * dz).sqrt()) as f32);
    }
    let mut err = vec![];
    let mut first = 0;
    while first < gt.len() {
        for len in [100.0f32, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0] {
            let Some(last) = (first..dist.len()).find(|&i| dist[i] > dist[first] + len) else {
                continue;
            };
            let dg = mul(&inv(&gt[first]), &gt[last]);
            let dr = mul(&inv(&res[first]), &res[last]);
            let e = mul(&inv(&dr), &dg);
            let d = 0.5 * (e[0][0] + e[1][1] + e[2][2] - 1.0);
            let r_err = d.clamp(-1.0, 1.0).acos();
            let t_err = (e[0][3] * e[0][3] + e[1][3] * e[1][3] + e[2][3] * e[2][3]).sqrt();
            err.push((first, len as f64, r_err / len as f64, t_err / len as f64));
        }
        first += 10;
    }
    err
}

#[test]
fn kitti_segments_match_the_devkit() {
    let r = drive(4000, 10.0);
    // A drifting estimate: error growing along the path.
    let mut e = r.clone();
    for i in 0..e.len() {
        let drift = i as f64 * 1e-4;
        e.p[i] = [
            e.p[i][0] * (1.0 + 0.01 * drift),
            e.p[i][1] + drift,
            e.p[i][2],
        ];
        e.q[i] = (Quat::from_wxyz(e.q[i]) * Quat::from_rotvec([0.0, 0.0, drift * 0.01])).to_wxyz();
    }
    let ours = segments(&r, &e);
    let gt: Vec<M4> = (0..r.len()).map(|i| mat(r.pose(i))).collect();
    let res: Vec<M4> = (0..e.len()).map(|i| mat(e.pose(i))).collect();
    let theirs = devkit(&gt, &res);
    assert!(!theirs.is_empty());
    assert_eq!(ours.errors.len(), theirs.len());
    for (o, t) in ours.errors.iter().zip(&theirs) {
        assert_eq!((o.first, o.len_m), (t.0, t.1));
        assert!((o.t_err - t.3).abs() <= 1e-10 * t.3, "{o:?} {t:?}");
        // acos of the trace carries about 1e-8 rad of rounding; ours is exact to a few eps.
        assert!((o.r_err - t.2).abs() <= 3e-8 / o.len_m, "{o:?} {t:?}");
    }
    let mean_t: f64 = theirs.iter().map(|t| t.3).sum::<f64>() / theirs.len() as f64;
    assert!((ours.t_err_percent - 100.0 * mean_t).abs() < 1e-10 * ours.t_err_percent);
    assert!(
        (ours.r_err_deg_per_100m - ours.r_err_rad_per_m * 18000.0 / std::f64::consts::PI).abs()
            < 1e-12
    );
}

#[test]
fn rpe_is_the_relative_error_of_relative_poses() {
    let r = drive(300, 10.0);
    let e = moved(
        &r,
        sim([0.0, 1.0, 0.0], 0.3, [1.0, 2.0, 3.0], 1.0),
        0.01,
        "estimate",
    );
    let opts = CompareOptions {
        sync: Sync::Index,
        align: Align::None,
        rpe: Some(RpeOptions {
            delta: 3.0,
            ..Default::default()
        }),
        ..Default::default()
    };
    let c = compare(&r, &e, &opts).unwrap();
    let rp = c.rpe.unwrap();
    for (k, (&i, &j)) in rp.i.iter().zip(&rp.j).enumerate() {
        let q = mul(&inv(&mat(r.pose(i))), &mat(r.pose(j)));
        let p = mul(&inv(&mat(e.pose(i))), &mat(e.pose(j)));
        let m = mul(&inv(&q), &p);
        let t = (m[0][3].powi(2) + m[1][3].powi(2) + m[2][3].powi(2)).sqrt();
        assert!((rp.trans[k] - t).abs() < 1e-12);
        let d = (0.5 * (m[0][0] + m[1][1] + m[2][2] - 1.0))
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        assert!((rp.rot_deg[k] - d).abs() < 1e-5);
    }
    assert_eq!(c.rpe_trans.unwrap().count, rp.i.len());
}

#[test]
fn the_offset_of_a_shifted_log_is_found_below_a_millisecond() {
    let r = drive(6000, 100.0);
    for shift in [123_456_789i64, -40_000_000, 3_300_000] {
        let mut e = r.clone();
        e.name = "estimate".into();
        for t in e.t.iter_mut() {
            *t -= shift;
        }
        let o = estimate_offset(&r, &e, 0, 1_000_000_000).unwrap();
        assert!((o.offset_ns - shift).abs() < 1_000_000, "{shift}: {o:?}");
        assert!(o.confidence > 0.99, "{o:?}");
        let c = compare(
            &r,
            &e,
            &CompareOptions {
                estimate_offset: true,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(c.offset_ns, o.offset_ns);
        assert!(c.ape_trans.rmse < 0.01, "{:?}", c.ape_trans);
    }
}

#[test]
fn bad_input_is_one_line() {
    let r = drive(50, 10.0);
    let mut late = r.clone();
    late.name = "estimate".into();
    for t in late.t.iter_mut() {
        *t += 100_000_000_000;
    }
    let msg = compare(&r, &late, &CompareOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("no time overlap")
            && msg.contains("[101, 105.9] s")
            && msg.contains("[1, 5.9] s"),
        "{msg}"
    );
    let mut off = r.clone();
    off.name = "estimate".into();
    for t in off.t.iter_mut() {
        *t += 50_000_000;
    }
    let opts = CompareOptions {
        sync: Sync::Nearest,
        max_diff_ns: 10_000_000,
        ..Default::default()
    };
    let msg = compare(&r, &off, &opts).unwrap_err().to_string();
    assert!(
        msg.contains("least |dt| is 0.05 s") && msg.contains("estimate_offset"),
        "{msg}"
    );
    let two = Trajectory::new(
        "estimate",
        r.t[..2].to_vec(),
        r.p[..2].to_vec(),
        r.q[..2].to_vec(),
    )
    .unwrap();
    let msg = compare(
        &r,
        &two,
        &CompareOptions {
            sync: Sync::Index,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("2 pairs to align, at least 3 needed"), "{msg}");
    let mut line = r.clone();
    for (i, p) in line.p.iter_mut().enumerate() {
        *p = [i as f64, 2.0 * i as f64, 0.0];
    }
    let msg = compare(
        &line,
        &line,
        &CompareOptions {
            sync: Sync::Index,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("collinear") && !msg.contains('\n'), "{msg}");
    let msg = Sync::parse("closest").unwrap_err().to_string();
    assert_eq!(
        msg,
        "unknown association \"closest\"; choose nearest, index or interpolate"
    );
    assert_eq!(DeltaUnit::parse("m").unwrap(), DeltaUnit::Metres);
    let msg = Trajectory::new(
        "x",
        vec![2, 1],
        vec![[0.0; 3]; 2],
        vec![[1.0, 0.0, 0.0, 0.0]; 2],
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("row 1: the stamp goes backwards"), "{msg}");
}

#[test]
fn files_compare_as_in_memory() {
    let dir = tempfile::tempdir().unwrap();
    let r = drive(200, 10.0);
    let e = moved(
        &r,
        sim([1.0, 1.0, 0.0], 0.2, [5.0, 0.0, 0.0], 1.0),
        0.02,
        "estimate",
    );
    let write = |traj: &Trajectory, name: &str| {
        let path = dir.path().join(name);
        let mut s = String::new();
        for i in 0..traj.len() {
            let (p, q) = (traj.p[i], traj.q[i]);
            s += &format!(
                "{}.{:09} {:?} {:?} {:?} {:?} {:?} {:?} {:?}\n",
                traj.t[i] / 1_000_000_000,
                traj.t[i] % 1_000_000_000,
                p[0],
                p[1],
                p[2],
                q[1],
                q[2],
                q[3],
                q[0]
            );
        }
        std::fs::write(&path, s).unwrap();
        path.to_string_lossy().into_owned()
    };
    let input = |path: String| compare::Input {
        path,
        read: quat_io::ReadOptions::new(quat_io::Format::Tum),
        meaning: Default::default(),
        invalid: Default::default(),
    };
    let (rp, ep) = (write(&r, "ref.tum"), write(&e, "est.tum"));
    let opts = CompareOptions {
        sync: Sync::Nearest,
        rpe: Some(RpeOptions::default()),
        ..Default::default()
    };
    let from_files = compare::compare_files(&input(rp.clone()), &input(ep.clone()), &opts).unwrap();
    let r2 = Trajectory { name: rp, ..r };
    let e2 = Trajectory { name: ep, ..e };
    let in_memory = compare(&r2, &e2, &opts).unwrap();
    assert_eq!(from_files.pairs.len(), 200);
    assert!((from_files.ape_trans.rmse - in_memory.ape_trans.rmse).abs() < 1e-12);
    assert!((from_files.rpe_rot.unwrap().mean - in_memory.rpe_rot.unwrap().mean).abs() < 1e-9);
}

#[test]
fn a_check_between_the_stages_stops_the_comparison() {
    let r = drive(300, 10.0);
    let mut calls = 0;
    let stopped = compare::compare_checked(&r, &r, &CompareOptions::default(), &mut || {
        calls += 1;
        if calls == 2 {
            Err(quat_io::Error::Stopped)
        } else {
            Ok(())
        }
    });
    assert!(matches!(stopped, Err(quat_io::Error::Stopped)));
    assert_eq!(calls, 2);
    let mut all = 0;
    let done = compare::compare_checked(&r, &r, &CompareOptions::default(), &mut || {
        all += 1;
        Ok(())
    });
    // The defaults: no offset estimate, no RPE, no segments; a check after the association,
    // the alignment and the APE.
    assert!(done.is_ok() && all == 3, "{all} checks");
}
