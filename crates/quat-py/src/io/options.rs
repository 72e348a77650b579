//! The options dict of `quatkit convert` and `quatkit.io` (the command line's names) parsed
//! into quat-io's types, each option once.

use super::py_err;
use crate::conversion::{MethodArg, OrderArg};
use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_core::batch::{Order, ResampleMethod};
use quat_io::conventions::{Convention, Direction, Frames};
use quat_io::pipeline::{
    ConvertOptions, Duplicates, GapPolicy, Invalid, Meaning, Output, Resample, Signs, Target,
    Unsorted,
};
use quat_io::table::{Delim, OnError};
use quat_io::{Format, ReadOptions, Repr, TimeUnit};

/// Typed access to the options dict: absent and `None` are the same.
pub(crate) struct Opts<'a, 'py>(pub(crate) &'a Bound<'py, PyDict>);

impl<'py> Opts<'_, 'py> {
    pub(crate) fn get<T: for<'a> FromPyObject<'a, 'py>>(&self, key: &str) -> PyResult<Option<T>> {
        match self.0.get_item(key)? {
            Some(v) if !v.is_none() => v.extract::<T>().map(Some).map_err(Into::into),
            _ => Ok(None),
        }
    }

    pub(crate) fn str(&self, key: &str) -> PyResult<Option<String>> {
        self.get::<String>(key)
    }

    /// A string option mapped through `parse`, with `default` when absent.
    fn choice<T>(
        &self,
        key: &str,
        default: T,
        parse: impl Fn(&str) -> Option<T>,
        valid: &str,
    ) -> PyResult<T> {
        match self.str(key)? {
            None => Ok(default),
            Some(s) => parse(&s).ok_or_else(|| {
                PyValueError::new_err(format!("{key} must be one of {valid}, not {s:?}"))
            }),
        }
    }
}

pub(crate) fn read_options(o: &Opts, format: Format) -> PyResult<ReadOptions> {
    let mut r = ReadOptions::new(format);
    r.order = o.get::<OrderArg>("in_order")?.map(|a| a.0);
    r.times = o.str("times")?;
    r.columns = o.str("columns")?;
    r.time_unit = match o.str("time_unit")? {
        Some(s) => Some(TimeUnit::parse(&s).ok_or_else(|| {
            PyValueError::new_err(format!("time_unit must be s, ms, us or ns, not {s:?}"))
        })?),
        None => None,
    };
    if let Some(sep) = o.str("sep")? {
        r.delim = match sep.as_bytes() {
            [b] if *b != b'\n' && *b != b'"' => Delim::Byte(*b),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "sep must be one character, not {sep:?}"
                )))
            }
        };
    }
    r.on_error = o.choice(
        "on_error",
        OnError::Error,
        |s| match s {
            "error" => Some(OnError::Error),
            "skip" => Some(OnError::Skip),
            _ => None,
        },
        "error, skip",
    )?;
    if let Some(b) = o.get::<usize>("block_bytes")? {
        r.block_bytes = b;
    }
    Ok(r)
}

fn meaning(o: &Opts, side: &str, default_frames: Option<&str>) -> PyResult<Meaning> {
    let convention = match o.str(&format!("{side}_convention"))? {
        Some(s) => Convention::parse(&s).map_err(py_err)?,
        None => Convention::Hamilton,
    };
    let direction = match o.str(&format!("{side}_direction"))? {
        Some(s) => Direction::parse(&s).map_err(py_err)?,
        None => Direction::BodyToWorld,
    };
    let frames = match o
        .str(&format!("frame_{side}"))?
        .as_deref()
        .or(default_frames)
    {
        Some(s) => Some(Frames::parse(s).map_err(py_err)?),
        None => None,
    };
    Ok(Meaning {
        convention,
        direction,
        frames,
    })
}

pub(crate) fn format_of(name: &str) -> PyResult<Format> {
    Format::parse(name).map_err(py_err)
}

