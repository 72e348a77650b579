//! Delimited text tables: one block of whole lines into columns, on all cores.
//!
//! A data line is split into fields (on runs of spaces and tabs, or on one delimiter byte with
//! the fields trimmed); blank lines and lines starting with `#` are skipped. Only the wanted
//! columns are parsed: the time exactly ([`crate::time`]), the floats correctly rounded
//! ([`crate::number`]). Memory per line is constant however many fields it has.
//!
//! A block is cut at line ends into pieces parsed in parallel (rayon); the pieces are joined in
//! order, so the result, and the first error reported, are the same for any number of threads.

use crate::number::parse_f64;
use crate::time::{parse_ns, TimeUnit};
use crate::{Error, Result};
use rayon::prelude::*;

/// How fields are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delim {
    /// Any run of spaces or tabs (TUM, KITTI).
    Whitespace,
    /// One byte, such as `,` or `;`; spaces around fields are ignored.
    Byte(u8),
}

impl Delim {
    /// A delimiter given as text: one byte, neither a newline nor a quote.
    ///
    /// ```
    /// use quat_io::table::Delim;
    /// assert_eq!(Delim::parse(";").unwrap(), Delim::Byte(b';'));
    /// assert!(Delim::parse("ab").is_err());
    /// ```
    pub fn parse(sep: &str) -> Result<Self> {
        match sep.as_bytes() {
            [b] if *b != b'\n' && *b != b'"' => Ok(Delim::Byte(*b)),
            _ => Err(Error::Usage(format!(
                "`read.delim` must be one character, not {sep:?}"
            ))),
        }
    }
}

quat_core::vocab! {
    /// What a malformed data line does: `"error"` or `"skip"`.
    #[derive(Default)]
    pub enum OnError("on_error", "malformed-line policy") {
        /// Stop with an error naming the file and line (the default).
        #[default]
        Error = "error",
        /// Skip the line and count it.
        Skip = "skip",
    }
}

/// One float column to take from each line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Col {
    /// Field index in the line (0-based).
    pub index: usize,
    /// Whether an infinite value (or one too large for a float) is an error: positions. `nan`
    /// stays allowed, as the mark of a missing value. Quaternions take any value: invalid rows
    /// are the pipeline's policy.
    pub finite: bool,
}

/// The layout of a table's data lines.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableSpec {
    /// Field separator.
    pub delim: Delim,
    /// The exact number of fields of every line, or `None` for "at least enough".
    pub fields: Option<usize>,
    /// The time field and its unit, if the table has one.
    pub time: Option<(usize, TimeUnit)>,
    /// The float fields, in the order wanted in each row.
    pub cols: Vec<Col>,
}

impl TableSpec {
    fn min_fields(&self) -> usize {
        let t = self.time.map_or(0, |(i, _)| i + 1);
        self.cols.iter().map(|c| c.index + 1).fold(t, usize::max)
    }
}

/// Rows parsed from a block: times, `k` floats per row (row-major), and each row's line number.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Nanoseconds (empty when the spec has no time column).
    pub t: Vec<i64>,
    /// `cols.len()` floats per row.
    pub v: Vec<f64>,
    /// The 1-based line number of each row.
    pub line: Vec<u64>,
    /// Malformed lines skipped ([`OnError::Skip`]).
    pub skipped: u64,
}

/// Bytes per piece parsed by one task: small enough to spread a block over the cores, big
/// enough that the join costs nothing.
const PIECE: usize = 256 << 10;

/// Parses a block of whole lines whose first line is `first_line` of `path`.
pub fn parse_block(
    block: &[u8],
    spec: &TableSpec,
    first_line: u64,
    on_error: OnError,
    path: &str,
) -> Result<Table> {
    let pieces = split_lines(block, PIECE);
    let parsed: Vec<(PieceResult, u64)> = pieces
        .par_iter()
        .map(|p| parse_piece(p, spec, on_error))
        .collect();
    let mut out = Table::default();
    let mut line0 = first_line;
    for (res, lines) in parsed {
        match res {
            Ok(mut t) => {
                t.line.iter_mut().for_each(|l| *l += line0);
                out.t.append(&mut t.t);
                out.v.append(&mut t.v);
                out.line.append(&mut t.line);
                out.skipped += t.skipped;
            }
            Err((rel, msg)) => return Err(Error::line(path, line0 + rel, msg)),
        }
        line0 += lines;
    }
    Ok(out)
}

/// Cuts `block` after line ends into pieces of about `size` bytes.
pub(crate) fn split_lines(block: &[u8], size: usize) -> Vec<&[u8]> {
    let mut out = Vec::with_capacity(block.len() / size + 1);
    let mut rest = block;
    while rest.len() > size {
        match memchr::memchr(b'\n', &rest[size..]) {
            Some(k) => {
                let (a, b) = rest.split_at(size + k + 1);
                out.push(a);
                rest = b;
            }
            None => break,
        }
    }
    if !rest.is_empty() {
        out.push(rest);
    }
    out
}

