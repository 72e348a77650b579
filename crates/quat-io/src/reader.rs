//! Streaming readers: a log file as [`Chunk`]s of at most one block each.
//!
//! ```no_run
//! use quat_io::{Format, Reader, ReadOptions};
//! for chunk in Reader::open("groundtruth.txt", &ReadOptions::new(Format::Tum))? {
//!     let chunk = chunk?;
//!     println!("{} rows from line {}", chunk.len(), chunk.line[0]);
//! }
//! # Ok::<(), quat_io::Error>(())
//! ```

use crate::blocks::Blocks;
use crate::chunk::{Chunk, Rot};
use crate::format::{auto_columns, parse_columns, Format, ReadOptions};
use crate::header::{find, scan, Preamble};
use crate::table::{parse_block, Col, Delim, OnError, Table, TableSpec};
use crate::time::TimeUnit;
use crate::{Error, Result};
use quat_core::batch::Order;
use quat_core::Vocab;
use std::collections::VecDeque;
use std::fs::File;
use std::io::Read;

/// Where each part of a parsed row lands in a [`Chunk`].
#[derive(Clone, Copy, Debug)]
enum Shape {
    /// `[w, x, y, z]` at 0..4 (already in that order), position at 4..7 if `pos`, reset last.
    Quat { pos: bool, reset: bool },
    /// A 3x3 matrix at 0..9, the position at 9..12.
    Matrix,
}

/// A log file being read, block by block.
pub struct Reader {
    path: String,
    blocks: Blocks<File>,
    spec: TableSpec,
    shape: Shape,
    on_error: OnError,
    times: Option<TimesFeed>,
    done: bool,
}

/// Opens `path` for reading, refusing folders with a clear message.
pub(crate) fn open_file(path: &str) -> Result<File> {
    let f = File::open(path).map_err(|e| Error::io(path, e))?;
    let meta = f.metadata().map_err(|e| Error::io(path, e))?;
    if meta.is_dir() {
        return Err(Error::input(path, "is a folder, not a log file"));
    }
    Ok(f)
}

/// Bytes scanned for the leading lines.
const HEAD: u64 = 64 << 10;

/// The leading lines, and the blocks of the data from the first data line on. Nothing is read
/// twice and nothing seeks, so a pipe works as well as a file.
fn open_blocks(path: &str, delim: Delim, block: usize) -> Result<(Blocks<File>, Preamble)> {
    let mut f = open_file(path)?;
    let mut head = Vec::new();
    (&mut f)
        .take(HEAD.min(block as u64))
        .read_to_end(&mut head)
        .map_err(|e| Error::io(path, e))?;
    let p = scan(&head, delim);
    head.drain(..p.offset);
    Ok((Blocks::new(f, path, block, p.line).starting_with(head), p))
}

/// Quaternion columns `first..first + 4` as stored in `order`, listed as w, x, y, z.
fn quat_cols(first: usize, order: Order) -> [usize; 4] {
    match order {
        Order::Wxyz => [first, first + 1, first + 2, first + 3],
        Order::Xyzw => [first + 3, first, first + 1, first + 2],
    }
}

fn cols(idx: &[usize], finite: bool) -> Vec<Col> {
    idx.iter().map(|&index| Col { index, finite }).collect()
}

fn need_header(path: &str, p: &Preamble) -> Result<Vec<String>> {
    p.header
        .clone()
        .ok_or_else(|| Error::input(path, "a header line naming the columns is required"))
}

fn column(path: &str, header: &[String], name: &str) -> Result<usize> {
    find(header, name).ok_or_else(|| {
        Error::input(
            path,
            format!("no column {name:?} in the header [{}]", header.join(", ")),
        )
    })
}

