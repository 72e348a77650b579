//! Streaming resampling: queries between consecutive keyframes, the last key carried over.
//!
//! Rotations by quat-core's `batch::resample` (slerp, nlerp or nearest); positions linearly, as
//! `numpy.interp` does: `p = slope * (s - t_j) + p_j` with `slope = (p_{j+1} - p_j) / (t_{j+1} - t_j)`,
//! exactly `p_j` at a key. A query inside a gap (keys further apart than the maximum gap, or a
//! PX4 reset between them) gives no row or a NaN row.

use super::options::{GapPolicy, Resample, Target};
use super::Summary;
use crate::chunk::{Chunk, Rot};
use quat_core::batch::{self, Order};

/// The resampling stage's state between chunks.
pub(crate) struct Resampler {
    r: Resample,
    /// The last key of the previous chunk.
    carry: Option<Chunk>,
    /// Next grid index (rate) or next target index (times).
    next: usize,
    /// The grid's origin: the first key's stamp.
    t0: Option<i64>,
}

impl Resampler {
    pub fn new(r: Resample) -> Self {
        Resampler {
            r,
            carry: None,
            next: 0,
            t0: None,
        }
    }

    /// Grid point `k`: `t0 + floor(k 1e9 den / num)`, exact.
    fn grid(t0: i64, num: u64, den: u64, k: usize) -> Option<i64> {
        let off = (k as i128) * 1_000_000_000i128 * den as i128 / num as i128;
        i64::try_from(t0 as i128 + off).ok()
    }

    /// The query stamps in `(previous last key, last]`.
    fn queries(&mut self, fresh: bool, first: i64, last: i64, s: &mut Summary) -> Vec<i64> {
        let mut q = Vec::new();
        match &self.r.target {
            Target::Rate { num, den } => {
                let t0 = *self.t0.get_or_insert(first);
                while let Some(t) = Self::grid(t0, *num, *den, self.next).filter(|&t| t <= last) {
                    q.push(t);
                    self.next += 1;
                }
            }
            Target::Times(times) => {
                if fresh {
                    let before = times[self.next..]
                        .iter()
                        .take_while(|&&t| t < first)
                        .count();
                    s.outside += before as u64;
                    self.next += before;
                }
                let n = times[self.next..]
                    .iter()
                    .take_while(|&&t| t <= last)
                    .count();
                q.extend_from_slice(&times[self.next..self.next + n]);
                self.next += n;
            }
        }
        q
    }

    /// The resampled rows for this chunk of keys.
    pub fn push(&mut self, c: Chunk, s: &mut Summary) -> Option<Chunk> {
        let fresh = self.carry.is_none();
        let keys = match self.carry.take() {
            Some(mut k) => {
                k.append(c);
                k
            }
            None => c,
        };
        if keys.is_empty() {
            return None;
        }
        let t = &keys.t;
        let (first, last) = (t[0], t[t.len() - 1]);
        let qs = self.queries(fresh, first, last, s);
        let out = self.interpolate(&keys, qs, s);
        let mut carry = keys;
        let tail = carry.split_off(carry.len() - 1);
        self.carry = Some(tail);
        out
    }

    /// Targets after the last key are outside the log.
    pub fn finish(&mut self, s: &mut Summary) {
        if let Target::Times(times) = &self.r.target {
            s.outside += (times.len() - self.next) as u64;
        }
    }

    fn interpolate(&self, keys: &Chunk, qs: Vec<i64>, s: &mut Summary) -> Option<Chunk> {
        if qs.is_empty() {
            return None;
        }
        let t = &keys.t;
        let n = t.len();
        let mut q = vec![[0.0; 4]; qs.len()];
        // Keys and queries are sorted here (the stamp stage saw to it), so this cannot fail.
        let _ = batch::resample(
            t,
            keys.q(),
            Order::Wxyz,
            &qs,
            &mut q,
            Order::Wxyz,
            self.r.method,
        );
        let mut j = 0usize;
        let mut p = keys.p.as_ref().map(|_| Vec::with_capacity(qs.len()));
        let mut reset = keys.reset.as_ref().map(|_| Vec::with_capacity(qs.len()));
        let mut cut = vec![false; qs.len()];
        for (k, &x) in qs.iter().enumerate() {
            while j + 1 < n && t[j + 1] <= x {
                j += 1;
            }
            let i = j;
            let nx = (i + 1).min(n - 1);
            let at_key = t[i] == x;
            let gap = self.r.max_gap.is_some_and(|g| t[nx] - t[i] > g)
                || keys.reset.as_ref().is_some_and(|r| r[nx] != r[i]);
            cut[k] = gap && !at_key;
            if let (Some(out), Some(kp)) = (p.as_mut(), keys.p.as_ref()) {
                out.push(lerp_like_numpy(t, kp, i, x));
            }
            if let (Some(out), Some(kr)) = (reset.as_mut(), keys.reset.as_ref()) {
                out.push(kr[i]);
            }
        }
        s.in_gap += cut.iter().filter(|&&c| c).count() as u64;
        let mut out = Chunk {
            line: vec![0; qs.len()],
            t: qs,
            rot: Rot::Quat(q),
            p,
            reset,
            skipped: 0,
        };
        match self.r.gaps {
            GapPolicy::Nan => {
                for (k, _) in cut.iter().enumerate().filter(|(_, c)| **c) {
                    out.q_mut()[k] = [f64::NAN; 4];
                    if let Some(p) = &mut out.p {
                        p[k] = [f64::NAN; 3];
                    }
                }
            }
            GapPolicy::Split => out.retain(|k| !cut[k]),
        }
        Some(out)
    }
}

/// Linear interpolation of positions at `x`, with `t[i] <= x`, as `numpy.interp` computes it.
fn lerp_like_numpy(t: &[i64], p: &[[f64; 3]], i: usize, x: i64) -> [f64; 3] {
    if t[i] == x || i + 1 == t.len() {
        return p[i];
    }
    let dt = (t[i + 1] - t[i]) as f64;
    let dx = (x - t[i]) as f64;
    [0, 1, 2].map(|c| {
        let slope = (p[i + 1][c] - p[i][c]) / dt;
        let v = slope * dx + p[i][c];
        if v.is_nan() {
            let w = slope * (x - t[i + 1]) as f64 + p[i + 1][c];
            if w.is_nan() && p[i][c] == p[i + 1][c] {
                p[i][c]
            } else {
                w
            }
        } else {
            v
        }
    })
}
