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

use crate::eigen::max_eigenvector;
use crate::exact::two_sum;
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

/// Neumaier's compensated sum: `s + c` carries the exact sum's leading digits and its error.
#[derive(Clone, Copy, Debug, Default)]
struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    #[inline(always)]
    fn add(&mut self, x: f64) {
        let (s, e) = two_sum(self.s, x);
        self.s = s;
        self.c += e;
    }

    #[inline(always)]
    fn merge(&mut self, o: Sum) {
        self.add(o.s);
        self.c += o.c;
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self.s + self.c
    }
}

/// The running sums of an alignment, over pairs shifted by the first pair added:
/// `sum u`, `sum v`, `sum u v^T`, `sum u u^T`, `sum v v^T` with `u = src - shift_src`,
/// `v = dst - shift_dst`, each compensated. Add pairs with [`add`](Self::add), join the
/// accumulators of separate chunks with [`merge`](Self::merge) (in any grouping: the result
/// differs only in rounding), then [`solve`](Self::solve). 41 `f64` and a count: a fixed size
/// whatever the number of pairs.
///
/// ```
/// use quat_core::align::{Accumulator, Model};
/// let src = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0f64]];
/// let dst = src.map(|p| [p[0] + 1e6, p[1], p[2]]);
/// let (mut a, mut b) = (Accumulator::new(), Accumulator::new());
/// for i in 0..2 { a.add(src[i], dst[i]).unwrap(); }
/// for i in 2..4 { b.add(src[i], dst[i]).unwrap(); }
/// a.merge(&b);
/// let fit = a.solve::<f64>(Model::Se3).unwrap();
/// assert!((fit.rigid.translation[0] - 1e6).abs() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Accumulator {
    count: usize,
    shift_src: [f64; 3],
    shift_dst: [f64; 3],
    su: [Sum; 3],
    sv: [Sum; 3],
    // suv[a][b] = sum u_a v_b; suu and svv: upper triangles (6 each) of sum u u^T and sum v v^T.
    suv: [[Sum; 3]; 3],
    suu: [Sum; 6],
    svv: [Sum; 6],
}

/// The index pairs of a symmetric 3x3 matrix's upper triangle, in the order of `suu` and `svv`.
const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

impl Accumulator {
    /// No pairs yet.
    pub const fn new() -> Self {
        const Z: Sum = Sum { s: 0.0, c: 0.0 };
        Accumulator {
            count: 0,
            shift_src: [0.0; 3],
            shift_dst: [0.0; 3],
            su: [Z; 3],
            sv: [Z; 3],
            suv: [[Z; 3]; 3],
            suu: [Z; 6],
            svv: [Z; 6],
        }
    }

    /// Pairs added (and merged) so far.
    #[inline]
    pub fn count(&self) -> usize {
        self.count
    }

    /// Adds the pair `src -> dst`. A non-finite coordinate adds nothing and is
    /// [`AlignError::NonFinite`] with this pair's index (the count before it).
    #[inline]
    pub fn add<T: Real>(&mut self, src: Vec3<T>, dst: Vec3<T>) -> Result<(), AlignError> {
        let (p, q) = (src.map(T::to_f64), dst.map(T::to_f64));
        if !p.iter().chain(&q).all(|x| x.is_finite()) {
            return Err(AlignError::NonFinite { index: self.count });
        }
        if self.count == 0 {
            self.shift_src = p;
            self.shift_dst = q;
        }
        let u: [f64; 3] = core::array::from_fn(|i| p[i] - self.shift_src[i]);
        let v: [f64; 3] = core::array::from_fn(|i| q[i] - self.shift_dst[i]);
        for a in 0..3 {
            self.su[a].add(u[a]);
            self.sv[a].add(v[a]);
            for (s, vb) in self.suv[a].iter_mut().zip(v) {
                s.add(u[a] * vb);
            }
        }
        for (k, &(a, b)) in UPPER.iter().enumerate() {
            self.suu[k].add(u[a] * u[b]);
            self.svv[k].add(v[a] * v[b]);
        }
        self.count += 1;
        Ok(())
    }

