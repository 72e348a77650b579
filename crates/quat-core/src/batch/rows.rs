//! The one loop of the compute-then-redo kernels: every row of a lane group of `LANES` rows goes
//! through the branch-free [`RowKernel::fast`] body (which LLVM vectorises across rows), and a
//! group in which one row is outside the fast range is redone row by row by
//! [`RowKernel::exact`], the scalar function. So each row equals the scalar result, and the
//! common case costs one predictable branch per group.
//!
//! The kernel is a type, not a closure: its `#[inline(always)]` methods are monomorphised and
//! inlined into each instruction-set copy of the calling kernel (a closure is compiled apart
//! from the `target_feature` function that creates it, which measured 5x slower on AVX-512).

use super::groups::LANES;
use super::Order;
use crate::{Quat, Real};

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

/// `(q, ok)` with `q` stored as a row in `order`: the `fast` result of a kernel whose branch-free
/// body gives a quaternion.
#[inline(always)]
pub(crate) fn stored<T: Real>(order: Order, (q, ok): (Quat<T>, bool)) -> ([T; 4], bool) {
    (order.store(q), ok)
}

/// Defines [`RowKernel`] types with one [`Order`] field from their two row functions, one
/// definition per `;`: `quat ->` kernels load their input row in that order
/// (`fast(q: Quat) -> (Out, bool)`, `exact(q: Quat) -> Out`), `=> quat` kernels store their
/// result in it (`fast(x) -> (Quat, bool)`, `exact(x) -> Quat`), `quat -> quat` kernels do both.
macro_rules! order_kernel {
    () => {};
    (@impl $(#[$meta:meta])* $name:ident($o:ident, $x:ident: $in:ty) -> $out:ty, $fast:expr, $exact:expr) => {
        $(#[$meta])*
        struct $name(Order);

        impl<T: Real> $crate::batch::rows::RowKernel<T> for $name {
            type In = $in;
            type Out = $out;
            #[inline(always)]
            fn fast(&self, $x: $in) -> ($out, bool) {
                let $o = self.0;
                $fast
            }
            #[inline(always)]
            fn exact(&self, $x: $in) -> $out {
                let $o = self.0;
                $exact
            }
        }
    };
    ($(#[$meta:meta])* $name:ident: quat -> quat, $fast:path, $exact:path; $($rest:tt)*) => {
        $crate::batch::rows::order_kernel!(
            @impl $(#[$meta])* $name(o, r: [T; 4]) -> [T; 4],
            $crate::batch::rows::stored(o, $fast(o.load(&r))), o.store($exact(o.load(&r)))
        );
        $crate::batch::rows::order_kernel! { $($rest)* }
    };
    ($(#[$meta:meta])* $name:ident: quat -> $out:ty, $fast:path, $exact:path; $($rest:tt)*) => {
        $crate::batch::rows::order_kernel!(
            @impl $(#[$meta])* $name(o, r: [T; 4]) -> $out, $fast(o.load(&r)), $exact(o.load(&r))
        );
        $crate::batch::rows::order_kernel! { $($rest)* }
    };
    ($(#[$meta:meta])* $name:ident: $in:ty => quat, $fast:path, $exact:path; $($rest:tt)*) => {
        $crate::batch::rows::order_kernel!(
            @impl $(#[$meta])* $name(o, x: $in) -> [T; 4],
            $crate::batch::rows::stored(o, $fast(x)), o.store($exact(x))
        );
        $crate::batch::rows::order_kernel! { $($rest)* }
    };
}
pub(crate) use order_kernel;

/// Defines batch kernels over rows: the lengths of the other slices are checked against the
/// first input's, then every row is computed, `each` by the expression (a plain loop, which LLVM
/// vectorises across rows) or `lanes` by a [`RowKernel`] through [`by_lane_groups`]; the body is
/// compiled per instruction set by [`kernel!`](super::kernel). Inputs and outputs are one slice
/// or a pair of slices read or written in step; the signature is the public one, less `<T: Real>`
/// and the result `Result<(), BatchError>`.
macro_rules! rows_kernel {
    () => {};
    (@rows $a:ident) => { $a };
    (@rows $a:ident, $b:ident) => { ($a, $b) };
    (@run each($input:expr, $out:expr) { |$x:pat_param| $row:expr }) => {{
        let mut out = $out;
        let slots = $crate::batch::rows::RowsMut::slots(&mut out);
        for (mut o, $x) in slots.zip($crate::batch::rows::Rows::iter($input)) {
            $crate::batch::rows::Slot::set(&mut o, $row);
        }
    }};
    (@run lanes($input:expr, $out:expr) { $k:expr }) => {
        $crate::batch::rows::by_lane_groups::<T, _, _, _>(&$k, $input, $out)
    };
    (
        $(#[$meta:meta])*
        pub fn $name:ident($($arg:ident: $ty:ty),* $(,)?);
        $how:ident ($first:ident $(, $i:ident)?) -> ($($o:ident),+) $k:tt
        $($rest:tt)*
    ) => {
        $crate::batch::kernel! {
            $(#[$meta])*
            pub fn $name<T: Real>($($arg: $ty),*) -> Result<(), $crate::batch::BatchError> {
                $($crate::batch::same_len(stringify!($i), $first.len(), $i.len())?;)?
                $($crate::batch::same_len(stringify!($o), $first.len(), $o.len())?;)+
                $crate::batch::rows::rows_kernel!(
                    @run $how(
                        $crate::batch::rows::rows_kernel!(@rows $first $(, $i)?),
                        $crate::batch::rows::rows_kernel!(@rows $($o),+)
                    ) $k
                );
                Ok(())
            }
        }
        $crate::batch::rows::rows_kernel! { $($rest)* }
    };
}
pub(crate) use rows_kernel;
