//! Alignment of paired points: the similarity `dst ≈ s R src + t` that best maps each `src[i]` onto
//! its `dst[i]` in least squares, in closed form.
//!
//! - [`Model::Se3`]: Horn's absolute orientation by unit quaternions (Horn 1987, "Closed-form
//!   solution of absolute orientation using unit quaternions", JOSA A 4(4):629). With the centred
//!   points `x_i = src_i - mean(src)`, `y_i = dst_i - mean(dst)` and the cross-covariance
//!   `S_ab = sum x_a y_b`, the rotation is the unit eigenvector of the largest eigenvalue of the
//!   symmetric, traceless 4x4 matrix
//!   ```text
//!   N = [ Sxx+Syy+Szz  Syz-Szy      Szx-Sxz      Sxy-Syx    ]
//!       [ Syz-Szy      Sxx-Syy-Szz  Sxy+Syx      Szx+Sxz    ]
//!       [ Szx-Sxz      Sxy+Syx     -Sxx+Syy-Szz  Syz+Szy    ]
//!       [ Sxy-Syx      Szx+Sxz      Syz+Szy     -Sxx-Syy+Szz ]
//!   ```
//!   (the same Jacobi solver as [`crate::stats::mean`]); `s = 1`, `t = mean(dst) - R mean(src)`.
//! - [`Model::Sim3`]: Umeyama's scale on top (Umeyama 1991, "Least-squares estimation of
//!   transformation parameters between two point patterns", IEEE PAMI 13(4):376):
//!   `s = trace(D S) / sigma_src^2`, which for Horn's rotation is `sum y_i . R x_i / sum |x_i|^2`;
//!   `t = mean(dst) - s R mean(src)`.
//! - [`Model::Yaw`]: the 4-DoF fit of visual-inertial odometry (rotation about the gravity axis `z`
//!   only, plus a translation), as rpg_trajectory_evaluation does it: the yaw
//!   `theta = atan2(Sxy - Syx, Sxx + Syy)` maximises `sum y_i . Rz(theta) x_i`.
//! - [`origin`] / [`align_origin`]: the transform `P_dst0 P_src0^-1` that maps the first source pose
//!   onto the first destination pose (evo's `align_origin`).
//!
//! The sums run in `f64` (also for `f32` input) in an [`Accumulator`]: shifted by its first pair
//! (so a trajectory far from the origin does not cancel its own extent away) and compensated
//! (Neumaier's summation), so the sums' error is a few ulp of the data's *extent*, not of its
//! offset, for any number of pairs. Accumulators of separate chunks [`merge`](Accumulator::merge),
//! so that a long log is aligned in parallel and in bounded memory.
//!
//! ## Accuracy
//!
//! On noise-free data (`dst` exactly a similarity of `src`, both rounded to `T`), with
//! `u = eps max|coordinate| / extent` (the data's own rounding against its extent: `eps` for a
//! cloud about the origin, more for one far from it, which no method can undo) and
//! `k = 1 + l1/l2` (`l1 >= l2` the two largest eigenvalues of the source scatter: 2 to 4 for a
//! well-spread cloud, 100 for a 10:1:1 box), the rotation is found within `2 u k` rad, the scale
//! within `2 u k` relative, and the translation within `2 u k` times the largest of `|dst|`,
//! `|t|` and `s |src|` (ACCURACY.md, rows "align ..."; measured at most 1.14 of those units). A
//! large common offset adds nothing beyond the data's rounding: the sums are shifted.
//!
//! ## Degenerate input
//!
//! An [`AlignError`], never a panic or a silent answer: fewer than [`MIN_PAIRS`] pairs, a
//! non-finite coordinate, zero extent (all points equal, on either side), and for se3/sim3
//! collinear points (either side): with the scatter matrix `C = sum x_i x_i^T` and its eigenvalues
//! `l1 >= l2 >= l3`, the second invariant `m = l1 l2 + l1 l3 + l2 l3` (the sum of C's principal
//! 2x2 minors) lies in `[l1 l2, 3 l1 l2]` and `trace(C)^2` in `[l1^2, 9 l1^2]`, so
//! `m / trace(C)^2` is `l2 / l1` within a factor 27; the points are judged collinear when it is
//! below `sqrt(eps)` of `T` (the rotation about their line would then be uncertain by more than
//! about `sqrt(eps)` rad). For yaw, the points need a horizontal extent: the scatter in `x, y`
//! at least `sqrt(eps)` of the whole.
//!
//! ```
//! use quat_core::align::{align, Model};
//! use quat_core::Quat;
//! let q = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.5f64);
//! let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]];
//! let dst = src.map(|p| {
//!     let r = q.rotate(p);
//!     [2.0 * r[0] + 1.0, 2.0 * r[1] - 1.0, 2.0 * r[2] + 5.0]
//! });
//! let fit = align(Model::Sim3, &src, &dst).unwrap();
//! assert!(fit.rigid.rotation.angle_between(q) < 1e-14);
//! assert!((fit.scale - 2.0).abs() < 1e-14);
//! ```

