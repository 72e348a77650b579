//! ROS 1 bags (format 2.0), read record by record.
//!
//! A bag is `#ROSBAG V2.0\n` then records: `header_len u32, header, data_len u32, data`, the
//! header a list of `len u32, name=value` fields, `op` naming the record. Chunks (`op` 5) hold
//! connection (7) and message (2) records, stored plain, bz2 or lz4 (frame format) as their
//! `compression` field says; the index records after the chunks (4, 6) and the connection
//! records repeated there are passed over. The file is read sequentially, so a bag whose
//! writer stopped before the index (a recording cut off) still reads up to its last complete
//! record; a record cut in the middle is an error naming its offset.

use super::batch::Batch;
use super::decode::{normalise_type, Wire};
use super::{Conn, Visit, MAX_RECORD};
use crate::{Error, Result};
use std::collections::HashMap;
use std::io::{self, BufReader, Read};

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

/// Fills `buf` from `r`: `false` when the bag ends first.
fn fill(path: &str, r: &mut impl Read, buf: &mut [u8]) -> Result<bool> {
    match r.read_exact(buf) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => Ok(false),
        Err(e) => Err(Error::io(path, e)),
    }
}

/// A little-endian `u32` length from `r`, `None` when the bag ends first.
fn word(path: &str, r: &mut impl Read) -> Result<Option<u64>> {
    let mut w = [0u8; 4];
    Ok(fill(path, r, &mut w)?.then(|| u64::from(u32::from_le_bytes(w))))
}

/// A chunk read and waiting for its batch: where it starts, its header and data, and the buffer
/// it decompresses into.
#[derive(Default)]
struct Pending {
    at: u64,
    header: Vec<u8>,
    body: Vec<u8>,
    plain: Vec<u8>,
}

/// Decompresses the chunks held in `batch` on all cores, then visits their records in file
/// order; the first error in file order is returned, as a chunk-by-chunk scan would give it.
fn flush(
    path: &str,
    batch: &mut Batch<Pending>,
    conns: &mut HashMap<u32, Conn>,
    visit: &mut Visit,
) -> Result<()> {
    use rayon::prelude::*;
    let held = batch.take();
    let decompressed: Vec<Result<bool>> = held
        .par_iter_mut()
        .map(|p| {
            let bad = |what: &str| Error::input(path, format!("{what} at byte {}", p.at));
            let plain = chunk(&p.header, &p.body, &mut p.plain, &bad)?;
            Ok(!std::ptr::eq(plain, p.body.as_slice()))
        })
        .collect();
    for (p, d) in held.iter().zip(decompressed) {
        let inner = if d? { &p.plain } else { &p.body };
        chunk_records(path, inner, p.at, conns, visit)?;
    }
    Ok(())
}

/// Reads the bag at `path`, calling `visit` for every message in file order.
///
/// The file is streamed, one top-level record at a time; chunks are read ahead in a [`Batch`]
/// and decompressed on all cores, then their messages visited in order. Memory is bounded by
/// one batch: its chunks (768 KiB each by rosbag's default) and their decompressed bytes, a
/// record at most [`MAX_RECORD`]. Lengths are checked
/// against the bytes the file has before anything is allocated for them.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    let file = super::open(path)?;
    let len = file.limit();
    let mut r = BufReader::with_capacity(1 << 16, file);
    let mut magic = [0u8; MAGIC.len()];
    if !fill(path, &mut r, &mut magic)? || magic != MAGIC {
        return Err(Error::input(path, "not a ROS 1 bag (no #ROSBAG V2.0 line)"));
    }
    let mut conns: HashMap<u32, Conn> = HashMap::new();
    let mut batch = Batch::default();
    let result = records(path, &mut r, len, &mut batch, &mut conns, visit);
    if matches!(result, Err(Error::Stopped)) {
        return result; // the consumer stopped: nothing more to decompress
    }
    // The chunks read before a failure come first: their errors (and messages) precede it.
    flush(path, &mut batch, &mut conns, visit)?;
    result
}

