//! MCAP files (plain, or the storage of a ROS 2 bag) through the official `mcap` crate's
//! streaming reader.
//!
//! The file is fed to the crate's sans-io linear reader a block at a time: it yields the
//! records in file order, decompressing zstd and lz4 chunks as it goes and checking the magic at
//! both ends (a file cut short is an error). Every record length, in or out of a chunk, is
//! checked against [`MAX_RECORD`] before anything is allocated for it, so memory is bounded by
//! one record (and one read block) whatever the file's size or a corrupt length claims. The
//! channel's `message_encoding` says the wire format: `cdr` (ROS 2) or `ros1`; the schema name
//! is the message type. The bag time of a message is its `log_time`.

use super::decode::{normalise_type, Wire};
use super::{Conn, Visit, MAX_RECORD};
use crate::{Error, Result};
use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::HashMap;
use std::io::{self, Read};

/// The most read from the file at a time.
const BLOCK: usize = 1 << 20;

/// Reads the MCAP file at `path`, calling `visit` for every message in file order.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    let mut file = super::open(path)?;
    let bad = |e: mcap::McapError| Error::input(path, format!("corrupt MCAP: {e}"));
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default().with_record_length_limit(MAX_RECORD),
    );
    let mut schemas: HashMap<u16, String> = HashMap::new();
    let mut conns: HashMap<u16, Conn> = HashMap::new();
    while let Some(event) = reader.next_event() {
        let (opcode, data) = match event.map_err(bad)? {
            LinearReadEvent::ReadRequest(need) => {
                let buf = reader.insert(need.min(BLOCK));
                let n = loop {
                    match file.read(buf) {
                        Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                        r => break r.map_err(|e| Error::io(path, e))?,
                    }
                };
                reader.notify_read(n);
                continue;
            }
            LinearReadEvent::Record { opcode, data } => (opcode, data),
        };
        match mcap::parse_record(opcode, data).map_err(bad)? {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, normalise_type(&header.name));
            }
            Record::Channel(ch) => {
                let typ = match ch.schema_id {
                    0 => String::new(),
                    id => schemas.get(&id).cloned().ok_or_else(|| {
                        Error::input(
                            path,
                            format!("corrupt MCAP: channel {} before its schema {id}", ch.id),
                        )
                    })?,
                };
                let wire = if ch.message_encoding == "ros1" {
                    Wire::Ros1
                } else {
                    Wire::Cdr
                };
                conns.entry(ch.id).or_insert(Conn {
                    topic: ch.topic,
                    typ,
                    wire,
                });
            }
            Record::Message { header, data } => {
                let conn = conns.get(&header.channel_id).ok_or_else(|| {
                    Error::input(
                        path,
                        format!(
                            "corrupt MCAP: message {} on channel {} before the channel",
                            header.sequence, header.channel_id
                        ),
                    )
                })?;
                let t = i64::try_from(header.log_time).map_err(|_| {
                    Error::input(
                        path,
                        format!("log time {} beyond int64 ns", header.log_time),
                    )
                })?;
                visit(conn, t, &data)?;
            }
            _ => {}
        }
    }
    Ok(())
}
