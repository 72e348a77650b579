//! The sizes of the lane groups: how many rows each kernel takes through its branch-free body at
//! once. A kernel with a fallback decides per group whether the fast body applies, so these sizes
//! also say where a caller may split a batch without changing its bits.

/// Rows per lane group of the compute-then-redo kernels (`rows.rs`). 16 rows fill a 512-bit
/// register with f32 lanes; against 8 they were as fast or faster for every kernel but
/// `euler_to_quat`, which keeps [`E2Q_LANES`].
pub(crate) const LANES: usize = 16;

/// Rows per group of the slerp, resample and quat -> rotvec loops, and of the component arrays
/// [`super::soa::Soa`] by default: several vectors' worth, so that the long polynomial dependency
/// chains of independent vectors overlap.
pub(crate) const GROUP: usize = 2 * LANES;

/// Rows per lane group of `quat_to_euler`: twice [`LANES`], the fastest measured with its body
/// (4, 8 and 16 rows slower, 64 no faster).
pub(crate) const EULER_GROUP: usize = 2 * LANES;

/// Rows per lane group of `euler_to_quat`: its f64 working arrays for 16 rows outgrow the
/// registers, and 8 rows measured the faster.
pub(crate) const E2Q_LANES: usize = 8;

/// The largest lane group of any kernel, in rows; every kernel's group divides it. A caller that
/// splits a batch only at multiples of it gives every kernel the groups of one whole call, so the
/// bits do not depend on the split.
pub const MAX_GROUP_ROWS: usize = GROUP;
const _: () = assert!(
    MAX_GROUP_ROWS.is_multiple_of(LANES)
        && MAX_GROUP_ROWS.is_multiple_of(GROUP)
        && MAX_GROUP_ROWS.is_multiple_of(EULER_GROUP)
        && MAX_GROUP_ROWS.is_multiple_of(E2Q_LANES)
);
