//! Everything a conversion can be asked to do, parsed and checked once.

use crate::conventions::{Convention, Direction, Frames};
use crate::format::{Format, ReadOptions};
use crate::repr::Repr;
use crate::time::TimeUnit;
use crate::{Error, Result};
use quat_core::batch::ResampleMethod;

/// What the stored quaternions mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Meaning {
    /// Hamilton or JPL.
    pub convention: Convention,
    /// body -> world or world -> body.
    pub direction: Direction,
    /// Named world/body frames, when known.
    pub frames: Option<Frames>,
}

/// Non-finite or zero quaternions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Invalid {
    /// An error naming the line (the default).
    #[default]
    Error,
    /// Drop the row.
    Drop,
    /// Write the row as NaN.
    Nan,
}

/// Rows whose stamp equals the previous row's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Duplicates {
    /// Keep them as they are and count them (the default; resampling then asks for a policy).
    #[default]
    Keep,
    /// An error naming the line.
    Error,
    /// The first row of each group.
    First,
    /// The last row of each group.
    Last,
    /// The mean rotation of each group (Markley) and the mean position.
    Mean,
}

/// Rows whose stamp is earlier than an earlier row's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Unsorted {
    /// Keep them and count them (the default; resampling then asks for a policy).
    #[default]
    Keep,
    /// An error naming the line.
    Error,
    /// Drop them.
    Drop,
}

/// Sign policy of the output quaternions (same rotations either way).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Signs {
    /// As computed.
    #[default]
    Keep,
    /// Hemisphere continuity: `q[i] . q[i-1] >= 0`, across chunks.
    Unflip,
    /// `w >= 0` on every row (scipy's canonical form).
    Canonical,
}

/// Queries inside a gap (longer than the maximum gap, or across a PX4 reset).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GapPolicy {
    /// No rows there (the default).
    #[default]
    Split,
    /// NaN rows.
    Nan,
}

/// Where to resample.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// A grid from the first stamp at a rate `num / den` Hz, exactly: `t0 + floor(k 1e9 den / num)`.
    Rate {
        /// Numerator of the rate.
        num: u64,
        /// Denominator of the rate.
        den: u64,
    },
    /// The sorted stamps of another log.
    Times(Vec<i64>),
}

impl Target {
    /// A rate given as a decimal (`"100"`, `"29.97"`), kept exact.
    pub fn rate(text: &str) -> Result<Self> {
        let bad = || {
            Error::Usage(format!(
                "--resample: the rate must be a positive decimal in Hz, not {text:?}"
            ))
        };
        let (int, frac) = text.trim().split_once('.').unwrap_or((text.trim(), ""));
        if int.len() + frac.len() == 0
            || int.len() + frac.len() > 18
            || !int.chars().chain(frac.chars()).all(|c| c.is_ascii_digit())
        {
            return Err(bad());
        }
        let num: u64 = format!("{int}{frac}").parse().map_err(|_| bad())?;
        if num == 0 {
            return Err(bad());
        }
        Ok(Target::Rate {
            num,
            den: 10u64.pow(frac.len() as u32),
        })
    }
}

/// Resampling.
#[derive(Clone, Debug, PartialEq)]
pub struct Resample {
    /// Where.
    pub target: Target,
    /// How.
    pub method: ResampleMethod,
    /// No interpolation across a gap longer than this (ns).
    pub max_gap: Option<i64>,
    /// What queries in a gap give.
    pub gaps: GapPolicy,
}

/// The output side.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// File, or `None`/`"-"` for standard output.
    pub path: Option<String>,
    /// Format.
    pub format: Format,
    /// KITTI: the stamps file.
    pub times: Option<String>,
    /// csv: the representation.
    pub repr: Repr,
    /// csv: the time unit.
    pub time_unit: TimeUnit,
    /// What the written quaternions mean (frames: the target frames).
    pub meaning: Meaning,
}

/// A whole conversion.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvertOptions {
    /// How to read the input.
    pub read: ReadOptions,
    /// What the input's quaternions mean.
    pub input: Meaning,
    /// Where and how to write.
    pub output: Output,
    /// Invalid quaternions.
    pub invalid: Invalid,
    /// Repeated stamps.
    pub duplicates: Duplicates,
    /// Stamps going backwards.
    pub unsorted: Unsorted,
    /// Normalise every quaternion; count those further than this from norm 1.
    pub renormalize: Option<f64>,
    /// Sign policy.
    pub signs: Signs,
    /// Resampling, if asked.
    pub resample: Option<Resample>,
}

impl ConvertOptions {
    /// Checks the combinations that cannot work, before anything is read.
    pub fn check(&self) -> Result<()> {
        let out = &self.output;
        if out.format != Format::Csv && out.repr != Repr::Quat(Default::default()) {
            return Err(Error::Usage(format!(
                "--repr is for --to csv; {} has a fixed layout",
                out.format.name()
            )));
        }
        if !matches!(out.repr, Repr::Quat(_)) && out.meaning.convention == Convention::Jpl {
            return Err(Error::Usage(
                "--out-convention jpl applies to quaternions only; use --repr quat".into(),
            ));
        }
        if out.meaning.frames.is_some() && self.input.frames.is_none() {
            return Err(Error::Usage(format!(
                "--frame-out: the input frames of {} are unknown: give --frame-in WORLD/BODY",
                self.read.format.name()
            )));
        }
        if let Some(tol) = self.renormalize {
            if tol.is_nan() || tol < 0.0 {
                return Err(Error::Usage(format!(
                    "--renormalize: the tolerance must be >= 0, not {tol}"
                )));
            }
        }
        if let Some(r) = &self.resample {
            if let Some(g) = r.max_gap {
                if g <= 0 {
                    return Err(Error::Usage("--max-gap must be positive".into()));
                }
            }
            if let Target::Times(t) = &r.target {
                if let Some(k) = t.windows(2).position(|w| w[1] < w[0]) {
                    return Err(Error::Usage(format!(
                        "--at: the stamps are not sorted (row {} goes backwards)",
                        k + 2
                    )));
                }
            }
        }
        Ok(())
    }
}
