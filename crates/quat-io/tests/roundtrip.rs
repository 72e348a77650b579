//! Round trips through every format, exact times at the int64 edges, block and thread independence.

mod common;

use common::{file, read_all, small_blocks};
use quat_io::pipeline::{self, ConvertOptions, Meaning, Output};
use quat_io::Vocab;
use quat_io::{Format, Layout, LogWriter, ReadOptions, Repr, Rot, TimeUnit};

fn rows(n: usize) -> (Vec<i64>, Vec<[f64; 4]>, Vec<[f64; 3]>) {
    let t = (0..n as i64)
        .map(|i| 1_305_031_102_175_304_000 + i * 3_333_333 + i % 7)
        .collect();
    let q = (0..n)
        .map(|i| {
            let a = i as f64 * 0.37;
            let (s, c) = (a.sin(), a.cos());
            let n = (c * c + s * s * 0.5 + 1e-3).sqrt();
            [
                c / n,
                s * 0.5f64.sqrt() / n,
                -s * 0.5 / n,
                1e-3f64.sqrt() / n,
            ]
        })
        .collect();
    let p = (0..n)
        .map(|i| [i as f64 * 1e-7, -(i as f64) * 1e5, 0.1 + i as f64])
        .collect();
    (t, q, p)
}

fn write(
    path: &str,
    layout: Layout,
    times: Option<&str>,
    t: &[i64],
    q: &[[f64; 4]],
    p: &[[f64; 3]],
) {
    let mut w = LogWriter::create(Some(path), layout, times).unwrap();
    w.write_quats(t, q, Some(p), None).unwrap();
    w.commit().unwrap();
}

#[test]
fn tum_and_euroc_round_trip_exactly_at_any_block_size() {
    let dir = tempfile::tempdir().unwrap();
    let (t, q, p) = rows(3000);
    for (fmt, layout) in [(Format::Tum, Layout::Tum), (Format::Euroc, Layout::Euroc)] {
        let path = dir.path().join(fmt.name()).to_string_lossy().into_owned();
        write(&path, layout, None, &t, &q, &p);
        for block in [1 << 10, 5000, 1 << 20] {
            let c = read_all(&path, &small_blocks(fmt, block)).unwrap().unwrap();
            assert_eq!(c.t, t);
            assert_eq!(c.q(), &q[..]);
            assert_eq!(c.p.as_deref().unwrap(), &p[..]);
            assert_eq!(c.line[0], 2, "the header is line 1");
            assert_eq!(*c.line.last().unwrap(), 3001);
        }
    }
}

#[test]
fn int64_edges_survive_every_unit() {
    let dir = tempfile::tempdir().unwrap();
    let t = vec![i64::MIN, -1, 0, 1, i64::MAX];
    let q = [[1.0, 0.0, 0.0, 0.0]; 5];
    for &unit in TimeUnit::ALL {
        let path = file(&dir, unit.name(), b"");
        let layout = Layout::Csv {
            names: ["t", "qw", "qx", "qy", "qz"].map(String::from).into(),
            unit,
        };
        let mut w = LogWriter::create(Some(&path), layout, None).unwrap();
        w.write_values(&t, &q.concat(), 4).unwrap();
        w.commit().unwrap();
        let mut o = ReadOptions::new(Format::Csv);
        o.time_unit = Some(unit);
        let c = read_all(&path, &o).unwrap().unwrap();
        assert_eq!(c.t, t, "{unit}");
    }
}

#[test]
fn kitti_poses_and_times() {
    let dir = tempfile::tempdir().unwrap();
    let (t, q, p) = rows(500);
    let m: Vec<[f64; 9]> = q
        .iter()
        .map(|&r| {
            let a = quat_core::Quat::from_wxyz(r).to_matrix();
            [
                a[0][0], a[0][1], a[0][2], a[1][0], a[1][1], a[1][2], a[2][0], a[2][1], a[2][2],
            ]
        })
        .collect();
    let (poses, times) = (file(&dir, "k.txt", b""), file(&dir, "t.txt", b""));
    let mut w = LogWriter::create(Some(&poses), Layout::Kitti, Some(&times)).unwrap();
    w.write_matrices(&t, &m, Some(&p)).unwrap();
    w.commit().unwrap();
    let mut o = small_blocks(Format::Kitti, 4096);
    o.times = Some(times.clone());
    let c = read_all(&poses, &o).unwrap().unwrap();
    assert_eq!(c.t, t);
    assert_eq!(c.rot, Rot::Matrix(m));
    assert_eq!(c.p.unwrap(), p);
    std::fs::write(&times, "0\n1\n").unwrap();
    let e = read_all(&poses, &o).unwrap_err().to_string();
    assert!(
        e.ends_with(&format!("fewer timestamps than poses in {poses}")),
        "{e}"
    );
}

fn euler_csv(out: &str) -> ConvertOptions {
    ConvertOptions {
        read: ReadOptions::new(Format::Tum),
        input: Meaning::default(),
        output: Output {
            path: Some(out.to_owned()),
            format: Format::Csv,
            times: None,
            repr: Repr::parse("euler:ZYX:deg:unwrap").unwrap(),
            time_unit: TimeUnit::S,
            meaning: Meaning::default(),
        },
        invalid: Default::default(),
        duplicates: Default::default(),
        unsorted: Default::default(),
        renormalize: Some(1e-6),
        signs: quat_io::pipeline::Signs::Unflip,
        resample: None,
    }
}

/// The same output for any thread count. (Across block sizes the times and row counts are the
/// same, but a row's last bit may differ: the batch kernels pick their path per lane group of
/// rows, and a block boundary moves the groups.)
#[test]
fn output_is_the_same_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let (t, q, p) = rows(20_000);
    let input = dir.path().join("in.tum").to_string_lossy().into_owned();
    write(&input, Layout::Tum, None, &t, &q, &p);
    for block in [1 << 20, 3000] {
        let mut outputs = Vec::new();
        for threads in [1, 2, 3] {
            let out = dir
                .path()
                .join(format!("o{block}_{threads}"))
                .to_string_lossy()
                .into_owned();
            let mut o = euler_csv(&out);
            o.read.block_bytes = block;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let s = pool
                .install(|| pipeline::convert_file(&input, &o, &mut |_| Ok(())))
                .unwrap();
            assert_eq!((s.read, s.written), (20_000, 20_000));
            outputs.push(std::fs::read(&out).unwrap());
        }
        assert!(outputs.windows(2).all(|w| w[0] == w[1]), "block {block}");
    }
}
