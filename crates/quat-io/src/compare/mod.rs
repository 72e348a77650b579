//! How far an estimated trajectory is from a reference: association, alignment, APE, RPE and
//! the KITTI segment metric, on exact int64-ns stamps.
//!
//! The public API, for the bindings:
//!
//! - [`Trajectory`] `{ name, t: Vec<i64>, p: Vec<[f64; 3]>, q: Vec<[f64; 4]> }`: stamps in ns,
//!   positions in metres, Hamilton body -> world quaternions `[w, x, y, z]`;
//!   [`Trajectory::new`] checks lengths, finiteness and sorted stamps; [`Trajectory::read`] and
//!   [`Trajectory::from_chunks`] read any format `convert` reads.
//! - [`CompareOptions`] (with [`Default`]): `sync` ([`Sync`]), `max_diff_ns`, `max_gap_ns`,
//!   `offset_ns`, `estimate_offset`, `max_offset_ns`, `align` ([`Align`]), `align_on`
//!   ([`AlignOn`]), `rpe` (`Option<`[`RpeOptions`]`>`: `delta`, `unit` ([`DeltaUnit`]),
//!   `all_pairs`, `rel_tol`), `segments`.
//! - [`compare`]`(&reference, &estimate, &opts) -> Result<`[`Comparison`]`>` and
//!   [`compare_files`]; the steps alone: [`associate()`], [`align_pairs`], [`ape`], [`rpe`],
//!   [`segments()`], [`estimate_offset()`], [`Stats::of`].
//! - Enums [`Sync`], [`Align`], [`DeltaUnit`]: `ALL`, `name()`, `parse()` (the error lists the
//!   choices).
//!
//! Conventions (evo's, `evo/core/metrics.py`): the estimate is aligned onto the reference
//! (`est' = s R est + t`, orientations `R q`); APE translation `|p_est' - p_ref|` (m), rotation
//! the angle of `R_ref^-1 R_est'` (deg); RPE over the pairs `(i, j)` chosen on the aligned
//! estimate, `E = (P_ref,i^-1 P_ref,j)^-1 (P_est,i^-1 P_est,j)`, translation `|t(E)|`, rotation
//! `angle(E)`.
//!
//! Memory: a trajectory holds 64 bytes per row (stamp, position, quaternion); a comparison holds
//! both inputs, the pairs (2 x 64 bytes) and the per-pair errors (8 bytes each per metric): about
//! 300 bytes per pair for APE and RPE, so 1e7 pairs take about 3 GB whatever the block size the
//! files are read in. The readers stream the files in blocks of `block_bytes`.

mod associate;
mod errors_csv;
mod metrics;
mod offset;
mod segments;
mod stats;

pub use associate::{associate, Associated};
pub use errors_csv::{write_errors_csv, ErrorRows};
pub use metrics::{ape, rpe, rpe_pairs, PoseErrors, RpeErrors};
pub use offset::{estimate_offset, OffsetEstimate};
pub use segments::{segments, SegmentError, Segments, SEGMENT_LENGTHS, SEGMENT_STEP};
pub use stats::Stats;

use crate::chunk::Chunk;
use crate::format::ReadOptions;
use crate::pipeline::{Internal, Invalid, Meaning};
use crate::reader::Reader;
use crate::{Error, Result, Vocab};
use quat_core::align::{Accumulator, AlignError, Model, Similarity};
use quat_core::{Quat, Rigid};
use rayon::prelude::*;

/// `ns` as exact decimal seconds, for messages.
pub(crate) fn secs(ns: i64) -> String {
    let mut s = Vec::new();
    crate::time::write_ns(ns, crate::TimeUnit::S, &mut s);
    String::from_utf8_lossy(&s).into_owned()
}

quat_core::vocab! {
    /// How estimate poses are paired with reference poses.
    #[derive(Default)]
    pub enum Sync("sync", "association") {
        /// evo's rule: for each stamp of the shorter log, the nearest stamp of the longer one
        /// (the earlier on a tie), kept when within `max_diff_ns`.
        Nearest = "nearest",
        /// Row `i` with row `i` (logs without stamps), up to the shorter length.
        Index = "index",
        /// The reference interpolated at each estimate stamp (slerp, linear position), never
        /// across a reference gap wider than `max_gap_ns` (the default).
        #[default]
        Interpolate = "interpolate",
    }
}

