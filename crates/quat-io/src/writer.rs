//! Writers: text tables formatted on all cores, each file replaced atomically.
//!
//! A file is written to a temporary file beside it, then renamed over the destination once
//! complete, so a failure (disk full, an interrupt) leaves the previous file as it was and no
//! partial output; dropping a writer without [`LogWriter::commit`] removes the temporary file.
//! (The data are not forced to the disk before the rename, as with numpy, pandas or polars: after
//! a power failure the new file may be empty.)
//! New files get the usual permissions (0666 less the umask). A file is written by a thread of
//! its own, so that the kernel's copy of one block overlaps the formatting of the next; at most
//! [`IN_FLIGHT`] formatted parts wait for it (bounded memory).

use crate::format::Format;
use crate::number::write_f64;
use crate::time::{write_ns, TimeUnit};
use crate::{Error, Result};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// Rows formatted by one task.
const ROWS_PER_TASK: usize = 8192;

/// Formatted parts waiting for the writing thread.
const IN_FLIGHT: usize = 4;

/// A temporary file written by a thread of its own: parts go in through a bounded channel; the
/// thread hands the file back at the end, or its first error. Dropping this without
/// [`Background::finish`] stops the thread, which removes the file, and waits for it.
struct Background {
    tx: Option<SyncSender<Vec<u8>>>,
    thread: Option<JoinHandle<std::io::Result<tempfile::NamedTempFile>>>,
}

impl Background {
    fn start(mut tmp: tempfile::NamedTempFile) -> Self {
        let (tx, rx) = sync_channel::<Vec<u8>>(IN_FLIGHT);
        let thread = std::thread::spawn(move || {
            for part in rx {
                tmp.as_file_mut().write_all(&part)?;
            }
            Ok(tmp)
        });
        Background {
            tx: Some(tx),
            thread: Some(thread),
        }
    }

    /// The thread's error, once it has stopped.
    fn failure(&mut self) -> std::io::Error {
        self.tx = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => e,
            _ => std::io::Error::other("the writing thread stopped"),
        }
    }

    fn send(&mut self, part: Vec<u8>) -> std::io::Result<()> {
        match self.tx.as_ref().map(|tx| tx.send(part)) {
            Some(Ok(())) => Ok(()),
            _ => Err(self.failure()),
        }
    }

    fn finish(mut self) -> std::io::Result<tempfile::NamedTempFile> {
        self.tx = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            _ => Err(std::io::Error::other("the writing thread stopped")),
        }
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        self.tx = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

enum Sink {
    Stdout(std::io::Stdout),
    /// A destination that is not a regular file (`/dev/null`, a FIFO, a terminal): written
    /// in place, as stdout is, since renaming a file onto it would replace the device.
    Device(std::fs::File),
    File {
        w: Background,
        path: String,
    },
}