/// The input format's defaults for the meaning of its quaternions (PX4: NED/FRD).
pub(crate) fn input_meaning(o: &Opts, format_frames: Option<&str>) -> PyResult<Meaning> {
    meaning(o, "in", format_frames)
}

pub(super) fn convert_options(
    o: &Opts,
    input: Format,
    input_frames: Option<&str>,
) -> PyResult<ConvertOptions> {
    let to = format_of(
        &o.str("to")?
            .ok_or_else(|| PyValueError::new_err("option to: the output format is needed"))?,
    )?;
    let repr = match o.str("repr")? {
        Some(s) => Repr::parse(&s).map_err(PyValueError::new_err)?,
        None => Repr::Quat(Order::Wxyz),
    };
    let time_unit = o.choice(
        "out_time_unit",
        TimeUnit::S,
        TimeUnit::parse,
        "s, ms, us, ns",
    )?;
    let output = Output {
        path: o.str("output")?,
        format: to,
        times: o.str("times_out")?,
        repr,
        time_unit,
        meaning: meaning(o, "out", None)?,
    };
    let signs = o.choice(
        "signs",
        Signs::Keep,
        |s| match s {
            "keep" => Some(Signs::Keep),
            "unflip" => Some(Signs::Unflip),
            "canonical" => Some(Signs::Canonical),
            _ => None,
        },
        "keep, unflip, canonical",
    )?;
    let method = o
        .get::<MethodArg>("method")?
        .map_or(ResampleMethod::Slerp, |m| m.0);
    let gaps = o.choice(
        "gap_policy",
        GapPolicy::Split,
        |s| match s {
            "split" => Some(GapPolicy::Split),
            "nan" => Some(GapPolicy::Nan),
            _ => None,
        },
        "split, nan",
    )?;
    let max_gap = match o.str("max_gap")? {
        Some(s) => Some(
            quat_io::time::parse_ns(s.trim().as_bytes(), TimeUnit::S)
                .map_err(|e| PyValueError::new_err(format!("--max-gap {s:?} {e} (seconds)")))?,
        ),
        None => None,
    };
    let target = match (o.str("resample")?, o.get::<PyReadonlyArray1<i64>>("at")?) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "--resample and --at are exclusive: give one",
            ))
        }
        (Some(rate), None) => Some(Target::rate(&rate).map_err(py_err)?),
        (None, Some(at)) => Some(Target::Times(at.as_slice()?.to_vec())),
        (None, None) => None,
    };
    if max_gap.is_some() && target.is_none() {
        return Err(PyValueError::new_err(
            "--max-gap applies to resampling: give --resample RATE or --at FILE",
        ));
    }
    Ok(ConvertOptions {
        read: read_options(o, input)?,
        input: input_meaning(o, input_frames)?,
        output,
        invalid: o.choice(
            "invalid",
            Invalid::Error,
            |s| match s {
                "error" => Some(Invalid::Error),
                "drop" => Some(Invalid::Drop),
                "nan" => Some(Invalid::Nan),
                _ => None,
            },
            "error, drop, nan",
        )?,
        duplicates: o.choice(
            "duplicates",
            Duplicates::Keep,
            |s| match s {
                "keep" => Some(Duplicates::Keep),
                "error" => Some(Duplicates::Error),
                "first" => Some(Duplicates::First),
                "last" => Some(Duplicates::Last),
                "mean" => Some(Duplicates::Mean),
                _ => None,
            },
            "keep, error, first, last, mean",
        )?,
        unsorted: o.choice(
            "unsorted",
            Unsorted::Keep,
            |s| match s {
                "keep" => Some(Unsorted::Keep),
                "error" => Some(Unsorted::Error),
                "drop" => Some(Unsorted::Drop),
                _ => None,
            },
            "keep, error, drop",
        )?,
        renormalize: o.get::<f64>("renormalize")?,
        signs,
        resample: target.map(|target| Resample {
            target,
            method,
            max_gap,
            gaps,
        }),
    })
}
