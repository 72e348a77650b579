//! Pairing estimate poses with reference poses: nearest stamp (evo's rule), index, or the
//! reference interpolated at the estimate's stamps.

use super::secs as seconds;
use super::{Sync, Trajectory};
use crate::{Error, Result};
use quat_core::batch::{self, Order, ResampleMethod};
use rayon::prelude::*;

/// The paired poses: `reference` and `estimate` have one row per pair, both stamped in the
/// reference's clock (the estimate's stamp plus the offset; for `Nearest` the reference row
/// keeps its own stamp).
#[derive(Clone, Debug, PartialEq)]
pub struct Associated {
    /// The reference pose of each pair (interpolated for `Interpolate`).
    pub reference: Trajectory,
    /// The estimate pose of each pair.
    pub estimate: Trajectory,
    /// The estimate row of each pair.
    pub est_index: Vec<usize>,
    /// The largest |t_ref - (t_est + offset)| of a pair, ns (0 for `Interpolate` and `Index`).
    pub max_abs_dt_ns: i64,
    /// `Interpolate`: estimate stamps inside a reference gap wider than `max_gap_ns`, left out.
    pub in_gaps: usize,
    /// Left out: estimate stamps outside the reference's time range (`Interpolate`), or stamps
    /// of the shorter log with no stamp of the other within `max_diff_ns` (`Nearest`).
    pub unmatched: usize,
}

impl Associated {
    /// Pairs.
    pub fn len(&self) -> usize {
        self.est_index.len()
    }

    /// No pairs.
    pub fn is_empty(&self) -> bool {
        self.est_index.is_empty()
    }
}

/// The time range of a trajectory for messages, `[first, last] s`.
fn range(t: &[i64], offset: i64) -> String {
    match (t.first(), t.last()) {
        (Some(&a), Some(&b)) => format!("[{}, {}] s", seconds(a + offset), seconds(b + offset)),
        _ => "no rows".into(),
    }
}

/// Pairs `estimate` with `reference` by `sync`, the estimate's stamps shifted by `offset_ns`.
///
/// - `Nearest` (evo's `associate_trajectories`): the shorter log's stamps (the estimate's when
///   both have as many rows) are each matched to the longer log's stamp of least |dt| (the
///   earlier on a tie, as `numpy.argmin`), kept when |dt| <= `max_diff_ns`; a longer-log row
///   may serve several pairs. Exact in ns: evo compares float seconds, which can break a tie or a
///   `max_diff` boundary the other way.
/// - `Index`: row `i` with row `i`, up to the shorter length.
/// - `Interpolate`: at each estimate stamp inside the reference's range, the reference's
///   quaternion by slerp (`batch::resample`) and position linearly between the keys around it,
///   unless those keys are more than `max_gap_ns` apart (counted in `in_gaps`); a stamp equal to
///   a key takes that key (the later of repeated stamps).
///
/// Errors: no time overlap (both ranges named), no pair within `max_diff_ns` (the least |dt|
/// found named).
pub fn associate(
    reference: &Trajectory,
    estimate: &Trajectory,
    sync: Sync,
    max_diff_ns: i64,
    max_gap_ns: Option<i64>,
    offset_ns: i64,
) -> Result<Associated> {
    if reference.is_empty() || estimate.is_empty() {
        return Err(Error::input(
            if reference.is_empty() {
                &reference.name
            } else {
                &estimate.name
            },
            "no poses to compare",
        ));
    }
    let et: Vec<i64> = estimate
        .t
        .iter()
        .map(|&t| t.saturating_add(offset_ns))
        .collect();
    if sync != Sync::Index {
        let (r0, r1) = (reference.t[0], *reference.t.last().unwrap_or(&0));
        let (e0, e1) = (et[0], *et.last().unwrap_or(&0));
        let reach = if sync == Sync::Nearest {
            max_diff_ns
        } else {
            0
        };
        if e0 > r1.saturating_add(reach) || e1 < r0.saturating_sub(reach) {
            return Err(Error::input(
                &estimate.name,
                format!(
                    "no time overlap: the estimate spans {} (offset {} s), the reference {} ({})",
                    range(&estimate.t, offset_ns),
                    seconds(offset_ns),
                    range(&reference.t, 0),
                    reference.name
                ),
            ));
        }
    }
    match sync {
        Sync::Index => {
            let n = reference.len().min(estimate.len());
            let idx: Vec<usize> = (0..n).collect();
            Ok(Associated {
                reference: take(reference, &idx, None),
                estimate: take(estimate, &idx, Some(&et)),
                est_index: idx,
                max_abs_dt_ns: 0,
                in_gaps: 0,
                unmatched: 0,
            })
        }
        Sync::Nearest => nearest(reference, estimate, &et, max_diff_ns, offset_ns),
        Sync::Interpolate => interpolate(reference, estimate, &et, max_gap_ns),
    }
}

/// The rows `idx` of `traj`, stamped `t[idx]` when given.
fn take(traj: &Trajectory, idx: &[usize], t: Option<&[i64]>) -> Trajectory {
    let t = t.unwrap_or(&traj.t);
    Trajectory {
        name: traj.name.clone(),
        t: idx.iter().map(|&i| t[i]).collect(),
        p: idx.iter().map(|&i| traj.p[i]).collect(),
        q: idx.iter().map(|&i| traj.q[i]).collect(),
    }
}

