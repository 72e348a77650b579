//! The log formats, what their numbers mean, and the options that read them.

use crate::table::{Delim, OnError};
use crate::time::TimeUnit;
use crate::{Error, Result};
use quat_core::batch::Order;

quat_core::vocab! {
    /// A text log format: the ones quat-io's reader and writer handle.
    pub enum Format("text_format", "text log format") {
        /// TUM RGB-D: `t tx ty tz qx qy qz qw`, seconds, spaces.
        Tum = "tum",
        /// EuRoC MAV: `t_ns, px, py, pz, qw, qx, qy, qz[, more]`, commas, a `#` header.
        Euroc = "euroc",
        /// KITTI odometry: 12 numbers per line (3x4 pose, row-major), times in a second file.
        Kitti = "kitti",
        /// PX4 `ulog2csv` of `vehicle_attitude`: `timestamp` (us), `q[0..3]` (w x y z).
        Px4 = "px4",
        /// Any delimited table with a header; columns mapped by name.
        Csv = "csv",
    }
}

impl Format {
    /// The quaternion storage order of the format (`None`: a matrix, or mapped by name).
    pub fn order(self) -> Option<Order> {
        match self {
            Format::Tum => Some(Order::Xyzw),
            Format::Euroc | Format::Px4 => Some(Order::Wxyz),
            Format::Kitti | Format::Csv => None,
        }
    }

    /// The time unit the format stores (for csv, the default when no unit is given).
    pub fn time_unit(self) -> TimeUnit {
        match self {
            Format::Tum | Format::Kitti | Format::Csv => TimeUnit::S,
            Format::Euroc => TimeUnit::Ns,
            Format::Px4 => TimeUnit::Us,
        }
    }

    /// The world/body frames the format defines, if any (PX4: NED/FRD).
    pub fn frames(self) -> Option<&'static str> {
        match self {
            Format::Px4 => Some("NED/FRD"),
            _ => None,
        }
    }

    /// Whether rows carry a position.
    pub fn has_position(self) -> bool {
        matches!(self, Format::Tum | Format::Euroc | Format::Kitti)
    }
}

/// How to read a log.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadOptions {
    /// The format.
    pub format: Format,
    /// The storage order when it differs from the format's (`--in-order`; not for csv/kitti).
    pub order: Option<Order>,
    /// KITTI: the times file (seconds, one per line).
    pub times: Option<String>,
    /// csv: `t=COL,w=COL,x=COL,y=COL,z=COL[,px=,py=,pz=,reset=]`; from the header when absent.
    pub columns: Option<String>,
    /// csv: the time column's unit (required for csv).
    pub time_unit: Option<TimeUnit>,
    /// csv: the delimiter.
    pub delim: Delim,
    /// Malformed lines: error or skip.
    pub on_error: OnError,
    /// Bytes per block (memory cap per stage; also the longest line accepted).
    pub block_bytes: usize,
}

impl ReadOptions {
    /// The defaults for `format`.
    pub fn new(format: Format) -> Self {
        ReadOptions {
            format,
            order: None,
            times: None,
            columns: None,
            time_unit: None,
            delim: Delim::Byte(b','),
            on_error: OnError::Error,
            block_bytes: crate::blocks::BLOCK_BYTES,
        }
    }
}

/// The csv column-mapping keys, in row order of what they fill.
pub const COLUMN_KEYS: [&str; 9] = ["t", "w", "x", "y", "z", "px", "py", "pz", "reset"];

/// Parses `t=time,w=qw,...` into `(key, column name)` pairs.
pub fn parse_columns(spec: &str) -> Result<Vec<(&'static str, String)>> {
    let mut out: Vec<(&'static str, String)> = Vec::new();
    for item in spec.split(',').filter(|s| !s.trim().is_empty()) {
        let (k, v) = item.split_once('=').ok_or_else(|| {
            Error::Usage(format!(
                "`read.columns`: {item:?} is not KEY=COLUMN (keys: {})",
                COLUMN_KEYS.join(", ")
            ))
        })?;
        let key = COLUMN_KEYS
            .into_iter()
            .find(|c| *c == k.trim())
            .ok_or_else(|| {
                Error::Usage(format!(
                    "`read.columns`: unknown key {:?} (keys: {})",
                    k.trim(),
                    COLUMN_KEYS.join(", ")
                ))
            })?;
        if out.iter().any(|(c, _)| *c == key) {
            return Err(Error::Usage(format!("`read.columns`: {key}= given twice")));
        }
        out.push((key, v.trim().to_owned()));
    }
    Ok(out)
}

/// Header names recognised without `--columns`, per key.
const AUTO: [(&str, &[&str]); 5] = [
    (
        "t",
        &[
            "t",
            "time",
            "timestamp",
            "#timestamp",
            "stamp",
            "time_ns",
            "t_ns",
        ],
    ),
    ("w", &["qw", "q_w", "w", "quat_w", "q_rs_w []", "q_rs_w"]),
    ("x", &["qx", "q_x", "x", "quat_x", "q_rs_x []", "q_rs_x"]),
    ("y", &["qy", "q_y", "y", "quat_y", "q_rs_y []", "q_rs_y"]),
    ("z", &["qz", "q_z", "z", "quat_z", "q_rs_z []", "q_rs_z"]),
];

/// The mapping when the header names t, qw, qx, qy, qz unambiguously.
pub fn auto_columns(header: &[String]) -> Option<Vec<(&'static str, String)>> {
    let low: Vec<String> = header
        .iter()
        .map(|h| h.trim().to_ascii_lowercase())
        .collect();
    AUTO.iter()
        .map(|(key, names)| {
            let hits: Vec<&String> = low.iter().filter(|h| names.contains(&h.as_str())).collect();
            match hits.as_slice() {
                [one] => Some((*key, (*one).clone())),
                _ => None,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_grammar() {
        let c = parse_columns("t=time, w=qw,x=qx ,y=qy,z=qz").unwrap();
        assert_eq!(c[0], ("t", "time".into()));
        assert_eq!(c[2], ("x", "qx".into()));
        assert!(parse_columns("t").is_err());
        assert!(parse_columns("q=a").is_err());
        assert!(parse_columns("t=a,t=b").is_err());
        let h: Vec<String> = ["time", "qz", "qy", "qx", "qw"].map(String::from).into();
        let a = auto_columns(&h).unwrap();
        assert_eq!(a[1], ("w", "qw".into()));
        let h: Vec<String> = ["time", "t", "qw", "qx", "qy", "qz"]
            .map(String::from)
            .into();
        assert!(auto_columns(&h).is_none());
    }
}