use core::fmt;

mod accumulator;

pub use accumulator::Accumulator;

use crate::vec3::{self, Vec3};
use crate::{Quat, Real, Rigid};

/// The fewest pairs [`align`] and [`Accumulator::solve`] accept.
pub const MIN_PAIRS: usize = 3;

/// What is fitted by [`align`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    /// Rotation and translation (Horn), scale 1.
    Se3,
    /// Rotation, translation and scale (Horn, then Umeyama's scale).
    Sim3,
    /// Rotation about `z` only, and translation, scale 1 (the 4-DoF VIO fit).
    Yaw,
}

/// Why an alignment has no answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlignError {
    /// The two slices differ in length.
    LengthMismatch {
        /// Source points (or orientations) given.
        src: usize,
        /// Destination points (or orientations) given.
        dst: usize,
    },
    /// Fewer pairs than the model needs.
    TooFewPairs {
        /// Pairs given.
        found: usize,
        /// Pairs needed.
        needed: usize,
    },
    /// A coordinate (or quaternion component) that is NaN or infinite, in the pair at `index`
    /// (counted from the first pair added to the accumulator).
    NonFinite {
        /// The pair's index.
        index: usize,
    },
    /// A zero quaternion in the pair at `index` ([`align_origin`]).
    ZeroQuaternion {
        /// The pair's index.
        index: usize,
    },
    /// All points of one side coincide: no rotation (or scale) is determined.
    ZeroExtent {
        /// True for the source side, false for the destination side.
        src: bool,
    },
    /// The points of one side lie on a line (se3/sim3): the rotation about it is undetermined.
    Collinear {
        /// True for the source side, false for the destination side.
        src: bool,
        /// `m / trace(C)^2`, about the ratio of the two largest eigenvalues of the scatter.
        ratio: f64,
        /// The limit it fell below, `sqrt(eps)`.
        limit: f64,
    },
    /// The points of one side lie on a vertical line (yaw): the yaw is undetermined.
    NoHorizontalExtent {
        /// True for the source side, false for the destination side.
        src: bool,
    },
}

impl fmt::Display for AlignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let side = |src: bool| if src { "source" } else { "destination" };
        match *self {
            AlignError::LengthMismatch { src, dst } => {
                write!(f, "{src} source items but {dst} destination items")
            }
            AlignError::TooFewPairs { found, needed } => {
                write!(f, "{found} pairs to align, at least {needed} needed")
            }
            AlignError::NonFinite { index } => {
                write!(f, "pair {index} has a non-finite coordinate")
            }
            AlignError::ZeroQuaternion { index } => {
                write!(f, "pair {index} has a zero quaternion")
            }
            AlignError::ZeroExtent { src } => {
                write!(f, "all {} points coincide: nothing to align", side(src))
            }
            AlignError::Collinear { src, ratio, limit } => write!(
                f,
                "the {} points are collinear (eigenvalue ratio {ratio:.3e} < {limit:.3e}): \
                 the rotation about their line is undetermined",
                side(src)
            ),
            AlignError::NoHorizontalExtent { src } => write!(
                f,
                "the {} points lie on a vertical line: the yaw is undetermined",
                side(src)
            ),
        }
    }
}

/// A similarity transform `x -> s R x + t`: `rigid` holds `R` (as a unit quaternion) and `t`,
/// `scale` holds `s` (1 for se3, yaw and origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity<T> {
    /// The rotation `R` and translation `t`.
    pub rigid: Rigid<T>,
    /// The scale `s`, applied before the rotation.
    pub scale: T,
}

impl<T: Real> Similarity<T> {
    /// The identity: no rotation, no translation, scale 1.
    pub const IDENTITY: Self = Self {
        rigid: Rigid::IDENTITY,
        scale: T::ONE,
    };

    /// `s R x + t`.
    #[inline]
    pub fn transform_point(self, x: Vec3<T>) -> Vec3<T> {
        self.rigid.transform_point(vec3::scale(x, self.scale))
    }

    /// A pose `(q, p)` moved by the transform, as evo aligns a trajectory: orientation `R q`,
    /// position `s R p + t` (the scale moves positions only).
    #[inline]
    pub fn transform_pose(self, pose: Rigid<T>) -> Rigid<T> {
        Rigid::new(
            self.rigid.rotation * pose.rotation,
            self.transform_point(pose.translation),
        )
    }
}

/// The fit of `model` to the pairs `src[i] -> dst[i]` (one [`Accumulator`] over them).
///
/// ```
/// use quat_core::align::{align, AlignError, Model};
/// let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0f64]];
/// assert!(matches!(align(Model::Se3, &line, &line), Err(AlignError::Collinear { .. })));
/// ```
pub fn align<T: Real>(
    model: Model,
    src: &[Vec3<T>],
    dst: &[Vec3<T>],
) -> Result<Similarity<T>, AlignError> {
    if src.len() != dst.len() {
        return Err(AlignError::LengthMismatch {
            src: src.len(),
            dst: dst.len(),
        });
    }
    let mut acc = Accumulator::new();
    for (&p, &q) in src.iter().zip(dst) {
        acc.add(p, q)?;
    }
    acc.solve(model)
}

