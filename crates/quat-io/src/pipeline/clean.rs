//! The row policies: matrices to quaternions, invalid rows, renormalisation, stamps that go
//! backwards or repeat.

use super::options::{Duplicates, Invalid, Unsorted};
use super::Summary;
use crate::chunk::{Chunk, Rot};
use crate::time::{write_ns, TimeUnit};
use crate::{Error, Result};
use quat_core::batch::{self, Order};
use quat_core::Quat;

/// Orthogonality tolerance under which a matrix is converted by the exact formula (the default of
/// `quatkit.from_matrix` for float64); above it, the nearest rotation is taken (a text log's
/// rounded matrices are a few 1e-7 off).
const MATRIX_TOL: f64 = 1e-12;

/// Replaces matrix rows by quaternions, by quat-core's checked conversion: for rotations within
/// [`MATRIX_TOL`] Markley's formula refined by a power step, the nearest rotation (Bar-Itzhack)
/// for other finite matrices with `det > 0`, NaN for the rest; each within a few eps of the
/// nearest rotation of its matrix.
pub(crate) fn to_quats(c: &mut Chunk) {
    let Rot::Matrix(m) = &c.rot else { return };
    let mut q = vec![[0.0; 4]; m.len()];
    let mut valid = vec![false; m.len()];
    // The lengths match by construction, so the kernel cannot fail.
    let _ = batch::matrix_to_quat_checked(m, MATRIX_TOL, &mut q, Order::Wxyz, &mut valid);
    c.rot = Rot::Quat(q);
}

/// A quaternion that no rotation can be read from.
fn is_invalid(q: &[f64; 4]) -> bool {
    !q.iter().all(|v| v.is_finite()) || q.iter().all(|&v| v == 0.0)
}

/// The stamp as seconds, for messages.
pub(crate) fn seconds(t: i64) -> String {
    let mut s = Vec::new();
    write_ns(t, TimeUnit::S, &mut s);
    format!("{} s", String::from_utf8_lossy(&s))
}

/// Applies the invalid-row policy.
pub(crate) fn invalid(c: &mut Chunk, policy: Invalid, path: &str, s: &mut Summary) -> Result<()> {
    let bad: Vec<bool> = c.q().iter().map(is_invalid).collect();
    let n = bad.iter().filter(|&&b| b).count() as u64;
    if n == 0 {
        return Ok(());
    }
    s.invalid += n;
    match policy {
        Invalid::Error => {
            let k = bad.iter().position(|&b| b).unwrap_or(0);
            Err(Error::line(
                path,
                c.line[k],
                "invalid quaternion (NaN, inf or all zero): choose `invalid` drop|nan",
            ))
        }
        Invalid::Drop => {
            s.dropped_invalid += n;
            c.retain(|i| !bad[i]);
            Ok(())
        }
        Invalid::Nan => {
            for (q, _) in c.q_mut().iter_mut().zip(&bad).filter(|(_, b)| **b) {
                *q = [f64::NAN; 4];
            }
            Ok(())
        }
    }
}

/// Normalises every valid row; counts rows not at norm 1 and those beyond `tol`.
pub(crate) fn renormalize(c: &mut Chunk, tol: f64, s: &mut Summary) {
    for q in c.q_mut().iter_mut().filter(|q| !is_invalid(q)) {
        let p = Quat::from_wxyz(*q);
        let off = (p.norm() - 1.0).abs();
        if off > 0.0 {
            s.renormalised += 1;
            s.beyond_tolerance += u64::from(off > tol);
            *q = p.normalize().to_wxyz();
        }
    }
}

/// Stamp order across chunks: drops or refuses rows that go backwards, resolves repeated stamps.
#[derive(Default)]
pub(crate) struct Stamps {
    /// The largest stamp so far.
    high: Option<i64>,
    /// The previous kept row's stamp.
    prev: Option<i64>,
    /// Rows of the last stamp, held back until the next chunk shows whether it repeats.
    tail: Option<Chunk>,
}

/// The policies in force and whether time must increase (resampling).
pub(crate) struct StampRules {
    pub unsorted: Unsorted,
    pub duplicates: Duplicates,
    pub increasing: bool,
}

impl Stamps {
    /// The rows ready for the next stage (the last stamp's rows may be held back).
    pub fn push(
        &mut self,
        mut c: Chunk,
        rules: &StampRules,
        path: &str,
        s: &mut Summary,
    ) -> Result<Option<Chunk>> {
        self.backwards(&mut c, rules, path, s)?;
        self.repeats(&c, rules, path, s)?;
        if !matches!(
            rules.duplicates,
            Duplicates::First | Duplicates::Last | Duplicates::Mean
        ) {
            return Ok((!c.is_empty()).then_some(c));
        }
        let mut c = match self.tail.take() {
            Some(mut t) => {
                t.append(c);
                t
            }
            None => c,
        };
        let Some(&last) = c.t.last() else {
            return Ok(None);
        };
        let k = c.t.iter().rposition(|&t| t != last).map_or(0, |k| k + 1);
        self.tail = Some(c.split_off(k));
        resolve(&mut c, rules.duplicates);
        Ok((!c.is_empty()).then_some(c))
    }

