//! Statistics of rotations: the weighted mean.

use crate::eigen::max_eigenvector;
use crate::{Quat, Real};

/// The weighted chordal L2 mean of rotations (Markley, Cheng, Crassidis & Oshman 2007, "Averaging
/// Quaternions", JGCD 30(4):1193): the unit eigenvector of the largest eigenvalue of
/// `M = (sum w_i q_i q_i^T) / sum w_i`, which minimises `sum w_i |R_i - R|²_F` over rotations `R`.
/// `q q^T` does not change under `q -> -q`, so the input signs do not matter and no alignment is
/// done. Each `q_i` is normalised first; `weights = None` weighs all equally.
///
/// The sums and the eigen solve (fixed-sweep 4x4 Jacobi) run in `f64` even for `f32` input, so an
/// `f32` mean is within 1e-6 rad of the `f64` mean of the same inputs. Sign: `w >= 0`. When the
/// largest eigenvalue is repeated (e.g. two rotations 180 degrees apart) the mean is not unique and
/// one of the minimisers is returned.
///
/// NaN when the slice is empty, the lengths differ, a quaternion is zero or not finite, a weight is
/// negative or not finite, or the weights sum to zero; see [`try_mean`].
///
/// ```
/// use quat_core::{stats::mean, Quat};
/// let a = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.2f64);
/// let b = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.4f64);
/// let m = mean(&[a, -b], None); // signs do not matter
/// assert!(m.angle_between(Quat::from_axis_angle([0.0, 0.0, 1.0], 0.3)) < 1e-15);
/// ```
pub fn mean<T: Real>(quats: &[Quat<T>], weights: Option<&[T]>) -> Quat<T> {
    try_mean(quats, weights).unwrap_or(Quat::nan())
}

/// As [`mean`], but `None` for an empty slice, a length mismatch, a zero or non-finite
/// quaternion, a negative or non-finite weight, or a zero total weight.
///
/// ```
/// use quat_core::{stats::try_mean, Quat};
/// assert!(try_mean::<f32>(&[], None).is_none());
/// assert!(try_mean(&[Quat::<f32>::identity()], Some(&[0.0])).is_none());
/// ```
pub fn try_mean<T: Real>(quats: &[Quat<T>], weights: Option<&[T]>) -> Option<Quat<T>> {
    if weights.is_some_and(|w| w.len() != quats.len()) {
        return None;
    }
    let mut acc = Markley::new();
    for (i, q) in quats.iter().enumerate() {
        let w = match weights {
            Some(ws) => ws.get(i)?.to_f64(),
            None => 1.0,
        };
        if !acc.add(*q, w) {
            return None;
        }
    }
    acc.solve()
}

/// The running sums of the Markley mean: `sum w_i u_i u_i^T` (upper triangle, f64) over the
/// normalised `u_i`, and `sum w_i`. Shared by [`try_mean`] and the batch kernel
/// [`crate::batch::mean`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Markley {
    m: [[f64; 4]; 4],
    total: f64,
    count: usize,
}

impl Markley {
    pub(crate) const fn new() -> Self {
        Markley {
            m: [[0.0; 4]; 4],
            total: 0.0,
            count: 0,
        }
    }

    /// Adds `w q q^T` for the normalised `q`; false (nothing added) for a zero or non-finite `q`
    /// or a negative or non-finite weight.
    #[inline]
    pub(crate) fn add<T: Real>(&mut self, q: Quat<T>, w: f64) -> bool {
        if !(w >= 0.0 && w.is_finite()) {
            return false;
        }
        let q = Quat::new(q.w.to_f64(), q.x.to_f64(), q.y.to_f64(), q.z.to_f64());
        // u u^T = q q^T / |q|^2: one division instead of a normalisation, unless |q|^2 over- or
        // underflows.
        let s = q.norm_squared();
        let (u, wu_scale) = if (f64::MIN_POSITIVE..=f64::MAX).contains(&s) {
            (q.to_wxyz(), w / s)
        } else {
            match q.try_normalize() {
                Some(u) => (u.to_wxyz(), w),
                None => return false,
            }
        };
        for (r, &ur) in u.iter().enumerate() {
            let wu = wu_scale * ur;
            for (mc, &uc) in self.m[r].iter_mut().zip(&u).skip(r) {
                *mc += wu * uc;
            }
        }
        self.total += w;
        self.count += 1;
        true
    }

    /// The mean (sign `w >= 0`), or `None` with no rows or a zero (or non-finite) total weight.
    pub(crate) fn solve<T: Real>(self) -> Option<Quat<T>> {
        let Markley {
            mut m,
            total,
            count,
        } = self;
        if count == 0 || !(total > 0.0 && total.is_finite()) {
            return None;
        }
        // Dividing by the total before the solve keeps the eigenvalues in [0, 1] (scipy's remark:
        // leaving the scale to the solver is numerically worse).
        for row in m.iter_mut() {
            for v in row.iter_mut() {
                *v /= total;
            }
        }
        let v = max_eigenvector(m);
        // One power step: M is positive semi-definite, so it shrinks every other eigenvector's share
        // by l_i / l_1 < 1 and wipes out most of the rounding left by the Jacobi rotations.
        for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
            m[j][i] = m[i][j];
        }
        let e = Quat::from_wxyz(core::array::from_fn(|i| {
            m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] + m[i][3] * v[3]
        }))
        .normalize();
        let q = Quat::new(
            T::from_f64(e.w),
            T::from_f64(e.x),
            T::from_f64(e.y),
            T::from_f64(e.z),
        );
        Some(if q.w.is_sign_negative() { -q } else { q })
    }
}