quat_core::vocab! {
    /// What the estimate is aligned by before the errors are taken.
    #[derive(Default)]
    pub enum Align("align", "alignment") {
        /// No alignment.
        None = "none",
        /// The first estimate pose onto the first reference pose.
        Origin = "origin",
        /// Rotation and translation (Horn), the default.
        #[default]
        Se3 = "se3",
        /// Rotation, translation and scale (Umeyama).
        Sim3 = "sim3",
        /// Rotation about z and translation (the 4-DoF fit of VIO).
        Yaw = "yaw",
    }
}

quat_core::vocab! {
    /// The unit of an RPE delta.
    #[derive(Default)]
    pub enum DeltaUnit("delta_unit", "RPE delta unit") {
        /// Frames (pairs `delta` indices apart).
        #[default]
        Frames = "f",
        /// Metres travelled along the aligned estimate.
        Metres = "m",
        /// Degrees of the orientations' angle, accumulated (evo's rule).
        Degrees = "deg",
        /// Radians, as degrees.
        Radians = "rad",
        /// Seconds between the stamps.
        Seconds = "s",
    }
}

/// Which pairs the alignment is fitted on (all of them by default; evo's `n_to_align` is
/// `First`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AlignOn {
    /// Every pair.
    #[default]
    All,
    /// The first `n` pairs.
    First(usize),
    /// Pairs `start..end` (0-based, `end` excluded).
    Window(usize, usize),
}

/// The relative pose error's pairs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RpeOptions {
    /// The distance between the two poses of a pair, in `unit`.
    pub delta: f64,
    /// The unit of `delta`.
    pub unit: DeltaUnit,
    /// Every pair `delta` apart (within `rel_tol`), not only consecutive ones.
    pub all_pairs: bool,
    /// The tolerance of all-pairs matching, relative to `delta` (evo's 0.1).
    pub rel_tol: f64,
}

impl Default for RpeOptions {
    /// One frame, consecutive pairs, tolerance 0.1 (evo's defaults).
    fn default() -> Self {
        RpeOptions {
            delta: 1.0,
            unit: DeltaUnit::Frames,
            all_pairs: false,
            rel_tol: 0.1,
        }
    }
}

/// Everything a comparison can be asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompareOptions {
    /// The association.
    pub sync: Sync,
    /// `Nearest`: the largest |dt| of a pair, ns (evo's default 0.01 s).
    pub max_diff_ns: i64,
    /// `Interpolate`: the widest reference interval interpolated across, ns (`None`: any).
    pub max_gap_ns: Option<i64>,
    /// Added to every estimate stamp before pairing (the estimate's clock offset), ns.
    pub offset_ns: i64,
    /// Estimate the clock offset from the angular speeds and add it to `offset_ns`.
    pub estimate_offset: bool,
    /// The largest offset `estimate_offset` searches, ns.
    pub max_offset_ns: i64,
    /// The alignment.
    pub align: Align,
    /// The pairs the alignment is fitted on.
    pub align_on: AlignOn,
    /// The relative pose error, when asked for.
    pub rpe: Option<RpeOptions>,
    /// The KITTI segment metric.
    pub segments: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            sync: Sync::Interpolate,
            max_diff_ns: 10_000_000,
            max_gap_ns: None,
            offset_ns: 0,
            estimate_offset: false,
            max_offset_ns: 5_000_000_000,
            align: Align::Se3,
            align_on: AlignOn::All,
            rpe: None,
            segments: false,
        }
    }
}

/// A trajectory: stamps (ns, non-decreasing), positions (m) and Hamilton body -> world
/// quaternions `[w, x, y, z]` (normalised by [`Trajectory::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Named in errors (a path, or "reference"/"estimate").
    pub name: String,
    /// Stamps, int64 ns.
    pub t: Vec<i64>,
    /// Positions.
    pub p: Vec<[f64; 3]>,
    /// Orientations, unit `[w, x, y, z]`.
    pub q: Vec<[f64; 4]>,
}