    /// Adds every pair of `other` (an accumulator of another chunk), re-shifting its sums to this
    /// accumulator's shift: with `d = shift_other - shift_self`, `u' = u + d`, so
    /// `sum u' v'^T = sum u v^T + d (sum v)^T + (sum u) e^T + n d e^T` and so on. The shifts of two
    /// chunks of one trajectory differ by about its extent, so this adds rounding of the extent's
    /// size, not of the offset's.
    pub fn merge(&mut self, other: &Accumulator) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let d: [f64; 3] = core::array::from_fn(|i| other.shift_src[i] - self.shift_src[i]);
        let e: [f64; 3] = core::array::from_fn(|i| other.shift_dst[i] - self.shift_dst[i]);
        let n = other.count as f64;
        let ou = other.su.map(Sum::value);
        let ov = other.sv.map(Sum::value);
        for a in 0..3 {
            self.su[a].merge(other.su[a]);
            self.su[a].add(n * d[a]);
            self.sv[a].merge(other.sv[a]);
            self.sv[a].add(n * e[a]);
            for b in 0..3 {
                let s = &mut self.suv[a][b];
                s.merge(other.suv[a][b]);
                s.add(d[a] * ov[b]);
                s.add(ou[a] * e[b]);
                s.add(n * d[a] * e[b]);
            }
        }
        for (k, &(a, b)) in UPPER.iter().enumerate() {
            let s = &mut self.suu[k];
            s.merge(other.suu[k]);
            s.add(d[a] * ou[b] + ou[a] * d[b]);
            s.add(n * d[a] * d[b]);
            let s = &mut self.svv[k];
            s.merge(other.svv[k]);
            s.add(e[a] * ov[b] + ov[a] * e[b]);
            s.add(n * e[a] * e[b]);
        }
        self.count += other.count;
    }

    /// The fit of `model` to the pairs added, or why there is none (see the module's
    /// "Degenerate input").
    pub fn solve<T: Real>(&self, model: Model) -> Result<Similarity<T>, AlignError> {
        if self.count < MIN_PAIRS {
            return Err(AlignError::TooFewPairs {
                found: self.count,
                needed: MIN_PAIRS,
            });
        }
        let n = self.count as f64;
        let mu = self.su.map(|s| s.value() / n);
        let mv = self.sv.map(|s| s.value() / n);
        // Centred second moments: sum (u - mu)(v - mv)^T = sum u v^T - n mu mv^T.
        let h: [[f64; 3]; 3] = core::array::from_fn(|a| {
            core::array::from_fn(|b| self.suv[a][b].value() - n * mu[a] * mv[b])
        });
        let scatter = |s: &[Sum; 6], m: [f64; 3]| -> [[f64; 3]; 3] {
            let mut c = [[0.0; 3]; 3];
            for (k, &(a, b)) in UPPER.iter().enumerate() {
                c[a][b] = s[k].value() - n * m[a] * m[b];
                c[b][a] = c[a][b];
            }
            c
        };
        let cu = scatter(&self.suu, mu);
        let cv = scatter(&self.svv, mv);
        let limit = Real::sqrt(T::EPSILON.to_f64());
        for (c, src) in [(&cu, true), (&cv, false)] {
            check_spread(c, model, limit, src)?;
        }
        let q = match model {
            Model::Se3 | Model::Sim3 => horn(&h),
            Model::Yaw => {
                let yaw = Real::atan2(h[0][1] - h[1][0], h[0][0] + h[1][1]);
                let (half_s, half_c) = Real::sin_cos(yaw * 0.5);
                Quat::new(half_c, 0.0, 0.0, half_s)
            }
        };
        let r = q.to_matrix();
        let scale = match model {
            Model::Sim3 => {
                // sum y . R x = sum_ab R_ab H_ba; sum |x|^2 = trace(C_u).
                let mut num = 0.0;
                for (a, row) in r.iter().enumerate() {
                    for (b, rab) in row.iter().enumerate() {
                        num += rab * h[b][a];
                    }
                }
                num / (cu[0][0] + cu[1][1] + cu[2][2])
            }
            Model::Se3 | Model::Yaw => 1.0,
        };
        // t = mean(dst) - s R mean(src), the means as shift + centred mean.
        let ms: [f64; 3] = core::array::from_fn(|i| self.shift_src[i] + mu[i]);
        let md: [f64; 3] = core::array::from_fn(|i| self.shift_dst[i] + mv[i]);
        let rms = q.rotate(ms);
        let t: [f64; 3] = core::array::from_fn(|i| md[i] - scale * rms[i]);
        let qt = Quat::new(
            T::from_f64(q.w),
            T::from_f64(q.x),
            T::from_f64(q.y),
            T::from_f64(q.z),
        );
        Ok(Similarity {
            rigid: Rigid::new(
                if qt.w.is_sign_negative() { -qt } else { qt },
                t.map(T::from_f64),
            ),
            scale: T::from_f64(scale),
        })
    }
}

/// The degeneracy tests of one side's centred scatter `c` (see the module's "Degenerate input").
fn check_spread(c: &[[f64; 3]; 3], model: Model, limit: f64, src: bool) -> Result<(), AlignError> {
    let trace = c[0][0] + c[1][1] + c[2][2];
    // NaN or infinity: squares of coordinates past 1e154 overflow the sums.
    if !trace.is_finite() || trace <= 0.0 {
        return Err(AlignError::ZeroExtent { src });
    }
    match model {
        Model::Se3 | Model::Sim3 => {
            let m = (c[0][0] * c[1][1] - c[0][1] * c[0][1])
                + (c[0][0] * c[2][2] - c[0][2] * c[0][2])
                + (c[1][1] * c[2][2] - c[1][2] * c[1][2]);
            let ratio = m / (trace * trace);
            if ratio.is_nan() || ratio < limit {
                return Err(AlignError::Collinear { src, ratio, limit });
            }
        }
        Model::Yaw => {
            if c[0][0] + c[1][1] < limit * trace {
                return Err(AlignError::NoHorizontalExtent { src });
            }
        }
    }
    Ok(())
}

/// Horn's rotation from the cross-covariance `h[a][b] = sum x_a y_b`: the top eigenvector of N,
/// scaled first by its largest entry so that the solver sees entries of order 1.
fn horn(h: &[[f64; 3]; 3]) -> Quat<f64> {
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = *h;
    let mut n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [0.0, sxx - syy - szz, sxy + syx, szx + sxz],
        [0.0, 0.0, -sxx + syy - szz, syz + szy],
        [0.0, 0.0, 0.0, -sxx - syy + szz],
    ];
    let big = n
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| Real::max(m, Real::abs(*v)));
    for v in n.iter_mut().flatten() {
        *v /= big;
    }
    Quat::from_wxyz(max_eigenvector(n))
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
