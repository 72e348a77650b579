//! The absolute and relative pose errors, as evo defines them (`evo/core/metrics.py`), and the
//! pairs of the relative error (`evo/core/filters.py`).

use super::{DeltaUnit, RpeOptions, Trajectory};
use crate::{Error, Result, Vocab};
use quat_core::{vec3, Quat, Rigid};
use rayon::prelude::*;

/// Per-pair absolute errors.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseErrors {
    /// The pair's stamp (ns, the reference's clock).
    pub t: Vec<i64>,
    /// `|p_est - p_ref|`, metres.
    pub trans: Vec<f64>,
    /// The angle of `R_ref^-1 R_est`, degrees.
    pub rot_deg: Vec<f64>,
}

/// The relative errors of the pairs `(i, j)`.
#[derive(Clone, Debug, PartialEq)]
pub struct RpeErrors {
    /// First pose of each pair.
    pub i: Vec<usize>,
    /// Second pose of each pair (evo's `delta_ids`).
    pub j: Vec<usize>,
    /// The stamp of pose `j` (ns).
    pub t: Vec<i64>,
    /// `|t(E)|`, metres.
    pub trans: Vec<f64>,
    /// `angle(E)`, degrees.
    pub rot_deg: Vec<f64>,
}

/// The rotation angle of a unit quaternion in degrees, `2 atan2(|v|, |w|)`: accurate at every
/// angle (evo's `|so3_log|` through scipy's rotation vector is the same angle).
fn angle_deg(q: Quat<f64>) -> f64 {
    q.angle().to_degrees()
}

/// APE of the aligned `estimate` against `reference` (row `k` with row `k`): translation
/// `|p_est - p_ref|` and the angle of `R_ref^-1 R_est` (evo's `translation_part` and
/// `rotation_angle_deg`; the angle of `R_est^-1 R_ref` is the same).
pub fn ape(reference: &Trajectory, estimate: &Trajectory) -> PoseErrors {
    let (trans, rot_deg) = (0..reference.len())
        .into_par_iter()
        .map(|k| {
            let d = vec3::sub(estimate.p[k], reference.p[k]);
            let r = Quat::from_wxyz(reference.q[k]).conjugate() * Quat::from_wxyz(estimate.q[k]);
            (vec3::norm(d), angle_deg(r))
        })
        .unzip();
    PoseErrors {
        t: reference.t.clone(),
        trans,
        rot_deg,
    }
}

