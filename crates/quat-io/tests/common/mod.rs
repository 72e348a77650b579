//! Helpers for the quat-io integration tests: temporary files and whole-file reads.

#![allow(dead_code)]

use quat_io::{Chunk, Format, ReadOptions, Reader, Result};

/// Writes `text` to a new file in `dir` and returns its path.
pub fn file(dir: &tempfile::TempDir, name: &str, text: &[u8]) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Every chunk of `path`, joined.
pub fn read_all(path: &str, opts: &ReadOptions) -> Result<Option<Chunk>> {
    let mut all: Option<Chunk> = None;
    for c in Reader::open(path, opts)? {
        let c = c?;
        match &mut all {
            Some(a) => a.append(c),
            None => all = Some(c),
        }
    }
    Ok(all)
}

/// Read options for `format` with a small block, so that tests cross block boundaries.
pub fn small_blocks(format: Format, block: usize) -> ReadOptions {
    let mut o = ReadOptions::new(format);
    o.block_bytes = block;
    o
}
