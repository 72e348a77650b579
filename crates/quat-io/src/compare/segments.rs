//! The KITTI odometry segment metric, as the devkit's `calcSequenceErrors` computes it
//! (`devkit/cpp/evaluate_odometry.cpp`).

use super::metrics::relative_error;
use super::Trajectory;
use quat_core::vec3;
use rayon::prelude::*;

/// The segment lengths, metres.
pub const SEGMENT_LENGTHS: [f64; 8] = [100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0];

/// One segment start every this many frames.
pub const SEGMENT_STEP: usize = 10;

/// The error of one segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentError {
    /// The segment's first pair.
    pub first: usize,
    /// The segment's last pair: the first whose path length from `first` exceeds `len_m`.
    pub last: usize,
    /// The segment length, metres.
    pub len_m: f64,
    /// `|t(E)| / len`, a ratio (x 100 for %).
    pub t_err: f64,
    /// `angle(E) / len`, rad/m.
    pub r_err: f64,
    /// `len / (0.1 (last - first + 1))`, m/s at KITTI's 10 Hz (the devkit's speed).
    pub speed: f64,
}

/// The segment errors and their means.
#[derive(Clone, Debug, PartialEq)]
pub struct Segments {
    /// Every segment, by first frame, then length.
    pub errors: Vec<SegmentError>,
    /// The mean translational error over all segments, % (the leaderboard's).
    pub t_err_percent: f64,
    /// The mean rotational error over all segments, rad/m (the devkit's unit).
    pub r_err_rad_per_m: f64,
    /// The same, deg/100 m.
    pub r_err_deg_per_100m: f64,
    /// Per segment length: (length m, segments, mean t_err %, mean r_err deg/100 m).
    pub per_length: Vec<(f64, usize, f64, f64)>,
}

/// The devkit's path lengths: `dist[0] = 0`, `dist[i] = dist[i - 1] + |p_i - p_(i-1)|` over the
/// reference, stored as `f32` as the devkit's `vector<float>` stores them (the step in `f64`).
fn distances(p: &[[f64; 3]]) -> Vec<f32> {
    let mut d = Vec::with_capacity(p.len());
    let mut last = 0.0f32;
    for i in 0..p.len() {
        if i > 0 {
            last = (last as f64 + vec3::norm(vec3::sub(p[i - 1], p[i]))) as f32;
        }
        d.push(last);
    }
    d
}

/// The KITTI segment errors of `estimate` (aligned or not: relative poses do not change under a
/// rigid alignment, but do under sim3's scale) against `reference`, pair `k` with pair `k`:
/// for each first frame `0, 10, 20, ...` and length `100 .. 800` m, the last frame is the first
/// `i >= first` with `dist[i] > dist[first] + len` (in `f32`, as the devkit; none: no
/// segment), `E = (Q_f^-1 Q_l)^-1 (P_f^-1 P_l)`, `t_err = |t(E)| / len`, `r_err = angle(E) /
/// len`. The devkit takes the angle as `acos((trace R - 1) / 2)`, which loses half the digits
/// of a small angle (about 1e-8 rad); here it is `2 atan2(|v|, |w|)`, exact to a few eps, so the
/// two differ by at most that much per segment.
pub fn segments(reference: &Trajectory, estimate: &Trajectory) -> Segments {
    let dist = distances(&reference.p);
    let n = dist.len();
    let firsts: Vec<usize> = (0..n).step_by(SEGMENT_STEP).collect();
    let errors: Vec<SegmentError> = firsts
        .par_iter()
        .flat_map_iter(|&first| {
            let dist = &dist;
            SEGMENT_LENGTHS.iter().filter_map(move |&len| {
                let bound = dist[first] + len as f32;
                // `dist` never decreases (non-negative steps, each sum rounded to f32, a
                // monotone rounding), so the devkit's scan for the first `d > bound` is a
                // binary search.
                let last = first + dist[first..].partition_point(|&d| d <= bound);
                if last == n {
                    return None;
                }
                let e = relative_error(reference, estimate, first, last);
                Some(SegmentError {
                    first,
                    last,
                    len_m: len,
                    t_err: vec3::norm(e.translation) / len,
                    r_err: e.rotation.angle() / len,
                    speed: len / (0.1 * (last - first + 1) as f64),
                })
            })
        })
        .collect();
    let mean = |f: &dyn Fn(&SegmentError) -> f64, of: &[&SegmentError]| {
        if of.is_empty() {
            f64::NAN
        } else {
            of.iter().map(|e| f(e)).sum::<f64>() / of.len() as f64
        }
    };
    let all: Vec<&SegmentError> = errors.iter().collect();
    let deg100 = 180.0 / std::f64::consts::PI * 100.0;
    let per_length = SEGMENT_LENGTHS
        .iter()
        .map(|&len| {
            let of: Vec<&SegmentError> = errors.iter().filter(|e| e.len_m == len).collect();
            (
                len,
                of.len(),
                mean(&|e| e.t_err, &of) * 100.0,
                mean(&|e| e.r_err, &of) * deg100,
            )
        })
        .collect();
    let r = mean(&|e| e.r_err, &all);
    Segments {
        t_err_percent: mean(&|e| e.t_err, &all) * 100.0,
        r_err_rad_per_m: r,
        r_err_deg_per_100m: r * deg100,
        per_length,
        errors,
    }
}