impl Reader {
    /// Opens `path` as `opts.format`. Format errors in the header are reported here; line errors
    /// come with the chunks.
    pub fn open(path: &str, opts: &ReadOptions) -> Result<Self> {
        let fmt = opts.format;
        if opts.order.is_some() && fmt.order().is_none() {
            return Err(Error::Usage(format!(
                "`read.order` applies to tum, euroc and px4; {} {}",
                fmt.name(),
                if fmt == Format::Csv {
                    "maps the quaternion columns by name with `read.columns`"
                } else {
                    "stores matrices"
                }
            )));
        }
        let order = opts.order.or(fmt.order()).unwrap_or_default();
        let delim = match fmt {
            Format::Tum | Format::Kitti => Delim::Whitespace,
            Format::Euroc | Format::Px4 => Delim::Byte(b','),
            Format::Csv => opts.delim,
        };
        let (blocks, pre) = open_blocks(path, delim, opts.block_bytes)?;
        let (spec, shape) = match fmt {
            Format::Tum => {
                let mut idx = vec![1, 2, 3];
                idx.splice(0..0, quat_cols(4, order));
                let mut c = cols(&idx[..4], false);
                c.extend(cols(&idx[4..], true));
                let spec = TableSpec {
                    delim,
                    fields: Some(8),
                    time: Some((0, TimeUnit::S)),
                    cols: c,
                };
                (
                    spec,
                    Shape::Quat {
                        pos: true,
                        reset: false,
                    },
                )
            }
            Format::Euroc => {
                let fields = pre.header.as_ref().map(Vec::len);
                if let Some(n) = fields.filter(|&n| n < 8) {
                    return Err(Error::input(
                        path,
                        format!(
                            "EuRoC needs at least 8 columns (t, p xyz, q wxyz); the header has {n}"
                        ),
                    ));
                }
                let mut c = cols(&quat_cols(4, order), false);
                c.extend(cols(&[1, 2, 3], true));
                let spec = TableSpec {
                    delim,
                    fields,
                    time: Some((0, TimeUnit::Ns)),
                    cols: c,
                };
                (
                    spec,
                    Shape::Quat {
                        pos: true,
                        reset: false,
                    },
                )
            }
            Format::Kitti => {
                let c = cols(&[0, 1, 2, 4, 5, 6, 8, 9, 10, 3, 7, 11], true);
                let spec = TableSpec {
                    delim,
                    fields: Some(12),
                    time: None,
                    cols: c,
                };
                (spec, Shape::Matrix)
            }
            Format::Px4 => {
                let h = need_header(path, &pre)?;
                let t = column(path, &h, "timestamp")?;
                let q: Vec<usize> = (0..4)
                    .map(|k| column(path, &h, &format!("q[{k}]")))
                    .collect::<Result<_>>()?;
                let stored = [q[0], q[1], q[2], q[3]];
                let wxyz = match order {
                    Order::Wxyz => stored,
                    Order::Xyzw => [stored[3], stored[0], stored[1], stored[2]],
                };
                let mut c = cols(&wxyz, false);
                let reset = find(&h, "quat_reset_counter");
                c.extend(cols(reset.as_slice(), true));
                let spec = TableSpec {
                    delim,
                    fields: Some(h.len()),
                    time: Some((t, TimeUnit::Us)),
                    cols: c,
                };
                (
                    spec,
                    Shape::Quat {
                        pos: false,
                        reset: reset.is_some(),
                    },
                )
            }
            Format::Csv => Self::csv_spec(path, &pre, opts, delim)?,
        };
        let times = match (fmt, &opts.times) {
            (Format::Kitti, Some(t)) => Some(TimesFeed::open(t, opts.block_bytes)?),
            (Format::Kitti, None) => return Err(Error::input(
                path,
                "KITTI poses have no timestamps: give `read.times` FILE (seconds, one per line)",
            )),
            _ => None,
        };
        Ok(Reader {
            path: path.to_owned(),
            blocks,
            spec,
            shape,
            on_error: opts.on_error,
            times,
            done: false,
        })
    }

    fn csv_spec(
        path: &str,
        pre: &Preamble,
        opts: &ReadOptions,
        delim: Delim,
    ) -> Result<(TableSpec, Shape)> {
        let h = need_header(path, pre)?;
        let map = match &opts.columns {
            Some(spec) => parse_columns(spec)?,
            None => auto_columns(&h).ok_or_else(|| {
                Error::input(
                    path,
                    format!(
                        "cannot tell the columns from the header [{}]: give `read.columns` t=TIME,w=QW,x=QX,y=QY,z=QZ",
                        h.join(", ")
                    ),
                )
            })?,
        };
        let get = |key: &str| map.iter().find(|(k, _)| *k == key).map(|(_, v)| v.as_str());
        for k in ["t", "w", "x", "y", "z"] {
            if get(k).is_none() {
                return Err(Error::Usage(format!(
                    "`read.columns` lacks {k}= (t, w, x, y, z are needed)"
                )));
            }
        }
        let unit = opts.time_unit.ok_or_else(|| {
            Error::input(
                path,
                format!(
                    "the time unit of column {:?} is unknown: give `read.time_unit` s|ms|us|ns",
                    get("t").unwrap_or_default()
                ),
            )
        })?;
        let idx = |k: &str| column(path, &h, get(k).unwrap_or_default());
        let t = idx("t")?;
        let mut c = Vec::new();
        for k in ["w", "x", "y", "z"] {
            c.push(Col {
                index: idx(k)?,
                finite: false,
            });
        }
        let pos = ["px", "py", "pz"].iter().all(|k| get(k).is_some());
        if pos {
            for k in ["px", "py", "pz"] {
                c.push(Col {
                    index: idx(k)?,
                    finite: true,
                });
            }
        }
        let reset = get("reset").is_some();
        if reset {
            c.push(Col {
                index: idx("reset")?,
                finite: true,
            });
        }
        let spec = TableSpec {
            delim,
            fields: Some(h.len()),
            time: Some((t, unit)),
            cols: c,
        };
        Ok((spec, Shape::Quat { pos, reset }))
    }

