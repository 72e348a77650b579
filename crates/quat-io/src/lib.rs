//! Orientation logs, exactly and at disk speed: the formats and the convert pipeline of quatkit.
//!
//! - Formats ([`Format`]): TUM, EuRoC, KITTI (+ a times file), PX4's `ulog2csv` CSV and any
//!   delimited table with a header. Readers stream blocks of whole lines ([`Reader`]); writers
//!   replace their files atomically ([`LogWriter`]).
//! - Time is `i64` nanoseconds parsed from the decimal text and written back as the shortest
//!   exact decimal, never through a float ([`time`]). Floats are parsed correctly rounded and
//!   written as the shortest string that reads back to the same bits ([`number`]).
//! - Memory is bounded by the block size (8 MiB by default; a longer line is an error naming it).
//!   Blocks are parsed and formatted on all cores, with the same output for any thread count.
//! - Errors are one line naming the file and line ([`Error`]).
//! - [`bag`]: ROS 1 bags, ROS 2 bags (sqlite3, MCAP) and MCAP files, decoded without ROS.
//! - [`pipeline`]: conventions (order, Hamilton/JPL, direction, frames), the invalid, duplicate
//!   and unsorted policies, renormalisation, unflip/canonical signs, resampling, and
//!   representations ([`Repr`]); [`info`]: the statistics of `quatkit info`.
//!
//! Read a TUM file, convert its rotations to Euler angles and write a CSV:
//!
//! ```
//! use quat_io::pipeline::{self, ConvertOptions, Meaning, Output};
//! use quat_io::{Format, ReadOptions, Repr, TimeUnit};
//! let dir = tempfile::tempdir()?;
//! let input = dir.path().join("gt.tum");
//! std::fs::write(&input, "1.5 0 0 0 0 0 0.7071067811865476 0.7071067811865476\n")?;
//! let out = dir.path().join("rpy.csv");
//! let opts = ConvertOptions {
//!     read: ReadOptions::new(Format::Tum),
//!     input: Meaning::default(),
//!     output: Output {
//!         path: Some(out.to_string_lossy().into_owned()),
//!         format: Format::Csv,
//!         times: None,
//!         repr: Repr::parse("euler:ZYX:deg").unwrap(),
//!         time_unit: TimeUnit::S,
//!         meaning: Meaning::default(),
//!     },
//!     invalid: Default::default(),
//!     duplicates: Default::default(),
//!     unsorted: Default::default(),
//!     renormalize: None,
//!     signs: Default::default(),
//!     resample: None,
//! };
//! let s = pipeline::convert_file(&input.to_string_lossy(), &opts, &mut |_| Ok(()))?;
//! assert_eq!(s.written, 1);
//! let text = std::fs::read_to_string(&out)?;
//! assert_eq!(text, "t,1_Z [deg],2_Y [deg],3_X [deg]\n1.5,90.0,0.0,0.0\n");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

pub mod bag;
pub mod blocks;
mod chunk;
pub mod compare;
pub mod conventions;
mod error;
mod format;
pub mod gimbal;
pub mod header;
pub mod info;
mod log_format;
pub mod number;
pub mod pipeline;
mod reader;
mod repr;
pub mod table;
pub mod time;
mod writer;

pub use chunk::{Chunk, Rot};
pub use error::{Error, Result};
pub use format::{auto_columns, parse_columns, Format, ReadOptions, COLUMN_KEYS};
pub use log_format::{Facts, LogFormat};
pub use quat_core::Vocab;
pub use reader::Reader;
pub use repr::{Repr, GRAMMAR};
pub use time::TimeUnit;
pub use writer::{Layout, LogWriter};
