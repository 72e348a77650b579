//! The output stage: the written convention, then each format's layout or the chosen
//! representation.

use super::options::Output;
use super::Summary;
use crate::chunk::Chunk;
use crate::conventions::{conjugate_rows, conjugated};
use crate::format::Format;
use crate::gimbal::{near_gimbal_lock, GIMBAL_BAND_DEG};
use crate::repr::Repr;
use crate::writer::{Layout, LogWriter};
use crate::Result;
use quat_core::batch::{self, Order};

/// Degrees per radian as numpy's `degrees` computes it (`180 / pi` rounded once).
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Unwrapping of angle columns over time, as `numpy.unwrap` over the whole log: the corrections
/// accumulate across chunks, so the result does not depend on the block size (NaN rows are
/// passed over instead of spoiling every later row).
#[derive(Default)]
struct Unwrap {
    /// The previous finite row as computed, before unwrapping.
    prev: Option<[f64; 3]>,
    /// The running sum of the corrections.
    sum: [f64; 3],
}

/// `a mod b` with the sign of `b` (numpy's and Python's `%` on floats).
fn floor_mod(a: f64, b: f64) -> f64 {
    let m = a % b;
    if m != 0.0 && ((b < 0.0) != (m < 0.0)) {
        m + b
    } else if m == 0.0 {
        0.0f64.copysign(b)
    } else {
        m
    }
}

impl Unwrap {
    fn apply(&mut self, v: &mut [f64], period: f64) {
        let high = period / 2.0;
        let low = -high;
        for row in v.chunks_exact_mut(3) {
            let raw = [row[0], row[1], row[2]];
            if raw.iter().any(|x| x.is_nan()) {
                continue;
            }
            if let Some(p) = self.prev {
                for c in 0..3 {
                    let dd = raw[c] - p[c];
                    let mut m = floor_mod(dd - low, period) + low;
                    if m == low && dd > 0.0 {
                        m = high;
                    }
                    if dd.abs() >= high {
                        self.sum[c] += m - dd;
                    }
                    row[c] = raw[c] + self.sum[c];
                }
            }
            self.prev = Some(raw);
        }
    }
}

/// The writer and what it needs between chunks.
pub(crate) struct OutStage {
    w: LogWriter,
    format: Format,
    repr: Repr,
    conj: bool,
    unwrap: Unwrap,
}

impl OutStage {
    pub fn create(out: &Output) -> Result<Self> {
        let layout = match Layout::of(out.format) {
            Some(l) => l,
            None => {
                let mut names = vec!["t".to_owned()];
                names.extend(out.repr.columns());
                Layout::Csv {
                    names,
                    unit: out.time_unit,
                }
            }
        };
        Ok(OutStage {
            w: LogWriter::create(out.path.as_deref(), layout, out.times.as_deref())?,
            format: out.format,
            repr: out.repr,
            conj: conjugated(out.meaning.convention, out.meaning.direction),
            unwrap: Unwrap::default(),
        })
    }

    pub fn write(&mut self, mut c: Chunk, s: &mut Summary) -> Result<()> {
        if self.conj {
            conjugate_rows(c.q_mut());
        }
        let q = c.q();
        let n = q.len();
        // Every slice below is sized from `q`, so the kernels cannot fail on lengths.
        let unit_matrices = || {
            let mut u = vec![[0.0; 4]; n];
            let _ = batch::normalize(q, Order::Wxyz, &mut u);
            let mut m = vec![[0.0; 9]; n];
            let _ = batch::quat_to_matrix(&u, Order::Wxyz, &mut m);
            m
        };
        match self.format {
            Format::Tum | Format::Euroc => self.w.write_quats(&c.t, q, c.p.as_deref(), None)?,
            Format::Px4 => self.w.write_quats(&c.t, q, None, c.reset.as_deref())?,
            Format::Kitti => self
                .w
                .write_matrices(&c.t, &unit_matrices(), c.p.as_deref())?,
            Format::Csv => {
                let k = self.repr.width();
                let v: Vec<f64> = match self.repr {
                    Repr::Quat(Order::Wxyz) => q.concat(),
                    Repr::Quat(Order::Xyzw) => {
                        q.iter().flat_map(|r| [r[1], r[2], r[3], r[0]]).collect()
                    }
                    Repr::Matrix => unit_matrices().concat(),
                    Repr::Mrp => {
                        let mut m = vec![[0.0; 3]; n];
                        let _ = batch::quat_to_mrp(q, Order::Wxyz, &mut m);
                        m.concat()
                    }
                    Repr::Rotvec { deg } => {
                        let mut r = vec![[0.0; 3]; n];
                        let _ = batch::quat_to_rotvec(q, Order::Wxyz, &mut r);
                        r.iter()
                            .flatten()
                            .map(|&x| if deg { x * DEG } else { x })
                            .collect()
                    }
                    Repr::AxisAngle { deg } => {
                        let mut axis = vec![[0.0; 3]; n];
                        let mut angle = vec![0.0; n];
                        let _ = batch::quat_to_axis_angle(q, Order::Wxyz, &mut axis, &mut angle);
                        axis.iter()
                            .zip(&angle)
                            .flat_map(|(a, &g)| [a[0], a[1], a[2], if deg { g * DEG } else { g }])
                            .collect()
                    }
                    Repr::Euler { seq, deg, unwrap } => {
                        let mut e = vec![[0.0; 3]; n];
                        // The kernel's own flag is the exact lock; the summary counts the rows
                        // near it, as `info` does.
                        let _ = batch::quat_to_euler(q, Order::Wxyz, seq, &mut e, None);
                        s.gimbal += e
                            .iter()
                            .filter(|a| near_gimbal_lock(seq, a[1], GIMBAL_BAND_DEG))
                            .count() as u64;
                        let mut v: Vec<f64> = e.concat();
                        if deg {
                            v.iter_mut().for_each(|x| *x *= DEG);
                        }
                        if unwrap {
                            let period = if deg {
                                360.0
                            } else {
                                2.0 * std::f64::consts::PI
                            };
                            self.unwrap.apply(&mut v, period);
                        }
                        v
                    }
                };
                self.w.write_values(&c.t, &v, k)?;
            }
        }
        s.written += n as u64;
        Ok(())
    }

    pub fn commit(self) -> Result<()> {
        self.w.commit()
    }
}
