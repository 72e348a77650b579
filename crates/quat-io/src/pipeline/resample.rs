//! Streaming resampling: queries between consecutive keyframes, the last key carried over, the
//! output made and handed on in pieces of at most [`PIECE_ROWS`] rows.
//!
//! Rotations by quat-core's `batch::resample` (slerp, nlerp or nearest); positions linearly, as
//! `numpy.interp` does: `p = slope * (s - t_j) + p_j` with `slope = (p_{j+1} - p_j) / (t_{j+1} - t_j)`,
//! exactly `p_j` at a key. A query inside a gap (keys further apart than the maximum gap, or a
//! PX4 reset between them) gives no row or a NaN row.
//!
//! The queries of one chunk of keys are cut into pieces counted from the chunk's first query, in
//! whole lane groups (`batch::MAX_GROUP_ROWS`), so every query meets the kernel in the group it
//! would have in one call over the whole chunk: the rows, bit for bit, do not depend on the piece
//! size.

use super::options::{GapPolicy, Resample, Target};
use super::Summary;
use crate::chunk::{Chunk, Rot};
use crate::Result;
use quat_core::batch::{self, Order, MAX_GROUP_ROWS};

/// Output rows made at once. Upsampling makes any number of rows from one chunk of keys (a 100 Hz
/// log at 100 kHz: 1000 per key), so the output goes on to the writer, and the caller's progress
/// and interrupt check runs, once per piece: about 5 MB of rows and 10 MB of text, 10 to 20 ms
/// of work, large enough that the per-piece costs (a progress call, the formatting's fan-out over
/// the cores) vanish, small enough that an interrupt lands at once.
pub(crate) const PIECE_ROWS: usize = 1 << 16;

const _: () = assert!(PIECE_ROWS.is_multiple_of(MAX_GROUP_ROWS));

/// The rate grid `t0 + floor(k 1e9 den / num)`, walked exactly in integers: `k 1e9 den` is kept
/// as `quot num + rem` (`rem < num`), so a step adds the step's own quotient and remainder and
/// carries once, instead of dividing per point.
struct Grid {
    t0: i64,
    num: u128,
    step_quot: u128,
    step_rem: u128,
    quot: u128,
    rem: u128,
}

impl Grid {
    fn new(t0: i64, num: u64, den: u64) -> Self {
        let (num, step) = (num as u128, 1_000_000_000u128 * den as u128);
        Grid {
            t0,
            num,
            step_quot: step / num,
            step_rem: step % num,
            quot: 0,
            rem: 0,
        }
    }

    /// The current point; `None` past the range of `i64`.
    fn point(&self) -> Option<i64> {
        let off = i128::try_from(self.quot).ok()?;
        i64::try_from((self.t0 as i128).checked_add(off)?).ok()
    }

    fn advance(&mut self) {
        self.quot = self.quot.saturating_add(self.step_quot);
        self.rem += self.step_rem;
        if self.rem >= self.num {
            self.rem -= self.num;
            self.quot = self.quot.saturating_add(1);
        }
    }
}

/// The resampling stage's state between chunks.
pub(crate) struct Resampler {
    r: Resample,
    /// The last key of the previous chunk.
    carry: Option<Chunk>,
    /// The next target index (times).
    next: usize,
    /// The rate grid at its next point, from the first key's stamp.
    grid: Option<Grid>,
    /// Rows per piece, a multiple of `MAX_GROUP_ROWS`.
    piece: usize,
}

impl Resampler {
    pub fn new(r: Resample) -> Self {
        Resampler {
            r,
            carry: None,
            next: 0,
            grid: None,
            piece: PIECE_ROWS,
        }
    }

    /// The same stage with pieces of `rows` rows, rounded up to whole lane groups.
    #[cfg(test)]
    fn with_piece(r: Resample, rows: usize) -> Self {
        Resampler {
            piece: rows.max(1).next_multiple_of(MAX_GROUP_ROWS),
            ..Resampler::new(r)
        }
    }

    /// The next piece of query stamps in `(previous last key, last]`, empty when none is left.
    fn queries(&mut self, last: i64) -> Vec<i64> {
        let mut q = Vec::new();
        match &self.r.target {
            Target::Rate { .. } => {
                if let Some(g) = &mut self.grid {
                    q.reserve(self.piece.min(PIECE_ROWS));
                    while let Some(t) = g.point().filter(|&t| t <= last && q.len() < self.piece) {
                        q.push(t);
                        g.advance();
                    }
                }
            }
            Target::Times(times) => {
                let n = times[self.next..]
                    .iter()
                    .take(self.piece)
                    .take_while(|&&t| t <= last)
                    .count();
                q.extend_from_slice(&times[self.next..self.next + n]);
                self.next += n;
            }
        }
        q
    }

