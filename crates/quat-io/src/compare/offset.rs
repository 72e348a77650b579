//! The clock offset between two logs, from the correlation of their angular speeds.

use super::{secs, Trajectory};
use crate::{Error, Result};
use quat_core::batch::{self, Order, ResampleMethod};
use quat_core::Quat;
use rayon::prelude::*;

/// A clock offset found by [`estimate_offset`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OffsetEstimate {
    /// Add this to the estimate's stamps (beyond the offset already given), ns.
    pub offset_ns: i64,
    /// The normalised correlation (Pearson) of the angular speeds at the peak, in [-1, 1]: near
    /// 1 for logs of the same motion, near 0 when the motions do not match.
    pub confidence: f64,
    /// The grid step the speeds were compared on, ns.
    pub step_ns: i64,
}

/// The median step of sorted stamps (0 for fewer than 2).
fn median_step(t: &[i64]) -> i64 {
    let mut d: Vec<i64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|&d| d > 0)
        .collect();
    if d.is_empty() {
        return 0;
    }
    let mid = d.len() / 2;
    *d.select_nth_unstable(mid).1
}

/// The angular speed (rad/s) of `traj` on the grid `start + k step` (its own clock), `k < n`:
/// the angle between the slerped orientations at `k` and `k + 1` over the step; NaN outside its
/// range.
fn speed(traj: &Trajectory, start: i64, step: i64, n: usize) -> Vec<f64> {
    let grid: Vec<i64> = (0..=n as i64).map(|k| start + k * step).collect();
    let mut q = vec![[0.0; 4]; grid.len()];
    // Sorted stamps (Trajectory::new) and sorted grid: the kernel cannot fail.
    let _ = batch::resample(
        &traj.t,
        &traj.q,
        Order::Wxyz,
        &grid,
        &mut q,
        Order::Wxyz,
        ResampleMethod::Slerp,
    );
    let dt = step as f64 * 1e-9;
    (0..n)
        .into_par_iter()
        .map(|k| Quat::from_wxyz(q[k]).angle_between(Quat::from_wxyz(q[k + 1])) / dt)
        .collect()
}

/// The offset `d` (ns) such that `estimate` stamped `t + offset_ns + d` best matches
/// `reference` in angular speed, searched within `|d| <= max_offset_ns`.
///
/// Both logs are resampled by slerp on one grid (the step: the coarser median step of the two);
/// the angular speeds `w_ref(t_k)` and `w_est(t_k - lag)` are correlated (Pearson, over the
/// samples both cover) at every whole lag, and the peak is refined below one step by the
/// parabola through it and its two neighbours. Speeds are invariant to any fixed rotation
/// between the two logs' frames, so the logs need not be aligned first.
///
/// Errors: too few rows, or overlaps too short to correlate (fewer than 16 common samples at
/// every lag).
pub fn estimate_offset(
    reference: &Trajectory,
    estimate: &Trajectory,
    offset_ns: i64,
    max_offset_ns: i64,
) -> Result<OffsetEstimate> {
    if reference.len() < 3 || estimate.len() < 3 {
        return Err(Error::Usage(
            "offset estimation needs at least 3 poses in each log".into(),
        ));
    }
    let step = median_step(&reference.t).max(median_step(&estimate.t));
    if step <= 0 {
        return Err(Error::Usage(
            "offset estimation needs distinct stamps".into(),
        ));
    }
    // One grid in the reference's clock; the estimate read at grid - offset - lag.
    let start = reference.t[0];
    let n = ((reference.t[reference.len() - 1] - start) / step) as usize;
    let max_lag = (max_offset_ns / step).max(1);
    let w_ref = speed(reference, start, step, n);
    // The estimate's speeds on the grid shifted by max_lag steps either way.
    let m = n + 2 * max_lag as usize;
    let w_est = speed(estimate, start - offset_ns - max_lag * step, step, m);
    let corr: Vec<f64> = (-max_lag..=max_lag)
        .into_par_iter()
        .map(|lag| {
            // w_est(t_k - lag) = w_est[k + max_lag - lag].
            let base = (max_lag - lag) as usize;
            let (mut c, mut sx, mut sy, mut sxx, mut syy, mut sxy) =
                (0usize, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (k, &x) in w_ref.iter().enumerate() {
                let y = w_est[base + k];
                if x.is_finite() && y.is_finite() {
                    c += 1;
                    sx += x;
                    sy += y;
                    sxx += x * x;
                    syy += y * y;
                    sxy += x * y;
                }
            }
            if c < 16 {
                return f64::NAN;
            }
            let cf = c as f64;
            let cov = sxy - sx * sy / cf;
            let vx = sxx - sx * sx / cf;
            let vy = syy - sy * sy / cf;
            cov / (vx * vy).sqrt()
        })
        .collect();
    let best = corr
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .ok_or_else(|| {
            Error::Usage(format!(
                "offset estimation: the logs overlap too little within `max_offset_ns` {} s",
                secs(max_offset_ns)
            ))
        })?;
    let mut frac = 0.0;
    if best > 0 && best + 1 < corr.len() {
        let (a, b, c) = (corr[best - 1], corr[best], corr[best + 1]);
        let den = a - 2.0 * b + c;
        if a.is_finite() && c.is_finite() && den < 0.0 {
            frac = (0.5 * (a - c) / den).clamp(-0.5, 0.5);
        }
    }
    let lag = (best as f64 - max_lag as f64) + frac;
    Ok(OffsetEstimate {
        offset_ns: (lag * step as f64).round() as i64,
        confidence: corr[best],
        step_ns: step,
    })
}
