//! quat-core batch kernels beside loops over glam, nalgebra, ultraviolet (wide) and
//! quaternion-core, and the memory floor, for every operation at N = 1, 4096 and 1_000_000, f32
//! and f64. Benchmark ids are `op/type/N/impl`; `scripts/bench_results.py` turns criterion's
//! output into `benches/RESULTS.md`.
//!
//! Settings: the default is the full run (about 10 minutes). `QUAT_BENCH_QUICK=1` gives short
//! settings for a noisy look on a shared machine; `QUAT_BENCH_PATHS=1` adds quat-core on every
//! other SIMD path the CPU supports (`ours@baseline`, `ours@avx2+fma`). Criterion's own flags (`--warm-up-time`,
//! `--measurement-time`, a filter such as `compose/f64`) override both.

use std::hint::black_box;
use std::mem::size_of;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, Criterion, SamplingMode, Throughput,
};
use quat_benches::data::{
    angles, fractions, matrices, quats, resample_times, rotvecs, vecs, walk_quats,
};
use quat_benches::{memory_floor, Float, Named, M, Q, V};
use quat_core::batch::{force_path, SimdPath};

const SIZES: [usize; 3] = [1, 4096, 1_000_000];

/// `QUAT_BENCH_PATHS=1`: also time ours on every other supported SIMD path.
fn all_paths() -> bool {
    std::env::var_os("QUAT_BENCH_PATHS").is_some_and(|v| v != "0")
}

fn quick() -> bool {
    std::env::var_os("QUAT_BENCH_QUICK").is_some_and(|v| v != "0")
}

/// (warm-up s, measurement s, samples)
fn settings() -> (f64, f64, usize) {
    if quick() {
        (0.1, 0.3, 10)
    } else {
        (0.3, 0.7, 20)
    }
}

fn config() -> Criterion {
    let (w, m, s) = settings();
    write_run_info(w, m, s);
    Criterion::default()
        .warm_up_time(Duration::from_secs_f64(w))
        .measurement_time(Duration::from_secs_f64(m))
        .sample_size(s)
        .nresamples(10_000)
        .without_plots()
}

/// Writes `<target>/criterion/quat-benches-run.json`: the SIMD path of the kernels and the
/// settings, for the results script.
fn write_run_info(w: f64, m: f64, s: usize) {
    let Ok(exe) = std::env::current_exe() else {
        return;
    };
    // <target>/release/deps/ops-<hash>
    let Some(target) = exe.ancestors().nth(3) else {
        return;
    };
    let dir = std::env::var_os("CRITERION_HOME")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| target.join("criterion"));
    let _ = std::fs::create_dir_all(&dir);
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = format!(
        "{{\"active_path\": \"{}\", \"quick\": {}, \"warm_up_s\": {w}, \"measurement_s\": {m}, \
         \"samples\": {s}, \"large_n_samples\": 10, \"unix_time\": {secs}, \"args\": \"{}\"}}\n",
        quat_core::batch::active_path().name(),
        quick(),
        args.join(" ").replace('\\', "\\\\").replace('"', "\\\"")
    );
    let _ = std::fs::write(dir.join("quat-benches-run.json"), json);
}

fn group<'a>(c: &'a mut Criterion, op: &str, ty: &str, n: usize) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(format!("{op}/{ty}/{n}"));
    g.throughput(Throughput::Elements(n as u64));
    if n >= 100_000 {
        // One call takes milliseconds: equal iteration counts per sample, the minimum of samples.
        g.sampling_mode(SamplingMode::Flat);
        g.sample_size(10);
    }
    g
}

/// The memory floor of a kernel reading `read` bytes and writing `write` bytes.
fn floor(g: &mut BenchmarkGroup<'_, WallTime>, read: usize, write: usize) {
    let src: Vec<u8> = (0..read).map(|i| (i * 31 + 7) as u8).collect();
    let mut dst = vec![1u8; write];
    g.bench_function("memcpy", |b| {
        b.iter(|| black_box(memory_floor(black_box(&src), black_box(&mut dst))))
    });
}

fn run<F: Copy>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    impls: Named<F>,
    mut bench: impl FnMut(&mut criterion::Bencher<'_>, F),
) {
    for (name, f) in impls {
        if name == "ours" && all_paths() {
            // Every other supported SIMD path too, as `ours@<path>`.
            let active = quat_core::batch::active_path();
            for p in SimdPath::ALL {
                if p.is_supported() && p != active {
                    force_path(Some(p)).unwrap();
                    g.bench_function(format!("ours@{}", p.name()), |b| bench(b, f));
                }
            }
            force_path(None).unwrap();
        }
        g.bench_function(name, |b| bench(b, f));
    }
}

fn zq<T: Float>(n: usize) -> Vec<Q<T>> {
    vec![[T::ZERO; 4]; n]
}
fn zv<T: Float>(n: usize) -> Vec<V<T>> {
    vec![[T::ZERO; 3]; n]
}
fn zm<T: Float>(n: usize) -> Vec<M<T>> {
    vec![[T::ZERO; 9]; n]
}