    /// Resamples this chunk of keys, handing each piece of rows to `emit`, which may stop the
    /// stage with an error.
    pub fn push(
        &mut self,
        c: Chunk,
        s: &mut Summary,
        emit: &mut dyn FnMut(Chunk, &mut Summary) -> Result<()>,
    ) -> Result<()> {
        let fresh = self.carry.is_none();
        let keys = match self.carry.take() {
            Some(mut k) => {
                k.append(c);
                k
            }
            None => c,
        };
        if keys.is_empty() {
            return Ok(());
        }
        let t = &keys.t;
        let (first, last) = (t[0], t[t.len() - 1]);
        match &self.r.target {
            Target::Rate { num, den } => {
                self.grid
                    .get_or_insert_with(|| Grid::new(first, *num, *den));
            }
            Target::Times(times) if fresh => {
                let before = times[self.next..]
                    .iter()
                    .take_while(|&&t| t < first)
                    .count();
                s.outside += before as u64;
                self.next += before;
            }
            Target::Times(_) => {}
        }
        // The key at or before the next query: the walk goes on from piece to piece.
        let mut j = 0usize;
        loop {
            let qs = self.queries(last);
            if qs.is_empty() {
                break;
            }
            emit(self.interpolate(&keys, &mut j, qs, s), s)?;
        }
        let mut carry = keys;
        let tail = carry.split_off(carry.len() - 1);
        self.carry = Some(tail);
        Ok(())
    }

    /// Targets after the last key are outside the log.
    pub fn finish(&mut self, s: &mut Summary) {
        if let Target::Times(times) = &self.r.target {
            s.outside += (times.len() - self.next) as u64;
        }
    }

