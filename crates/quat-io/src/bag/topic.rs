//! One topic of a bag, decoded in Rust: whole ([`read`]), or streamed in blocks of
//! [`BLOCK_ROWS`] messages ([`with_topic_chunks`]) so that converting a bag of any length takes
//! the memory of two blocks and one bag record.
//!
//! Rows come in the bag's order (its records', which is receive-time order); out-of-order header
//! stamps are left to the pipeline's unsorted policy, as for a text log.

use super::decode::{self, Kind};
use super::{listing, only_topic, scan, supported, BagOptions, Rows, Stamp};
use crate::chunk::Chunk;
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering::Relaxed};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

/// Messages per streamed block: 64 Ki rows, 4 MB of stamps, quaternions and positions; large
/// enough that a block's hand-over costs nothing, small enough that two of them are little
/// memory.
pub const BLOCK_ROWS: usize = 1 << 16;

/// How long the consumer waits for a block before it hands on an empty one: the pipeline's
/// progress call after each chunk is its interrupt check, and a scan can read for long between
/// two messages of the topic (a bag of mostly camera images).
const TICK: Duration = Duration::from_millis(100);

/// One decoded message: the stamp (header or bag time), `[w, x, y, z]`, the position if the
/// type has one.
type Row = (i64, [f64; 4], Option<[f64; 3]>);

/// Calls `row` for every message of the topic `opts` names (or the bag's one decoded topic), in
/// bag order, until `stop` is set (then [`Error::Stopped`]). A topic that is not in the bag,
/// holds tf messages or has a type not decoded here is an error naming what the bag has.
fn scan_topic(
    path: &str,
    opts: &BagOptions,
    stop: &AtomicBool,
    row: &mut dyn FnMut(Row) -> Result<()>,
) -> Result<()> {
    let topic = match &opts.topic {
        Some(t) => t.clone(),
        None => only_topic(path)?,
    };
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    let mut count = 0u64;
    scan(path, &mut |c, bag_t, data| {
        if stop.load(Relaxed) {
            return Err(Error::Stopped);
        }
        if !seen.contains_key(&c.topic) {
            seen.insert(c.topic.clone(), c.typ.clone());
        }
        if c.topic != topic {
            return Ok(());
        }
        let kind = match Kind::of(&c.typ) {
            Some(Kind::TfMessage) => {
                return Err(Error::Usage(format!(
                    "{path}: {topic} holds tf2_msgs/TFMessage: choose a transform with `tf` \
                     PARENT:CHILD"
                )))
            }
            Some(k) => k,
            None => {
                return Err(Error::Input {
                    path: path.to_owned(),
                    msg: format!(
                        "topic {topic} has type {}, which is not decoded here (decoded: {}); \
                         other types are read through rosbags (pip install 'quatkit[ros]')",
                        c.typ,
                        supported()
                    ),
                })
            }
        };
        count += 1;
        let s = decode::sample(kind, c.wire, data)
            .map_err(|e| Error::input(path, format!("message {count} on {topic}: {e}")))?;
        let t = match opts.stamp {
            Stamp::Header => s.stamp,
            Stamp::Bag => bag_t,
        };
        row((t, s.q, s.p))
    })?;
    if !seen.contains_key(&topic) {
        return Err(Error::input(
            path,
            format!("no topic {topic} in the bag; {}", listing(&seen)),
        ));
    }
    Ok(())
}

/// The whole topic.
pub(super) fn read(path: &str, opts: &BagOptions) -> Result<Rows> {
    let (mut t, mut q, mut p) = (Vec::new(), Vec::new(), Vec::new());
    let mut has_p = true;
    scan_topic(path, opts, &AtomicBool::new(false), &mut |(ti, qi, pi)| {
        t.push(ti);
        q.push(qi);
        match pi {
            Some(v) => p.push(v),
            None => has_p = false,
        }
        Ok(())
    })?;
    Ok((t, q, has_p.then_some(p)))
}

