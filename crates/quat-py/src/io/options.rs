//! The options dict of `quatkit convert` and `quatkit.io` (the command line's names) read into
//! quat-io's types, each option once. The spellings are the vocabularies' own ([`Vocab`]) and
//! the rules between options are quat-io's (`Resample::from_request`, `ConvertOptions::check`):
//! nothing here decides what an option may be.

use crate::args::must_be;
use crate::error::py_err;
use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quat_core::batch::{Order, ResampleMethod};
use quat_io::conventions::{Convention, Direction, Frames};
use quat_io::pipeline::{
    ConvertOptions, Duplicates, GapPolicy, Invalid, Meaning, Output, Resample, Signs, Unsorted,
};
use quat_io::table::{Delim, OnError};
use quat_io::{Format, ReadOptions, Repr, TimeUnit, Vocab};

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

    /// A vocabulary option ([`Vocab`]); an unknown spelling is a `ValueError` under the
    /// option's key.
    pub(crate) fn opt_choice<T: Vocab>(&self, key: &str) -> PyResult<Option<T>> {
        self.str(key)?
            .map(|s| {
                T::parse(&s)
                    .map_err(|_| PyValueError::new_err(format!("{}, got {s:?}", must_be::<T>(key))))
            })
            .transpose()
    }

    /// The same, with `default` when absent.
    pub(crate) fn choice<T: Vocab>(&self, key: &str, default: T) -> PyResult<T> {
        Ok(self.opt_choice(key)?.unwrap_or(default))
    }
}

pub(crate) fn read_options(o: &Opts, format: Format) -> PyResult<ReadOptions> {
    let mut r = ReadOptions::new(format);
    r.order = o.opt_choice::<Order>("in_order")?;
    r.times = o.str("times")?;
    r.columns = o.str("columns")?;
    r.time_unit = o.opt_choice::<TimeUnit>("time_unit")?;
    if let Some(sep) = o.str("sep")? {
        r.delim = Delim::parse(&sep).map_err(py_err)?;
    }
    r.on_error = o.choice("on_error", OnError::Error)?;
    if let Some(b) = o.get::<usize>("block_bytes")? {
        r.block_bytes = b;
    }
    Ok(r)
}

fn meaning(o: &Opts, side: &str, default_frames: Option<&str>) -> PyResult<Meaning> {
    let convention = o.choice(&format!("{side}_convention"), Convention::Hamilton)?;
    let direction = o.choice(&format!("{side}_direction"), Direction::BodyToWorld)?;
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
    Format::parse(name).map_err(|e| py_err(e.into()))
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
    let output = Output {
        path: o.str("output")?,
        format: to,
        times: o.str("times_out")?,
        repr,
        time_unit: o.choice("out_time_unit", TimeUnit::S)?,
        meaning: meaning(o, "out", None)?,
    };
    let at = o.get::<PyReadonlyArray1<i64>>("at")?;
    let resample = Resample::from_request(
        o.str("resample")?.as_deref(),
        at.map(|a| a.as_slice().map(|s| s.to_vec())).transpose()?,
        o.choice("method", ResampleMethod::Slerp)?,
        o.str("max_gap")?.as_deref(),
        o.choice("gap_policy", GapPolicy::Split)?,
    )
    .map_err(py_err)?;
    Ok(ConvertOptions {
        read: read_options(o, input)?,
        input: input_meaning(o, input_frames)?,
        output,
        invalid: o.choice("invalid", Invalid::Error)?,
        duplicates: o.choice("duplicates", Duplicates::Keep)?,
        unsorted: o.choice("unsorted", Unsorted::Keep)?,
        renormalize: o.get::<f64>("renormalize")?,
        signs: o.choice("signs", Signs::Keep)?,
        resample,
    })
}
