//! The one error type of quat-io: every message is one line that names the file (and the line).

use std::fmt;
use std::io;

/// Why reading, converting or writing a log stopped. Nothing was half-written: writers remove
/// their temporary file before this reaches the caller.
#[derive(Debug)]
pub enum Error {
    /// A malformed or refused input line: `path:line: message`.
    Line {
        /// The input file.
        path: String,
        /// 1-based line number.
        line: u64,
        /// What is wrong with the line.
        msg: String,
    },
    /// An input that is inconsistent as a whole (missing header, too few timestamps, a policy
    /// needed): `path: message`.
    Input {
        /// The input file.
        path: String,
        /// What is wrong.
        msg: String,
    },
    /// An operating-system error on a file: `path: message`.
    Io {
        /// The file.
        path: String,
        /// The error.
        source: io::Error,
    },
    /// Options that do not fit together or are not known.
    Usage(String),
    /// The progress callback asked to stop (for example on Ctrl-C).
    Stopped,
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An error on `line` of `path`.
    pub fn line(path: &str, line: u64, msg: impl Into<String>) -> Self {
        Error::Line {
            path: path.to_owned(),
            line,
            msg: msg.into(),
        }
    }

    /// An error about `path` as a whole.
    pub fn input(path: &str, msg: impl Into<String>) -> Self {
        Error::Input {
            path: path.to_owned(),
            msg: msg.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &str, source: io::Error) -> Self {
        Error::Io {
            path: path.to_owned(),
            source,
        }
    }
}

/// The OS message without Rust's " (os error N)" suffix, as a user reads it.
fn os_message(e: &io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(k) => s[..k].to_owned(),
        None => s,
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Line { path, line, msg } => write!(f, "{path}:{line}: {msg}"),
            Error::Input { path, msg } => write!(f, "{path}: {msg}"),
            Error::Io { path, source } => write!(f, "{path}: {}", os_message(source)),
            Error::Usage(msg) => f.write_str(msg),
            Error::Stopped => f.write_str("stopped"),
        }
    }
}

impl<T: quat_core::Vocab> From<quat_core::Unknown<'_, T>> for Error {
    fn from(e: quat_core::Unknown<'_, T>) -> Self {
        Error::Usage(e.to_string())
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
