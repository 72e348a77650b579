//! Statistics over a batch: the weighted rotation mean.

use super::{kernel, same_len, BatchError, Order};
use crate::stats::Markley;
use crate::{Quat, Real};

kernel! {
    /// `out` = the weighted chordal L2 mean of the rows of `q` (in `order`), written in
    /// `out_order`: exactly [`crate::stats::try_mean`] (Markley's eigenvector of
    /// `sum w_i u_i u_i^T / sum w_i` over the normalised rows, sums and solve in f64, sign `w >= 0`,
    /// independent of the input signs), read straight from the rows with no allocation.
    /// `weights = None` weighs all rows equally.
    ///
    /// Returns `Ok(true)` with the mean, or `Ok(false)` with a NaN `out` when no mean is defined:
    /// no rows, a zero or non-finite row, a negative or non-finite weight, or a zero total weight
    /// (one bad row spoils the mean: it is a single value, not a row per row). `weights` of
    /// another length than `q` is a [`BatchError`] (nothing written).
    pub fn mean<T: Real>(
        q: &[[T; 4]],
        order: Order,
        weights: Option<&[T]>,
        out: &mut [T; 4],
        out_order: Order,
    ) -> Result<bool, BatchError> {
        if let Some(w) = weights {
            same_len("weights", q.len(), w.len())?;
        }
        let mut acc = Markley::new();
        let mut ok = true;
        match weights {
            Some(ws) => {
                for (r, w) in q.iter().zip(ws) {
                    ok &= acc.add(order.load(r), w.to_f64());
                }
            }
            None => {
                for r in q {
                    ok &= acc.add(order.load(r), 1.0);
                }
            }
        }
        let m: Option<Quat<T>> = if ok { acc.solve() } else { None };
        *out = out_order.store(m.unwrap_or(Quat::nan()));
        Ok(m.is_some())
    }
}