/// The pairs `(i, j)` of the relative error, chosen on `traj` (the aligned estimate) as evo's
/// `id_pairs_from_delta` (evo 1.38):
///
/// - frames: consecutive `(0, d), (d, 2d), ...`; all pairs `(i, i + d)` (`d = int(delta)`);
/// - metres: consecutive: row 0 and then each row where the path length travelled since the
///   last chosen row reaches `delta`, paired in order; all pairs: for each `i`, the first
///   `j > i` whose path length from `i` is nearest `delta`, kept within `delta * rel_tol`;
/// - degrees and radians (`delta` within 0 to 180 degrees, pi radians; compared in radians):
///   consecutive: row 0 and then each row where the relative rotation angles of consecutive
///   rows, `angle(R_(k-1)^-1 R_k)`, summed since the last chosen row reach `delta`; all pairs:
///   every `i < j` whose relative angle `angle(R_i^-1 R_j)` is within `delta * rel_tol` of
///   `delta`;
/// - seconds (not in evo): as metres, with the stamps' difference in place of the path length.
///
/// An empty list is an error (evo's "produced an empty index list").
pub fn rpe_pairs(traj: &Trajectory, opts: &RpeOptions) -> Result<Vec<(usize, usize)>> {
    let n = traj.len();
    let delta = opts.delta;
    let tol = delta * opts.rel_tol;
    let pairs: Vec<(usize, usize)> = match opts.unit {
        DeltaUnit::Frames => {
            let d = delta as usize;
            if d == 0 {
                return Err(Error::Usage(format!(
                    "`rpe.delta` of {delta} frames: at least 1"
                )));
            }
            if opts.all_pairs {
                (0..n.saturating_sub(d)).map(|i| (i, i + d)).collect()
            } else {
                let ids: Vec<usize> = (0..n).step_by(d).collect();
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
        DeltaUnit::Metres | DeltaUnit::Seconds => {
            let acc: Vec<f64> = if opts.unit == DeltaUnit::Metres {
                let mut d = vec![0.0; n];
                for i in 1..n {
                    d[i] = d[i - 1] + vec3::norm(vec3::sub(traj.p[i], traj.p[i - 1]));
                }
                d
            } else {
                traj.t
                    .iter()
                    .map(|&t| (t - traj.t[0]) as f64 * 1e-9)
                    .collect()
            };
            if opts.all_pairs {
                (0..n.saturating_sub(1))
                    .into_par_iter()
                    .filter_map(|i| nearest_ahead(&acc, i, delta, tol).map(|j| (i, j)))
                    .collect()
            } else if opts.unit == DeltaUnit::Metres {
                let mut ids = vec![0];
                let mut path = 0.0;
                for i in 1..n {
                    path += vec3::norm(vec3::sub(traj.p[i], traj.p[i - 1]));
                    if path >= delta {
                        ids.push(i);
                        path = 0.0;
                    }
                }
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            } else {
                let mut ids = vec![];
                let mut last = traj.t.first().copied().unwrap_or(0);
                for (i, &t) in traj.t.iter().enumerate() {
                    if (t - last) as f64 * 1e-9 >= delta {
                        ids.push(i);
                        last = t;
                    }
                }
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
        DeltaUnit::Degrees | DeltaUnit::Radians => {
            // evo's bounds and its conversion: the delta and the tolerance in radians.
            let (delta, tol, top) = if opts.unit == DeltaUnit::Degrees {
                (delta.to_radians(), tol.to_radians(), 180.0)
            } else {
                (delta, tol, std::f64::consts::PI)
            };
            if !(0.0..=top).contains(&opts.delta) {
                return Err(Error::Usage(format!(
                    "`rpe.delta` {} {} is not an angle between 0 and {top}",
                    opts.delta,
                    opts.unit.name()
                )));
            }
            let q: Vec<Quat<f64>> = traj.q.iter().map(|&q| Quat::from_wxyz(q)).collect();
            if opts.all_pairs {
                let (lo, hi) = (delta - tol, delta + tol);
                (0..n)
                    .into_par_iter()
                    .flat_map_iter(|i| {
                        let q = &q;
                        (i + 1..n).filter_map(move |j| {
                            let d = q[i].angle_between(q[j]);
                            (lo <= d && d <= hi).then_some((i, j))
                        })
                    })
                    .collect()
            } else {
                let mut ids = vec![0];
                let mut sum = 0.0;
                for i in 1..n {
                    sum += q[i - 1].angle_between(q[i]);
                    if sum >= delta {
                        ids.push(i);
                        sum = 0.0;
                    }
                }
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
    };
    if pairs.is_empty() {
        return Err(Error::Usage(format!(
            "`rpe.delta` {delta} {} gives no pairs among {n} poses: try a smaller delta or a larger `rpe.rel_tol`",
            opts.unit.name()
        )));
    }
    Ok(pairs)
}

/// evo's all-pairs rule on a non-decreasing accumulated quantity: the first `j > i` of least
/// `|acc[j] - acc[i] - delta|` (numpy's first minimum), if within `tol`.
fn nearest_ahead(acc: &[f64], i: usize, delta: f64, tol: f64) -> Option<usize> {
    let e = |j: usize| ((acc[j] - acc[i]) - delta).abs();
    let rest = &acc[i + 1..];
    let k = i + 1 + rest.partition_point(|&x| (x - acc[i]) - delta < 0.0);
    let mut best: Option<usize> = None;
    if k > i + 1 {
        let v = acc[k - 1];
        best = Some(i + 1 + acc[i + 1..k].partition_point(|&x| x < v));
    }
    if k < acc.len() && best.is_none_or(|b| e(k) < e(b)) {
        best = Some(k);
    }
    best.filter(|&j| e(j) <= tol)
}

/// RPE of the aligned `estimate` against `reference` over the pairs of [`rpe_pairs`] (chosen on
/// the estimate, as evo does): `E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)` with `Q` the reference and `P`
/// the estimate poses; translation `|t(E)|` (m) and `angle(E)` (deg).
pub fn rpe(reference: &Trajectory, estimate: &Trajectory, opts: &RpeOptions) -> Result<RpeErrors> {
    let pairs = rpe_pairs(estimate, opts)?;
    let (trans, rot_deg): (Vec<f64>, Vec<f64>) = pairs
        .par_iter()
        .map(|&(i, j)| {
            let e = relative_error(reference, estimate, i, j);
            (vec3::norm(e.translation), angle_deg(e.rotation))
        })
        .unzip();
    Ok(RpeErrors {
        t: pairs.iter().map(|&(_, j)| estimate.t[j]).collect(),
        i: pairs.iter().map(|p| p.0).collect(),
        j: pairs.iter().map(|p| p.1).collect(),
        trans,
        rot_deg,
    })
}

/// `(Q_i^-1 Q_j)^-1 (P_i^-1 P_j)`.
pub(crate) fn relative_error(
    reference: &Trajectory,
    estimate: &Trajectory,
    i: usize,
    j: usize,
) -> Rigid<f64> {
    let rel = |t: &Trajectory| t.pose(i).inverse() * t.pose(j);
    rel(reference).inverse() * rel(estimate)
}