/// Line breaks in `piece` (the last line may lack one).
#[cfg(test)]
fn count_lines(piece: &[u8]) -> u64 {
    memchr::memchr_iter(b'\n', piece).count() as u64
}

/// The lines of `block`, without their `\n` or `\r\n`.
pub(crate) fn lines(block: &[u8]) -> impl Iterator<Item = &[u8]> {
    let block = block.strip_suffix(b"\n").unwrap_or(block);
    block
        .split(|&c| c == b'\n')
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
}

/// `line` without leading and trailing spaces, tabs and carriage returns.
pub(crate) fn trim(line: &[u8]) -> &[u8] {
    let blank = |c: &u8| matches!(*c, b' ' | b'\t' | b'\r');
    let a = line.iter().position(|c| !blank(c)).unwrap_or(line.len());
    let b = line.iter().rposition(|c| !blank(c)).map_or(a, |k| k + 1);
    &line[a..b]
}

/// A field as written, without surrounding spaces and one pair of double quotes.
fn unquote(field: &[u8]) -> &[u8] {
    let f = trim(field);
    match f {
        [b'"', inner @ .., b'"'] => inner,
        _ => f,
    }
}

/// Calls `each(index, field)` for every field of `line`; returns the number of fields.
pub(crate) fn fields<'a>(
    line: &'a [u8],
    delim: Delim,
    mut each: impl FnMut(usize, &'a [u8]),
) -> usize {
    let mut n = 0;
    match delim {
        Delim::Whitespace => {
            for f in line
                .split(|&c| c == b' ' || c == b'\t')
                .filter(|f| !f.is_empty())
            {
                each(n, f);
                n += 1;
            }
        }
        Delim::Byte(d) => {
            for f in line.split(|&c| c == d) {
                each(n, unquote(f));
                n += 1;
            }
        }
    }
    n
}

/// At most this many bytes of a bad line are quoted in its error.
const QUOTE: usize = 80;

fn quoted(line: &[u8]) -> String {
    let s = String::from_utf8_lossy(&line[..line.len().min(QUOTE)]).into_owned();
    if line.len() > QUOTE {
        format!("{s:?}...")
    } else {
        format!("{s:?}")
    }
}

/// A piece's rows, or its first error: the line's offset within the piece and the message.
type PieceResult = std::result::Result<Table, (u64, String)>;

/// Parses one piece in one pass over its bytes; also returns its number of line ends.
fn parse_piece(b: &[u8], spec: &TableSpec, on_error: OnError) -> (PieceResult, u64) {
    let k = spec.cols.len();
    let guess = b.len() / 48 + 1;
    let mut out = Table {
        t: Vec::with_capacity(if spec.time.is_some() { guess } else { 0 }),
        v: Vec::with_capacity(guess * k),
        line: Vec::with_capacity(guess),
        skipped: 0,
    };
    // slot[i]: where field i goes (0 = the time, 1 + j = float column j).
    let width = spec.min_fields();
    let mut slot = vec![usize::MAX; width];
    if let Some((i, _)) = spec.time {
        slot[i] = 0;
    }
    for (j, c) in spec.cols.iter().enumerate() {
        slot[c.index] = 1 + j;
    }
    let mut taken: Vec<&[u8]> = vec![&[]; k + 1];
    let n = b.len();
    let (mut i, mut rel) = (0usize, 0u64);
    while i < n {
        let start = i;
        while i < n && matches!(b[i], b' ' | b'\t' | b'\r') {
            i += 1;
        }
        if i == n {
            break;
        }
        if b[i] == b'\n' || b[i] == b'#' {
            i = memchr::memchr(b'\n', &b[i..]).map_or(n, |e| i + e + 1);
            rel += 1;
            continue;
        }
        let mut nf = 0usize;
        match spec.delim {
            Delim::Whitespace => loop {
                let s = i;
                while i < n && !matches!(b[i], b' ' | b'\t' | b'\r' | b'\n') {
                    i += 1;
                }
                put(&slot, &mut taken, nf, &b[s..i]);
                nf += 1;
                while i < n && matches!(b[i], b' ' | b'\t' | b'\r') {
                    i += 1;
                }
                if i >= n || b[i] == b'\n' {
                    break;
                }
            },
            Delim::Byte(d) => loop {
                let s = i;
                while i < n && b[i] != d && b[i] != b'\n' {
                    i += 1;
                }
                put(&slot, &mut taken, nf, unquote(&b[s..i]));
                nf += 1;
                if i >= n || b[i] == b'\n' {
                    break;
                }
                i += 1;
            },
        }
        let end = i;
        i = (i + 1).min(n);
        match parse_row(&taken, nf, spec, width, &mut out) {
            Ok(()) => out.line.push(rel),
            Err(msg) => match on_error {
                OnError::Skip => out.skipped += 1,
                OnError::Error => {
                    let raw = &b[start..end];
                    let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
                    return (Err((rel, format!("{msg}: {}", quoted(raw)))), 0);
                }
            },
        }
        rel += 1;
    }
    (Ok(out), rel)
}

