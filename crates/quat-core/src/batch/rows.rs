//! The one loop of the compute-then-redo kernels: every row of a lane group of `LANES` rows goes
//! through the branch-free [`RowKernel::fast`] body (which LLVM vectorises across rows), and a
//! group in which one row is outside the fast range is redone row by row by
//! [`RowKernel::exact`], the scalar function. So each row equals the scalar result, and the
//! common case costs one predictable branch per group.
//!
//! The kernel is a type, not a closure: its `#[inline(always)]` methods are monomorphised and
//! inlined into each instruction-set copy of the calling kernel (a closure is compiled apart
//! from the `target_feature` function that creates it, which measured 5x slower on AVX-512).

use super::LANES;
use crate::Real;

/// The per-row work of a compute-then-redo batch kernel on rows of `T`.
pub(crate) trait RowKernel<T: Real> {
    /// One input row (a tuple for kernels with several input slices).
    type In: Copy;
    /// One output row (a tuple for kernels with several output slices).
    type Out: Copy;
    /// The branch-free body and whether it gives the scalar result for this row.
    fn fast(&self, x: Self::In) -> (Self::Out, bool);
    /// The scalar function: the result for any row.
    fn exact(&self, x: Self::In) -> Self::Out;
}

/// Input rows: a slice, or a pair of slices read in step.
pub(crate) trait Rows: Copy {
    /// One row.
    type Row: Copy;
    /// The number of rows.
    fn rows(&self) -> usize;
    /// Rows `start..start + len`.
    fn part(self, start: usize, len: usize) -> Self;
    /// Row `i`.
    fn row(&self, i: usize) -> Self::Row;
}

/// Output rows: a slice, or a pair of slices written in step.
pub(crate) trait RowsMut {
    /// One row.
    type Row: Copy;
    /// The part of rows `start..start + len`.
    type Part<'p>: RowsMut<Row = Self::Row>
    where
        Self: 'p;
    /// Rows `start..start + len`.
    fn part(&mut self, start: usize, len: usize) -> Self::Part<'_>;
    /// Writes row `i`.
    fn set(&mut self, i: usize, r: Self::Row);
}

impl<R: Copy> Rows for &[R] {
    type Row = R;
    #[inline(always)]
    fn rows(&self) -> usize {
        self.len()
    }
    #[inline(always)]
    fn part(self, start: usize, len: usize) -> Self {
        &self[start..start + len]
    }
    #[inline(always)]
    fn row(&self, i: usize) -> R {
        self[i]
    }
}

impl<A: Rows, B: Rows> Rows for (A, B) {
    type Row = (A::Row, B::Row);
    #[inline(always)]
    fn rows(&self) -> usize {
        self.0.rows()
    }
    #[inline(always)]
    fn part(self, start: usize, len: usize) -> Self {
        (self.0.part(start, len), self.1.part(start, len))
    }
    #[inline(always)]
    fn row(&self, i: usize) -> Self::Row {
        (self.0.row(i), self.1.row(i))
    }
}

impl<R: Copy> RowsMut for &mut [R] {
    type Row = R;
    type Part<'p>
        = &'p mut [R]
    where
        Self: 'p;
    #[inline(always)]
    fn part(&mut self, start: usize, len: usize) -> &mut [R] {
        &mut self[start..start + len]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, r: R) {
        self[i] = r;
    }
}

impl<A: RowsMut, B: RowsMut> RowsMut for (A, B) {
    type Row = (A::Row, B::Row);
    type Part<'p>
        = (A::Part<'p>, B::Part<'p>)
    where
        Self: 'p;
    #[inline(always)]
    fn part(&mut self, start: usize, len: usize) -> Self::Part<'_> {
        (self.0.part(start, len), self.1.part(start, len))
    }
    #[inline(always)]
    fn set(&mut self, i: usize, r: Self::Row) {
        self.0.set(i, r.0);
        self.1.set(i, r.1);
    }
}

/// Runs `k` over all rows of `input` into `out` by lane groups of `LANES` rows (the last one
/// shorter): the fast body for the whole group, then the exact one for every row of a group in
/// which a row was refused (`T` names the kernel's float type). The caller has checked that `out` has as many rows as `input`.
#[inline(always)]
pub(crate) fn by_lane_groups<T, K, I, O>(k: &K, input: I, mut out: O)
where
    T: Real,
    K: RowKernel<T>,
    I: Rows<Row = K::In>,
    O: RowsMut<Row = K::Out>,
{
    let n = input.rows();
    let mut start = 0;
    while start < n {
        let len = LANES.min(n - start);
        let ic = input.part(start, len);
        let mut oc = out.part(start, len);
        let mut ok = true;
        for l in 0..len {
            let (r, good) = k.fast(ic.row(l));
            oc.set(l, r);
            ok &= good;
        }
        if !ok {
            for l in 0..len {
                oc.set(l, k.exact(ic.row(l)));
            }
        }
        start += len;
    }
}

/// `s` (a squared norm) is a normal float: finite, not zero, no rescaling needed. The fast-range
/// test of the kernels whose scalar twin rescales a norm outside this range.
#[inline(always)]
pub(crate) fn normal_norm2<T: Real>(s: T) -> bool {
    (s >= T::MIN_POSITIVE) & (s <= T::MAX)
}
