//! MCAP files (plain, or the storage of a ROS 2 bag) through the official `mcap` crate.
//!
//! The crate streams the records in file order, decompressing zstd and lz4 chunks and checking
//! the magic at both ends (a file cut short is an error). The channel's `message_encoding`
//! says the wire format: `cdr` (ROS 2) or `ros1`; the schema name is the message type.
//! The bag time of a message is its `log_time`.

use super::decode::{normalise_type, Wire};
use super::{Conn, Visit};
use crate::{Error, Result};
use std::collections::HashMap;

/// Reads the MCAP file at `path`, calling `visit` for every message in file order.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    let data = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |e: mcap::McapError| Error::input(path, format!("corrupt MCAP: {e}"));
    let mut conns: HashMap<u16, Conn> = HashMap::new();
    for m in mcap::MessageStream::new(&data).map_err(bad)? {
        let m = m.map_err(bad)?;
        let ch = &m.channel;
        let conn = conns.entry(ch.id).or_insert_with(|| Conn {
            topic: ch.topic.clone(),
            typ: normalise_type(ch.schema.as_ref().map_or("", |s| s.name.as_str())),
            wire: if ch.message_encoding == "ros1" {
                Wire::Ros1
            } else {
                Wire::Cdr
            },
        });
        let t = i64::try_from(m.log_time)
            .map_err(|_| Error::input(path, format!("log time {} beyond int64 ns", m.log_time)))?;
        visit(conn, t, &m.data)?;
    }
    Ok(())
}
