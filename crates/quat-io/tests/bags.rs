//! The bag readers on bags built here byte by byte (ROS 1), with the mcap crate's writer and
//! with rusqlite (the rosbag2 schema): the same PoseStamped messages from each, exact.

use quat_io::bag::{self, BagOptions, Stamp};
use std::collections::BTreeMap;

const SEC: u32 = 1_700_000_000;

/// (stamp sec, nsec, position, x y z w) of the test messages.
fn poses() -> Vec<(u32, u32, [f64; 3], [f64; 4])> {
    (0..5u32)
        .map(|k| {
            let a = 0.1 * f64::from(k);
            let (s, c) = (a.sin(), a.cos());
            (
                SEC + k,
                999_999_999 - k,
                [f64::from(k), 2.0, -3.5],
                [0.0, 0.0, s, c],
            )
        })
        .collect()
}

fn ros1_msg(sec: u32, nsec: u32, p: [f64; 3], q: [f64; 4]) -> Vec<u8> {
    let mut b = Vec::new();
    for w in [0, sec, nsec, 3] {
        b.extend(u32::to_le_bytes(w));
    }
    b.extend(b"map");
    for v in p.iter().chain(&q) {
        b.extend(v.to_le_bytes());
    }
    b
}

fn cdr_msg(sec: u32, nsec: u32, p: [f64; 3], q: [f64; 4]) -> Vec<u8> {
    let mut b = vec![0, 1, 0, 0];
    for w in [sec, nsec, 4] {
        b.extend(u32::to_le_bytes(w));
    }
    b.extend(b"map\0"); // 16 bytes after the encapsulation: aligned for the f64s
    for v in p.iter().chain(&q) {
        b.extend(v.to_le_bytes());
    }
    b
}

/// `len u32, name=value` fields.
fn fields(header: &[(&str, &[u8])]) -> Vec<u8> {
    let mut h = Vec::new();
    for (k, v) in header {
        h.extend(((k.len() + 1 + v.len()) as u32).to_le_bytes());
        h.extend(k.as_bytes());
        h.push(b'=');
        h.extend(*v);
    }
    h
}

fn record(header: &[(&str, &[u8])], data: &[u8]) -> Vec<u8> {
    let h = fields(header);
    let mut r = (h.len() as u32).to_le_bytes().to_vec();
    r.extend(h);
    r.extend((data.len() as u32).to_le_bytes());
    r.extend(data);
    r
}

fn ros1_bag() -> Vec<u8> {
    let conn = 0u32.to_le_bytes();
    let mut chunk = record(
        &[("op", &[7]), ("conn", &conn), ("topic", b"/pose")],
        &fields(&[("topic", b"/pose"), ("type", b"geometry_msgs/PoseStamped")]),
    );
    for (k, (s, n, p, q)) in poses().into_iter().enumerate() {
        let mut time = (SEC + 10 + k as u32).to_le_bytes().to_vec();
        time.extend(5u32.to_le_bytes());
        chunk.extend(record(
            &[("op", &[2]), ("conn", &conn), ("time", &time)],
            &ros1_msg(s, n, p, q),
        ));
    }
    let mut b = b"#ROSBAG V2.0\n".to_vec();
    b.extend(record(&[("op", &[5]), ("compression", b"none")], &chunk));
    b
}

fn expect(c: &quat_io::Chunk) {
    let want = poses();
    assert_eq!(c.len(), want.len());
    for (k, (s, n, p, q)) in want.into_iter().enumerate() {
        assert_eq!(c.t[k], i64::from(s) * 1_000_000_000 + i64::from(n));
        assert_eq!(c.q()[k], [q[3], q[0], q[1], q[2]]);
        assert_eq!(c.p.as_ref().unwrap()[k], p);
    }
}

fn pose_opts() -> BagOptions {
    BagOptions {
        topic: Some("/pose".into()),
        ..Default::default()
    }
}

