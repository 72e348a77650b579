//! A block of log rows in memory: exact times, rotations, positions, PX4 reset counters.

/// The rotations of a chunk, as the format stores them.
#[derive(Clone, Debug, PartialEq)]
pub enum Rot {
    /// Quaternions, `[w, x, y, z]` (the reader has applied the file's storage order).
    Quat(Vec<[f64; 4]>),
    /// Row-major 3x3 matrices (KITTI).
    Matrix(Vec<[f64; 9]>),
}

impl Rot {
    /// Rows.
    pub fn len(&self) -> usize {
        match self {
            Rot::Quat(q) => q.len(),
            Rot::Matrix(m) => m.len(),
        }
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Consecutive rows of a log.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    /// Times, int64 nanoseconds.
    pub t: Vec<i64>,
    /// One rotation per row.
    pub rot: Rot,
    /// Positions (metres), when the format has them.
    pub p: Option<Vec<[f64; 3]>>,
    /// PX4's `quat_reset_counter`, when present: interpolation never crosses a change.
    pub reset: Option<Vec<i64>>,
    /// The 1-based input line of each row (the row index + 1 for in-memory logs).
    pub line: Vec<u64>,
    /// Malformed lines skipped while reading this chunk.
    pub skipped: u64,
}

impl Chunk {
    /// A chunk of quaternion rows.
    pub fn quats(t: Vec<i64>, q: Vec<[f64; 4]>, line: Vec<u64>) -> Self {
        Chunk {
            t,
            rot: Rot::Quat(q),
            p: None,
            reset: None,
            line,
            skipped: 0,
        }
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The quaternions (empty for a matrix chunk).
    pub fn q(&self) -> &[[f64; 4]] {
        match &self.rot {
            Rot::Quat(q) => q,
            Rot::Matrix(_) => &[],
        }
    }

    /// The quaternions, mutable (empty for a matrix chunk).
    pub fn q_mut(&mut self) -> &mut [[f64; 4]] {
        match &mut self.rot {
            Rot::Quat(q) => q,
            Rot::Matrix(_) => &mut [],
        }
    }

    /// Keeps the rows for which `keep(i)` is true, in order.
    pub fn retain(&mut self, mut keep: impl FnMut(usize) -> bool) {
        let mask: Vec<bool> = (0..self.len()).map(&mut keep).collect();
        fn filter<T>(v: &mut Vec<T>, mask: &[bool]) {
            let mut k = 0;
            v.retain(|_| {
                k += 1;
                mask[k - 1]
            });
        }
        filter(&mut self.t, &mask);
        filter(&mut self.line, &mask);
        match &mut self.rot {
            Rot::Quat(q) => filter(q, &mask),
            Rot::Matrix(m) => filter(m, &mask),
        }
        if let Some(p) = &mut self.p {
            filter(p, &mask);
        }
        if let Some(r) = &mut self.reset {
            filter(r, &mask);
        }
    }

    /// Splits off the rows from `at` on into a new chunk (`skipped` stays here).
    pub fn split_off(&mut self, at: usize) -> Chunk {
        Chunk {
            t: self.t.split_off(at),
            rot: match &mut self.rot {
                Rot::Quat(q) => Rot::Quat(q.split_off(at)),
                Rot::Matrix(m) => Rot::Matrix(m.split_off(at)),
            },
            p: self.p.as_mut().map(|p| p.split_off(at)),
            reset: self.reset.as_mut().map(|r| r.split_off(at)),
            line: self.line.split_off(at),
            skipped: 0,
        }
    }

    /// Appends the rows of `other` (same columns).
    pub fn append(&mut self, mut other: Chunk) {
        self.t.append(&mut other.t);
        self.line.append(&mut other.line);
        match (&mut self.rot, other.rot) {
            (Rot::Quat(a), Rot::Quat(mut b)) => a.append(&mut b),
            (Rot::Matrix(a), Rot::Matrix(mut b)) => a.append(&mut b),
            _ => unreachable!("chunks of one log share their rotation kind"),
        }
        if let (Some(a), Some(mut b)) = (self.p.as_mut(), other.p) {
            a.append(&mut b);
        }
        if let (Some(a), Some(mut b)) = (self.reset.as_mut(), other.reset) {
            a.append(&mut b);
        }
        self.skipped += other.skipped;
    }
}
