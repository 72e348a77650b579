//! The option grammars on arbitrary strings: a value or an error, never a panic; what parses
//! prints back to something that parses to the same value.

#![no_main]

use libfuzzer_sys::fuzz_target;
use quat_core::EulerSeq;
use quat_io::conventions::Frames;
use quat_io::pipeline::Target;
use quat_io::time::{parse_ns, write_ns, TimeUnit};
use quat_io::{parse_columns, Repr, Vocab};

fuzz_target!(|data: &[u8]| {
    let s = String::from_utf8_lossy(data);
    if let Ok(seq) = EulerSeq::parse(&s) {
        assert_eq!(EulerSeq::parse(&seq.to_string()), Ok(seq));
    }
    if let Ok(r) = Repr::parse(&s) {
        assert_eq!(r.columns().len(), r.width());
    }
    let _ = Frames::parse(&s).map(|f| assert_eq!(Frames::parse(&f.name()).ok(), Some(f)));
    let _ = Target::rate(&s);
    let _ = parse_columns(&s);
    for &unit in TimeUnit::ALL {
        if let Ok(ns) = parse_ns(data, unit) {
            let mut text = Vec::new();
            write_ns(ns, unit, &mut text);
            assert_eq!(parse_ns(&text, unit), Ok(ns));
        }
    }
});