impl Trajectory {
    /// Checks and normalises: equal lengths, finite values, non-zero quaternions, stamps that
    /// never go backwards (an error names the first row that breaks a rule).
    pub fn new(name: &str, t: Vec<i64>, p: Vec<[f64; 3]>, mut q: Vec<[f64; 4]>) -> Result<Self> {
        if p.len() != t.len() || q.len() != t.len() {
            return Err(Error::input(
                name,
                format!(
                    "{} stamps, {} positions and {} quaternions",
                    t.len(),
                    p.len(),
                    q.len()
                ),
            ));
        }
        for i in 0..t.len() {
            if i > 0 && t[i] < t[i - 1] {
                return Err(Error::input(
                    name,
                    format!("row {i}: the stamp goes backwards (sort it first, e.g. with convert's unsorted policy)"),
                ));
            }
            if !p[i].iter().chain(&q[i]).all(|v| v.is_finite()) {
                return Err(Error::input(name, format!("row {i}: a non-finite value")));
            }
            match Quat::from_wxyz(q[i]).try_normalize() {
                Some(u) => q[i] = u.to_wxyz(),
                None => return Err(Error::input(name, format!("row {i}: a zero quaternion"))),
            }
        }
        Ok(Trajectory {
            name: name.to_owned(),
            t,
            p,
            q,
        })
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Pose `i` as a rigid transform (body -> world).
    pub fn pose(&self, i: usize) -> Rigid<f64> {
        Rigid::new(Quat::from_wxyz(self.q[i]), self.p[i])
    }

    /// The rows of `chunks` (any reader's), their quaternions in the internal form of `meaning`;
    /// rows with a non-finite or zero rotation or position follow `invalid` (`Error`: an error
    /// naming the line; `Drop` and `Nan`: left out). A format without positions is an error
    /// (the metrics need them).
    pub fn from_chunks(
        name: &str,
        chunks: impl IntoIterator<Item = Result<Chunk>>,
        meaning: &Meaning,
        invalid: Invalid,
    ) -> Result<Self> {
        if invalid == Invalid::Nan {
            return Err(Error::Usage(
                "`invalid` nan writes bad rows as NaN, and a comparison writes no rows: choose error or drop".into(),
            ));
        }
        let internal = Internal::new(meaning, None);
        let (mut t, mut p, mut q) = (vec![], vec![], vec![]);
        for c in chunks {
            let mut c = c?;
            internal.apply(&mut c);
            let Some(pos) = c.p.as_ref() else {
                return Err(Error::input(
                    name,
                    "the log has no positions: compare needs them",
                ));
            };
            for (i, pi) in pos.iter().enumerate() {
                let qi = c.q()[i];
                let ok =
                    pi.iter().chain(&qi).all(|v| v.is_finite()) && qi.iter().any(|&v| v != 0.0);
                if !ok {
                    match invalid {
                        Invalid::Error => {
                            return Err(Error::line(name, c.line[i], "a non-finite or zero rotation or position (`invalid` drop leaves such rows out)"))
                        }
                        // Nan is refused above: a comparison writes no rows to fill.
                        Invalid::Drop | Invalid::Nan => continue,
                    }
                }
                t.push(c.t[i]);
                p.push(*pi);
                q.push(qi);
            }
        }
        Trajectory::new(name, t, p, q)
    }

    /// [`Trajectory::from_chunks`] of the file at `path`, streamed in blocks.
    pub fn read(
        path: &str,
        read: &ReadOptions,
        meaning: &Meaning,
        invalid: Invalid,
    ) -> Result<Self> {
        Trajectory::from_chunks(path, Reader::open(path, read)?, meaning, invalid)
    }
}

/// The result of [`compare`].
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The pairs and what the association left out.
    pub pairs: Associated,
    /// The clock offset used (the given one plus the estimate, when asked), ns.
    pub offset_ns: i64,
    /// The offset estimate, when asked for.
    pub offset_estimate: Option<OffsetEstimate>,
    /// The transform applied to the estimate (`IDENTITY` for `Align::None`).
    pub alignment: Similarity<f64>,
    /// Pairs the alignment was fitted on.
    pub aligned_on: usize,
    /// The absolute pose errors per pair.
    pub ape: PoseErrors,
    /// Statistics of the APE translation (m).
    pub ape_trans: Stats,
    /// Statistics of the APE rotation angle (deg).
    pub ape_rot: Stats,
    /// The relative pose errors, when asked for.
    pub rpe: Option<RpeErrors>,
    /// Statistics of the RPE translation (m).
    pub rpe_trans: Option<Stats>,
    /// Statistics of the RPE rotation angle (deg).
    pub rpe_rot: Option<Stats>,
    /// The KITTI segment metric, when asked for.
    pub segments: Option<Segments>,
}

