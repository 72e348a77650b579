//! Whatever parses as TUM writes back and reads again as the same rows, bit for bit.

#![no_main]

use libfuzzer_sys::fuzz_target;
use quat_io::{Chunk, Format, Layout, LogWriter, ReadOptions, Reader};
use std::io::Write;

fn read(path: &str) -> Option<Vec<Chunk>> {
    Reader::open(path, &ReadOptions::new(Format::Tum)).ok()?.collect::<Result<_, _>>().ok()
}

/// The times, then every quaternion, then every position, of all the rows in order: the rows, not
/// how the reader cut them into chunks (a file with comment lines may come back in other chunks).
fn bits(c: &[Chunk]) -> (Vec<i64>, Vec<u64>) {
    let t = c.iter().flat_map(|c| c.t.iter().copied()).collect();
    let q = c.iter().flat_map(|c| c.q().iter().flatten().copied().collect::<Vec<_>>());
    let p = c.iter().flat_map(|c| c.p.clone().unwrap_or_default().into_iter().flatten());
    let v = q.chain(p).map(|x| if x.is_nan() { 1 } else { x.to_bits() }).collect();
    (t, v)
}

fuzz_target!(|text: &[u8]| {
    let mut f = tempfile::NamedTempFile::new_in("/dev/shm").unwrap();
    f.write_all(text).unwrap();
    let Some(chunks) = read(&f.path().to_string_lossy()) else { return };
    let out = tempfile::NamedTempFile::new_in("/dev/shm").unwrap();
    let out_path = out.path().to_string_lossy().into_owned();
    let mut w = LogWriter::create(Some(&out_path), Layout::Tum, None).unwrap();
    for c in &chunks {
        w.write_quats(&c.t, c.q(), c.p.as_deref(), None).unwrap();
    }
    w.commit().unwrap();
    let back = read(&out_path).expect("what we wrote reads back");
    assert_eq!(bits(&back), bits(&chunks));
});
