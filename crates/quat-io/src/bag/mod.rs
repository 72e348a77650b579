//! Robot logs as they are recorded: ROS 1 bags, ROS 2 bags (sqlite3 or MCAP) and MCAP files,
//! read without a ROS install.
//!
//! A bag is a chunk source like any text log: [`read`] decodes one topic (or one transform of
//! the tf tree) into a [`Chunk`] with exact int64-ns stamps, `[w, x, y, z]` rotations (the
//! stored `x, y, z, w`, bit for bit) and positions, which [`crate::pipeline::convert`] then
//! converts; [`with_topic_chunks`] streams one topic in blocks instead, in bounded memory. Decoding is done here from the raw bytes, one pass over the file, for the types
//! of [`decode::SUPPORTED`]; other types are an error naming them.
//!
//! Paths: a `.bag` file (ROS 1), a `.db3` or `.mcap` file, or a ROS 2 bag folder (its `.db3` or
//! `.mcap` files, in name order). Unknown extensions are recognised by their first bytes.

mod batch;
mod db3;
pub mod decode;
mod mcap;
mod ros1;
pub mod tf;
mod topic;

pub use topic::{with_topic_chunks, BLOCK_ROWS};

use crate::chunk::Chunk;
use crate::{Error, Result};
use decode::{Kind, Wire};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Read;
use std::path::Path;

/// The most that one record (a ROS 1 record or decompressed chunk, an MCAP record) may hold:
/// the readers stream the file and keep one record at a time, so this bounds their memory
/// whatever the file's size, and a corrupt length claims nothing beyond it.
pub const MAX_RECORD: usize = 256 << 20;

/// The file at `path` and its length now: the readers read that many bytes, so a bag that grows
/// while it is read (a recording still going) reads as it was when opened.
fn open(path: &str) -> Result<std::io::Take<File>> {
    let f = File::open(path).map_err(|e| Error::io(path, e))?;
    let len = f.metadata().map_err(|e| Error::io(path, e))?.len();
    Ok(f.take(len))
}

/// A connection (ROS 1) / topic (ROS 2) / channel (MCAP).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Conn {
    /// Topic name.
    pub topic: String,
    /// Message type, `pkg/Type`.
    pub typ: String,
    /// Serialisation.
    pub wire: Wire,
}

/// Called for each message: its connection, the bag time (ns) and the serialised bytes.
pub type Visit<'a> = dyn FnMut(&Conn, i64, &[u8]) -> Result<()> + 'a;

quat_core::vocab! {
    /// Where a row's time comes from: `"header"` or `"bag"`.
    #[derive(Default)]
    pub enum Stamp("stamp", "stamp source") {
        /// `header.stamp` (the default).
        #[default]
        Header = "header",
        /// The time the recorder received the message.
        Bag = "bag",
    }
}

/// What to read from a bag.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BagOptions {
    /// The topic (optional when the bag has one topic of a decoded type; with `tf`, the
    /// dynamic transforms' topic instead of `/tf`).
    pub topic: Option<String>,
    /// `(parent, child)`: this transform of the tf tree.
    pub tf: Option<(String, String)>,
    /// Header or bag time.
    pub stamp: Stamp,
}

/// `"PARENT:CHILD"` as the `tf` of [`BagOptions`]: two frame names, neither empty.
///
/// ```
/// assert_eq!(quat_io::bag::parse_tf("map:base_link").unwrap(), ("map".into(), "base_link".into()));
/// assert!(quat_io::bag::parse_tf("map").is_err());
/// ```
pub fn parse_tf(s: &str) -> Result<(String, String)> {
    match s.split_once(':') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.to_owned(), b.to_owned())),
        _ => Err(Error::Usage(format!(
            "`tf` must be PARENT:CHILD, not {s:?}"
        ))),
    }
}

/// One topic of a bag.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TopicInfo {
    /// Name.
    pub topic: String,
    /// Type, `pkg/Type`.
    pub typ: String,
    /// Messages.
    pub count: u64,
    /// Bag time of the first and last message (ns).
    pub first: i64,
    /// See `first`.
    pub last: i64,
}

#[derive(Clone, Copy)]
enum Storage {
    Ros1,
    Mcap,
    Db3,
}

fn storage_of(path: &str) -> Result<Storage> {
    let low = path.to_ascii_lowercase();
    if low.ends_with(".bag") {
        return Ok(Storage::Ros1);
    }
    if low.ends_with(".mcap") {
        return Ok(Storage::Mcap);
    }
    if low.ends_with(".db3") {
        return Ok(Storage::Db3);
    }
    let mut head = [0u8; 16];
    let n = std::io::Read::read(
        &mut std::fs::File::open(path).map_err(|e| Error::io(path, e))?,
        &mut head,
    )
    .map_err(|e| Error::io(path, e))?;
    match &head[..n] {
        h if h.starts_with(b"#ROSBAG") => Ok(Storage::Ros1),
        h if h.starts_with(b"\x89MCAP") => Ok(Storage::Mcap),
        h if h.starts_with(b"SQLite format 3\0") => Ok(Storage::Db3),
        _ => Err(Error::input(
            path,
            "not a bag: neither a ROS 1 bag, an MCAP file, a .db3 nor a ROS 2 bag folder",
        )),
    }
}

