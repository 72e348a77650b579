//! Time series of rotations: resampling keyframes at new times, and hemisphere continuity.
//!
//! Times are `i64` counts of a fixed unit ([`resample`]; nanoseconds, as numpy's
//! `datetime64[ns]` and `timedelta64[ns]` and ROS stamps, are the intended one, but only
//! differences and order matter), or `f64` in any unit ([`resample_f64_times`], for float
//! seconds, hours or microseconds, interpolated in f64 without rounding to a grid).

use super::groups::{GROUP, LANES};
use super::interp::{fast_body, slerp_group};
use super::soa::{from_soa, row, Soa};
use super::{kernel, same_len, BatchError, Order};
use crate::{Quat, Real};

crate::vocab! {
    /// How [`resample`] interpolates between the two keyframes around a query time, spelled
    /// `"slerp"`, `"nlerp"` or `"nearest"` ([`crate::Vocab`]).
    #[derive(Default)]
    pub enum ResampleMethod("method", "interpolation method") {
        /// [`Quat::slerp`]: constant angular speed along the shortest arc (the default).
        #[default]
        Slerp = "slerp",
        /// [`Quat::nlerp`]: normalised linear interpolation along the shortest arc (faster; not
        /// at constant speed, see its error figures).
        Nlerp = "nlerp",
        /// The nearer keyframe as stored (no flip); at the exact middle, the later one.
        Nearest = "nearest",
    }
}

/// A time stamp of the resampling walk: ordered, with the fraction of an interval.
trait Time: Copy + PartialOrd {
    /// `(s - t0) / (t1 - t0)` in f64, for `t0 < s < t1`.
    fn fraction(s: Self, t0: Self, t1: Self) -> f64;
    /// False for a NaN or infinite float time.
    fn is_finite(self) -> bool;
}

impl Time for i64 {
    /// Both differences are positive and exact in `u64`; one rounding each to f64, one division.
    #[inline(always)]
    fn fraction(s: i64, t0: i64, t1: i64) -> f64 {
        let num = s.wrapping_sub(t0) as u64 as f64;
        let den = t1.wrapping_sub(t0) as u64 as f64;
        num / den
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        true
    }
}

