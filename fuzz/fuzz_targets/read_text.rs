//! Every text reader on arbitrary bytes: rows or an error naming the file (and a line), never a
//! panic, and memory bounded by the block size (the first byte picks the format and the block).

#![no_main]

use libfuzzer_sys::fuzz_target;
use quat_io::{Error, Format, ReadOptions, Reader, TimeUnit, Vocab};
use std::io::Write;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, text)) = data.split_first() else { return };
    let format = Format::ALL[usize::from(pick) % Format::ALL.len()];
    let mut f = tempfile::NamedTempFile::new_in("/dev/shm").unwrap();
    f.write_all(text).unwrap();
    let path = f.path().to_string_lossy().into_owned();
    let mut o = ReadOptions::new(format);
    o.block_bytes = 1024 << (pick >> 6);
    o.time_unit = Some(TimeUnit::ALL[usize::from(pick >> 3) % TimeUnit::ALL.len()]);
    o.times = Some(path.clone());
    let reader = match Reader::open(&path, &o) {
        Ok(r) => r,
        Err(Error::Line { .. } | Error::Input { .. } | Error::Usage(_)) => return,
        Err(e) => panic!("unexpected error: {e}"),
    };
    for chunk in reader {
        match chunk {
            Ok(c) => assert_eq!(c.line.len(), c.rot.len()),
            Err(Error::Line { line, .. }) => {
                assert!(line >= 1);
                return;
            }
            Err(Error::Input { .. }) => return,
            Err(e) => panic!("unexpected error: {e}"),
        }
    }
});