/// The transform of `align`, fitted on the pairs of `on` (the estimate's positions onto the
/// reference's), in parallel blocks merged in order (the same bits for any thread count).
/// Returns the transform and the number of pairs it was fitted on.
pub fn align_pairs(
    pairs: &Associated,
    align: Align,
    on: AlignOn,
) -> Result<(Similarity<f64>, usize)> {
    let n = pairs.len();
    let (start, end) = match on {
        AlignOn::All => (0, n),
        AlignOn::First(k) => (0, k.min(n)),
        AlignOn::Window(a, b) => {
            if a >= b || b > n {
                return Err(Error::Usage(format!(
                    "`align_on` window {a}:{b} is not within the {n} pairs"
                )));
            }
            (a, b)
        }
    };
    let used = end - start;
    let model = match align {
        Align::None => return Ok((Similarity::IDENTITY, 0)),
        Align::Origin => {
            if n == 0 {
                return Err(Error::Usage("no pairs to align the origin on".into()));
            }
            let t =
                quat_core::align::origin(pairs.estimate.pose(start), pairs.reference.pose(start));
            return Ok((t, 1));
        }
        Align::Se3 => Model::Se3,
        Align::Sim3 => Model::Sim3,
        Align::Yaw => Model::Yaw,
    };
    const BLOCK: usize = 1 << 16;
    let est = &pairs.estimate.p[start..end];
    let rf = &pairs.reference.p[start..end];
    let parts: Vec<Accumulator> = est
        .par_chunks(BLOCK)
        .zip(rf.par_chunks(BLOCK))
        .map(|(e, r)| {
            let mut a = Accumulator::new();
            for (&x, &y) in e.iter().zip(r) {
                // Finite by Trajectory::new and the interpolation of finite keys.
                let _ = a.add(x, y);
            }
            a
        })
        .collect();
    let mut acc = Accumulator::new();
    for a in &parts {
        acc.merge(a);
    }
    let fit = acc
        .solve::<f64>(model)
        .map_err(|e| align_error(e, align, used))?;
    Ok((fit, used))
}

/// A failed fit as one line, the sides named as the comparison's (the estimate is the source).
fn align_error(e: AlignError, align: Align, used: usize) -> Error {
    let side = |src: bool| if src { "estimate" } else { "reference" };
    let why = match e {
        AlignError::ZeroExtent { src } => format!("all {} positions coincide", side(src)),
        AlignError::Collinear { src, ratio, limit } => format!(
            "the {} positions are collinear (eigenvalue ratio {ratio:.3e} < {limit:.3e}): the rotation about their line is undetermined",
            side(src)
        ),
        AlignError::NoHorizontalExtent { src } => format!(
            "the {} positions lie on a vertical line: the yaw is undetermined",
            side(src)
        ),
        other => other.to_string(),
    };
    Error::Usage(format!(
        "cannot align {} on {used} pairs: {why}",
        align.name()
    ))
}

