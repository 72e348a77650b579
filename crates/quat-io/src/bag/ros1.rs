//! ROS 1 bags (format 2.0), read record by record.
//!
//! A bag is `#ROSBAG V2.0\n` then records: `header_len u32, header, data_len u32, data`, the
//! header a list of `len u32, name=value` fields, `op` naming the record. Chunks (`op` 5) hold
//! connection (7) and message (2) records, stored plain, bz2 or lz4 (frame format) as their
//! `compression` field says; the index records after the chunks (4, 6) and the connection
//! records repeated there are passed over. The whole file is read sequentially, so a bag whose
//! writer stopped before the index (a recording cut off) still reads up to its last complete
//! record; a record cut in the middle is an error naming its offset.

use super::decode::{normalise_type, Wire};
use super::{Conn, Visit};
use crate::{Error, Result};
use std::collections::HashMap;
use std::io::Read;

const MAGIC: &[u8] = b"#ROSBAG V2.0\n";

/// The `len u32, name=value` fields of a record header (or of a connection's data), parsed as
/// they are looked up: no allocation per record. An item is `None` where the fields are corrupt.
struct Fields<'a>(&'a [u8]);

impl<'a> Iterator for Fields<'a> {
    type Item = Option<(&'a [u8], &'a [u8])>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.0.is_empty() {
            return None;
        }
        let b = self.0;
        let field = b.get(..4).and_then(|w| {
            let n = u32::from_le_bytes(w.try_into().ok()?) as usize;
            let f = b.get(4..4 + n)?;
            let eq = f.iter().position(|&c| c == b'=')?;
            Some((&f[..eq], &f[eq + 1..], 4 + n))
        });
        Some(match field {
            Some((k, v, len)) => {
                self.0 = &b[len..];
                Some((k, v))
            }
            None => {
                self.0 = &[];
                None
            }
        })
    }
}

/// Whether `b` is a well-formed list of fields.
fn valid(b: &[u8]) -> bool {
    Fields(b).all(|f| f.is_some())
}

/// The value of field `name`.
fn get<'a>(b: &'a [u8], name: &[u8]) -> Option<&'a [u8]> {
    Fields(b)
        .flatten()
        .find(|(k, _)| *k == name)
        .map(|(_, v)| v)
}

fn u32_of(v: Option<&[u8]>) -> Option<u32> {
    Some(u32::from_le_bytes(v?.try_into().ok()?))
}

/// The most a chunk's claimed size reserves ahead of decompression: a corrupt header claiming
/// gigabytes costs nothing until the data are really there.
const MAX_RESERVE: usize = 64 << 20;

/// Reads the bag at `path`, calling `visit` for every message in file order.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    let data = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if !data.starts_with(MAGIC) {
        return Err(Error::input(path, "not a ROS 1 bag (no #ROSBAG V2.0 line)"));
    }
    let mut conns: HashMap<u32, Conn> = HashMap::new();
    records(path, &data, MAGIC.len(), &mut conns, visit, 0)
}

/// The records of `b` from `at` on (`chunk_at`: the chunk's offset in the file, for errors).
fn records(
    path: &str,
    b: &[u8],
    mut at: usize,
    conns: &mut HashMap<u32, Conn>,
    visit: &mut Visit,
    chunk_at: usize,
) -> Result<()> {
    let where_ = |at: usize| {
        if chunk_at == 0 {
            format!("at byte {at}")
        } else {
            format!("at byte {at} of the chunk at byte {chunk_at}")
        }
    };
    let word = |at: usize| -> Option<usize> {
        Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?) as usize)
    };
    while at < b.len() {
        let bad = |what: &str| Error::input(path, format!("{what} {}", where_(at)));
        let hlen = word(at).ok_or_else(|| bad("truncated record header"))?;
        let header = b
            .get(at + 4..at + 4 + hlen)
            .ok_or_else(|| bad("truncated record header"))?;
        let dlen = word(at + 4 + hlen).ok_or_else(|| bad("truncated record"))?;
        let start = at + 8 + hlen;
        let body = b
            .get(start..start + dlen)
            .ok_or_else(|| bad("truncated record (the bag ends inside it)"))?;
        if !valid(header) {
            return Err(bad("corrupt record header"));
        }
        let h = |name: &[u8]| get(header, name);
        let op = h(b"op").and_then(|v| v.first().copied());
        match op {
            Some(0x05) => {
                let method = h(b"compression").unwrap_or(b"none");
                let size = u32_of(h(b"size")).unwrap_or(0) as usize;
                let plain: Vec<u8>;
                let inner: &[u8] = match method {
                    b"none" => body,
                    b"bz2" => {
                        let mut v = Vec::with_capacity(size.min(MAX_RESERVE));
                        bzip2::read::BzDecoder::new(body)
                            .read_to_end(&mut v)
                            .map_err(|e| bad(&format!("corrupt bz2 chunk ({e})")))?;
                        plain = v;
                        &plain
                    }
                    b"lz4" => {
                        let mut v = Vec::with_capacity(size.min(MAX_RESERVE));
                        lz4_flex::frame::FrameDecoder::new(body)
                            .read_to_end(&mut v)
                            .map_err(|e| bad(&format!("corrupt lz4 chunk ({e})")))?;
                        plain = v;
                        &plain
                    }
                    other => {
                        return Err(bad(&format!(
                            "chunk compression {:?} is not none, bz2 or lz4",
                            String::from_utf8_lossy(other)
                        )))
                    }
                };
                records(path, inner, 0, conns, visit, at)?;
            }
            Some(0x07) => {
                let id = u32_of(h(b"conn")).ok_or_else(|| bad("connection without id"))?;
                let topic = h(b"topic").unwrap_or_default();
                if !valid(body) {
                    return Err(bad("corrupt connection record"));
                }
                let typ = get(body, b"type").unwrap_or_default();
                conns.entry(id).or_insert_with(|| Conn {
                    topic: String::from_utf8_lossy(topic).into_owned(),
                    typ: normalise_type(&String::from_utf8_lossy(typ)),
                    wire: Wire::Ros1,
                });
            }
            Some(0x02) => {
                let id = u32_of(h(b"conn")).ok_or_else(|| bad("message without conn"))?;
                let time = h(b"time")
                    .filter(|v| v.len() == 8)
                    .ok_or_else(|| bad("message without time"))?;
                let sec = i64::from(u32::from_le_bytes(time[..4].try_into().expect("4 bytes")));
                let nsec = i64::from(u32::from_le_bytes(time[4..].try_into().expect("4 bytes")));
                let conn = conns.get(&id).ok_or_else(|| {
                    bad(&format!(
                        "message on connection {id} before its connection record"
                    ))
                })?;
                visit(conn, sec * 1_000_000_000 + nsec, body)?;
            }
            Some(0x03) => {
                let index = h(b"index_pos")
                    .and_then(|v| Some(u64::from_le_bytes(v.try_into().ok()?)))
                    .unwrap_or(0);
                if index as usize >= b.len() {
                    return Err(bad(&format!(
                        "truncated: the bag header puts the index at byte {index}, past the end \
                         ({} bytes)",
                        b.len()
                    )));
                }
            }
            Some(0x04 | 0x06) => {}
            _ => return Err(bad("unknown record op")),
        }
        at = start + dlen;
    }
    Ok(())
}
