//! The lines before the data: blank lines, `#` comments and a header naming the columns.
//!
//! The header is the last leading line (commented or not) whose first field is not a number:
//! EuRoC writes `#timestamp [ns],p_RS_R_x [m],...`, ulog2csv `timestamp,q[0],...`. Data start at
//! the first line whose first field is a number.

use crate::number::parse_f64;
use crate::table::{fields, lines, trim, Delim};

/// What the leading lines hold.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Preamble {
    /// The header's field names, if there is a header.
    pub header: Option<Vec<String>>,
    /// Byte offset of the first data line.
    pub offset: usize,
    /// Its 1-based line number.
    pub line: u64,
}

/// Scans the leading lines of `head` (the first block of the file).
pub fn scan(head: &[u8], delim: Delim) -> Preamble {
    let mut p = Preamble {
        line: 1,
        ..Preamble::default()
    };
    for raw in lines(head) {
        let line = trim(raw);
        let comment = line.first() == Some(&b'#');
        let body = if comment { trim(&line[1..]) } else { line };
        let mut names = Vec::new();
        fields(body, delim, |_, f| {
            names.push(String::from_utf8_lossy(f).into_owned())
        });
        let numeric = names
            .first()
            .is_some_and(|f| parse_f64(f.as_bytes()).is_some());
        if !comment && !line.is_empty() && numeric {
            break;
        }
        if !names.is_empty() && !numeric && !body.is_empty() {
            p.header = Some(names);
        }
        p.offset += raw.len() + 1 + usize::from(head.get(p.offset + raw.len()) == Some(&b'\r'));
        p.line += 1;
    }
    p.offset = p.offset.min(head.len());
    p
}

/// The index of the column named `name` (case and surrounding spaces ignored).
pub fn find(header: &[String], name: &str) -> Option<usize> {
    let want = name.trim().to_ascii_lowercase();
    header
        .iter()
        .position(|h| h.trim().to_ascii_lowercase() == want)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_headers_and_data() {
        let p = scan(b"#timestamp [ns],x\n1,2\n", Delim::Byte(b','));
        assert_eq!(p.header, Some(vec!["timestamp [ns]".into(), "x".into()]));
        assert_eq!((p.offset, p.line), (18, 2));
        let p = scan(b"\n# a comment\n# 1 2 3\n1 2 3\n", Delim::Whitespace);
        assert_eq!(p.header, Some(vec!["a".into(), "comment".into()]));
        assert_eq!((p.offset, p.line), (21, 4));
        let p = scan(b"1 2\n", Delim::Whitespace);
        assert_eq!((p.header, p.offset, p.line), (None, 0, 1));
        let p = scan(b"t,qw\r\n5,1\r\n", Delim::Byte(b','));
        assert_eq!((p.offset, p.line), (6, 2));
        assert_eq!(find(&["T ".into(), "qw".into()], "t"), Some(0));
    }
}