/// Whether `dest` exists and is neither a regular file nor a folder (followed through links).
fn is_device(dest: &Path) -> bool {
    std::fs::metadata(dest).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// One delimited text file being written.
struct Text {
    sink: Sink,
    name: String,
}

impl Text {
    /// `path` `None` or `"-"` is standard output, and a device or FIFO is written in place
    /// (neither is atomic); a file is written to a temporary file beside it, renamed at commit.
    fn create(path: Option<&str>, header: Option<&str>) -> Result<Self> {
        let sink = match path {
            None | Some("-") => Sink::Stdout(std::io::stdout()),
            Some(p) if is_device(Path::new(p)) => Sink::Device(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(p)
                    .map_err(|e| Error::io(p, e))?,
            ),
            Some(p) => {
                let dest = Path::new(p);
                let dir = match dest.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                };
                if dest.is_dir() {
                    return Err(Error::input(p, "is a folder: give a file name to write"));
                }
                let name = dest
                    .file_name()
                    .map(|n| n.to_string_lossy())
                    .unwrap_or_default();
                let prefix = format!(".{name}.");
                let mut b = tempfile::Builder::new();
                b.prefix(&prefix).suffix(".tmp");
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    b.permissions(std::fs::Permissions::from_mode(0o666));
                }
                let tmp = b.tempfile_in(dir).map_err(|e| Error::io(p, e))?;
                Sink::File {
                    w: Background::start(tmp),
                    path: p.to_owned(),
                }
            }
        };
        let mut t = Text {
            sink,
            name: path.unwrap_or("-").to_owned(),
        };
        if let Some(h) = header {
            t.put(format!("{h}\n").into_bytes())?;
        }
        Ok(t)
    }

    fn put(&mut self, bytes: Vec<u8>) -> Result<()> {
        let r = match &mut self.sink {
            Sink::Stdout(s) => s.write_all(&bytes),
            Sink::Device(f) => f.write_all(&bytes),
            Sink::File { w, .. } => w.send(bytes),
        };
        r.map_err(|e| Error::io(&self.name, e))
    }

    /// Formats rows `0..n` with `row` (in parallel, joined in order) and writes them.
    fn rows(&mut self, n: usize, row: impl Fn(usize, &mut Vec<u8>) + Sync) -> Result<()> {
        let parts: Vec<Vec<u8>> = (0..n.div_ceil(ROWS_PER_TASK))
            .into_par_iter()
            .map(|k| {
                let mut s = Vec::with_capacity(ROWS_PER_TASK * 96);
                for i in k * ROWS_PER_TASK..((k + 1) * ROWS_PER_TASK).min(n) {
                    row(i, &mut s);
                    s.push(b'\n');
                }
                s
            })
            .collect();
        parts.into_iter().try_for_each(|p| self.put(p))
    }

    fn commit(self) -> Result<()> {
        match self.sink {
            Sink::Stdout(mut s) => s.flush().map_err(|e| Error::io("-", e)),
            Sink::Device(_) => Ok(()),
            Sink::File { w, path } => {
                let tmp = w.finish().map_err(|e| Error::io(&path, e))?;
                tmp.persist(&path).map_err(|e| Error::io(&path, e.error))?;
                Ok(())
            }
        }
    }
}

/// The layout written for each format.
#[derive(Clone, Debug, PartialEq)]
pub enum Layout {
    /// `t tx ty tz qx qy qz qw`, seconds.
    Tum,
    /// `t_ns,px,py,pz,qw,qx,qy,qz`.
    Euroc,
    /// 12 numbers per line; the stamps (seconds) in a second file.
    Kitti,
    /// `timestamp,q[0],q[1],q[2],q[3],quat_reset_counter`, whole microseconds.
    Px4,
    /// `t` in `unit`, then the values, under a header of `names` (the first is the time's).
    Csv {
        /// Column names, time first.
        names: Vec<String>,
        /// The time column's unit.
        unit: TimeUnit,
    },
}

const TUM_HEADER: &str = "# timestamp tx ty tz qx qy qz qw";
const EUROC_HEADER: &str =
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []";
const PX4_HEADER: &str = "timestamp,q[0],q[1],q[2],q[3],quat_reset_counter";

impl Layout {
    /// The layout of a fixed format (csv needs its column names: build [`Layout::Csv`]).
    pub fn of(format: Format) -> Option<Layout> {
        match format {
            Format::Tum => Some(Layout::Tum),
            Format::Euroc => Some(Layout::Euroc),
            Format::Kitti => Some(Layout::Kitti),
            Format::Px4 => Some(Layout::Px4),
            Format::Csv => None,
        }
    }
}

/// A log being written in one layout.
pub struct LogWriter {
    main: Text,
    times: Option<Text>,
    layout: Layout,
    rows: u64,
}

fn put_f(x: f64, s: &mut Vec<u8>, sep: u8) {
    s.push(sep);
    write_f64(x, s);
}

const ZERO: [f64; 3] = [0.0; 3];