/// The storage files of `path` (a file, or a ROS 2 bag folder).
fn files(path: &str) -> Result<Vec<(Storage, String)>> {
    if !Path::new(path).is_dir() {
        return Ok(vec![(storage_of(path)?, path.to_owned())]);
    }
    let mut out: Vec<(Storage, String)> = std::fs::read_dir(path)
        .map_err(|e| Error::io(path, e))?
        .filter_map(|d| d.ok().map(|d| d.path()))
        .filter_map(|p| {
            let s = p.to_string_lossy().into_owned();
            let low = s.to_ascii_lowercase();
            if low.ends_with(".db3") {
                Some((Storage::Db3, s))
            } else if low.ends_with(".mcap") {
                Some((Storage::Mcap, s))
            } else {
                None
            }
        })
        .collect();
    out.sort_by(|a, b| a.1.cmp(&b.1));
    if out.is_empty() {
        return Err(Error::input(
            path,
            "a folder without .db3 or .mcap files is not a ROS 2 bag",
        ));
    }
    Ok(out)
}

/// Calls `visit` for every message of the bag at `path`.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    for (storage, file) in files(path)? {
        match storage {
            Storage::Ros1 => ros1::scan(&file, visit)?,
            Storage::Mcap => mcap::scan(&file, visit)?,
            Storage::Db3 => db3::scan(&file, visit)?,
        }
    }
    Ok(())
}

/// The topics of the bag at `path`, by name.
pub fn topics(path: &str) -> Result<Vec<TopicInfo>> {
    let mut map: BTreeMap<String, TopicInfo> = BTreeMap::new();
    scan(path, &mut |c, t, _| {
        let e = map.entry(c.topic.clone()).or_insert_with(|| TopicInfo {
            topic: c.topic.clone(),
            typ: c.typ.clone(),
            count: 0,
            first: t,
            last: t,
        });
        e.count += 1;
        e.first = e.first.min(t);
        e.last = e.last.max(t);
        Ok(())
    })?;
    Ok(map.into_values().collect())
}

fn listing(seen: &BTreeMap<String, String>) -> String {
    if seen.is_empty() {
        return "the bag has no messages".into();
    }
    let l: Vec<String> = seen.iter().map(|(t, ty)| format!("{t} ({ty})")).collect();
    format!("topics: {}", l.join(", "))
}

/// The names of the decoded types, for error messages.
fn supported() -> String {
    let n: Vec<&str> = decode::SUPPORTED.iter().map(|(n, _)| *n).collect();
    n.join(", ")
}

/// The one topic of a decoded type, when `opts.topic` is not given.
fn only_topic(path: &str) -> Result<String> {
    let all = topics(path)?;
    let ok: Vec<&TopicInfo> = all
        .iter()
        .filter(|t| Kind::of(&t.typ).is_some_and(|k| k != Kind::TfMessage))
        .collect();
    match ok.as_slice() {
        [one] => Ok(one.topic.clone()),
        _ => {
            let seen = all
                .iter()
                .map(|t| (t.topic.clone(), t.typ.clone()))
                .collect();
            Err(Error::Usage(format!(
                "{path}: give `topic` (or `tf` PARENT:CHILD); {}",
                listing(&seen)
            )))
        }
    }
}

/// Reads one topic (or one transform of the tf tree) of the bag at `path`.
pub fn read(path: &str, opts: &BagOptions) -> Result<Chunk> {
    let (t, q, p) = match &opts.tf {
        Some((parent, child)) => read_tf(path, opts, parent, child)?,
        None => topic::read(path, opts)?,
    };
    let n = t.len() as u64;
    let mut c = Chunk::quats(t, q, (1..=n).collect());
    c.p = p;
    Ok(c)
}

type Rows = (Vec<i64>, Vec<[f64; 4]>, Option<Vec<[f64; 3]>>);

fn read_tf(path: &str, opts: &BagOptions, parent: &str, child: &str) -> Result<Rows> {
    if parent == child {
        return Err(Error::Usage(format!(
            "`tf` {parent}:{child}: parent and child are the same frame"
        )));
    }
    let dynamic = opts.topic.as_deref().unwrap_or("/tf");
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    let mut tree = tf::Tree::default();
    let mut count = 0u64;
    scan(path, &mut |c, bag_t, data| {
        if !seen.contains_key(&c.topic) {
            seen.insert(c.topic.clone(), c.typ.clone());
        }
        let is_static = c.topic == "/tf_static";
        if !(is_static || c.topic == dynamic) {
            return Ok(());
        }
        count += 1;
        let kind = match Kind::of(&c.typ) {
            Some(k @ (Kind::TfMessage | Kind::TransformStamped)) => k,
            _ => {
                return Err(Error::input(
                    path,
                    format!("{} has type {}, not tf2_msgs/TFMessage", c.topic, c.typ),
                ))
            }
        };
        let trs = decode::transforms(kind, c.wire, data)
            .map_err(|e| Error::input(path, format!("message {count} on {}: {e}", c.topic)))?;
        for tr in trs {
            let t = match opts.stamp {
                Stamp::Header => tr.sample.stamp,
                Stamp::Bag => bag_t,
            };
            tree.add(tr, t, is_static)
                .map_err(|e| Error::input(path, e))?;
        }
        Ok(())
    })?;
    if count == 0 {
        return Err(Error::input(
            path,
            format!("no {dynamic} or /tf_static in the bag; {}", listing(&seen)),
        ));
    }
    let (t, q, p) = tree
        .lookup(parent, child)
        .map_err(|e| Error::input(path, e))?;
    Ok((t, q, Some(p)))
}