/// The top-level records after the magic line, chunks into `batch` (flushed when full and
/// before a record that `visit`s or adds a connection outside a chunk).
fn records(
    path: &str,
    r: &mut impl Read,
    len: u64,
    batch: &mut Batch<Pending>,
    conns: &mut HashMap<u32, Conn>,
    visit: &mut Visit,
) -> Result<()> {
    let (mut header, mut body) = (Vec::new(), Vec::new());
    let mut at = MAGIC.len() as u64;
    while at < len {
        let bad = |what: &str| Error::input(path, format!("{what} at byte {at}"));
        let truncated = || bad("truncated record (the bag ends inside it)");
        let over = |what: &str, n: u64| {
            bad(&format!(
                "{what} of {n} bytes, over the {} MiB this reader holds",
                MAX_RECORD >> 20
            ))
        };
        let left = len - at;
        let hlen = word(path, r)?
            .filter(|&n| n + 4 <= left)
            .ok_or_else(|| bad("truncated record header"))?;
        if hlen > MAX_RECORD as u64 {
            return Err(over("a record header", hlen));
        }
        header.resize(hlen as usize, 0);
        if !fill(path, r, &mut header)? {
            return Err(bad("truncated record header"));
        }
        let dlen = word(path, r)?
            .filter(|_| hlen + 8 <= left)
            .ok_or_else(|| bad("truncated record"))?;
        if dlen > left - 8 - hlen {
            return Err(truncated());
        }
        if !valid(&header) {
            return Err(bad("corrupt record header"));
        }
        match op(&header) {
            Some(0x03 | 0x04 | 0x06) => {
                if op(&header) == Some(0x03) {
                    bag_header(&header, len).map_err(|m| bad(&m))?;
                }
                let skipped =
                    io::copy(&mut r.take(dlen), &mut io::sink()).map_err(|e| Error::io(path, e))?;
                if skipped < dlen {
                    return Err(truncated());
                }
            }
            Some(op @ (0x02 | 0x05 | 0x07)) => {
                if dlen > MAX_RECORD as u64 {
                    return Err(over("a record", dlen));
                }
                if op == 0x05 {
                    let p = batch.slot(dlen as usize);
                    p.at = at;
                    std::mem::swap(&mut p.header, &mut header);
                    p.body.resize(dlen as usize, 0);
                    if !fill(path, r, &mut p.body)? {
                        return Err(truncated());
                    }
                    if batch.full() {
                        flush(path, batch, conns, visit)?;
                    }
                } else {
                    flush(path, batch, conns, visit)?;
                    body.resize(dlen as usize, 0);
                    if !fill(path, r, &mut body)? {
                        return Err(truncated());
                    }
                    entry(op, &header, &body, conns, visit, &bad)?;
                }
            }
            _ => return Err(bad("unknown record op")),
        }
        at += 8 + hlen + dlen;
    }
    Ok(())
}

/// The `op` of a record header.
fn op(header: &[u8]) -> Option<u8> {
    get(header, b"op").and_then(|v| v.first().copied())
}

/// Checks the bag header record (op 3): its index position lies inside the file of `len` bytes.
fn bag_header(header: &[u8], len: u64) -> std::result::Result<(), String> {
    let index = get(header, b"index_pos")
        .and_then(|v| Some(u64::from_le_bytes(v.try_into().ok()?)))
        .unwrap_or(0);
    if index >= len {
        return Err(format!(
            "truncated: the bag header puts the index at byte {index}, past the end ({len} bytes)"
        ));
    }
    Ok(())
}

