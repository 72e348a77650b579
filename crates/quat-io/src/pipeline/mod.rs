//! The convert pipeline: read, clean, sign, resample, write, one block at a time.
//!
//! Stages, in order, each with its state carried from block to block so that the result does
//! not depend on the block size:
//!
//! 1. the input's rotations as Hamilton `[w, x, y, z]` body -> world (matrices converted,
//!    JPL or world -> body conjugated, frame presets changed);
//! 2. invalid rows, renormalisation;
//! 3. stamps going backwards, repeated stamps;
//! 4. signs (unflip or canonical);
//! 5. resampling (rate grid or another log's stamps, maximum gap, PX4 resets);
//! 6. the output convention and layout, written atomically.
//!
//! ```no_run
//! use quat_io::pipeline::{self, ConvertOptions, Meaning, Output};
//! use quat_io::{Format, ReadOptions, Repr, TimeUnit};
//! let opts = ConvertOptions {
//!     read: ReadOptions::new(Format::Tum),
//!     input: Meaning::default(),
//!     output: Output {
//!         path: Some("poses.kitti".into()),
//!         format: Format::Kitti,
//!         times: Some("times.txt".into()),
//!         repr: Repr::Quat(Default::default()),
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
//! let summary = pipeline::convert_file("groundtruth.tum", &opts, &mut |_| Ok(()))?;
//! println!("{} rows written", summary.written);
//! # Ok::<(), quat_io::Error>(())
//! ```

mod clean;
mod options;
mod output;
mod resample;
mod signs;

pub use options::{
    ConvertOptions, Duplicates, GapPolicy, Invalid, Meaning, Output, Resample, Signs, Target,
    Unsorted,
};

use crate::chunk::{Chunk, Rot};
use crate::conventions::{conjugate_rows, conjugated, FrameChange, Frames};
use crate::reader::Reader;
use crate::Result;
use clean::{StampRules, Stamps};
use output::OutStage;
use resample::Resampler;
use signs::SignStage;

/// What a conversion did, row by row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Data rows read.
    pub read: u64,
    /// Malformed lines skipped (`--on-error skip`).
    pub skipped: u64,
    /// Invalid quaternions (NaN, inf, all zero) seen.
    pub invalid: u64,
    /// Of those, rows dropped.
    pub dropped_invalid: u64,
    /// Rows whose norm was not exactly 1, normalised.
    pub renormalised: u64,
    /// Of those, rows further than the tolerance from norm 1.
    pub beyond_tolerance: u64,
    /// Rows whose stamp repeats the previous row's.
    pub duplicates: u64,
    /// Rows whose stamp is earlier than an earlier row's.
    pub unsorted: u64,
    /// Of those, rows dropped.
    pub unsorted_dropped: u64,
    /// Sign jumps repaired (unflip).
    pub flipped: u64,
    /// Rows negated (canonical).
    pub negated: u64,
    /// Rows near gimbal lock (Euler output): within [`crate::gimbal::GIMBAL_BAND_DEG`] of it, by
    /// [`crate::gimbal::near_gimbal_lock`].
    pub gimbal: u64,
    /// `--at` stamps outside the log's time span.
    pub outside: u64,
    /// Resampled stamps inside a gap.
    pub in_gap: u64,
    /// Rows written.
    pub written: u64,
}

/// Progress after each block read and each piece of resampled rows written: rows read so far.
/// Returning an error (for example [`crate::Error::Stopped`]) stops the conversion and removes
/// the partial output.
pub type Progress<'a> = dyn FnMut(u64) -> Result<()> + 'a;

/// Converts the log at `path` as `opts` says.
pub fn convert_file(path: &str, opts: &ConvertOptions, progress: &mut Progress) -> Result<Summary> {
    opts.check()?;
    let reader = Reader::open(path, &opts.read)?;
    convert(reader, path, opts, progress)
}