    /// The rows at the sorted queries `qs` (none before the key `j`, none after the last key).
    fn interpolate(&self, keys: &Chunk, j: &mut usize, qs: Vec<i64>, s: &mut Summary) -> Chunk {
        let t = &keys.t;
        let n = t.len();
        while *j + 1 < n && t[*j + 1] <= qs[0] {
            *j += 1;
        }
        // The keys these queries lie between: from the last at or before the first query to the
        // first after the last query. The kernel finds the same pair for each query as in all
        // the keys, so it gives the same bits.
        let lo = *j;
        let hi = (lo + t[lo..].partition_point(|&x| x <= qs[qs.len() - 1])).min(n - 1);
        let mut q = vec![[0.0; 4]; qs.len()];
        // Keys and queries are sorted here (the stamp stage saw to it), so this cannot fail.
        let _ = batch::resample(
            &t[lo..=hi],
            &keys.q()[lo..=hi],
            Order::Wxyz,
            &qs,
            &mut q,
            Order::Wxyz,
            self.r.method,
        );
        let mut p = keys.p.as_ref().map(|_| Vec::with_capacity(qs.len()));
        let mut reset = keys.reset.as_ref().map(|_| Vec::with_capacity(qs.len()));
        let mut cut = vec![false; qs.len()];
        for (k, &x) in qs.iter().enumerate() {
            while *j + 1 < n && t[*j + 1] <= x {
                *j += 1;
            }
            let i = *j;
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
        out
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

#[cfg(test)]
mod tests {
    use super::*;
    use quat_core::batch::ResampleMethod;

    /// A 100 Hz log with jittered stamps, stretches of small and of large rotation steps (so
    /// that some lane groups take the kernel's fast path and some its exact fallback), positions,
    /// two long gaps and PX4 resets every 150 rows.
    fn log(n: usize) -> Chunk {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rand = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut t, mut q, mut p, mut reset) = (vec![], vec![], vec![], vec![]);
        let (mut now, mut angle, mut pos) = (1_305_031_102_000_000_000i64, 0.0f64, [0.0; 3]);
        for i in 0..n {
            now += 10_000_000 + (rand() * 4e6) as i64 + if i % 97 == 50 { 900_000_000 } else { 0 };
            angle += if (i / 40) % 2 == 0 { 0.01 } else { 1.3 } * (1.0 + rand());
            let axis = [1.0, 2.0 + rand(), -0.5];
            let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            let (sn, cs) = (angle / 2.0).sin_cos();
            t.push(now);
            q.push([
                cs,
                sn * axis[0] / norm,
                sn * axis[1] / norm,
                sn * axis[2] / norm,
            ]);
            pos = pos.map(|x| x + rand());
            p.push(pos);
            reset.push((i / 150) as i64);
        }
        let mut c = Chunk::quats(t, q, (1..=n as u64).collect());
        c.p = Some(p);
        c.reset = Some(reset);
        c
    }

    /// Cuts `c` into chunks of the given sizes, in turn.
    fn blocks(mut c: Chunk, sizes: &[usize]) -> Vec<Chunk> {
        let mut out = vec![];
        for k in 0.. {
            if c.is_empty() {
                break;
            }
            let rest = c.split_off(sizes[k % sizes.len()].min(c.len()));
            out.push(std::mem::replace(&mut c, rest));
        }
        out
    }

    /// Every row's bits, and the counts.
    type Rows = (Vec<(i64, [u64; 4], [u64; 3], i64)>, Summary);

    fn run(r: &Resample, chunks: &[Chunk], piece: usize) -> Rows {
        let mut stage = Resampler::with_piece(r.clone(), piece);
        let (mut rows, mut s) = (vec![], Summary::default());
        let mut largest = 0;
        for c in chunks {
            stage
                .push(c.clone(), &mut s, &mut |out, _| {
                    largest = largest.max(out.len());
                    let p = out.p.as_ref().unwrap();
                    for (k, &t) in out.t.iter().enumerate() {
                        let (q, p) = (out.q()[k].map(f64::to_bits), p[k].map(f64::to_bits));
                        rows.push((t, q, p, out.reset.as_ref().map_or(-1, |r| r[k])));
                    }
                    Ok(())
                })
                .unwrap();
        }
        stage.finish(&mut s);
        assert!(largest <= stage.piece, "a piece of {largest} rows");
        (rows, s)
    }

    fn rate(hz: &str, method: ResampleMethod, max_gap: Option<i64>, gaps: GapPolicy) -> Resample {
        Resample {
            target: Target::rate(hz).unwrap(),
            method,
            max_gap,
            gaps,
        }
    }

    const PIECES: [usize; 6] = [1, 31, 33, 100, 4096, 1 << 30];

    #[test]
    fn pieces_of_any_size_give_the_rows_of_one_piece() {
        let keys = log(3000);
        let targets: Vec<i64> = (0..40_000)
            .map(|k| keys.t[0] - 50_000_000 + k * 1_000_000 + (k % 7) * 3)
            .chain([keys.t[2999]; 3])
            .chain([keys.t[2999] + 1, i64::MAX])
            .collect();
        let cases = [
            rate("1000", ResampleMethod::Slerp, None, GapPolicy::Split),
            rate(
                "333.3",
                ResampleMethod::Slerp,
                Some(200_000_000),
                GapPolicy::Split,
            ),
            rate(
                "1000",
                ResampleMethod::Nlerp,
                Some(200_000_000),
                GapPolicy::Nan,
            ),
            rate("250", ResampleMethod::Nearest, None, GapPolicy::Nan),
            Resample {
                target: Target::Times(targets),
                method: ResampleMethod::Slerp,
                max_gap: Some(200_000_000),
                gaps: GapPolicy::Nan,
            },
        ];
        for r in &cases {
            for sizes in [&[3000][..], &[1000], &[1, 700, 13, 1286]] {
                let chunks = blocks(keys.clone(), sizes);
                let whole = run(r, &chunks, 1 << 30);
                assert!(whole.0.len() > 5_000, "{r:?}: {} rows", whole.0.len());
                for piece in PIECES {
                    assert!(
                        run(r, &chunks, piece) == whole,
                        "{r:?}, blocks {sizes:?}, piece {piece}"
                    );
                }
            }
        }
    }

    /// One chunk of keys: the rows are those of one kernel call over every query, however the
    /// queries are cut into pieces.
    #[test]
    fn one_chunk_in_pieces_is_one_kernel_call() {
        let mut keys = log(2000);
        keys.reset = None;
        let r = rate("1000", ResampleMethod::Slerp, None, GapPolicy::Nan);
        let step = 1_000_000i64;
        let queries: Vec<i64> = (0..)
            .map(|k| keys.t[0] + k * step)
            .take_while(|&t| t <= keys.t[1999])
            .collect();
        let mut want = vec![[0.0; 4]; queries.len()];
        batch::resample(
            &keys.t,
            keys.q(),
            Order::Wxyz,
            &queries,
            &mut want,
            Order::Wxyz,
            r.method,
        )
        .unwrap();
        let chunks = [keys];
        for piece in PIECES {
            let (rows, s) = run(&r, &chunks, piece);
            assert_eq!(s.in_gap, 0);
            assert_eq!(rows.len(), queries.len());
            for (k, row) in rows.iter().enumerate() {
                assert_eq!((row.0, row.1), (queries[k], want[k].map(f64::to_bits)));
            }
        }
    }

    /// The exact grid walk gives `t0 + floor(k 1e9 den / num)` at every point.
    #[test]
    fn the_grid_walk_is_the_formula() {
        for (num, den) in [
            (2997, 100),
            (1, 1),
            (100_000, 1),
            (7, 3),
            (999_999_999_999, 1000),
        ] {
            let mut g = Grid::new(-5, num, den);
            for k in 0..10_000i128 {
                let want = -5 + k * 1_000_000_000 * den as i128 / num as i128;
                assert_eq!(g.point(), Some(want as i64), "{num}/{den} at {k}");
                g.advance();
            }
        }
        let mut g = Grid::new(i64::MAX - 10, 1, 1);
        assert_eq!(g.point(), Some(i64::MAX - 10));
        g.advance();
        assert_eq!(g.point(), None);
    }
}
