//! MCAP files (plain, or the storage of a ROS 2 bag), streamed.
//!
//! The file is fed to the official `mcap` crate's sans-io linear reader a block at a time: it
//! frames the file's records, checks the magic at both ends (a file cut short is an error) and
//! refuses a record longer than [`MAX_RECORD`] before anything is allocated for it. The records
//! needed (schema, channel, message) and the chunks are parsed here, each length checked
//! against the bytes it lies in: the crate's record parser reserves a string's claimed length
//! before reading it, and its chunk streaming trusts an inner record's length. A chunk is
//! decompressed whole (zstd or lz4, at most [`MAX_RECORD`] bytes), a batch of chunks at once
//! on all cores, so memory is bounded by one batch, compressed and plain, whatever the file's
//! size.
//!
//! The channel's `message_encoding` says the wire format: `cdr` (ROS 2) or `ros1`; the schema
//! name is the message type. The bag time of a message is its `log_time`.

use super::batch::Batch;
use super::decode::{normalise_type, Wire};
use super::{Conn, Visit, MAX_RECORD};
use crate::{Error, Result};
use mcap::records::op;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::HashMap;
use std::io::{self, Read};

/// The most read from the file at a time.
const BLOCK: usize = 1 << 20;

/// The fields of a record, read in order; each read checks that it fits in the record.
struct Fields<'a>(&'a [u8]);

impl<'a> Fields<'a> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.0.split_first_chunk::<N>()?;
        self.0 = rest;
        Some(*head)
    }

    fn u16(&mut self) -> Option<u16> {
        self.take().map(u16::from_le_bytes)
    }

    fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.take().map(u64::from_le_bytes)
    }

    /// The next `n` bytes.
    fn bytes(&mut self, n: u64) -> Option<&'a [u8]> {
        let n = usize::try_from(n).ok()?;
        let b = self.0.get(..n)?;
        self.0 = &self.0[n..];
        Some(b)
    }

    /// A `u32` length and that many bytes of UTF-8 (invalid bytes replaced).
    fn string(&mut self) -> Option<String> {
        let n = self.u32()?;
        Some(String::from_utf8_lossy(self.bytes(u64::from(n))?).into_owned())
    }
}

/// The schemas and channels seen so far, and what a message needs of them.
struct Channels<'p> {
    path: &'p str,
    schemas: HashMap<u16, String>,
    conns: HashMap<u16, Conn>,
}