    /// The input's name, as errors give it.
    pub fn path(&self) -> &str {
        &self.path
    }

    fn next_chunk(&mut self) -> Result<Option<Chunk>> {
        let Some((first, block)) = self.blocks.next_block()? else {
            if let Some(times) = &mut self.times {
                times.finish(&self.path)?;
            }
            return Ok(None);
        };
        let table = parse_block(&block, &self.spec, first, self.on_error, &self.path)?;
        drop(block);
        let mut c = build(table, self.spec.cols.len(), self.shape);
        if let Some(times) = &mut self.times {
            c.t = times.take(c.line.len(), &self.path)?;
        }
        Ok(Some(c))
    }
}

/// Moves a parsed table into a chunk of the given shape.
fn build(table: Table, k: usize, shape: Shape) -> Chunk {
    let rows = table.line.len();
    let row = |i: usize| &table.v[i * k..(i + 1) * k];
    let (rot, p, reset) = match shape {
        Shape::Quat { pos, reset } => {
            let q = (0..rows)
                .map(|i| {
                    let r = row(i);
                    [r[0], r[1], r[2], r[3]]
                })
                .collect();
            let p = pos.then(|| {
                (0..rows)
                    .map(|i| {
                        let r = row(i);
                        [r[4], r[5], r[6]]
                    })
                    .collect()
            });
            let reset = reset.then(|| (0..rows).map(|i| row(i)[k - 1] as i64).collect());
            (Rot::Quat(q), p, reset)
        }
        Shape::Matrix => {
            let m = (0..rows)
                .map(|i| {
                    let r = row(i);
                    [r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]]
                })
                .collect();
            let p = (0..rows)
                .map(|i| {
                    let r = row(i);
                    [r[9], r[10], r[11]]
                })
                .collect();
            (Rot::Matrix(m), Some(p), None)
        }
    };
    Chunk {
        t: table.t,
        rot,
        p,
        reset,
        line: table.line,
        skipped: table.skipped,
    }
}

impl Iterator for Reader {
    type Item = Result<Chunk>;

    fn next(&mut self) -> Option<Result<Chunk>> {
        if self.done {
            return None;
        }
        let r = self.next_chunk();
        if !matches!(r, Ok(Some(_))) {
            self.done = true;
        }
        r.transpose()
    }
}

/// KITTI's times file, read alongside the poses.
struct TimesFeed {
    path: String,
    blocks: Blocks<File>,
    spec: TableSpec,
    buf: VecDeque<i64>,
}

impl TimesFeed {
    fn open(path: &str, block: usize) -> Result<Self> {
        let (blocks, _) = open_blocks(path, Delim::Whitespace, block)?;
        let spec = TableSpec {
            delim: Delim::Whitespace,
            fields: Some(1),
            time: Some((0, TimeUnit::S)),
            cols: Vec::new(),
        };
        Ok(TimesFeed {
            path: path.to_owned(),
            blocks,
            spec,
            buf: VecDeque::new(),
        })
    }

    fn fill(&mut self) -> Result<bool> {
        match self.blocks.next_block()? {
            Some((first, block)) => {
                let t = parse_block(&block, &self.spec, first, OnError::Error, &self.path)?;
                self.buf.extend(t.t);
                Ok(true)
            }
            None => Ok(false),
        }
    }

    fn take(&mut self, n: usize, poses: &str) -> Result<Vec<i64>> {
        while self.buf.len() < n {
            if !self.fill()? {
                return Err(Error::input(
                    &self.path,
                    format!("fewer timestamps than poses in {poses}"),
                ));
            }
        }
        Ok(self.buf.drain(..n).collect())
    }

    fn finish(&mut self, poses: &str) -> Result<()> {
        let mut rest = self.buf.len();
        self.buf.clear();
        while self.fill()? {
            rest += self.buf.len();
            self.buf.clear();
        }
        if rest > 0 {
            return Err(Error::input(
                &self.path,
                format!("{rest} more timestamps than poses in {poses}"),
            ));
        }
        Ok(())
    }
}
