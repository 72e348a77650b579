//! Any bytes, in any format: rows or an error naming the file and a line, never a panic, and
//! whatever parses writes back and reads again as the same rows.

mod common;

use common::{file, read_all, small_blocks};
use proptest::prelude::*;
use quat_io::{Error, Format, Layout, LogWriter, Rot};

/// Bytes that look like log lines often enough to reach the parsers' corners.
fn texty() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        Just(b"0".to_vec()),
        Just(b"-1.5e3".to_vec()),
        Just(b"nan".to_vec()),
        Just(b"inf".to_vec()),
        Just(b"1305031102.175304".to_vec()),
        Just(b"9223372036854775807".to_vec()),
        Just(b"#".to_vec()),
        Just(b" ".to_vec()),
        Just(b",".to_vec()),
        Just(b"\t".to_vec()),
        Just(b"\n".to_vec()),
        Just(b"\r\n".to_vec()),
        Just(b"\"".to_vec()),
        Just(b"timestamp,q[0],q[1],q[2],q[3]\n".to_vec()),
        proptest::collection::vec(any::<u8>(), 0..8),
    ];
    proptest::collection::vec(token, 0..200).prop_map(|v| v.concat())
}

fn formats() -> impl Strategy<Value = Format> {
    prop_oneof![
        Just(Format::Tum),
        Just(Format::Euroc),
        Just(Format::Px4),
        Just(Format::Csv),
        Just(Format::Kitti),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn rows_or_an_error_naming_a_line(text in texty(), fmt in formats(), block in 1024usize..3000) {
        let dir = tempfile::tempdir().unwrap();
        let path = file(&dir, "in", &text);
        let mut o = small_blocks(fmt, block);
        o.time_unit = Some(quat_io::TimeUnit::S);
        o.times = Some(file(&dir, "times", &text));
        match read_all(&path, &o) {
            Ok(None) => {}
            Ok(Some(c)) => {
                prop_assert_eq!(c.line.len(), c.rot.len());
                prop_assert!(c.line.windows(2).all(|w| w[0] < w[1]));
                if fmt == Format::Tum {
                    // What parses writes back and reads again as the same rows.
                    let out = dir.path().join("out").to_string_lossy().into_owned();
                    let mut w = LogWriter::create(Some(&out), Layout::Tum, None).unwrap();
                    w.write_quats(&c.t, c.q(), c.p.as_deref(), None).unwrap();
                    w.commit().unwrap();
                    let back = read_all(&out, &small_blocks(Format::Tum, 1 << 16)).unwrap().unwrap();
                    prop_assert_eq!(&back.t, &c.t);
                    let same = |a: &[[f64; 4]], b: &[[f64; 4]]| {
                        a.iter().flatten().zip(b.iter().flatten())
                            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
                    };
                    prop_assert!(same(back.q(), c.q()));
                    if let Rot::Quat(_) = back.rot {} else { prop_assert!(false) }
                }
            }
            Err(Error::Line { path: p, line, .. }) => {
                prop_assert!(p == path || p.ends_with("times"));
                prop_assert!(line >= 1);
            }
            Err(Error::Input { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected error kind: {e}"),
        }
    }
}