/// Converts chunks from any source (an in-memory log, a reader of another format) named `path`
/// in errors.
pub fn convert(
    chunks: impl IntoIterator<Item = Result<Chunk>>,
    path: &str,
    opts: &ConvertOptions,
    progress: &mut Progress,
) -> Result<Summary> {
    opts.check()?;
    let mut p = Pipeline::new(path, opts)?;
    for c in chunks {
        p.push(c?, progress)?;
        progress(p.summary.read)?;
    }
    p.finish(progress)
}

/// Stage 1: the input's rotations in the internal form (Hamilton, body -> world, `[w, x, y, z]`),
/// in the target frames when they are named.
pub struct Internal {
    conj: bool,
    frames: Option<FrameChange>,
}

impl Internal {
    /// For input quaternions meaning `input`, changed to the frames `target` if given.
    pub fn new(input: &Meaning, target: Option<Frames>) -> Self {
        let frames = match (input.frames, target) {
            (Some(a), Some(b)) => FrameChange::new(a, b),
            _ => None,
        };
        Internal {
            conj: conjugated(input.convention, input.direction),
            frames,
        }
    }

    /// Converts a chunk in place.
    pub fn apply(&self, c: &mut Chunk) {
        clean::to_quats(c);
        if self.conj {
            conjugate_rows(c.q_mut());
        }
        if let (Some(f), Rot::Quat(q)) = (&self.frames, &mut c.rot) {
            f.apply(q, c.p.as_deref_mut());
        }
    }
}

struct Pipeline<'a> {
    path: &'a str,
    opts: &'a ConvertOptions,
    input: Internal,
    rules: StampRules,
    stamps: Stamps,
    signs: SignStage,
    resample: Option<Resampler>,
    out: OutStage,
    summary: Summary,
}

impl<'a> Pipeline<'a> {
    fn new(path: &'a str, opts: &'a ConvertOptions) -> Result<Self> {
        Ok(Pipeline {
            path,
            opts,
            input: Internal::new(&opts.input, opts.output.meaning.frames),
            rules: StampRules {
                unsorted: opts.unsorted,
                duplicates: opts.duplicates,
                increasing: opts.resample.is_some(),
            },
            stamps: Stamps::default(),
            signs: SignStage::default(),
            resample: opts.resample.clone().map(Resampler::new),
            out: OutStage::create(&opts.output)?,
            summary: Summary::default(),
        })
    }

    fn push(&mut self, mut c: Chunk, progress: &mut Progress) -> Result<()> {
        let s = &mut self.summary;
        s.read += c.len() as u64;
        s.skipped += c.skipped;
        self.input.apply(&mut c);
        clean::invalid(&mut c, self.opts.invalid, self.path, s)?;
        if let Some(tol) = self.opts.renormalize {
            clean::renormalize(&mut c, tol, s);
        }
        if let Some(c) = self.stamps.push(c, &self.rules, self.path, s)? {
            self.ordered(c, progress)?;
        }
        Ok(())
    }

    /// Stages after the stamp policies. Resampling hands its rows over in pieces, each written
    /// and followed by a progress call, so that neither memory nor the time to act on an
    /// interrupt grows with the output rate.
    fn ordered(&mut self, mut c: Chunk, progress: &mut Progress) -> Result<()> {
        let s = &mut self.summary;
        self.signs.apply(&mut c, self.opts.signs, s);
        match &mut self.resample {
            Some(r) => {
                let out = &mut self.out;
                r.push(c, s, &mut |piece, s| {
                    out.write(piece, s)?;
                    progress(s.read)
                })
            }
            None => self.out.write(c, s),
        }
    }

    fn finish(mut self, progress: &mut Progress) -> Result<Summary> {
        if let Some(c) = self.stamps.finish(&self.rules) {
            self.ordered(c, progress)?;
        }
        if let Some(r) = &mut self.resample {
            r.finish(&mut self.summary);
        }
        self.out.commit()?;
        Ok(self.summary)
    }
}