impl Channels<'_> {
    fn corrupt(&self, what: String) -> Error {
        Error::input(self.path, format!("corrupt MCAP: {what}"))
    }

    /// One record of the file or of a chunk: schemas and channels are kept, messages visited.
    fn record(&mut self, opcode: u8, data: &[u8], visit: &mut Visit) -> Result<()> {
        let mut f = Fields(data);
        let cut =
            |what: &str| self.corrupt(format!("a {what} record cut short ({} bytes)", data.len()));
        match opcode {
            op::SCHEMA => {
                let (id, name) = f.u16().zip(f.string()).ok_or_else(|| cut("schema"))?;
                self.schemas.insert(id, normalise_type(&name));
            }
            op::CHANNEL => {
                let (id, schema) = f.u16().zip(f.u16()).ok_or_else(|| cut("channel"))?;
                let (topic, encoding) = f.string().zip(f.string()).ok_or_else(|| cut("channel"))?;
                let typ = match schema {
                    0 => String::new(),
                    s => match self.schemas.get(&s) {
                        Some(t) => t.clone(),
                        None => {
                            return Err(self.corrupt(format!("channel {id} before its schema {s}")))
                        }
                    },
                };
                let wire = if encoding == "ros1" {
                    Wire::Ros1
                } else {
                    Wire::Cdr
                };
                self.conns.entry(id).or_insert(Conn { topic, typ, wire });
            }
            op::MESSAGE => {
                let (id, seq) = f.u16().zip(f.u32()).ok_or_else(|| cut("message"))?;
                let (log_time, _publish_time) =
                    f.u64().zip(f.u64()).ok_or_else(|| cut("message"))?;
                let Some(conn) = self.conns.get(&id) else {
                    return Err(
                        self.corrupt(format!("message {seq} on channel {id} before the channel"))
                    );
                };
                let t = i64::try_from(log_time).map_err(|_| {
                    Error::input(self.path, format!("log time {log_time} beyond int64 ns"))
                })?;
                visit(conn, t, f.0)?;
            }
            _ => {}
        }
        Ok(())
    }

    /// The records of a chunk record `data`: its own bytes, or their decompression into `plain`.
    fn unpack<'a>(&self, data: &'a [u8], plain: &'a mut Vec<u8>) -> Result<&'a [u8]> {
        let mut f = Fields(data);
        let cut = || self.corrupt(format!("a chunk record cut short ({} bytes)", data.len()));
        f.u64().zip(f.u64()).ok_or_else(cut)?; // message start and end times
        let (size, _crc) = f.u64().zip(f.u32()).ok_or_else(cut)?;
        let compression = f.string().ok_or_else(cut)?;
        let records = f.u64().and_then(|n| f.bytes(n)).ok_or_else(cut)?;
        match compression.as_str() {
            "" => Ok(records),
            "lz4" | "zstd" => {
                self.inflate(&compression, records, size, plain)?;
                Ok(plain)
            }
            other => Err(self.corrupt(format!(
                "chunk compression {other:?} is not zstd, lz4 or none"
            ))),
        }
    }

    /// The records of a chunk, in order.
    fn chunk_records(&mut self, records: &[u8], visit: &mut Visit) -> Result<()> {
        let mut f = Fields(records);
        while !f.0.is_empty() {
            let (opcode, len) = f.take::<1>().zip(f.u64()).ok_or_else(|| {
                self.corrupt(format!(
                    "a chunk ends inside a record header ({} bytes left)",
                    f.0.len()
                ))
            })?;
            let left = f.0.len();
            let body = f.bytes(len).ok_or_else(|| {
                self.corrupt(format!(
                    "a record in a chunk claims {len} bytes, past the chunk's end ({left} left)"
                ))
            })?;
            self.record(opcode[0], body, visit)?;
        }
        Ok(())
    }

    /// Decompresses the chunks held in `batch` on all cores, then reads their records in file
    /// order; the first error in file order is returned, as a chunk-by-chunk read gives it.
    fn flush(&mut self, batch: &mut Batch<Held>, visit: &mut Visit) -> Result<()> {
        use rayon::prelude::*;
        let this = &*self;
        let unpacked: Vec<Result<&[u8]>> = batch
            .take()
            .par_iter_mut()
            .map(|(data, plain)| this.unpack(data, plain))
            .collect();
        for records in unpacked {
            self.chunk_records(records?, visit)?;
        }
        Ok(())
    }

    /// Decompresses a chunk's `records` into `plain`: exactly `size` bytes, the size its header
    /// gives, at most [`MAX_RECORD`].
    fn inflate(&self, method: &str, records: &[u8], size: u64, plain: &mut Vec<u8>) -> Result<()> {
        if size > MAX_RECORD as u64 {
            return Err(self.corrupt(format!(
                "a chunk claims {size} bytes uncompressed, over the {} MiB this reader holds",
                MAX_RECORD >> 20
            )));
        }
        plain.clear();
        // One byte past `size` tells a chunk that decompresses to more than it claims.
        let limit = size + 1;
        let done = if method == "lz4" {
            lz4_flex::frame::FrameDecoder::new(records)
                .take(limit)
                .read_to_end(plain)
        } else {
            zstd::stream::read::Decoder::with_buffer(records)
                .and_then(|d| d.take(limit).read_to_end(plain))
        };
        done.map_err(|e| self.corrupt(format!("a {method} chunk does not decompress ({e})")))?;
        if plain.len() as u64 != size {
            return Err(self.corrupt(format!(
                "a {method} chunk decompresses to {}{} bytes, its header says {size}",
                plain.len(),
                if plain.len() as u64 > size {
                    " or more"
                } else {
                    ""
                }
            )));
        }
        Ok(())
    }
}

/// A chunk record held for its batch (copied out of the reader's buffer) and the buffer it
/// decompresses into.
type Held = (Vec<u8>, Vec<u8>);

/// Reads the MCAP file at `path`, calling `visit` for every message in file order. Chunks are
/// read ahead in a [`Batch`] and decompressed on all cores; a batch is read before any schema,
/// channel or message record outside a chunk.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    let mut channels = Channels {
        path,
        schemas: HashMap::new(),
        conns: HashMap::new(),
    };
    let mut batch = Batch::default();
    let result = records(path, &mut channels, &mut batch, visit);
    if matches!(result, Err(Error::Stopped)) {
        return result; // the consumer stopped: nothing more to decompress
    }
    // The chunks read before a failure come first: their errors (and messages) precede it.
    channels.flush(&mut batch, visit)?;
    result
}

/// The file's records through the linear reader: chunks into `batch`, schemas, channels and
/// messages outside chunks read in order after it.
fn records(
    path: &str,
    channels: &mut Channels,
    batch: &mut Batch<Held>,
    visit: &mut Visit,
) -> Result<()> {
    let mut file = super::open(path)?;
    let bad = |e: mcap::McapError| Error::input(path, format!("corrupt MCAP: {e}"));
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_emit_chunks(true)
            .with_record_length_limit(MAX_RECORD),
    );
    while let Some(event) = reader.next_event() {
        match event.map_err(bad)? {
            LinearReadEvent::ReadRequest(need) => {
                let buf = reader.insert(need.min(BLOCK));
                let n = loop {
                    match file.read(buf) {
                        Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                        r => break r.map_err(|e| Error::io(path, e))?,
                    }
                };
                reader.notify_read(n);
            }
            LinearReadEvent::Record { opcode, data } if opcode == op::CHUNK => {
                let (held, _) = batch.slot(data.len());
                held.clear();
                held.extend_from_slice(data);
                if batch.full() {
                    channels.flush(batch, visit)?;
                }
            }
            LinearReadEvent::Record { opcode, data }
                if matches!(opcode, op::SCHEMA | op::CHANNEL | op::MESSAGE) =>
            {
                channels.flush(batch, visit)?;
                channels.record(opcode, data, visit)?;
            }
            LinearReadEvent::Record { .. } => {}
        }
    }
    Ok(())
}
