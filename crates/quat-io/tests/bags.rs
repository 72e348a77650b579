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