#[test]
fn ros1_bag_reads_exactly_and_truncation_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.bag");
    let bytes = ros1_bag();
    std::fs::write(&path, &bytes).unwrap();
    let p = path.to_string_lossy();
    expect(&bag::read(&p, &pose_opts()).unwrap());
    let bag_time = bag::read(
        &p,
        &BagOptions {
            stamp: Stamp::Bag,
            ..pose_opts()
        },
    )
    .unwrap();
    assert_eq!(bag_time.t[1], i64::from(SEC + 11) * 1_000_000_000 + 5);
    let topics = bag::topics(&p).unwrap();
    assert_eq!((topics[0].topic.as_str(), topics[0].count), ("/pose", 5));
    std::fs::write(&path, &bytes[..bytes.len() - 30]).unwrap();
    let e = bag::read(&p, &pose_opts()).unwrap_err().to_string();
    assert!(e.starts_with(&*p) && e.contains("truncated"), "{e}");
    std::fs::write(&path, &bytes).unwrap();
    let e = bag::read(
        &p,
        &BagOptions {
            topic: Some("/x".into()),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("no topic /x") && e.contains("/pose (geometry_msgs/PoseStamped)"),
        "{e}"
    );
}

#[test]
fn mcap_reads_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.mcap");
    {
        let f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let mut w = mcap::Writer::new(f).unwrap();
        let schema = w
            .add_schema("geometry_msgs/msg/PoseStamped", "ros2msg", b"")
            .unwrap();
        let ch = w
            .add_channel(schema, "/pose", "cdr", &BTreeMap::new())
            .unwrap();
        for (k, (s, n, p, q)) in poses().into_iter().enumerate() {
            let h = mcap::records::MessageHeader {
                channel_id: ch,
                sequence: k as u32,
                log_time: 7 + k as u64,
                publish_time: 7,
            };
            w.write_to_known_channel(&h, &cdr_msg(s, n, p, q)).unwrap();
        }
        w.finish().unwrap();
    }
    let p = path.to_string_lossy();
    expect(&bag::read(&p, &pose_opts()).unwrap());
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = bag::read(&p, &pose_opts()).unwrap_err().to_string();
    assert!(e.starts_with(&*p) && e.contains("corrupt MCAP"), "{e}");
}

#[test]
fn db3_bag_folder_reads_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let db = rusqlite::Connection::open(dir.path().join("a_0.db3")).unwrap();
    db.execute_batch(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, \
         serialization_format TEXT, offered_qos_profiles TEXT);
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, \
         data BLOB);
         INSERT INTO topics VALUES (1, '/pose', 'geometry_msgs/msg/PoseStamped', 'cdr', '');",
    )
    .unwrap();
    for (k, (s, n, p, q)) in poses().into_iter().enumerate() {
        db.execute(
            "INSERT INTO messages(topic_id, timestamp, data) VALUES (1, ?1, ?2)",
            rusqlite::params![k as i64, cdr_msg(s, n, p, q)],
        )
        .unwrap();
    }
    drop(db);
    let p = dir.path().to_string_lossy();
    expect(&bag::read(&p, &pose_opts()).unwrap());
    expect(&bag::read(&p, &BagOptions::default()).unwrap()); // the only topic
}

/// A ROS 1 bag of the test messages in one chunk, whose header has `chunk_fields` besides `op`.
fn ros1_bag_with(chunk_fields: &[(&str, &[u8])], data: &[u8]) -> Vec<u8> {
    let mut header = vec![("op", &[5u8][..])];
    header.extend_from_slice(chunk_fields);
    let mut b = b"#ROSBAG V2.0\n".to_vec();
    b.extend(record(&header, data));
    b
}

/// The plain records of [`ros1_bag`]'s chunk.
fn ros1_chunk() -> Vec<u8> {
    let bag = ros1_bag();
    let h = u32::from_le_bytes(bag[13..17].try_into().unwrap()) as usize;
    bag[13 + 8 + h..].to_vec()
}

/// The largest resident set of this process so far, in bytes (Linux).
fn peak_rss() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .unwrap();
    kb.trim()
        .trim_end_matches(" kB")
        .trim()
        .parse::<u64>()
        .unwrap()
        << 10
}

/// `bag::read` of `bytes` (as `name`): its error text, or the rows; fast and without an
/// allocation of what a corrupt length claims.
fn read_fast(name: &str, bytes: &[u8]) -> Result<quat_io::Chunk, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let start = std::time::Instant::now();
    let r = bag::read(&path.to_string_lossy(), &pose_opts()).map_err(|e| e.to_string());
    assert!(start.elapsed().as_secs_f64() < 2.0, "{:?}", start.elapsed());
    assert!(peak_rss() < 256 << 20, "peak RSS {} bytes", peak_rss());
    if let Err(e) = &r {
        assert!(
            e.starts_with(&*path.to_string_lossy()) && !e.contains('\n'),
            "{e}"
        );
    }
    r
}

