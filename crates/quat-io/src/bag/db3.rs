//! ROS 2 sqlite3 bags (`.db3`) through rusqlite.
//!
//! rosbag2's schema: `topics(id, name, type, serialization_format, ...)` and
//! `messages(id, topic_id, timestamp, data)`, the timestamp the receive time in int64 ns. The
//! messages are read in timestamp order (rosbag2's index), as `ros2 bag play` replays them.

use super::decode::{normalise_type, Wire};
use super::{Conn, Visit};
use crate::{Error, Result};
use rusqlite::{Connection, OpenFlags};
use std::collections::HashMap;

/// Reads the sqlite3 bag file at `path`, calling `visit` for every message in time order.
pub fn scan(path: &str, visit: &mut Visit) -> Result<()> {
    // Opening does not read the file: check it exists for a plain "no such file" error.
    std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    let bad = |e: rusqlite::Error| Error::input(path, format!("corrupt sqlite3 bag: {e}"));
    let db = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(bad)?;
    let mut conns: HashMap<i64, Conn> = HashMap::new();
    let mut st = db
        .prepare("SELECT id, name, type, serialization_format FROM topics")
        .map_err(bad)?;
    let mut rows = st.query([]).map_err(bad)?;
    while let Some(r) = rows.next().map_err(bad)? {
        let format: String = r.get(3).map_err(bad)?;
        conns.insert(
            r.get(0).map_err(bad)?,
            Conn {
                topic: r.get(1).map_err(bad)?,
                typ: normalise_type(&r.get::<_, String>(2).map_err(bad)?),
                wire: if format == "ros1" {
                    Wire::Ros1
                } else {
                    Wire::Cdr
                },
            },
        );
    }
    let mut st = db
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(bad)?;
    let mut rows = st.query([]).map_err(bad)?;
    while let Some(r) = rows.next().map_err(bad)? {
        let id: i64 = r.get(0).map_err(bad)?;
        let conn = conns
            .get(&id)
            .ok_or_else(|| Error::input(path, format!("a message on unknown topic id {id}")))?;
        let data = r
            .get_ref(2)
            .map_err(bad)?
            .as_blob()
            .map_err(|e| bad(e.into()))?;
        visit(conn, r.get(1).map_err(bad)?, data)?;
    }
    Ok(())
}
