//! Everything a conversion can be asked to do, parsed and checked once.

use crate::conventions::{Convention, Direction, Frames};
use crate::format::{Format, ReadOptions};
use crate::repr::Repr;
use crate::time::TimeUnit;
use crate::{Error, Result};
use quat_core::batch::ResampleMethod;
use quat_core::Vocab;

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

quat_core::vocab! {
    /// Non-finite or zero quaternions.
    #[derive(Default)]
    pub enum Invalid("invalid", "invalid-row policy") {
        /// An error naming the line (the default).
        #[default]
        Error = "error",
        /// Drop the row.
        Drop = "drop",
        /// Write the row as NaN.
        Nan = "nan",
    }
}

quat_core::vocab! {
    /// Rows whose stamp equals the previous row's.
    #[derive(Default)]
    pub enum Duplicates("duplicates", "duplicate-stamp policy") {
        /// Keep them as they are and count them (the default; resampling then asks for a
        /// policy).
        #[default]
        Keep = "keep",
        /// An error naming the line.
        Error = "error",
        /// The first row of each group.
        First = "first",
        /// The last row of each group.
        Last = "last",
        /// The mean rotation of each group (Markley) and the mean position.
        Mean = "mean",
    }
}

quat_core::vocab! {
    /// Rows whose stamp is earlier than an earlier row's.
    #[derive(Default)]
    pub enum Unsorted("unsorted", "unsorted-stamp policy") {
        /// Keep them and count them (the default; resampling then asks for a policy).
        #[default]
        Keep = "keep",
        /// An error naming the line.
        Error = "error",
        /// Drop them.
        Drop = "drop",
    }
}

quat_core::vocab! {
    /// Sign policy of the output quaternions (same rotations either way).
    #[derive(Default)]
    pub enum Signs("signs", "sign policy") {
        /// As computed.
        #[default]
        Keep = "keep",
        /// Hemisphere continuity: `q[i] . q[i-1] >= 0`, across chunks.
        Unflip = "unflip",
        /// `w >= 0` on every row (scipy's canonical form).
        Canonical = "canonical",
    }
}

quat_core::vocab! {
    /// Queries inside a gap (longer than the maximum gap, or across a PX4 reset).
    #[derive(Default)]
    pub enum GapPolicy("gap_policy", "gap policy") {
        /// No rows there (the default).
        #[default]
        Split = "split",
        /// NaN rows.
        Nan = "nan",
    }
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
                "`resample.rate`: the rate must be a positive decimal in Hz, not {text:?}"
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

impl Resample {
    /// The resampling a request asks for, with its rules checked: a rate (a decimal in Hz, see
    /// [`Target::rate`]) or the stamps of another log, not both; a maximum gap (decimal seconds,
    /// exact to the nanosecond) only with one of them. `None` when neither is given.
    ///
    /// ```
    /// use quat_io::pipeline::{GapPolicy, Resample, Target};
    /// let r = Resample::from_request(Some("100"), None, Default::default(), Some("0.05"), GapPolicy::Split);
    /// let r = r.unwrap().unwrap();
    /// assert_eq!(r.target, Target::Rate { num: 100, den: 1 });
    /// assert_eq!(r.max_gap, Some(50_000_000));
    /// assert!(Resample::from_request(None, None, Default::default(), Some("1"), GapPolicy::Split).is_err());
    /// ```
    pub fn from_request(
        rate: Option<&str>,
        at: Option<Vec<i64>>,
        method: ResampleMethod,
        max_gap: Option<&str>,
        gaps: GapPolicy,
    ) -> Result<Option<Self>> {
        let target = match (rate, at) {
            (Some(_), Some(_)) => {
                return Err(Error::Usage(
                    "`resample.rate` and `resample.at` are exclusive: give one".into(),
                ))
            }
            (Some(rate), None) => Some(Target::rate(rate)?),
            (None, Some(at)) => Some(Target::Times(at)),
            (None, None) => None,
        };
        let max_gap = match max_gap {
            Some(s) => Some(
                crate::time::parse_ns(s.trim().as_bytes(), TimeUnit::S)
                    .map_err(|e| Error::Usage(format!("`resample.max_gap` {s:?} {e} (seconds)")))?,
            ),
            None => None,
        };
        match target {
            Some(target) => Ok(Some(Resample {
                target,
                method,
                max_gap,
                gaps,
            })),
            None if max_gap.is_some() => Err(Error::Usage(
                "`resample.max_gap` applies to resampling: give `resample.rate` or `resample.at`"
                    .into(),
            )),
            None => Ok(None),
        }
    }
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
                "`output.repr` is for csv output; {} has a fixed layout",
                out.format.name()
            )));
        }
        if !matches!(out.repr, Repr::Quat(_)) && out.meaning.convention == Convention::Jpl {
            return Err(Error::Usage(
                "`output.meaning.convention` jpl applies to quaternions only; use `output.repr` quat".into(),
            ));
        }
        if out.meaning.frames.is_some() && self.input.frames.is_none() {
            return Err(Error::Usage(format!(
                "`output.meaning.frames`: the input frames of {} are unknown: give `input.frames` WORLD/BODY",
                self.read.format.name()
            )));
        }
        if let Some(tol) = self.renormalize {
            if tol.is_nan() || tol < 0.0 {
                return Err(Error::Usage(format!(
                    "`renormalize`: the tolerance must be >= 0, not {tol}"
                )));
            }
        }
        if let Some(r) = &self.resample {
            if let Some(g) = r.max_gap {
                if g <= 0 {
                    return Err(Error::Usage("`resample.max_gap` must be positive".into()));
                }
            }
            if let Target::Times(t) = &r.target {
                if let Some(k) = t.windows(2).position(|w| w[1] < w[0]) {
                    return Err(Error::Usage(format!(
                        "`resample.at`: the stamps are not sorted (row {} goes backwards)",
                        k + 2
                    )));
                }
            }
        }
        Ok(())
    }
}