impl LogWriter {
    /// Creates the output (`None` or `"-"`: standard output); KITTI needs `times`, the stamps file.
    pub fn create(path: Option<&str>, layout: Layout, times: Option<&str>) -> Result<Self> {
        let header = match &layout {
            Layout::Tum => Some(TUM_HEADER.to_owned()),
            Layout::Euroc => Some(EUROC_HEADER.to_owned()),
            Layout::Kitti => None,
            Layout::Px4 => Some(PX4_HEADER.to_owned()),
            Layout::Csv { names, .. } => Some(names.join(",")),
        };
        let times = match (&layout, times) {
            (Layout::Kitti, Some(t)) => Some(Text::create(Some(t), None)?),
            (Layout::Kitti, None) => {
                return Err(Error::Usage(
                    "writing KITTI needs a file for the stamps (`output.times` FILE)".into(),
                ))
            }
            _ => None,
        };
        Ok(LogWriter {
            main: Text::create(path, header.as_deref())?,
            times,
            layout,
            rows: 0,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Writes quaternion rows (`[w, x, y, z]`) for tum, euroc and px4. Missing positions are
    /// written as zeros; a missing reset counter as 0. PX4 stamps must be whole microseconds.
    pub fn write_quats(
        &mut self,
        t: &[i64],
        q: &[[f64; 4]],
        p: Option<&[[f64; 3]]>,
        reset: Option<&[i64]>,
    ) -> Result<()> {
        let pos = |i: usize| p.map_or(ZERO, |p| p[i]);
        match self.layout {
            Layout::Tum => self.main.rows(t.len(), |i, s| {
                write_ns(t[i], TimeUnit::S, s);
                pos(i).iter().for_each(|&x| put_f(x, s, b' '));
                let [w, x, y, z] = q[i];
                [x, y, z, w].iter().for_each(|&v| put_f(v, s, b' '));
            })?,
            Layout::Euroc => self.main.rows(t.len(), |i, s| {
                write_ns(t[i], TimeUnit::Ns, s);
                pos(i).iter().for_each(|&x| put_f(x, s, b','));
                q[i].iter().for_each(|&v| put_f(v, s, b','));
            })?,
            Layout::Px4 => {
                if let Some(k) = t.iter().position(|&v| v % 1000 != 0) {
                    return Err(Error::Usage(format!(
                        "px4 timestamps are whole microseconds; row {} has {} ns",
                        self.rows + k as u64 + 1,
                        t[k]
                    )));
                }
                self.main.rows(t.len(), |i, s| {
                    s.extend_from_slice(itoa::Buffer::new().format(t[i] / 1000).as_bytes());
                    q[i].iter().for_each(|&v| put_f(v, s, b','));
                    s.push(b',');
                    let r = reset.map_or(0, |r| r[i]);
                    s.extend_from_slice(itoa::Buffer::new().format(r).as_bytes());
                })?
            }
            Layout::Kitti | Layout::Csv { .. } => {
                return Err(Error::Usage(
                    "this layout takes matrices or values, not quaternions".into(),
                ))
            }
        }
        self.rows += t.len() as u64;
        Ok(())
    }

    /// Writes KITTI rows: row-major rotation `m` and position `p` as a 3x4 pose; stamps to the
    /// times file (seconds).
    pub fn write_matrices(
        &mut self,
        t: &[i64],
        m: &[[f64; 9]],
        p: Option<&[[f64; 3]]>,
    ) -> Result<()> {
        let Some(times) = self.times.as_mut() else {
            return Err(Error::Usage("only KITTI takes matrices".into()));
        };
        times.rows(t.len(), |i, s| write_ns(t[i], TimeUnit::S, s))?;
        self.main.rows(t.len(), |i, s| {
            let r = m[i];
            let pi = p.map_or(ZERO, |p| p[i]);
            for row in 0..3 {
                for c in 0..3 {
                    if row + c > 0 {
                        s.push(b' ');
                    }
                    write_f64(r[3 * row + c], s);
                }
                put_f(pi[row], s, b' ');
            }
        })?;
        self.rows += t.len() as u64;
        Ok(())
    }

    /// Writes csv rows: the time, then `k` values per row (`v` row-major).
    pub fn write_values(&mut self, t: &[i64], v: &[f64], k: usize) -> Result<()> {
        let Layout::Csv { unit, .. } = self.layout else {
            return Err(Error::Usage("only csv takes values".into()));
        };
        self.main.rows(t.len(), |i, s| {
            write_ns(t[i], unit, s);
            v[i * k..(i + 1) * k]
                .iter()
                .for_each(|&x| put_f(x, s, b','));
        })?;
        self.rows += t.len() as u64;
        Ok(())
    }

    /// Flushes and renames every file into place.
    pub fn commit(self) -> Result<()> {
        if let Some(t) = self.times {
            t.commit()?;
        }
        self.main.commit()
    }
}
