//! The per-pose errors of comparisons as CSV (`quatkit compare --errors FILE.csv`).
//!
//! A header line of the column names, then one line per pose: the estimate's name (quoted as
//! RFC 4180 quotes a field when it holds a comma, a quote or a line end), its stamp in int64 ns,
//! then each error in shortest round-trip digits in Python's `repr` layout
//! ([`crate::number::write_f64`]: the file reads back bit for bit; `nan` where a pose has no
//! value, such as a pose where no RPE pair starts).
//!
//! ```
//! use quat_io::compare::{write_errors_csv, ErrorRows};
//! let mut out = Vec::new();
//! let (t, ape) = ([5_i64, 15], [0.25, f64::NAN]);
//! let rows = ErrorRows { estimate: "a,b.txt", t: &t, columns: vec![&ape] };
//! let header = ["estimate", "t_ns", "ape_m"];
//! write_errors_csv(&mut out, "errors.csv", &header, &[rows], &mut || Ok(())).unwrap();
//! assert_eq!(out, b"estimate,t_ns,ape_m\n\"a,b.txt\",5,0.25\n\"a,b.txt\",15,nan\n");
//! ```

use crate::number::write_f64;
use crate::{Error, Result};
use rayon::prelude::*;
use std::io::Write;

/// Rows formatted per block: a few MB of text, so that `check` (the interrupt check) runs
/// every few milliseconds and the blocks' formatting spreads over the cores.
const BLOCK: usize = 1 << 15;

/// The errors of one estimate: its name, the stamps of its poses and one column per error.
pub struct ErrorRows<'a> {
    /// The estimate's name, the first field of each of its lines.
    pub estimate: &'a str,
    /// Each pose's stamp, ns.
    pub t: &'a [i64],
    /// The error columns, each as long as `t`.
    pub columns: Vec<&'a [f64]>,
}

/// `field` as a CSV field: as is, or quoted with its quotes doubled.
fn csv_field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// Writes `header` and then every run's lines to `out` (the file `path`, for messages), calling `check` after each block of
/// lines (an error from it stops the writing and is returned). A column shorter or longer than
/// its run's stamps, or a header of another width, is [`Error::Usage`] before anything is
/// written.
pub fn write_errors_csv(
    out: &mut dyn Write,
    path: &str,
    header: &[&str],
    runs: &[ErrorRows],
    check: &mut dyn FnMut() -> Result<()>,
) -> Result<()> {
    for r in runs {
        if r.columns.len() + 2 != header.len() || r.columns.iter().any(|c| c.len() != r.t.len()) {
            return Err(Error::Usage(format!(
                "errors of {}: {} stamps, columns of {:?} rows, header of {} names",
                r.estimate,
                r.t.len(),
                r.columns.iter().map(|c| c.len()).collect::<Vec<_>>(),
                header.len()
            )));
        }
    }
    let head: Vec<String> = header.iter().map(|h| csv_field(h)).collect();
    let io = |e| Error::io(path, e);
    out.write_all(format!("{}\n", head.join(",")).as_bytes())
        .map_err(io)?;
    for r in runs {
        let name = csv_field(r.estimate);
        let starts: Vec<usize> = (0..r.t.len()).step_by(BLOCK).collect();
        // Two blocks at a time per core: formatted in parallel, written in order.
        for group in starts.chunks(2 * rayon::current_num_threads().max(1)) {
            let texts: Vec<Vec<u8>> = group
                .par_iter()
                .map(|&a| lines(&name, r, a..(a + BLOCK).min(r.t.len())))
                .collect();
            for t in texts {
                out.write_all(&t).map_err(io)?;
                check()?;
            }
        }
    }
    Ok(())
}

/// The lines of rows `range` of `r`.
fn lines(name: &str, r: &ErrorRows, range: std::ops::Range<usize>) -> Vec<u8> {
    let mut b = Vec::with_capacity(range.len() * (name.len() + 24 + 24 * r.columns.len()));
    let mut int = itoa::Buffer::new();
    for i in range {
        b.extend_from_slice(name.as_bytes());
        b.push(b',');
        b.extend_from_slice(int.format(r.t[i]).as_bytes());
        for c in &r.columns {
            b.push(b',');
            write_f64(c[i], &mut b);
        }
        b.push(b'\n');
    }
    b
}
