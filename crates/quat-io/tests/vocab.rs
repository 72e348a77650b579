//! Every vocabulary of quat-core and quat-io: each value round-trips through its name, and an
//! unknown name is an error that lists every choice.

use quat_core::batch::{Order, ResampleMethod};
use quat_io::bag::Stamp;
use quat_io::compare::{Align, DeltaUnit, Sync};
use quat_io::conventions::{Convention, Direction};
use quat_io::pipeline::{Duplicates, GapPolicy, Invalid, Signs, Unsorted};
use quat_io::table::OnError;
use quat_io::{Error, Format, LogFormat, TimeUnit, Vocab};

fn round_trip<T: Vocab>() -> &'static str {
    assert!(!T::ALL.is_empty());
    for &v in T::ALL {
        assert_eq!(T::parse(v.name()), Ok(v), "{}", T::KEY);
    }
    let e: Error = T::parse("no-such-name").unwrap_err().into();
    let msg = e.to_string();
    assert!(
        msg.contains(T::WHAT) && msg.contains("\"no-such-name\""),
        "{msg}"
    );
    for name in T::names() {
        assert!(msg.contains(name), "{msg} lacks {name}");
    }
    T::KEY
}

#[test]
fn every_vocabulary_round_trips_and_lists_its_choices() {
    let keys = [
        round_trip::<Order>(),
        round_trip::<ResampleMethod>(),
        round_trip::<LogFormat>(),
        round_trip::<Format>(),
        round_trip::<TimeUnit>(),
        round_trip::<Convention>(),
        round_trip::<Direction>(),
        round_trip::<Invalid>(),
        round_trip::<Duplicates>(),
        round_trip::<Unsorted>(),
        round_trip::<Sync>(),
        round_trip::<Align>(),
        round_trip::<DeltaUnit>(),
        round_trip::<Signs>(),
        round_trip::<GapPolicy>(),
        round_trip::<OnError>(),
        round_trip::<Stamp>(),
    ];
    let mut sorted = keys.to_vec();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), keys.len(), "two vocabularies share a key");
}

#[test]
fn the_message_reads_as_a_sentence() {
    let e = Duplicates::parse("avg").unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown duplicate-stamp policy \"avg\"; choose keep, error, first, last or mean"
    );
}