/// The transform that maps the pose `src` onto the pose `dst`: `dst src^-1`, scale 1 (evo's
/// `align_origin` with `src` the estimate's first pose and `dst` the reference's). Rotation within
/// 2 eps, translation within 6 eps of `|src| + |dst|` per component.
///
/// ```
/// use quat_core::align::origin;
/// use quat_core::{Quat, Rigid};
/// let a = Rigid::new(Quat::from_axis_angle([0.0, 1.0, 0.0], 0.3f64), [1.0, 2.0, 3.0]);
/// let b = Rigid::new(Quat::from_axis_angle([1.0, 0.0, 0.0], -0.2f64), [4.0, 0.0, 0.0]);
/// let t = origin(a, b);
/// let moved = t.transform_pose(a);
/// assert!(moved.rotation.angle_between(b.rotation) < 1e-15);
/// assert!((0..3).all(|i| (moved.translation[i] - b.translation[i]).abs() < 1e-14));
/// ```
pub fn origin<T: Real>(src: Rigid<T>, dst: Rigid<T>) -> Similarity<T> {
    Similarity {
        rigid: dst * src.inverse(),
        scale: T::ONE,
    }
}

/// [`origin`] of the first poses of two trajectories given as positions and `[w, x, y, z]`
/// quaternions (normalised here): an error for empty or mismatched slices, a non-finite value or
/// a zero quaternion in the first pair.
pub fn align_origin<T: Real>(
    src_pos: &[Vec3<T>],
    src_rot: &[[T; 4]],
    dst_pos: &[Vec3<T>],
    dst_rot: &[[T; 4]],
) -> Result<Similarity<T>, AlignError> {
    for (a, b) in [
        (src_pos.len(), src_rot.len()),
        (src_pos.len(), dst_pos.len()),
        (dst_pos.len(), dst_rot.len()),
    ] {
        if a != b {
            return Err(AlignError::LengthMismatch { src: a, dst: b });
        }
    }
    let (Some(&sp), Some(&sq), Some(&dp), Some(&dq)) = (
        src_pos.first(),
        src_rot.first(),
        dst_pos.first(),
        dst_rot.first(),
    ) else {
        return Err(AlignError::TooFewPairs {
            found: 0,
            needed: 1,
        });
    };
    if !sp
        .iter()
        .chain(&sq)
        .chain(&dp)
        .chain(&dq)
        .all(|v| v.is_finite())
    {
        return Err(AlignError::NonFinite { index: 0 });
    }
    let unit = |q: [T; 4]| {
        Quat::from_wxyz(q)
            .try_normalize()
            .ok_or(AlignError::ZeroQuaternion { index: 0 })
    };
    Ok(origin(Rigid::new(unit(sq)?, sp), Rigid::new(unit(dq)?, dp)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn too_few_zero_extent_and_non_finite() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0f64]];
        assert_eq!(
            align(Model::Se3, &p, &p),
            Err(AlignError::TooFewPairs {
                found: 2,
                needed: 3
            })
        );
        let same = [[1.0, 2.0, 3.0f32]; 5];
        assert_eq!(
            align(Model::Sim3, &same, &same),
            Err(AlignError::ZeroExtent { src: true })
        );
        let mut q = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0f64]];
        q[2][1] = f64::NAN;
        assert_eq!(
            align(Model::Yaw, &q, &q),
            Err(AlignError::NonFinite { index: 2 })
        );
        let vertical = [[1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [1.0, 1.0, 5.0f64]];
        assert_eq!(
            align(Model::Yaw, &vertical, &vertical),
            Err(AlignError::NoHorizontalExtent { src: true })
        );
    }

    #[test]
    fn merge_in_any_grouping_matches_one_pass() {
        let pts: [[f64; 3]; 7] = core::array::from_fn(|i| {
            let t = i as f64;
            [1e7 + t.sin() * 3.0, -2e6 + t * t * 0.1, 5.0 + t.cos()]
        });
        let q = Quat::from_axis_angle([0.3, -1.0, 0.2], 1.1);
        let dst = pts.map(|p| vec3::add(q.rotate(p), [3.0, 4.0, -5e5]));
        let whole = align(Model::Se3, &pts, &dst).unwrap();
        for cut in 1..6 {
            let (mut a, mut b) = (Accumulator::new(), Accumulator::new());
            for i in 0..cut {
                a.add(pts[i], dst[i]).unwrap();
            }
            for i in cut..7 {
                b.add(pts[i], dst[i]).unwrap();
            }
            b.merge(&a);
            let m = b.solve::<f64>(Model::Se3).unwrap();
            assert!(m.rigid.rotation.angle_between(whole.rigid.rotation) < 1e-12);
            for i in 0..3 {
                assert!((m.rigid.translation[i] - whole.rigid.translation[i]).abs() < 1e-6);
            }
        }
    }
}