fn lz4(b: &[u8]) -> Vec<u8> {
    let mut e = lz4_flex::frame::FrameEncoder::new(Vec::new());
    std::io::Write::write_all(&mut e, b).unwrap();
    e.finish().unwrap()
}

#[test]
fn ros1_chunk_sizes_past_the_limit_are_refused_fast() {
    let plain = ros1_chunk();
    let most = u32::MAX.to_le_bytes();
    let tera = 1_000_000_000_000u64.to_le_bytes();
    let small = 100u32.to_le_bytes();
    for (size, want) in [
        // 4 GiB: the field is a u32, 1e12 cannot be written there.
        (
            &most[..],
            "the chunk claims 4294967295 bytes decompressed, over the 256 MiB",
        ),
        // A size field of 8 bytes holding 1e12.
        (&tera[..], "corrupt chunk size field at byte 13"),
        // Less than the chunk decompresses to.
        (
            &small[..],
            "decompresses to more than its size field (100 bytes)",
        ),
    ] {
        let bag = ros1_bag_with(&[("compression", b"lz4"), ("size", size)], &lz4(&plain));
        let e = read_fast("a.bag", &bag).unwrap_err();
        assert!(e.contains(want), "{e}");
    }
    // An uncompressed chunk's size field is not needed: its rows read.
    let rows = read_fast(
        "a.bag",
        &ros1_bag_with(&[("compression", b"none"), ("size", &most)], &plain),
    )
    .unwrap();
    expect(&rows);
    // A record whose data length claims 4 GiB that the file does not have.
    let mut b = ros1_bag();
    let h = u32::from_le_bytes(b[13..17].try_into().unwrap()) as usize;
    b[17 + h..21 + h].copy_from_slice(&most);
    let e = read_fast("a.bag", &b).unwrap_err();
    assert!(
        e.contains("truncated record (the bag ends inside it) at byte 13"),
        "{e}"
    );
}

/// MCAP records, byte by byte: `op u8, len u64, body`.
fn mcap_record(op: u8, body: &[u8]) -> Vec<u8> {
    let mut r = vec![op];
    r.extend((body.len() as u64).to_le_bytes());
    r.extend(body);
    r
}

fn mcap_string(s: &str) -> Vec<u8> {
    let mut b = (s.len() as u32).to_le_bytes().to_vec();
    b.extend(s.as_bytes());
    b
}

/// Schema 1, channel 1 (`/pose`, cdr) and the test messages.
fn mcap_records() -> Vec<u8> {
    let mut schema = 1u16.to_le_bytes().to_vec();
    schema.extend(mcap_string("geometry_msgs/msg/PoseStamped"));
    schema.extend(mcap_string("ros2msg"));
    schema.extend(0u32.to_le_bytes());
    let mut channel = [1u16.to_le_bytes(), 1u16.to_le_bytes()].concat();
    channel.extend(mcap_string("/pose"));
    channel.extend(mcap_string("cdr"));
    channel.extend(0u32.to_le_bytes()); // no metadata
    let mut b = mcap_record(0x03, &schema);
    b.extend(mcap_record(0x04, &channel));
    for (k, (s, n, p, q)) in poses().into_iter().enumerate() {
        let mut m = 1u16.to_le_bytes().to_vec();
        m.extend((k as u32).to_le_bytes());
        m.extend((7 + k as u64).to_le_bytes());
        m.extend(7u64.to_le_bytes());
        m.extend(cdr_msg(s, n, p, q));
        b.extend(mcap_record(0x05, &m));
    }
    b
}

/// An MCAP file of `data` records (a header first, data end, footer and magic after).
fn mcap_file(data: &[u8]) -> Vec<u8> {
    const MAGIC: &[u8] = b"\x89MCAP0\r\n";
    let mut b = MAGIC.to_vec();
    b.extend(mcap_record(
        0x01,
        &[mcap_string(""), mcap_string("t")].concat(),
    ));
    b.extend(data);
    b.extend(mcap_record(0x0F, &0u32.to_le_bytes()));
    b.extend(mcap_record(0x02, &[0u8; 20]));
    b.extend(MAGIC);
    b
}

/// A chunk record claiming `uncompressed_size`, of `records` compressed as `compression`.
fn mcap_chunk(uncompressed_size: u64, compression: &str, records: &[u8]) -> Vec<u8> {
    let mut c = [0u64.to_le_bytes(), 9u64.to_le_bytes()].concat();
    c.extend(uncompressed_size.to_le_bytes());
    c.extend(0u32.to_le_bytes()); // no CRC
    c.extend(mcap_string(compression));
    c.extend((records.len() as u64).to_le_bytes());
    c.extend(records);
    mcap_record(0x06, &c)
}

