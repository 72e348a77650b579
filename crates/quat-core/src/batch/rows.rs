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
    /// The rows in order.
    type Iter: Iterator<Item = Self::Row>;
    /// The number of rows.
    fn rows(&self) -> usize;
    /// Rows `start..start + len`.
    fn part(self, start: usize, len: usize) -> Self;
    /// The rows in order.
    fn iter(self) -> Self::Iter;
}

/// Output rows: a slice, or a pair of slices written in step.
pub(crate) trait RowsMut {
    /// One row.
    type Row: Copy;
    /// A place for one row.
    type Slot<'s>: Slot<Row = Self::Row>
    where
        Self: 's;
    /// The places of the rows in order.
    type Slots<'s>: Iterator<Item = Self::Slot<'s>>
    where
        Self: 's;
    /// The part of rows `start..start + len`.
    type Part<'p>: RowsMut<Row = Self::Row>
    where
        Self: 'p;
    /// Rows `start..start + len`.
    fn part(&mut self, start: usize, len: usize) -> Self::Part<'_>;
    /// The places of the rows in order.
    fn slots(&mut self) -> Self::Slots<'_>;
}

/// A place for one output row.
pub(crate) trait Slot {
    /// The row.
    type Row;
    /// Writes the row.
    fn set(&mut self, r: Self::Row);
}

impl<R: Copy> Slot for &mut R {
    type Row = R;
    #[inline(always)]
    fn set(&mut self, r: R) {
        **self = r;
    }
}

impl<A: Slot, B: Slot> Slot for (A, B) {
    type Row = (A::Row, B::Row);
    #[inline(always)]
    fn set(&mut self, r: Self::Row) {
        self.0.set(r.0);
        self.1.set(r.1);
    }
}

impl<'a, R: Copy> Rows for &'a [R] {
    type Row = R;
    type Iter = core::iter::Copied<core::slice::Iter<'a, R>>;
    #[inline(always)]
    fn rows(&self) -> usize {
        self.len()
    }
    #[inline(always)]
    fn part(self, start: usize, len: usize) -> Self {
        &self[start..start + len]
    }
    #[inline(always)]
    fn iter(self) -> Self::Iter {
        <[R]>::iter(self).copied()
    }
}

impl<A: Rows, B: Rows> Rows for (A, B) {
    type Row = (A::Row, B::Row);
    type Iter = core::iter::Zip<A::Iter, B::Iter>;
    #[inline(always)]
    fn rows(&self) -> usize {
        self.0.rows()
    }
    #[inline(always)]
    fn part(self, start: usize, len: usize) -> Self {
        (self.0.part(start, len), self.1.part(start, len))
    }
    #[inline(always)]
    fn iter(self) -> Self::Iter {
        self.0.iter().zip(self.1.iter())
    }
}

impl<R: Copy> RowsMut for &mut [R] {
    type Row = R;
    type Slot<'s>
        = &'s mut R
    where
        Self: 's;
    type Slots<'s>
        = core::slice::IterMut<'s, R>
    where
        Self: 's;
    type Part<'p>
        = &'p mut [R]
    where
        Self: 'p;
    #[inline(always)]
    fn part(&mut self, start: usize, len: usize) -> &mut [R] {
        &mut self[start..start + len]
    }
    #[inline(always)]
    fn slots(&mut self) -> core::slice::IterMut<'_, R> {
        self.iter_mut()
    }
}

impl<A: RowsMut, B: RowsMut> RowsMut for (A, B) {
    type Row = (A::Row, B::Row);
    type Slot<'s>
        = (A::Slot<'s>, B::Slot<'s>)
    where
        Self: 's;
    type Slots<'s>
        = core::iter::Zip<A::Slots<'s>, B::Slots<'s>>
    where
        Self: 's;
    type Part<'p>
        = (A::Part<'p>, B::Part<'p>)
    where
        Self: 'p;
    #[inline(always)]
    fn part(&mut self, start: usize, len: usize) -> Self::Part<'_> {
        (self.0.part(start, len), self.1.part(start, len))
    }
    #[inline(always)]
    fn slots(&mut self) -> Self::Slots<'_> {
        self.0.slots().zip(self.1.slots())
    }
}

/// Runs `k` over all rows of `input` into `out` by lane groups of `LANES` rows (the last one
/// shorter): the fast body for the whole group, then the exact one for every row of a group in
/// which a row was refused (`T` names the kernel's float type). The caller has checked that
/// `out` has as many rows as `input`.
#[inline(always)]
pub(crate) fn by_lane_groups<T, K, I, O>(k: &K, input: I, mut out: O)
where
    T: Real,
    K: RowKernel<T>,
    I: Rows<Row = K::In>,
    O: RowsMut<Row = K::Out>,
{
    let n = input.rows();
    let full = n / LANES;
    // Full groups first, with a constant trip count for the vectoriser, then the short tail.
    for g in 0..full {
        group(k, input.part(g * LANES, LANES), out.part(g * LANES, LANES));
    }
    if n > full * LANES {
        group(
            k,
            input.part(full * LANES, n - full * LANES),
            out.part(full * LANES, n - full * LANES),
        );
    }
}

/// One lane group of [`by_lane_groups`].
#[inline(always)]
fn group<T, K, I, O>(k: &K, ic: I, mut oc: O)
where
    T: Real,
    K: RowKernel<T>,
    I: Rows<Row = K::In>,
    O: RowsMut<Row = K::Out>,
{
    let mut ok = true;
    for (mut o, x) in oc.slots().zip(ic.iter()) {
        let (r, good) = k.fast(x);
        o.set(r);
        ok &= good;
    }
    if !ok {
        for (mut o, x) in oc.slots().zip(ic.iter()) {
            o.set(k.exact(x));
        }
    }
}

/// `s` (a squared norm) is a normal float: finite, not zero, no rescaling needed. The fast-range
/// test of the kernels whose scalar twin rescales a norm outside this range.
#[inline(always)]
pub(crate) fn normal_norm2<T: Real>(s: T) -> bool {
    (s >= T::MIN_POSITIVE) & (s <= T::MAX)
}
