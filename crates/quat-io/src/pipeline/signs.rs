//! Output signs: hemisphere continuity across chunks, or the canonical sign.

use super::options::Signs;
use super::Summary;
use crate::chunk::Chunk;
use quat_core::batch::{self, Order, UnflipState};

/// The sign stage's state between chunks.
#[derive(Default)]
pub(crate) struct SignStage {
    state: UnflipState<f64>,
    /// Whether the previous usable row was negated (a change of this is one flip repaired).
    negated: bool,
}

fn usable(q: &[f64; 4]) -> bool {
    q.iter().all(|v| v.is_finite()) && q.iter().any(|&v| v != 0.0)
}

fn dot(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

impl SignStage {
    /// Applies `policy` to the chunk's quaternions; counts the sign jumps repaired (unflip) or
    /// the rows negated (canonical).
    pub fn apply(&mut self, c: &mut Chunk, policy: Signs, s: &mut Summary) {
        let q = c.q_mut();
        let mut out = vec![[0.0; 4]; q.len()];
        match policy {
            Signs::Keep => return,
            Signs::Unflip => {
                // Lengths match, so the kernel cannot fail.
                let _ = batch::unflip(q, Order::Wxyz, &mut out, &mut self.state);
                for (o, r) in out.iter().zip(q.iter()).filter(|(_, r)| usable(r)) {
                    let neg = dot(o, r) < 0.0;
                    s.flipped += u64::from(neg != self.negated);
                    self.negated = neg;
                }
            }
            Signs::Canonical => {
                let _ = batch::canonical(q, Order::Wxyz, &mut out);
                s.negated += out
                    .iter()
                    .zip(q.iter())
                    .filter(|(o, r)| dot(o, r) < 0.0)
                    .count() as u64;
            }
        }
        q.copy_from_slice(&out);
    }
}