#[test]
fn mcap_lengths_past_the_limit_are_refused_fast() {
    const TERA: u64 = 1_000_000_000_000;
    let records = mcap_records();
    expect(&read_fast("a.mcap", &mcap_file(&records)).unwrap());
    // A chunk claiming 1e12 bytes uncompressed: plain, the size is not needed to read its
    // records; compressed, it is refused before decompressing.
    let plain = mcap_file(&mcap_chunk(TERA, "", &records));
    expect(&read_fast("a.mcap", &plain).unwrap());
    let packed = mcap_file(&mcap_chunk(TERA, "lz4", &lz4(&records)));
    let e = read_fast("a.mcap", &packed).unwrap_err();
    assert!(
        e.contains("a chunk claims 1000000000000 bytes uncompressed, over the 256 MiB"),
        "{e}"
    );
    // A record in a chunk claiming more than the chunk has left (found by the bags fuzz
    // target: the mcap crate's chunk streaming subtracted it from what was left, overflowing).
    let mut short = vec![0x05];
    short.extend(1000u64.to_le_bytes());
    short.extend([0u8; 64]);
    let inner = [records.clone(), short].concat();
    let e = read_fast("a.mcap", &mcap_file(&mcap_chunk(0, "", &inner))).unwrap_err();
    assert!(
        e.contains("a record in a chunk claims 1000 bytes, past the chunk's end (64 left)"),
        "{e}"
    );
    // A record claiming 1e12 bytes: in the file, in a plain chunk, in an lz4 chunk.
    let mut huge = vec![0x05];
    huge.extend(TERA.to_le_bytes());
    huge.extend([0u8; 64]);
    let inner = [records.clone(), huge.clone()].concat();
    let len = inner.len() as u64;
    for file in [
        mcap_file(&[records.clone(), huge.clone()].concat()),
        mcap_file(&mcap_chunk(len, "", &inner)),
        mcap_file(&mcap_chunk(len, "lz4", &lz4(&inner))),
    ] {
        let e = read_fast("a.mcap", &file).unwrap_err();
        assert!(
            e.contains("corrupt MCAP") && e.contains("1000000000000"),
            "{e}"
        );
    }
}

/// Calls `change` on the file at `path` (opened for writing) when the reader visits its first
/// message: the file grows or shrinks while it is read. The messages read, or the error.
fn change_while_read(path: &str, change: impl Fn(&mut std::fs::File)) -> Result<u64, String> {
    let mut count = 0u64;
    bag::scan(path, &mut |_, _, _| {
        if count == 0 {
            change(&mut std::fs::OpenOptions::new().append(true).open(path).unwrap());
        }
        count += 1;
        Ok(())
    })
    .map_err(|e| e.to_string())?;
    Ok(count)
}

#[test]
fn a_bag_changing_while_read_reads_as_it_was_opened() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.bag");
    let p = path.to_string_lossy();
    let more = ros1_bag()[13..].to_vec(); // another chunk of 5 messages
    let append = |extra: &[u8]| {
        let extra = extra.to_vec();
        move |f: &mut std::fs::File| std::io::Write::write_all(f, &extra).unwrap()
    };
    std::fs::write(&path, ros1_bag()).unwrap();
    assert_eq!(change_while_read(&p, append(&more)), Ok(5));
    assert_eq!(
        std::fs::metadata(&path).unwrap().len() as usize,
        13 + 2 * more.len()
    );
    // Read again: the grown file.
    assert_eq!(change_while_read(&p, append(b"")), Ok(10));
    // Cut to its first chunk while that is read: past what the reader had buffered, the file
    // ends early (read, not mapped: no SIGBUS).
    let mut long = ros1_bag();
    for _ in 0..200 {
        long.extend(&more);
    }
    std::fs::write(&path, &long).unwrap();
    let at = (13 + more.len()) as u64;
    let e = change_while_read(&p, |f| f.set_len(at).unwrap()).unwrap_err();
    assert!(
        e.starts_with(&*p) && e.contains(": truncated record"),
        "{e}"
    );
    let path = dir.path().join("a.mcap");
    let p = path.to_string_lossy();
    std::fs::write(&path, mcap_file(&mcap_records())).unwrap();
    assert_eq!(change_while_read(&p, append(&mcap_records())), Ok(5));
}
