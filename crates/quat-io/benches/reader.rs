//! The TUM reader's throughput (MB/s of text, file in the page cache), on 1 and 2 threads, beside
//! the `csv` crate with `str::parse` doing the same job (times as f64: not even exact).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use quat_io::{Format, ReadOptions, Reader};
use std::hint::black_box;
use std::io::Write;

const ROWS: usize = 200_000;

fn tum_file() -> tempfile::NamedTempFile {
    let mut f = tempfile::NamedTempFile::new().unwrap();
    let mut s = String::new();
    s.push_str("# timestamp tx ty tz qx qy qz qw\n");
    for i in 0..ROWS {
        let a = i as f64 * 1e-3;
        let (sn, cs) = a.sin_cos();
        s.push_str(&format!(
            "{}.{:06} {} {} {} {} {} {} {}\n",
            1_305_031_102 + i / 100,
            (i % 100) * 10_000 + 7,
            a * 1.3,
            -a,
            0.5 + a / 7.0,
            sn * 0.6,
            0.0,
            sn * 0.8,
            cs
        ));
    }
    f.write_all(s.as_bytes()).unwrap();
    f
}

fn rows_of(path: &str) -> usize {
    Reader::open(path, &ReadOptions::new(Format::Tum))
        .unwrap()
        .map(|c| c.unwrap().len())
        .sum()
}

fn csv_baseline(path: &str) -> usize {
    let mut r = csv::ReaderBuilder::new()
        .delimiter(b' ')
        .has_headers(false)
        .comment(Some(b'#'))
        .from_path(path)
        .unwrap();
    let mut n = 0;
    let mut rec = csv::StringRecord::new();
    while r.read_record(&mut rec).unwrap() {
        let v: Vec<f64> = rec.iter().map(|f| f.parse::<f64>().unwrap()).collect();
        black_box(v);
        n += 1;
    }
    n
}

fn reader(c: &mut Criterion) {
    let f = tum_file();
    let path = f.path().to_string_lossy().into_owned();
    let bytes = std::fs::metadata(&path).unwrap().len();
    let mut g = c.benchmark_group("read_tum");
    g.throughput(Throughput::Bytes(bytes));
    g.sample_size(20);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("quat_io_{threads}_threads"), |b| {
            b.iter(|| assert_eq!(pool.install(|| rows_of(&path)), ROWS))
        });
    }
    g.bench_function("csv_crate_str_parse", |b| {
        b.iter(|| assert_eq!(csv_baseline(&path), ROWS))
    });
    g.finish();
}

criterion_group!(benches, reader);
criterion_main!(benches);
