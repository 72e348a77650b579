//! The running sums of an alignment ([`Accumulator`]) and their solution: Horn's rotation from
//! the 4x4 matrix `N`, Umeyama's scale, the yaw-only fit, and the spread checks that refuse
//! degenerate input (the formulas and bounds are in the parent module's text).

use super::{AlignError, Model, Similarity, MIN_PAIRS};
use crate::eigen::max_eigenvector;
use crate::exact::two_sum;
use crate::vec3::Vec3;
use crate::{Quat, Real, Rigid};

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