    /// The held-back rows at the end of the input.
    pub fn finish(&mut self, rules: &StampRules) -> Option<Chunk> {
        let mut c = self.tail.take()?;
        resolve(&mut c, rules.duplicates);
        Some(c)
    }

    fn backwards(
        &mut self,
        c: &mut Chunk,
        rules: &StampRules,
        path: &str,
        s: &mut Summary,
    ) -> Result<()> {
        let mut high = self.high;
        let back: Vec<bool> =
            c.t.iter()
                .map(|&t| {
                    let b = high.is_some_and(|h| t < h);
                    high = Some(high.map_or(t, |h| h.max(t)));
                    b
                })
                .collect();
        let Some(k) = back.iter().position(|&b| b) else {
            self.high = high;
            return Ok(());
        };
        let n = back.iter().filter(|&&b| b).count() as u64;
        s.unsorted += n;
        let earlier = c.t[..k]
            .iter()
            .copied()
            .chain(self.high)
            .max()
            .unwrap_or(c.t[k]);
        let msg = |hint: &str| {
            format!(
                "stamp {} goes backwards (after {}){hint}",
                seconds(c.t[k]),
                seconds(earlier)
            )
        };
        match rules.unsorted {
            Unsorted::Error => {
                return Err(Error::line(
                    path,
                    c.line[k],
                    msg(": give `unsorted` drop|keep"),
                ))
            }
            Unsorted::Keep if rules.increasing => {
                return Err(Error::line(
                    path,
                    c.line[k],
                    msg(": resampling needs increasing time: give `unsorted` drop"),
                ))
            }
            Unsorted::Keep => {}
            Unsorted::Drop => {
                s.unsorted_dropped += n;
                c.retain(|i| !back[i]);
            }
        }
        self.high = high;
        Ok(())
    }

    fn repeats(
        &mut self,
        c: &Chunk,
        rules: &StampRules,
        path: &str,
        s: &mut Summary,
    ) -> Result<()> {
        let mut prev = self.prev;
        let mut first = None;
        for (i, &t) in c.t.iter().enumerate() {
            if prev == Some(t) {
                s.duplicates += 1;
                first = first.or(Some(i));
            }
            prev = Some(t);
        }
        self.prev = prev;
        let Some(k) = first else { return Ok(()) };
        let msg = |hint: &str| format!("duplicate stamp {}{hint}", seconds(c.t[k]));
        match rules.duplicates {
            Duplicates::Error => Err(Error::line(
                path,
                c.line[k],
                msg(": choose `duplicates` first|last|mean|keep"),
            )),
            Duplicates::Keep if rules.increasing => Err(Error::line(
                path,
                c.line[k],
                msg(": resampling needs distinct stamps: give `duplicates` first|last|mean"),
            )),
            _ => Ok(()),
        }
    }
}

/// Replaces each run of rows with one stamp by one row.
fn resolve(c: &mut Chunk, policy: Duplicates) {
    let n = c.len();
    let mut keep = vec![false; n];
    let mut a = 0;
    while a < n {
        let b = a + c.t[a..].iter().take_while(|&&t| t == c.t[a]).count();
        match policy {
            Duplicates::Last => keep[b - 1] = true,
            Duplicates::Mean if b - a > 1 => {
                mean_into(c, a, b);
                keep[a] = true;
            }
            _ => keep[a] = true,
        }
        a = b;
    }
    if keep.iter().any(|k| !k) {
        c.retain(|i| keep[i]);
    }
}

/// Row `a` becomes the mean of rows `a..b`: Markley's mean rotation (signed like row `a`) and
/// the mean position.
fn mean_into(c: &mut Chunk, a: usize, b: usize) {
    let q: Vec<Quat<f64>> = c.q()[a..b].iter().map(|&r| Quat::from_wxyz(r)).collect();
    let m = quat_core::stats::mean(&q, None);
    let m = if m.dot(q[0]) < 0.0 { -m } else { m };
    c.q_mut()[a] = m.to_wxyz();
    if let Some(p) = &mut c.p {
        let k = (b - a) as f64;
        let sum = p[a..b]
            .iter()
            .fold([0.0; 3], |s, v| [s[0] + v[0], s[1] + v[1], s[2] + v[2]]);
        p[a] = sum.map(|v| v / k);
    }
}
