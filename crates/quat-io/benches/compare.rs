//! `compare` on in-memory trajectories of 1e5 and 1e6 poses at 100 Hz (a smooth drive, the
//! estimate a moved and noisy copy 3 ms late): interpolate + se3 + APE, and the same with RPE over
//! 1 frame; the nearest association alone. Run with `cargo bench -p quat-io --bench compare`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use quat_core::Quat;
use quat_io::compare::{associate, compare, CompareOptions, RpeOptions, Sync, Trajectory};
use std::hint::black_box;

fn pair(n: usize) -> (Trajectory, Trajectory) {
    let (mut t, mut p, mut q, mut pe, mut qe, mut te) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let turn = Quat::from_axis_angle([0.2, -0.3, 1.0], 0.8);
    for k in 0..n {
        let s = k as f64 * 0.01;
        t.push(k as i64 * 10_000_000);
        te.push(k as i64 * 10_000_000 - 3_000_000);
        let pos = [
            40.0 * (0.05 * s).sin() + 3.0 * s,
            25.0 * (0.07 * s).cos(),
            2.0 * (0.3 * s).sin(),
        ];
        let r = Quat::from_rotvec([0.2 * (0.9 * s).sin(), 0.15 * (1.3 * s).cos(), 0.05 * s]);
        p.push(pos);
        q.push(r.to_wxyz());
        let w = (k as f64 * 1.7).sin() * 0.01;
        let m = turn.rotate(pos);
        pe.push([m[0] + 5.0 + w, m[1] - w, m[2] + 1.0]);
        qe.push((turn * r * Quat::from_rotvec([w, 0.0, -w])).to_wxyz());
    }
    (
        Trajectory::new("reference", t, p, q).unwrap(),
        Trajectory::new("estimate", te, pe, qe).unwrap(),
    )
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("compare");
    g.sample_size(10);
    for n in [100_000usize, 1_000_000] {
        let (r, e) = pair(n);
        g.throughput(Throughput::Elements(n as u64));
        let ape = CompareOptions::default();
        g.bench_with_input(BenchmarkId::new("interpolate_se3_ape", n), &n, |b, _| {
            b.iter(|| black_box(compare(&r, &e, &ape).unwrap().ape_trans.rmse))
        });
        let both = CompareOptions {
            rpe: Some(RpeOptions::default()),
            ..Default::default()
        };
        g.bench_with_input(
            BenchmarkId::new("interpolate_se3_ape_rpe", n),
            &n,
            |b, _| b.iter(|| black_box(compare(&r, &e, &both).unwrap().ape_trans.rmse)),
        );
        g.bench_with_input(BenchmarkId::new("associate_nearest", n), &n, |b, _| {
            b.iter(|| {
                black_box(
                    associate(&r, &e, Sync::Nearest, 10_000_000, None, 0)
                        .unwrap()
                        .len(),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
