//! Slice kernels: the scalar operations applied to whole arrays, laid out as numpy's C order.
//!
//! Quaternions are `&[[T; 4]]` in the [`Order`] the caller names (so Python never copies to
//! reorder), vectors `&[[T; 3]]`, matrices `&[[T; 9]]` (row-major). The caller gives the output
//! slices: nothing allocates. A length mismatch is a [`BatchError`], never a panic. Each kernel meets
//! the error bound of its scalar twin (the tests compare them element by element on every
//! [`SimdPath`] this CPU supports) and runs on the best path detected at run time.
//!
//! ```
//! use quat_core::batch::{self, Order};
//! let q = [[1.0f64, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
//! let mut out = [[0.0; 4]; 2];
//! batch::compose(&q, Order::Wxyz, &q, Order::Wxyz, &mut out, Order::Wxyz).unwrap();
//! assert_eq!(out[1], [-1.0, 0.0, 0.0, 0.0]); // k * k = -1
//! ```

mod algebra;
mod dispatch;
mod euler;
mod groups;
mod interp;
mod matrix;
mod mrp;
mod rotvec;
mod rows;
mod series;
mod soa;
mod stats;
mod valid;

pub use algebra::{
    angle, angle_between, canonical, compose, compose_one, conjugate, inverse, normalize, rotate,
    rotate_by_one,
};
#[cfg(feature = "std")]
pub use dispatch::force_path;
pub(crate) use dispatch::kernel;
pub use dispatch::{active_path, best_path, SimdPath, UnsupportedPath};
pub use euler::{euler_to_quat, quat_to_euler};
pub use groups::MAX_GROUP_ROWS;
pub use interp::{slerp, slerp_scalar_t};
pub use matrix::{matrix_to_quat, matrix_to_quat_checked, matrix_to_quat_nearest, quat_to_matrix};
pub use mrp::{mrp_to_quat, quat_to_mrp};
pub use rotvec::{axis_angle_to_quat, quat_to_axis_angle, quat_to_rotvec, rotvec_to_quat};
pub use series::{resample, resample_f64_times, unflip, ResampleMethod, UnflipState};
pub use stats::mean;
pub use valid::{matrix_validity, validity};

use crate::{Quat, Real};
use core::fmt;

crate::vocab! {
    /// The storage order of the four components of a quaternion row, spelled `"wxyz"` or
    /// `"xyzw"` ([`crate::Vocab`]).
    #[derive(Default)]
    pub enum Order("order", "quaternion order") {
        /// `[w, x, y, z]`: scalar first (the default; the maths, Eigen's constructor,
        /// numpy-quaternion).
        #[default]
        Wxyz = "wxyz",
        /// `[x, y, z, w]`: scalar last (ROS, scipy, Eigen storage).
        Xyzw = "xyzw",
    }
}

impl Order {
    /// Reads a row as a quaternion.
    #[inline(always)]
    pub fn load<T: Real>(self, a: &[T; 4]) -> Quat<T> {
        match self {
            Order::Wxyz => Quat::from_wxyz(*a),
            Order::Xyzw => Quat::from_xyzw(*a),
        }
    }

    /// Writes a quaternion as a row.
    #[inline(always)]
    pub fn store<T: Real>(self, q: Quat<T>) -> [T; 4] {
        match self {
            Order::Wxyz => q.to_wxyz(),
            Order::Xyzw => q.to_xyzw(),
        }
    }

    /// A row's components rearranged as `[w, x, y, z]` (a copy for [`Order::Wxyz`]).
    ///
    /// ```
    /// use quat_core::batch::Order;
    /// assert_eq!(Order::Xyzw.row_to_wxyz(&[1, 2, 3, 4]), [4, 1, 2, 3]);
    /// ```
    #[inline(always)]
    pub fn row_to_wxyz<T: Copy>(self, r: &[T; 4]) -> [T; 4] {
        match self {
            Order::Wxyz => *r,
            Order::Xyzw => [r[3], r[0], r[1], r[2]],
        }
    }

    /// `[w, x, y, z]` components as a row in this order: the inverse of [`Order::row_to_wxyz`].
    ///
    /// ```
    /// use quat_core::batch::Order;
    /// assert_eq!(Order::Xyzw.row_from_wxyz([4, 1, 2, 3]), [1, 2, 3, 4]);
    /// ```
    #[inline(always)]
    pub fn row_from_wxyz<T: Copy>(self, r: [T; 4]) -> [T; 4] {
        match self {
            Order::Wxyz => r,
            Order::Xyzw => [r[1], r[2], r[3], r[0]],
        }
    }
}

/// Why a batch kernel refused its arguments. Nothing was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatchError {
    /// Two slices that must have the same number of rows do not.
    LengthMismatch {
        /// Which argument (for example `"out"`).
        argument: &'static str,
        /// The number of rows expected (that of the first input).
        expected: usize,
        /// The number of rows given.
        found: usize,
    },
    /// A slice that must be sorted (non-decreasing) is not.
    Unsorted {
        /// Which argument (for example `"times"`).
        argument: &'static str,
        /// The first index whose value is smaller than the one before it.
        index: usize,
    },
    /// A slice that must hold finite values (float times) holds a NaN or an infinity.
    NotFinite {
        /// Which argument (for example `"times"`).
        argument: &'static str,
        /// The first index whose value is not finite.
        index: usize,
    },
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BatchError::LengthMismatch {
                argument,
                expected,
                found,
            } => write!(f, "`{argument}` has {found} rows, expected {expected}"),
            BatchError::Unsorted { argument, index } => write!(
                f,
                "`{argument}` is not sorted: element {index} is smaller than the one before it"
            ),
            BatchError::NotFinite { argument, index } => {
                write!(f, "`{argument}` is not finite at element {index}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BatchError {}

/// `Ok` when `found == expected`, else the error naming `argument`.
#[inline]
pub(crate) fn same_len(
    argument: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), BatchError> {
    if expected == found {
        Ok(())
    } else {
        Err(BatchError::LengthMismatch {
            argument,
            expected,
            found,
        })
    }
}