/// Rows gathered into a chunk; its lines are the messages' numbers on the topic (from 1).
#[derive(Default)]
struct Block {
    t: Vec<i64>,
    q: Vec<[f64; 4]>,
    p: Vec<[f64; 3]>,
    has_p: bool,
    first: u64,
}

impl Block {
    fn push(&mut self, (t, q, p): Row) {
        if self.t.is_empty() {
            self.has_p = p.is_some();
        }
        self.t.push(t);
        self.q.push(q);
        self.p.push(p.unwrap_or([f64::NAN; 3]));
    }

    fn take(&mut self) -> Chunk {
        let n = self.t.len() as u64;
        let lines = (self.first + 1..=self.first + n).collect();
        self.first += n;
        let p = std::mem::take(&mut self.p);
        let mut c = Chunk::quats(
            std::mem::take(&mut self.t),
            std::mem::take(&mut self.q),
            lines,
        );
        c.p = self.has_p.then_some(p);
        c
    }
}

/// The consumer's side of the channel: the blocks, and an empty chunk after each [`TICK`]
/// without one (with positions when the blocks have them, so that it joins any chunk).
struct Chunks {
    rx: Receiver<Result<Chunk>>,
    has_p: bool,
}

impl Iterator for Chunks {
    type Item = Result<Chunk>;

    fn next(&mut self) -> Option<Result<Chunk>> {
        match self.rx.recv_timeout(TICK) {
            Ok(c) => {
                if let Ok(c) = &c {
                    self.has_p = c.p.is_some();
                }
                Some(c)
            }
            Err(RecvTimeoutError::Timeout) => {
                let mut tick = Chunk::quats(vec![], vec![], vec![]);
                tick.p = self.has_p.then(Vec::new);
                Some(Ok(tick))
            }
            Err(RecvTimeoutError::Disconnected) => None,
        }
    }
}

/// Runs `f` over the topic's messages as chunks of at most [`BLOCK_ROWS`] rows, decoded on a
/// second thread while `f` consumes them (at most two blocks wait between the two), with an
/// empty chunk after each 100 ms without one. The chunks end with the scan's error if it fails;
/// when `f` returns (done, an error downstream, an interrupt), the scan stops at its next
/// message.
pub fn with_topic_chunks<R>(
    path: &str,
    opts: &BagOptions,
    f: impl FnOnce(&mut dyn Iterator<Item = Result<Chunk>>) -> R,
) -> R {
    let (tx, rx) = mpsc::sync_channel::<Result<Chunk>>(2);
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let stop = &stop;
        s.spawn(move || {
            let mut block = Block::default();
            let r = scan_topic(path, opts, stop, &mut |row| {
                block.push(row);
                if block.t.len() == BLOCK_ROWS {
                    // The receiver is gone: the consumer stopped, and so does the scan.
                    tx.send(Ok(block.take())).map_err(|_| Error::Stopped)?;
                }
                Ok(())
            });
            // A failed send means the consumer has stopped; it needs nothing more.
            let _ = match r {
                Ok(()) if !block.t.is_empty() => tx.send(Ok(block.take())),
                Ok(()) | Err(Error::Stopped) => Ok(()),
                Err(e) => tx.send(Err(e)),
            };
        });
        let r = f(&mut Chunks { rx, has_p: false });
        stop.store(true, Relaxed);
        r
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_number_their_messages_across_blocks() {
        let mut b = Block::default();
        for k in 0..3 {
            b.push((k, [1.0, 0.0, 0.0, 0.0], Some([k as f64; 3])));
        }
        let c = b.take();
        assert_eq!(c.line, vec![1, 2, 3]);
        assert_eq!(c.p.as_deref(), Some(&[[0.0; 3], [1.0; 3], [2.0; 3]][..]));
        b.push((3, [1.0, 0.0, 0.0, 0.0], None));
        let c = b.take();
        assert_eq!((c.line.clone(), c.p.is_none()), (vec![4], true));
    }
}
