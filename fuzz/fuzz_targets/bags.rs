//! Every bag reader (ROS 1, MCAP, ROS 2 sqlite3) on arbitrary bytes: topics and rows, or an
//! error naming the file; never a panic, and memory bounded (the 1 GB cap of `scripts/fuzz`).
//! The first byte picks the storage; the rest is the file. Each topic listed is read, and the
//! `map` -> `base` transform of the tf tree.

#![no_main]

use libfuzzer_sys::fuzz_target;
use quat_io::bag::{self, BagOptions};
use quat_io::{Chunk, Error, Result};
use std::io::Write;

const EXTENSIONS: [&str; 3] = ["bag", "mcap", "db3"];

/// Rows that hang together, or an error about the input.
fn check(path: &str, r: Result<Chunk>) {
    match r {
        Ok(c) => {
            assert_eq!(c.t.len(), c.len());
            assert!(c.p.as_ref().is_none_or(|p| p.len() == c.len()));
        }
        Err(Error::Input { path: p, .. }) => assert_eq!(p, path),
        Err(Error::Usage(m)) => assert!(!m.is_empty()),
        Err(e) => panic!("unexpected error: {e}"),
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else { return };
    // A folder of its own: sqlite may leave a journal beside the file.
    let dir = tempfile::tempdir_in("/dev/shm").unwrap();
    let file = dir.path().join(format!("in.{}", EXTENSIONS[usize::from(pick) % 3]));
    std::fs::File::create(&file).unwrap().write_all(bytes).unwrap();
    let path = file.to_string_lossy().into_owned();
    let topics = match bag::topics(&path) {
        Ok(t) => t,
        Err(Error::Input { path: p, .. }) => return assert_eq!(p, path),
        Err(e) => panic!("unexpected error: {e}"),
    };
    for t in topics.iter().take(4) {
        assert!(t.count >= 1 && t.first <= t.last);
        let opts = BagOptions {
            topic: Some(t.topic.clone()),
            ..Default::default()
        };
        check(&path, bag::read(&path, &opts));
    }
    let tf = BagOptions {
        tf: Some(("map".into(), "base".into())),
        ..Default::default()
    };
    check(&path, bag::read(&path, &tf));
});
