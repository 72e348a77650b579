//! The statistics of `quatkit info`, in one streaming pass with memory bounded by the number of
//! distinct time steps.

use crate::chunk::Chunk;
use crate::gimbal::near_gimbal_lock;
use crate::pipeline::{Internal, Meaning};
use crate::Result;
use quat_core::batch::{self, Order};
use quat_core::{EulerSeq, Quat};
use std::collections::HashMap;

/// What `quatkit info` reports of a log.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Info {
    /// Data rows.
    pub rows: u64,
    /// The first row's stamp (ns).
    pub start: Option<i64>,
    /// Latest minus earliest stamp (ns).
    pub duration: i64,
    /// Median of the positive time steps (ns; the mean of the two middle ones for an even count).
    pub median_dt: f64,
    /// Gaps: steps longer than the threshold.
    pub gaps: u64,
    /// The threshold used (ns): the one given, or 5 x the median step.
    pub gap_threshold: f64,
    /// The longest step (ns).
    pub longest_gap: i64,
    /// Steps of zero (repeated stamps).
    pub duplicates: u64,
    /// Negative steps (stamps going backwards).
    pub unsorted: u64,
    /// Rows with a non-finite component.
    pub nan_rows: u64,
    /// Rows that are all zero.
    pub zero_rows: u64,
    /// Largest `||q| - 1|` over the valid rows.
    pub norm_error_max: f64,
    /// Root mean square of `|q| - 1` over the valid rows.
    pub norm_error_rms: f64,
    /// Consecutive rows with a negative dot product.
    pub sign_flips: u64,
    /// Rows with `w < 0`.
    pub w_negative_rows: u64,
    /// Valid rows near gimbal lock ([`near_gimbal_lock`]) in the ZYX sequence: pitch within the
    /// band of +-90 degrees.
    pub gimbal_rows: u64,
    /// Changes of PX4's reset counter, when the log has one.
    pub quat_resets: Option<u64>,
    /// Malformed lines skipped.
    pub skipped: u64,
}

/// Accumulates [`Info`] over the chunks of a log.
pub struct InfoBuilder {
    gimbal_band: f64,
    gap: Option<i64>,
    steps: HashMap<i64, u64>,
    prev_t: Option<i64>,
    prev_q: Option<[f64; 4]>,
    prev_reset: Option<i64>,
    t_min: i64,
    t_max: i64,
    sq: f64,
    valid: u64,
    info: Info,
}

impl InfoBuilder {
    /// `gimbal_deg`: the band around +-90 degrees of ZYX pitch; `gap`: the gap threshold (ns),
    /// or `None` for 5 x the median step.
    pub fn new(gimbal_deg: f64, gap: Option<i64>) -> Self {
        InfoBuilder {
            gimbal_band: gimbal_deg,
            gap,
            steps: HashMap::new(),
            prev_t: None,
            prev_q: None,
            prev_reset: None,
            t_min: i64::MAX,
            t_max: i64::MIN,
            sq: 0.0,
            valid: 0,
            info: Info::default(),
        }
    }

    /// Adds a chunk (quaternion rows, `[w, x, y, z]`).
    pub fn push(&mut self, c: &Chunk) {
        let i = &mut self.info;
        i.rows += c.len() as u64;
        i.skipped += c.skipped;
        for &t in &c.t {
            i.start.get_or_insert(t);
            self.t_min = self.t_min.min(t);
            self.t_max = self.t_max.max(t);
            if let Some(p) = self.prev_t {
                let dt = t.saturating_sub(p);
                *self.steps.entry(dt).or_insert(0) += 1;
                i.duplicates += u64::from(dt == 0);
                i.unsorted += u64::from(dt < 0);
            }
            self.prev_t = Some(t);
        }
        let q = c.q();
        let mut unit = vec![[0.0; 4]; q.len()];
        let _ = batch::normalize(q, Order::Wxyz, &mut unit);
        let mut e = vec![[0.0; 3]; q.len()];
        let _ = batch::quat_to_euler(&unit, Order::Wxyz, EulerSeq::INTRINSIC_ZYX, &mut e, None);
        for (k, r) in q.iter().enumerate() {
            let finite = r.iter().all(|v| v.is_finite());
            let zero = finite && r.iter().all(|&v| v == 0.0);
            i.nan_rows += u64::from(!finite);
            i.zero_rows += u64::from(zero);
            i.w_negative_rows += u64::from(r[0] < 0.0);
            if let Some(p) = self.prev_q {
                i.sign_flips += u64::from(Quat::from_wxyz(p).dot(Quat::from_wxyz(*r)) < 0.0);
            }
            self.prev_q = Some(*r);
            if finite && !zero {
                let err = (Quat::from_wxyz(*r).norm() - 1.0).abs();
                i.norm_error_max = i.norm_error_max.max(err);
                self.sq += err * err;
                self.valid += 1;
                i.gimbal_rows += u64::from(near_gimbal_lock(
                    EulerSeq::INTRINSIC_ZYX,
                    e[k][1],
                    self.gimbal_band,
                ));
            }
        }
        if let Some(r) = &c.reset {
            let n = i.quat_resets.get_or_insert(0);
            for &v in r {
                *n += u64::from(self.prev_reset.is_some_and(|p| p != v));
                self.prev_reset = Some(v);
            }
        }
    }

    /// The statistics.
    pub fn finish(mut self) -> Info {
        let mut i = self.info;
        if i.rows == 0 {
            return i;
        }
        i.duration = self.t_max.saturating_sub(self.t_min);
        let mut steps: Vec<(i64, u64)> = self.steps.drain().collect();
        steps.sort_unstable();
        i.longest_gap = steps.last().map_or(0, |s| s.0);
        let pos: Vec<(i64, u64)> = steps.iter().copied().filter(|s| s.0 > 0).collect();
        let n: u64 = pos.iter().map(|s| s.1).sum();
        let nth = |k: u64| {
            let mut seen = 0;
            pos.iter()
                .find(|s| {
                    seen += s.1;
                    seen > k
                })
                .map_or(0, |s| s.0)
        };
        if n > 0 {
            i.median_dt = if n % 2 == 1 {
                nth(n / 2) as f64
            } else {
                (nth(n / 2 - 1) as f64 + nth(n / 2) as f64) / 2.0
            };
        }
        i.gap_threshold = self.gap.map_or(5.0 * i.median_dt, |g| g as f64);
        if i.median_dt > 0.0 {
            i.gaps = steps
                .iter()
                .filter(|s| s.0 as f64 > i.gap_threshold)
                .map(|s| s.1)
                .sum();
        }
        if self.valid > 0 {
            i.norm_error_rms = (self.sq / self.valid as f64).sqrt();
        }
        i
    }
}

/// The statistics of a whole log whose quaternions mean `input`.
pub fn info(
    chunks: impl IntoIterator<Item = Result<Chunk>>,
    input: &Meaning,
    gimbal_deg: f64,
    gap: Option<i64>,
) -> Result<Info> {
    let internal = Internal::new(input, None);
    let mut b = InfoBuilder::new(gimbal_deg, gap);
    for c in chunks {
        let mut c = c?;
        internal.apply(&mut c);
        b.push(&c);
    }
    Ok(b.finish())
}