/// Keeps field `f` if the spec wants it.
#[inline(always)]
fn put<'a>(slot: &[usize], taken: &mut [&'a [u8]], f: usize, field: &'a [u8]) {
    if let Some(&s) = slot.get(f) {
        if s != usize::MAX {
            taken[s] = field;
        }
    }
}

/// Checks the field count, parses the taken fields and appends the row (nothing on error).
fn parse_row(
    taken: &[&[u8]],
    n: usize,
    spec: &TableSpec,
    width: usize,
    out: &mut Table,
) -> std::result::Result<(), String> {
    match spec.fields {
        Some(want) if n != want => return Err(format!("expected {want} fields, found {n}")),
        None if n < width => return Err(format!("expected at least {width} fields, found {n}")),
        _ => {}
    }
    let t = match spec.time {
        Some((i, unit)) => Some(parse_ns(taken[0], unit).map_err(|e| {
            format!(
                "time {:?} (field {}) {e}",
                String::from_utf8_lossy(taken[0]),
                i + 1
            )
        })?),
        None => None,
    };
    let start = out.v.len();
    for (j, c) in spec.cols.iter().enumerate() {
        let f = taken[1 + j];
        match parse_f64(f) {
            Some(x) if !x.is_infinite() || !c.finite => out.v.push(x),
            res => {
                out.v.truncate(start);
                let what = if res.is_some() {
                    "is infinite"
                } else {
                    "is not a number"
                };
                return Err(format!(
                    "field {} {:?} {what}",
                    c.index + 1,
                    String::from_utf8_lossy(&f[..f.len().min(QUOTE)])
                ));
            }
        }
    }
    if let Some(t) = t {
        out.t.push(t);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tum() -> TableSpec {
        TableSpec {
            delim: Delim::Whitespace,
            fields: Some(3),
            time: Some((0, TimeUnit::S)),
            cols: vec![
                Col {
                    index: 2,
                    finite: false,
                },
                Col {
                    index: 1,
                    finite: true,
                },
            ],
        }
    }

    #[test]
    fn parses_lines_comments_and_crlf() {
        let b = b"# c\n1.5 2 3\r\n\n  2\t4   5  \n#x\n3 6 7";
        let t = parse_block(b, &tum(), 10, OnError::Error, "f").unwrap();
        assert_eq!(t.t, vec![1_500_000_000, 2_000_000_000, 3_000_000_000]);
        assert_eq!(t.v, vec![3.0, 2.0, 5.0, 4.0, 7.0, 6.0]);
        assert_eq!(t.line, vec![11, 13, 15]);
    }

    #[test]
    fn errors_name_the_line() {
        let b = b"1 2 3\n1 2\n";
        let e = parse_block(b, &tum(), 1, OnError::Error, "f.tum").unwrap_err();
        assert_eq!(
            e.to_string(),
            "f.tum:2: expected 3 fields, found 2: \"1 2\""
        );
        let e = parse_block(b"1 inf 3\n", &tum(), 7, OnError::Error, "f").unwrap_err();
        assert_eq!(
            e.to_string(),
            "f:7: field 2 \"inf\" is infinite: \"1 inf 3\""
        );
        let t = parse_block(b"1 2 nan\nx 1 1\n2 2 2\n", &tum(), 1, OnError::Skip, "f").unwrap();
        assert_eq!((t.t.len(), t.skipped), (2, 1));
        assert!(t.v[0].is_nan());
    }

    #[test]
    fn csv_fields_are_trimmed_and_unquoted() {
        let spec = TableSpec {
            delim: Delim::Byte(b','),
            fields: None,
            time: Some((1, TimeUnit::Ns)),
            cols: vec![Col {
                index: 0,
                finite: true,
            }],
        };
        let t = parse_block(b"\"1.5\" , 12,extra\n", &spec, 1, OnError::Error, "f").unwrap();
        assert_eq!((t.t[0], t.v[0]), (12, 1.5));
    }

    #[test]
    fn pieces_join_in_order_for_any_split() {
        let mut text = Vec::new();
        for i in 0..5000 {
            text.extend_from_slice(format!("{i} {i}.5 -{i}\n").as_bytes());
        }
        let whole = parse_block(&text, &tum(), 1, OnError::Error, "f").unwrap();
        for size in [1, 7, 100, 1 << 20] {
            let mut joined = Table::default();
            let mut line = 1;
            for p in split_lines(&text, size) {
                let mut t = parse_block(p, &tum(), line, OnError::Error, "f").unwrap();
                line += count_lines(p);
                joined.t.append(&mut t.t);
                joined.v.append(&mut t.v);
                joined.line.append(&mut t.line);
            }
            assert_eq!(joined, whole);
        }
    }
}