/// The estimate's poses moved by `t` (orientations `R q`, positions `s R p + t`).
pub fn apply(t: Similarity<f64>, traj: &Trajectory) -> Trajectory {
    let (p, q): (Vec<[f64; 3]>, Vec<[f64; 4]>) = traj
        .p
        .par_iter()
        .zip(&traj.q)
        .map(|(&p, &q)| {
            let m = t.transform_pose(Rigid::new(Quat::from_wxyz(q), p));
            (m.translation, m.rotation.to_wxyz())
        })
        .unzip();
    Trajectory {
        name: traj.name.clone(),
        t: traj.t.clone(),
        p,
        q,
    }
}

/// Compares `estimate` with `reference`: the offset (estimated when asked), the association,
/// the alignment, APE, and RPE and the segments when asked.
pub fn compare(
    reference: &Trajectory,
    estimate: &Trajectory,
    opts: &CompareOptions,
) -> Result<Comparison> {
    compare_checked(reference, estimate, opts, &mut || Ok(()))
}

/// [`compare`], calling `check` between its stages (offset, association, alignment, APE, RPE,
/// segments): an error it returns (an interrupt: [`Error::Stopped`]) ends the comparison there.
/// Each stage of 1e7 pairs takes about a second on two cores.
pub fn compare_checked(
    reference: &Trajectory,
    estimate: &Trajectory,
    opts: &CompareOptions,
    check: &mut dyn FnMut() -> Result<()>,
) -> Result<Comparison> {
    if let Some(r) = &opts.rpe {
        if !(r.delta > 0.0 && r.delta.is_finite() && r.rel_tol >= 0.0 && r.rel_tol.is_finite()) {
            return Err(Error::Usage(format!(
                "`rpe.delta` must be positive and `rpe.rel_tol` non-negative, not {} and {}",
                r.delta, r.rel_tol
            )));
        }
    }
    let mut offset_ns = opts.offset_ns;
    let offset_estimate = if opts.estimate_offset {
        let e = estimate_offset(reference, estimate, offset_ns, opts.max_offset_ns)?;
        offset_ns += e.offset_ns;
        check()?;
        Some(e)
    } else {
        None
    };
    let pairs = associate(
        reference,
        estimate,
        opts.sync,
        opts.max_diff_ns,
        opts.max_gap_ns,
        offset_ns,
    )?;
    check()?;
    let (alignment, aligned_on) = align_pairs(&pairs, opts.align, opts.align_on)?;
    let est = apply(alignment, &pairs.estimate);
    check()?;
    let ape = ape(&pairs.reference, &est);
    let ape_trans = Stats::of(&ape.trans);
    let ape_rot = Stats::of(&ape.rot_deg);
    check()?;
    let (rpe, rpe_trans, rpe_rot) = match &opts.rpe {
        Some(r) => {
            let e = rpe(&pairs.reference, &est, r)?;
            check()?;
            let (st, sr) = (Stats::of(&e.trans), Stats::of(&e.rot_deg));
            (Some(e), Some(st), Some(sr))
        }
        None => (None, None, None),
    };
    let segments = opts.segments.then(|| segments(&pairs.reference, &est));
    Ok(Comparison {
        pairs,
        offset_ns,
        offset_estimate,
        alignment,
        aligned_on,
        ape,
        ape_trans,
        ape_rot,
        rpe,
        rpe_trans,
        rpe_rot,
        segments,
    })
}

/// One side of [`compare_files`]: where and how to read it.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// The file.
    pub path: String,
    /// Its format and reader options.
    pub read: ReadOptions,
    /// What its quaternions mean.
    pub meaning: Meaning,
    /// Rows with a non-finite or zero value.
    pub invalid: Invalid,
}

/// [`compare`] of two files, read with quat-io's readers (any format `convert` reads).
pub fn compare_files(
    reference: &Input,
    estimate: &Input,
    opts: &CompareOptions,
) -> Result<Comparison> {
    let r = Trajectory::read(
        &reference.path,
        &reference.read,
        &reference.meaning,
        reference.invalid,
    )?;
    let e = Trajectory::read(
        &estimate.path,
        &estimate.read,
        &estimate.meaning,
        estimate.invalid,
    )?;
    compare(&r, &e, opts)
}
