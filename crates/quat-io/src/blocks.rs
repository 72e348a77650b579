//! Reading a file as blocks of whole lines, in bounded memory.
//!
//! Each block holds at most `block_bytes` bytes (8 MiB unless set), cut after a line end; a line
//! longer than a block is an error naming it, so no input, however long its lines, needs more
//! than about one block of memory per stage.

use crate::{Error, Result};
use std::io::Read;

/// Bytes per block when the caller does not choose.
pub const BLOCK_BYTES: usize = 8 << 20;

/// The smallest block size accepted (a block must hold a line).
pub const MIN_BLOCK_BYTES: usize = 1 << 10;

/// Blocks of whole lines from a reader.
pub struct Blocks<R> {
    src: R,
    path: String,
    size: usize,
    /// Bytes read but not yet handed out (the start of a line).
    carry: Vec<u8>,
    /// The line number of the next block's first line.
    line: u64,
    eof: bool,
}

impl<R: Read> Blocks<R> {
    /// Blocks of at most `size` bytes from `src` (named `path` in errors), whose first byte is the
    /// start of line `line`.
    pub fn new(src: R, path: &str, size: usize, line: u64) -> Self {
        Blocks {
            src,
            path: path.to_owned(),
            size: size.max(MIN_BLOCK_BYTES),
            carry: Vec::new(),
            line,
            eof: false,
        }
    }

    /// Starts with `bytes` already read from the source (the data after a scanned preamble).
    pub fn starting_with(mut self, bytes: Vec<u8>) -> Self {
        self.carry = bytes;
        self
    }

    /// The next block and the number of its first line, or `None` at the end. The last line of
    /// a file gets a line end if it lacks one.
    pub fn next_block(&mut self) -> Result<Option<(u64, Vec<u8>)>> {
        let mut buf = std::mem::take(&mut self.carry);
        let mut filled = buf.len();
        // Zeroed once per block: a pipe hands out 64 KiB a read.
        buf.resize(self.size.max(filled), 0);
        while !self.eof && filled < self.size {
            match self.src.read(&mut buf[filled..]) {
                Ok(0) => self.eof = true,
                Ok(n) => filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(Error::io(&self.path, e)),
            }
        }
        buf.truncate(filled);
        if buf.is_empty() {
            return Ok(None);
        }
        let cut = match memchr::memrchr(b'\n', &buf) {
            Some(k) => k + 1,
            None if self.eof => {
                buf.push(b'\n');
                buf.len()
            }
            None => {
                return Err(Error::line(
                    &self.path,
                    self.line,
                    format!(
                        "the line is longer than {} bytes (the block size): is this a text log?",
                        self.size
                    ),
                ))
            }
        };
        self.carry = buf.split_off(cut);
        if self.eof && !self.carry.is_empty() {
            self.carry.push(b'\n');
        }
        let first = self.line;
        self.line += memchr::memchr_iter(b'\n', &buf).count() as u64;
        Ok(Some((first, buf)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &[u8], size: usize) -> Result<Vec<(u64, Vec<u8>)>> {
        let mut b = Blocks::new(text, "f", size, 1);
        let mut out = Vec::new();
        while let Some(x) = b.next_block()? {
            out.push(x);
        }
        Ok(out)
    }

    #[test]
    fn whole_lines_with_numbers() {
        let mut text = Vec::new();
        for i in 0..1000 {
            text.extend_from_slice(format!("line {i}\n").as_bytes());
        }
        text.extend_from_slice(b"last");
        let blocks = all(&text, 1024).unwrap();
        assert!(blocks.len() > 5);
        let mut joined = Vec::new();
        let mut line = 1;
        for (first, b) in &blocks {
            assert_eq!(*first, line);
            assert!(b.len() <= 1024 + 1 && b.ends_with(b"\n"));
            line += b.iter().filter(|&&c| c == b'\n').count() as u64;
            joined.extend_from_slice(b);
        }
        text.push(b'\n');
        assert_eq!(joined, text);
    }

    #[test]
    fn a_line_longer_than_a_block_is_an_error() {
        let mut text = b"1\n2\n".to_vec();
        text.extend(std::iter::repeat_n(b'9', 5000));
        text.push(b'\n');
        let e = all(&text, 1024).unwrap_err();
        assert_eq!(
            e.to_string(),
            "f:3: the line is longer than 1024 bytes (the block size): is this a text log?"
        );
    }
}
