//! The case grid of the batch-kernel tests: every SIMD path this CPU supports, both quaternion
//! orders, and slice lengths around every lane-group boundary of the kernels.

use quat_core::batch::{force_path, Order, SimdPath};

/// Both storage orders of a quaternion row.
pub const ORDERS: [Order; 2] = [Order::Wxyz, Order::Xyzw];

/// Slice lengths for the batch tests: empty, one row, and each side of the group sizes the
/// kernels decide in (8 rows for `euler_to_quat`, 16 for the lane groups, 32 for the slerp and
/// resample groups, and two of each), plus a long slice.
pub const LENGTHS: [usize; 18] = [
    0, 1, 7, 8, 9, 15, 16, 17, 31, 32, 33, 47, 48, 49, 63, 64, 65, 1000,
];

/// The SIMD paths of the batch kernels that this CPU supports.
pub fn supported_paths() -> Vec<SimdPath> {
    SimdPath::ALL
        .into_iter()
        .filter(|p| p.is_supported())
        .collect()
}

/// Runs `f` once on each supported batch path (forced on this thread), then restores the best.
pub fn on_paths(mut f: impl FnMut(SimdPath)) {
    for p in supported_paths() {
        force_path(Some(p)).unwrap();
        f(p);
    }
    force_path(None).unwrap();
}