fn ops<T: Float>(c: &mut Criterion) {
    let t = T::NAME;
    let s = size_of::<T>();
    for n in SIZES {
        let qa = quats::<T>(n, 1);
        let qb = quats::<T>(n, 2);
        let v = vecs::<T>(n, 3);

        let mut g = group(c, "compose", t, n);
        let mut o = zq::<T>(n);
        run(&mut g, T::impls().compose, |b, f| {
            b.iter(|| f(black_box(&qa), black_box(&qb), black_box(&mut o)))
        });
        floor(&mut g, 8 * s * n, 4 * s * n);
        g.finish();

        let mut g = group(c, "rotate", t, n);
        let mut o = zv::<T>(n);
        run(&mut g, T::impls().rotate, |b, f| {
            b.iter(|| f(black_box(&qa), black_box(&v), black_box(&mut o)))
        });
        floor(&mut g, 7 * s * n, 3 * s * n);
        g.finish();

        let mut g = group(c, "rotate_by_one", t, n);
        let mut o = zv::<T>(n);
        run(&mut g, T::impls().rotate_by_one, |b, f| {
            b.iter(|| f(black_box(qa[0]), black_box(&v), black_box(&mut o)))
        });
        floor(&mut g, 3 * s * n, 3 * s * n);
        g.finish();

        let mut g = group(c, "quat_to_matrix", t, n);
        let mut o = zm::<T>(n);
        run(&mut g, T::impls().quat_to_matrix, |b, f| {
            b.iter(|| f(black_box(&qa), black_box(&mut o)))
        });
        floor(&mut g, 4 * s * n, 9 * s * n);
        g.finish();

        let m = matrices::<T>(n, 4);
        let mut g = group(c, "matrix_to_quat", t, n);
        let mut o = zq::<T>(n);
        run(&mut g, T::impls().matrix_to_quat, |b, f| {
            b.iter(|| f(black_box(&m), black_box(&mut o)))
        });
        floor(&mut g, 9 * s * n, 4 * s * n);
        g.finish();
        drop(m);

        for (op, impls) in [
            ("quat_to_euler_zyx", T::impls().quat_to_euler_zyx),
            ("quat_to_euler_zyz", T::impls().quat_to_euler_zyz),
            ("quat_to_rotvec", T::impls().quat_to_rotvec),
        ] {
            let mut g = group(c, op, t, n);
            let mut o = zv::<T>(n);
            run(&mut g, impls, |b, f| {
                b.iter(|| f(black_box(&qa), black_box(&mut o)))
            });
            floor(&mut g, 4 * s * n, 3 * s * n);
            g.finish();
        }

        for (op, impls, input) in [
            (
                "euler_to_quat_zyx",
                T::impls().euler_to_quat_zyx,
                angles::<T>(n, 5),
            ),
            (
                "rotvec_to_quat",
                T::impls().rotvec_to_quat,
                rotvecs::<T>(n, 6),
            ),
        ] {
            let mut g = group(c, op, t, n);
            let mut o = zq::<T>(n);
            run(&mut g, impls, |b, f| {
                b.iter(|| f(black_box(&input), black_box(&mut o)))
            });
            floor(&mut g, 3 * s * n, 4 * s * n);
            g.finish();
        }

        let tt = fractions::<T>(n, 7);
        let mut g = group(c, "slerp", t, n);
        let mut o = zq::<T>(n);
        run(&mut g, T::impls().slerp, |b, f| {
            b.iter(|| {
                f(
                    black_box(&qa),
                    black_box(&qb),
                    black_box(&tt),
                    black_box(&mut o),
                )
            })
        });
        floor(&mut g, 9 * s * n, 4 * s * n);
        g.finish();

        // n output rows from n + 1 keyframes.
        let keys = walk_quats::<T>(n + 1, 8);
        let (times, queries) = resample_times(n + 1, n, 9);
        let mut g = group(c, "resample", t, n);
        let mut o = zq::<T>(n);
        run(&mut g, T::impls().resample, |b, f| {
            b.iter(|| {
                f(
                    black_box(&times),
                    black_box(&keys),
                    black_box(&queries),
                    black_box(&mut o),
                )
            })
        });
        floor(&mut g, (4 * s + 8) * (n + 1) + 8 * n, 4 * s * n);
        g.finish();

        for (op, impls, input) in [
            ("unflip", T::impls().unflip, &keys[..n]),
            ("normalize", T::impls().normalize, &qa[..]),
        ] {
            let mut g = group(c, op, t, n);
            let mut o = zq::<T>(n);
            run(&mut g, impls, |b, f| {
                b.iter(|| f(black_box(input), black_box(&mut o)))
            });
            floor(&mut g, 4 * s * n, 4 * s * n);
            g.finish();
        }
    }
}

fn all(c: &mut Criterion) {
    ops::<f32>(c);
    ops::<f64>(c);
}

criterion_group! {
    name = benches;
    config = config();
    targets = all
}
criterion_main!(benches);