impl Time for f64 {
    /// Two roundings of the differences and one of the division: within about 1.5 ulp (f64) of the
    /// exact fraction of the given times, and within `[0, 1]`.
    #[inline(always)]
    fn fraction(s: f64, t0: f64, t1: f64) -> f64 {
        (s - t0) / (t1 - t0)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

/// The first index whose time is not finite, or smaller than its predecessor.
#[inline]
fn check_times<S: Time>(argument: &'static str, x: &[S]) -> Result<(), BatchError> {
    if let Some(index) = x.iter().position(|t| !t.is_finite()) {
        return Err(BatchError::NotFinite { argument, index });
    }
    match x.windows(2).position(|w| w[1] < w[0]) {
        Some(i) => Err(BatchError::Unsorted {
            argument,
            index: i + 1,
        }),
        None => Ok(()),
    }
}

/// What a query time is, relative to the keyframes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Query {
    /// Strictly between key `j` and key `j + 1`.
    Between,
    /// Exactly at key `j` (the last of equal times).
    AtKey,
    /// Before the first or after the last keyframe.
    Outside,
}

/// Normalised lerp of one row along the shortest arc, as [`Quat::nlerp`] for inputs whose lerp
/// has a normal `|r|^2` (which [`fast_ok`] inputs have).
#[inline(always)]
fn nlerp_lane<T: Real>(a: [T; 4], b: [T; 4], t: T) -> [T; 4] {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    let b = if d < T::ZERO {
        [-b[0], -b[1], -b[2], -b[3]]
    } else {
        b
    };
    let s = T::ONE - t;
    let r = [
        a[0] * s + b[0] * t,
        a[1] * s + b[1] * t,
        a[2] * s + b[2] * t,
        a[3] * s + b[3] * t,
    ];
    let k = T::ONE / (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt();
    [r[0] * k, r[1] * k, r[2] * k, r[3] * k]
}

/// Queries that [`locate`] takes at a time, and the keys it counts over for them: twice as
/// many, so that keys may come up to about twice as often as queries.
const BLOCK: usize = 8;
const WINDOW: usize = 2 * BLOCK;

/// For each query `s = sc[l]` (sorted), `at[l]` = the last key index `k >= j` with
/// `times[k] <= s` (the last of equal times), or `j` when there is none; returns the last
/// query's, the `j` of the next call (or `j` for no query). `times` is non-decreasing, not
/// empty, and `j` in range; so j only moves forward, by at most n - 1 steps over a whole call.
///
/// A plain walk mispredicts its loop exit about once per query when the steps between
/// queries vary, as with jittered or random times. So with `COUNT`, in blocks of [`BLOCK`]
/// queries whose keys lie within the next [`WINDOW`] keys, each index is `j` plus the number of
/// those keys at or before `s` (they are sorted): a fixed-length count that vectorises, with no
/// branch: faster for random times, about even for a regular grid (whose steps the branch
/// predictor learns). Denser keys take the walk, whose long steps make the one exit cheap,
/// and so do the last queries, within [`WINDOW`] keys of the end. `COUNT` is for the paths that
/// compare 64-bit lanes (AVX2, NEON); on SSE2, which has no 64-bit integer compare, the count of
/// int64 times was the slower.
#[inline(always)]
fn locate<S: Time, const COUNT: bool>(
    times: &[S],
    mut j: usize,
    sc: &[S],
    at: &mut [usize],
) -> usize {
    let last = times.len() - 1;
    for (sb, ab) in sc.chunks(BLOCK).zip(at.chunks_mut(BLOCK)) {
        let s_max = sb[sb.len() - 1];
        let window = times[j + 1..].first_chunk::<WINDOW>();
        if let Some(keys) = window.filter(|w| COUNT && w[WINDOW - 1] > s_max) {
            for (a, &s) in ab.iter_mut().zip(sb) {
                *a = j + keys.iter().filter(|&&tk| tk <= s).count();
            }
            j = ab[ab.len() - 1];
        } else {
            for (a, &s) in ab.iter_mut().zip(sb) {
                while j < last && times[j + 1] <= s {
                    j += 1;
                }
                *a = j;
            }
        }
    }
    j
}

/// The walk and interpolation of [`resample`] and [`resample_f64_times`], for either time type:
/// the keys, the query times, and the output.
#[inline(always)]
fn resample_rows<T: Real, S: Time, const FMA: bool>(
    (times, q, order): (&[S], &[[T; 4]], Order),
    new_times: &[S],
    (out, out_order): (&mut [[T; 4]], Order),
    method: ResampleMethod,
) -> Result<usize, BatchError> {
    same_len("q", times.len(), q.len())?;
    same_len("out", new_times.len(), out.len())?;
    check_times("times", times)?;
    check_times("new_times", new_times)?;
    let (first, last) = match (times.first(), times.last()) {
        (Some(&f), Some(&l)) => (f, l),
        _ => {
            out.fill([T::NAN; 4]);
            return Ok(out.len());
        }
    };
    let nan = [T::NAN; 4];
    let mut outside = 0usize;
    let mut j = 0usize;
    let mut at = [0usize; GROUP];
    let mut u = [T::ZERO; GROUP];
    let mut kind = [Query::Outside; GROUP];
    let zero: Soa<T> = [[T::ZERO; GROUP]; 4];
    let (mut sa, mut sb, mut so) = (zero, zero, zero);
    for (sc, oc) in new_times.chunks(GROUP).zip(out.chunks_mut(GROUP)) {
        // Every query of the group strictly between two keys: the interpolation writes them all.
        let mut all_between = true;
        j = locate::<S, FMA>(times, j, sc, &mut at);
        for (l, &s) in sc.iter().enumerate() {
            if s < first || s > last {
                (kind[l], u[l]) = (Query::Outside, T::ZERO);
                all_between = false;
                continue;
            }
            let j = at[l];
            if times[j] == s {
                (kind[l], u[l]) = (Query::AtKey, T::ZERO);
                all_between = false;
            } else {
                let f = S::fraction(s, times[j], times[j + 1]);
                (kind[l], u[l]) = (Query::Between, T::from_f64(f));
            }
        }
        let len = sc.len();
        let key = |l: usize| order.load(&q[at[l]]);
        let next = |l: usize| {
            if kind[l] == Query::Between {
                order.load(&q[at[l] + 1])
            } else {
                order.load(&q[at[l]])
            }
        };
        let mut done = false;
        if len == GROUP && method != ResampleMethod::Nearest {
            // The keys of each query, gathered straight into component arrays.
            for l in 0..GROUP {
                let (a, b) = (key(l).to_wxyz(), next(l).to_wxyz());
                for c in 0..4 {
                    (sa[c][l], sb[c][l]) = (a[c], b[c]);
                }
            }
            // Every fraction is in [0, 1]: the test's `unit` holds whenever the group is fast.
            if fast_body::<T, FMA>(&sa, &sb, &u).is_some() {
                if method == ResampleMethod::Slerp {
                    slerp_group::<T, FMA, true>(&sa, &sb, &u, &mut so);
                    from_soa(&so, oc, out_order);
                } else {
                    for (l, o) in oc.iter_mut().enumerate() {
                        *o = out_order.row_from_wxyz(nlerp_lane(row(&sa, l), row(&sb, l), u[l]));
                    }
                }
                done = true;
                if all_between {
                    continue;
                }
            }
        }
        for (l, o) in oc.iter_mut().enumerate() {
            *o = match kind[l] {
                Query::Outside => {
                    outside += 1;
                    nan
                }
                Query::AtKey => out_order.store(key(l)),
                Query::Between if done => *o,
                Query::Between => out_order.store(match method {
                    ResampleMethod::Slerp => key(l).slerp(next(l), u[l]),
                    ResampleMethod::Nlerp => key(l).nlerp(next(l), u[l]),
                    ResampleMethod::Nearest => {
                        if u[l] < T::HALF {
                            key(l)
                        } else {
                            next(l)
                        }
                    }
                }),
            };
        }
    }
    Ok(outside)
}

/// Defines the public resample kernels, one per time type, each [`resample_rows`] compiled per
/// instruction set.
macro_rules! resample_kernels {
    ($($(#[$meta:meta])* pub fn $name:ident(times: &[$time:ty]);)+) => {$(
        kernel! {
            $(#[$meta])*
            pub fn $name<T: Real>(
                times: &[$time],
                q: &[[T; 4]],
                order: Order,
                new_times: &[$time],
                out: &mut [[T; 4]],
                out_order: Order,
                method: ResampleMethod,
            ) -> Result<usize, BatchError> {
                resample_rows::<T, _, FMA>((times, q, order), new_times, (out, out_order), method)
            }
        }
    )+};
}

resample_kernels! {
    /// Resamples the keyframes `(times[k], q[k])` at the query times `new_times`: a merge walk
    /// over both sorted arrays, O(N + M).
    ///
    /// Times are `i64` (nanoseconds, by convention; see the module). For a query `s` strictly
    /// between keys `j` and `j + 1` the fraction is
    /// `u = ((s - times[j]) as f64 / (times[j + 1] - times[j]) as f64)` rounded to `T` (the
    /// differences are exact), and `out` is `method`'s interpolation of `q[j]`, `q[j + 1]` at `u`:
    /// for `Slerp` and `Nlerp` along the shortest arc of that interval (`q[j + 1]` is flipped into
    /// `q[j]`'s hemisphere, as [`Quat::slerp`] does, with its bounds). A query equal to a key time
    /// gives that key exactly (in `out_order`); for repeated key times (a step in the data) the
    /// later key is taken, and no interval of zero length is ever divided by. Queries before
    /// `times[0]` or after the last key give NaN rows (no extrapolation; an empty `times` makes every
    /// row NaN). Intervals touching a zero or non-finite key give NaN rows (`Slerp`, `Nlerp`).
    ///
    /// `times` must be non-decreasing (repeats allowed) and `new_times` too, else
    /// [`BatchError::Unsorted`] names the first offending index; lengths: `q` as `times`, `out` as
    /// `new_times`. Nothing is written on error. Returns the number of NaN rows from queries
    /// outside the keyframe range.
    pub fn resample(times: &[i64]);

    /// [`resample`] with `f64` times in any unit (float seconds, hours, microseconds): the walk,
    /// the key and outside rules and the bounds are those of [`resample`]; the fraction of a query
    /// `s` strictly between keys `j` and `j + 1` is `(s - times[j]) / (times[j + 1] - times[j])`
    /// computed in f64 (within about 1.5 ulp of f64 of the exact fraction of the given times) and
    /// then rounded to `T`, so no time is rounded to a grid first. NaN or infinite times are
    /// refused with [`BatchError::NotFinite`] (before the sort check), unsorted ones with
    /// [`BatchError::Unsorted`]; nothing is written on error. Returns the number of NaN rows from
    /// queries outside the keyframe range.
    pub fn resample_f64_times(times: &[f64]);
}

/// The state [`unflip`] carries from one chunk of a series to the next: the last output row that
/// can serve as the hemisphere reference (`None` before the first finite non-zero row).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct UnflipState<T: Real> {
    /// The last reference row (as a quaternion, so independent of the chunks' [`Order`]).
    pub last: Option<Quat<T>>,
}

impl<T: Real> UnflipState<T> {
    /// The state at the start of a series: no reference yet.
    pub const fn new() -> Self {
        UnflipState { last: None }
    }
}

/// True for a row that can be a hemisphere reference: finite and not zero.
#[inline(always)]
fn reference<T: Real>(r: &[T; 4]) -> bool {
    let n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
    (r[0].is_finite() & r[1].is_finite() & r[2].is_finite() & r[3].is_finite()) & (n2 != T::ZERO)
}

kernel! {
    /// Hemisphere continuity of a series: `out[i] = -q[i]` when `dot(out[p], q[i]) < 0` for the
    /// previous reference row `p`, else `q[i]` (same rotations, no sign jumps, as for plotting,
    /// filtering or finite differences). Returns the number of rows flipped. Exact (only signs
    /// change).
    ///
    /// Rows that are non-finite (NaN) or zero pass through unchanged and are not used as the
    /// reference: the next row is compared with the last finite non-zero output. `state` carries
    /// that reference between calls, so a long log processed in chunks (same `state`, any chunk
    /// sizes) gives exactly the result of one call; start with [`UnflipState::new`] (the first
    /// usable row is kept as it is). `out` is in the same `order` as `q`.
    ///
    /// The only serial dependency is a sign: the dot products are taken with the previous *input*
    /// row, and the output sign is their running parity.
    pub fn unflip<T: Real>(
        q: &[[T; 4]],
        order: Order,
        out: &mut [[T; 4]],
        state: &mut UnflipState<T>,
    ) -> Result<usize, BatchError> {
        same_len("out", q.len(), out.len())?;
        // prev: the last reference input row (in `order`), sign: its output sign.
        let (mut prev, mut have) = match state.last {
            Some(p) => (order.store(p), true),
            None => ([T::ZERO; 4], false),
        };
        let mut neg = false;
        let mut flips = 0usize;
        let mut d = [T::ZERO; LANES];
        for (qc, oc) in q.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let all_ref = qc.iter().fold(true, |ok, r| ok & reference(r));
            if have && all_ref && qc.len() == LANES {
                // Dot products with the previous input row: independent of the signs.
                let mut p = prev;
                for (dl, r) in d.iter_mut().zip(qc) {
                    *dl = p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3];
                    p = *r;
                }
                for ((o, r), &dl) in oc.iter_mut().zip(qc).zip(&d) {
                    // dot(out[p], q[i]) = +-d < 0; d = 0 (or NaN) resets the sign.
                    let flip = ((dl < T::ZERO) & !neg) | ((dl > T::ZERO) & neg);
                    neg = flip;
                    flips += flip as usize;
                    let s = if flip { -T::ONE } else { T::ONE };
                    *o = [r[0] * s, r[1] * s, r[2] * s, r[3] * s];
                }
                prev = p;
                continue;
            }
            for (o, r) in oc.iter_mut().zip(qc) {
                if !reference(r) {
                    *o = *r;
                    continue;
                }
                let dl = prev[0] * r[0] + prev[1] * r[1] + prev[2] * r[2] + prev[3] * r[3];
                let flip = have & (((dl < T::ZERO) & !neg) | ((dl > T::ZERO) & neg));
                neg = flip;
                flips += flip as usize;
                *o = if flip { [-r[0], -r[1], -r[2], -r[3]] } else { *r };
                prev = *r;
                have = true;
            }
        }
        if have {
            let p = order.load(&prev);
            state.last = Some(if neg { -p } else { p });
        }
        Ok(flips)
    }
}
