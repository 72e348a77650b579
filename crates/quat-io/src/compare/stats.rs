//! The summary statistics of a list of errors, as evo reports them (numpy's definitions).

use rayon::prelude::*;

/// Statistics of a list of errors: `rmse = sqrt(sse / n)`, `mean`, `median` (the mean of the two
/// middle values for an even count, as `numpy.median`), `std` (population, `ddof = 0`, as
/// `numpy.std`), `min`, `max`, `sse = sum e^2`, `count`. All NaN (and `count = 0`) for no errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Root mean square.
    pub rmse: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Smallest error.
    pub min: f64,
    /// Largest error.
    pub max: f64,
    /// Sum of squares.
    pub sse: f64,
    /// Number of errors.
    pub count: usize,
}

impl Stats {
    /// The statistics of `e`. The sums are pairwise in fixed blocks (the same bits for any thread
    /// count), the standard deviation two-pass (`sqrt(mean((e - mean)^2))`, as numpy), the median
    /// by selection on a copy (O(n)).
    pub fn of(e: &[f64]) -> Stats {
        let n = e.len();
        if n == 0 {
            return Stats {
                rmse: f64::NAN,
                mean: f64::NAN,
                median: f64::NAN,
                std: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
                sse: f64::NAN,
                count: 0,
            };
        }
        let sum = block_sum(e, |x| x);
        let sse = block_sum(e, |x| x * x);
        let mean = sum / n as f64;
        let var = block_sum(e, |x| (x - mean) * (x - mean)) / n as f64;
        let (min, max) = e
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        let mut v = e.to_vec();
        let mid = n / 2;
        let (_, &mut upper, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
        let median = if n % 2 == 1 {
            upper
        } else {
            let lower = v[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lower + upper) / 2.0
        };
        Stats {
            rmse: (sse / n as f64).sqrt(),
            mean,
            median,
            std: var.sqrt(),
            min,
            max,
            sse,
            count: n,
        }
    }
}

/// Blocks of the sums: fixed, so the result does not depend on the threads.
const BLOCK: usize = 1 << 14;

/// `sum f(e_i)`: each block summed in order, the block sums added in order.
fn block_sum(e: &[f64], f: impl Fn(f64) -> f64 + Sync) -> f64 {
    let parts: Vec<f64> = e
        .par_chunks(BLOCK)
        .map(|c| c.iter().map(|&x| f(x)).sum::<f64>())
        .collect();
    parts.iter().sum()
}

#[cfg(test)]
mod tests {
    use super::Stats;

    #[test]
    fn numpy_definitions() {
        let s = Stats::of(&[3.0, 1.0, 4.0, 1.0]);
        assert_eq!(s.median, 2.0);
        assert_eq!(s.mean, 2.25);
        assert_eq!(s.sse, 27.0);
        assert_eq!(s.min, 1.0);
        assert_eq!(s.max, 4.0);
        assert!((s.std - 1.299038105676658).abs() < 1e-15);
        assert!((s.rmse - (27.0f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(Stats::of(&[5.0, 1.0, 2.0]).median, 2.0);
        assert_eq!(Stats::of(&[]).count, 0);
    }
}