/// For each stamp of `short`, the index of the stamp of `long` nearest to it (the first on a
/// tie, as `numpy.argmin`) and their |dt|. Both are sorted, so one merge walk finds them all,
/// O(N + M).
fn nearest_all(long: &[i64], short: &[i64]) -> Vec<(usize, i64)> {
    let dist = |a: i64, b: i64| a.abs_diff(b).min(i64::MAX as u64) as i64;
    let mut out = Vec::with_capacity(short.len());
    // k: the first stamp at or above s; run: the first of the stamps equal to long[k - 1].
    let (mut k, mut run) = (0, 0);
    for &s in short {
        while k < long.len() && long[k] < s {
            if k == 0 || long[k] != long[k - 1] {
                run = k;
            }
            k += 1;
        }
        let mut best = (usize::MAX, i64::MAX);
        if k > 0 {
            best = (run, dist(s, long[k - 1]));
        }
        if k < long.len() && dist(long[k], s) < best.1 {
            best = (k, dist(long[k], s));
        }
        out.push(best);
    }
    out
}

fn nearest(
    reference: &Trajectory,
    estimate: &Trajectory,
    et: &[i64],
    max_diff_ns: i64,
    offset_ns: i64,
) -> Result<Associated> {
    // evo: the shorter log is walked (the second, the estimate, when the lengths are equal).
    let est_short = estimate.len() <= reference.len();
    let (short, long): (&[i64], &[i64]) = if est_short {
        (et, &reference.t)
    } else {
        (&reference.t, et)
    };
    let found = nearest_all(long, short);
    let least = found.iter().map(|f| f.1).min().unwrap_or(i64::MAX);
    let (mut ri, mut ei) = (
        Vec::with_capacity(short.len()),
        Vec::with_capacity(short.len()),
    );
    let mut largest = 0;
    for (i, &(j, d)) in found.iter().enumerate() {
        if d <= max_diff_ns {
            let (r, e) = if est_short { (j, i) } else { (i, j) };
            ri.push(r);
            ei.push(e);
            largest = largest.max(d);
        }
    }
    if ri.is_empty() {
        return Err(Error::input(
            &estimate.name,
            format!(
                "no stamps within `max_diff_ns` {} s of the reference's (the least |dt| is {} s, with `offset_ns` {} s): set `offset_ns` or `estimate_offset`, or raise `max_diff_ns`",
                seconds(max_diff_ns),
                seconds(least),
                seconds(offset_ns)
            ),
        ));
    }
    Ok(Associated {
        reference: take(reference, &ri, None),
        estimate: take(estimate, &ei, Some(et)),
        max_abs_dt_ns: largest,
        in_gaps: 0,
        unmatched: short.len() - ri.len(),
        est_index: ei,
    })
}

fn interpolate(
    reference: &Trajectory,
    estimate: &Trajectory,
    et: &[i64],
    max_gap_ns: Option<i64>,
) -> Result<Associated> {
    let rt = &reference.t;
    let (r0, r1) = (rt[0], rt[rt.len() - 1]);
    let mut in_gaps = 0;
    let mut unmatched = 0;
    let mut idx = Vec::with_capacity(et.len());
    // For each kept stamp: the key j at or before it (the last of repeated stamps). Both
    // stamp lists are sorted, so j only moves forward: a merge walk, O(N + M).
    let mut keys = Vec::with_capacity(et.len());
    let mut j = 0;
    for (i, &s) in et.iter().enumerate() {
        if s < r0 || s > r1 {
            unmatched += 1;
            continue;
        }
        while j + 1 < rt.len() && rt[j + 1] <= s {
            j += 1;
        }
        if rt[j] != s {
            let gap = rt[j + 1] - rt[j];
            if max_gap_ns.is_some_and(|g| gap > g) {
                in_gaps += 1;
                continue;
            }
        }
        idx.push(i);
        keys.push(j);
    }
    if idx.is_empty() {
        return Err(Error::input(
            &estimate.name,
            format!(
                "no estimate stamp can be interpolated in the reference: {in_gaps} lie in reference gaps wider than max_gap, {unmatched} outside its range {}",
                range(rt, 0)
            ),
        ));
    }
    let t: Vec<i64> = idx.iter().map(|&i| et[i]).collect();
    let mut q = vec![[0.0; 4]; t.len()];
    batch::resample(
        rt,
        &reference.q,
        Order::Wxyz,
        &t,
        &mut q,
        Order::Wxyz,
        ResampleMethod::Slerp,
    )
    .map_err(|e| Error::input(&reference.name, format!("interpolation: {e:?}")))?;
    let p: Vec<[f64; 3]> = t
        .par_iter()
        .zip(&keys)
        .map(|(&s, &j)| {
            let a = reference.p[j];
            if rt[j] == s {
                return a;
            }
            let b = reference.p[j + 1];
            let u = (s - rt[j]) as f64 / (rt[j + 1] - rt[j]) as f64;
            std::array::from_fn(|k| a[k] + u * (b[k] - a[k]))
        })
        .collect();
    Ok(Associated {
        reference: Trajectory {
            name: reference.name.clone(),
            t: t.clone(),
            p,
            q,
        },
        estimate: take(estimate, &idx, Some(et)),
        est_index: idx,
        max_abs_dt_ns: 0,
        in_gaps,
        unmatched,
    })
}

#[cfg(test)]
mod tests {
    use super::nearest_all;

    #[test]
    fn ties_take_the_first_minimum() {
        let long = [0, 10, 10, 20];
        let found = nearest_all(&long, &[-3, 5, 10, 15, 25]);
        assert_eq!(found, vec![(0, 3), (0, 5), (1, 0), (1, 5), (3, 5)]);
        assert_eq!(nearest_all(&[], &[1]), vec![(usize::MAX, i64::MAX)]);
    }
}
