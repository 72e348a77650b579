//! Every log format quatkit reads or writes, with the facts users are told about each: the one
//! table that the command line's choices, its notes on conventions, the output extensions and
//! the guess from a file name are made from.
//!
//! quat-io reads and writes the text formats ([`Format`]) and reads the bags ([`crate::bag`]);
//! the Python layer decodes ULog (pyulog) and Parquet (pyarrow), reads and writes Foxglove MCAP
//! (mcap) and Rerun recordings (rerun-sdk), and writes bags and Parquet, on the same facts.
//!
//! ```
//! use quat_io::{LogFormat, Vocab};
//! let f = LogFormat::guess("run_17.bag").unwrap();
//! assert_eq!(f, LogFormat::Rosbag);
//! assert_eq!(LogFormat::Euroc.extension(), "csv");
//! assert_eq!(LogFormat::parse("tum").unwrap().text(), Some(quat_io::Format::Tum));
//! ```

use crate::format::Format;
use std::path::Path;

quat_core::vocab! {
    /// A log format, by the name the command line takes (`--from`, `--to`).
    pub enum LogFormat("format", "log format") {
        /// TUM RGB-D text.
        Tum = "tum",
        /// EuRoC MAV CSV.
        Euroc = "euroc",
        /// KITTI odometry poses (and a times file).
        Kitti = "kitti",
        /// PX4 `ulog2csv` CSV of `vehicle_attitude`.
        Px4 = "px4",
        /// PX4 ULog (read only).
        Ulog = "ulog",
        /// A delimited table with a header.
        Csv = "csv",
        /// ROS 1 bag, ROS 2 bag (sqlite3 or MCAP), or an MCAP file.
        Rosbag = "rosbag",
        /// Apache Parquet with quatkit's schema and metadata.
        Parquet = "parquet",
        /// An MCAP file of Foxglove's well-known schemas (`foxglove.PoseInFrame`,
        /// `foxglove.FrameTransform`), for Foxglove's 3D panel.
        Mcap = "mcap",
        /// A Rerun recording (`.rrd`): the path, orientation axes and scalars on a timeline.
        Rerun = "rerun",
    }
}

/// What a format's numbers mean, as the command line prints it before converting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Facts {
    /// The quaternion storage (or matrix layout).
    pub order: &'static str,
    /// Hamilton or JPL (`"-"` for matrices).
    pub convention: &'static str,
    /// Which way the rotation maps.
    pub direction: &'static str,
    /// The world/body frames the format defines, if any.
    pub frames: Option<&'static str>,
    /// Where the time comes from and its unit.
    pub time: &'static str,
}

impl LogFormat {
    /// The text format quat-io reads and writes, if this is one.
    pub fn text(self) -> Option<Format> {
        match self {
            LogFormat::Tum => Some(Format::Tum),
            LogFormat::Euroc => Some(Format::Euroc),
            LogFormat::Kitti => Some(Format::Kitti),
            LogFormat::Px4 => Some(Format::Px4),
            LogFormat::Csv => Some(Format::Csv),
            LogFormat::Ulog
            | LogFormat::Rosbag
            | LogFormat::Parquet
            | LogFormat::Mcap
            | LogFormat::Rerun => None,
        }
    }

    /// Whether quatkit writes it (ULog is read only).
    pub fn writable(self) -> bool {
        self != LogFormat::Ulog
    }

    /// The file name extension of an output in this format (many-file runs name outputs so).
    pub fn extension(self) -> &'static str {
        match self {
            LogFormat::Tum => "tum",
            LogFormat::Euroc | LogFormat::Px4 | LogFormat::Csv => "csv",
            LogFormat::Kitti => "txt",
            LogFormat::Ulog => "ulg",
            LogFormat::Rosbag => "bag",
            LogFormat::Parquet => "parquet",
            LogFormat::Mcap => "mcap",
            LogFormat::Rerun => "rrd",
        }
    }

    /// The format a path's name (or a ROS 2 bag folder's `metadata.yaml`) makes certain, or
    /// `None` when it is ambiguous (`.csv`, `.txt`: several formats use them).
    pub fn guess(path: &str) -> Option<Self> {
        let low = path.to_ascii_lowercase();
        let ends = |exts: &[&str]| exts.iter().any(|e| low.ends_with(e));
        if ends(&[".bag", ".mcap", ".db3"]) || Path::new(path).join("metadata.yaml").is_file() {
            Some(LogFormat::Rosbag)
        } else if ends(&[".parquet"]) {
            Some(LogFormat::Parquet)
        } else if ends(&[".ulg"]) {
            Some(LogFormat::Ulog)
        } else if ends(&[".rrd"]) {
            Some(LogFormat::Rerun)
        } else if ends(&[".tum"]) {
            Some(LogFormat::Tum)
        } else {
            None
        }
    }

    /// What the format's numbers mean.
    pub fn facts(self) -> Facts {
        let hamilton = |order, frames, time| Facts {
            order,
            convention: "hamilton",
            direction: "body->world",
            frames,
            time,
        };
        match self {
            LogFormat::Tum => hamilton("xyzw", None, "s"),
            LogFormat::Euroc => hamilton("wxyz", None, "ns"),
            LogFormat::Kitti => Facts {
                convention: "-",
                ..hamilton("matrix row-major 3x4", None, "s (the times file)")
            },
            LogFormat::Px4 | LogFormat::Ulog => hamilton("wxyz", Some("NED/FRD"), "us"),
            LogFormat::Csv => hamilton("by the column mapping", None, "the time unit given"),
            LogFormat::Rosbag => Facts {
                direction: "body->world (child->parent)",
                ..hamilton(
                    "xyzw (geometry_msgs/Quaternion)",
                    None,
                    "header.stamp ns (or the receive time)",
                )
            },
            LogFormat::Parquet => Facts {
                order: "as its metadata says",
                convention: "as its metadata says",
                direction: "as its metadata says",
                frames: None,
                time: "t int64 ns",
            },
            LogFormat::Mcap => Facts {
                direction: "body->world (PoseInFrame; FrameTransform child->parent)",
                ..hamilton("xyzw (foxglove.Quaternion)", None, "timestamp ns")
            },
            LogFormat::Rerun => hamilton(
                "xyzw (Transform3D quaternion, float32)",
                None,
                "timeline time, timestamp[ns]",
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quat_core::Vocab;

    #[test]
    fn text_formats_agree_with_their_facts() {
        for f in LogFormat::ALL {
            if let Some(t) = f.text() {
                assert_eq!(t.name(), f.name());
                assert_eq!(t.frames(), f.facts().frames);
                if let Some(o) = t.order() {
                    assert_eq!(o.name(), f.facts().order);
                }
            }
        }
        assert_eq!(LogFormat::guess("a/B.ULG"), Some(LogFormat::Ulog));
        assert_eq!(LogFormat::guess("a.csv"), None);
    }
}