/// The plain records of a chunk (op 5) whose data are `body`: `body` itself, or its bz2 / lz4
/// decompression into `plain`, at most the chunk's `size` field (and [`MAX_RECORD`]) bytes.
fn chunk<'a>(
    header: &[u8],
    body: &'a [u8],
    plain: &'a mut Vec<u8>,
    bad: &dyn Fn(&str) -> Error,
) -> Result<&'a [u8]> {
    let method = get(header, b"compression").unwrap_or(b"none");
    if method == b"none" {
        return Ok(body);
    }
    let size = match get(header, b"size") {
        None => MAX_RECORD,
        Some(v) => u32_of(Some(v)).ok_or_else(|| bad("corrupt chunk size field"))? as usize,
    };
    if size > MAX_RECORD {
        return Err(bad(&format!(
            "the chunk claims {size} bytes decompressed, over the {} MiB this reader holds",
            MAX_RECORD >> 20
        )));
    }
    plain.clear();
    plain.reserve(size.min(MAX_RESERVE));
    // One byte past `size` tells a chunk that decompresses to more than it claims.
    let limit = size as u64 + 1;
    let done = match method {
        b"bz2" => bzip2::read::BzDecoder::new(body)
            .take(limit)
            .read_to_end(plain),
        b"lz4" => lz4_flex::frame::FrameDecoder::new(body)
            .take(limit)
            .read_to_end(plain),
        other => {
            return Err(bad(&format!(
                "chunk compression {:?} is not none, bz2 or lz4",
                String::from_utf8_lossy(other)
            )))
        }
    };
    done.map_err(|e| {
        bad(&format!(
            "corrupt {} chunk ({e})",
            String::from_utf8_lossy(method)
        ))
    })?;
    if plain.len() > size {
        return Err(bad(&format!(
            "the chunk decompresses to more than its size field ({size} bytes)"
        )));
    }
    Ok(plain)
}

/// The records of a chunk's plain bytes `b` (the chunk at byte `chunk_at` of the file): only
/// connections and messages.
fn chunk_records(
    path: &str,
    b: &[u8],
    chunk_at: u64,
    conns: &mut HashMap<u32, Conn>,
    visit: &mut Visit,
) -> Result<()> {
    let word = |at: usize| -> Option<usize> {
        Some(u32::from_le_bytes(b.get(at..at.checked_add(4)?)?.try_into().ok()?) as usize)
    };
    let mut at = 0usize;
    while at < b.len() {
        let bad = |what: &str| {
            Error::input(
                path,
                format!("{what} at byte {at} of the chunk at byte {chunk_at}"),
            )
        };
        let hlen = word(at).ok_or_else(|| bad("truncated record header"))?;
        let header = b
            .get(at + 4..)
            .and_then(|h| h.get(..hlen))
            .ok_or_else(|| bad("truncated record header"))?;
        let dlen = word(at + 4 + hlen).ok_or_else(|| bad("truncated record"))?;
        let start = at + 8 + hlen;
        let body = b
            .get(start..)
            .and_then(|d| d.get(..dlen))
            .ok_or_else(|| bad("truncated record (the bag ends inside it)"))?;
        if !valid(header) {
            return Err(bad("corrupt record header"));
        }
        match op(header) {
            Some(op @ (0x02 | 0x07)) => entry(op, header, body, conns, visit, &bad)?,
            Some(op) => {
                return Err(bad(&format!(
                    "record op {op} inside a chunk (a chunk holds connections and messages)"
                )))
            }
            None => return Err(bad("unknown record op")),
        }
        at = start + dlen;
    }
    Ok(())
}

/// A connection (op 7) or message (op 2) record.
fn entry(
    op: u8,
    header: &[u8],
    body: &[u8],
    conns: &mut HashMap<u32, Conn>,
    visit: &mut Visit,
    bad: &dyn Fn(&str) -> Error,
) -> Result<()> {
    let h = |name: &[u8]| get(header, name);
    if op == 0x07 {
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
        return Ok(());
    }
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
    visit(conn, sec * 1_000_000_000 + nsec, body)
}
