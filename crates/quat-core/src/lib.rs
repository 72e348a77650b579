//! # quat-core
//!
//! Accurate, `no_std` quaternion and 3D-rotation maths for `f32` and `f64`: no allocation, no
//! panics on any float input.
//!
//! ## Conventions
//!
//! - Hamilton product (`ij = k`); quaternions stored scalar first, [`Quat`] `{ w, x, y, z }`.
//! - Rotations are active: `q.rotate(v)` turns the vector `v`. Matrices act on column vectors and are
//!   stored row-major (`m[i][j]`, row `i`, column `j`), as numpy stores them.
//! - `p * q` applies `q` first, then `p`.
//! - `q` and `-q` are the same rotation. Results keep the sign they compute, unless a function says
//!   `canonical` (`w > 0`; if `w = 0` the first non-zero of `x, y, z` positive).
//! - Angles are in radians.
//!
//! ## Accuracy
//!
//! Every conversion states its error bound in units of the type's machine epsilon (`eps`), measured
//! as the angle of the relative rotation against a higher-precision reference; the tests enforce
//! those bounds in the hard bands (near identity, near 180 degrees, gimbal lock, tiny slerp angles).
//! See `ACCURACY.md` in the crate for the measured table.
//!
//! ## Targets
//!
//! The batch kernels are written once as plain loops over rows and compiled per instruction set:
//! on x86_64 three times (baseline SSE2, AVX2 + FMA, AVX-512), the best chosen at run time. On
//! aarch64 (its test suite run in CI under qemu-user for `aarch64-unknown-linux-gnu`) and every other
//! target, the same generic body runs as the compiler vectorises it for the target's baseline
//! (NEON on aarch64); there is no hand-written NEON or other intrinsic code.
//!
//! ## Bad input
//!
//! NaN or infinity in gives NaN out. A zero quaternion or zero axis gives NaN; the `try_*` forms
//! return `None` instead.
//!
//! ```
//! use quat_core::Quat;
//! let q = Quat::from_axis_angle([0.0, 0.0, 1.0], core::f64::consts::FRAC_PI_2);
//! let v = q.rotate([1.0, 0.0, 0.0]);
//! assert!((v[1] - 1.0).abs() < 1e-15);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(docsrs, feature(doc_cfg))]
#![deny(missing_docs)]
// Unsafe code is allowed in three places only: the bytemuck `Pod` impls (`interop::bytemuck`),
// the calls into the kernels compiled for the detected instruction set (`batch::dispatch`), and
// the FMA instruction in the code compiled for it (`vmath::VMath::fused` and its callers).
#![deny(unsafe_code)]
#![forbid(unsafe_op_in_unsafe_fn)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "quat-core needs its math functions from `std` or `libm`: enable one of those features"
);

pub mod align;
pub mod batch;
mod convert;
mod eigen;
mod exact;
pub mod interop;
mod interp;
pub mod ortho;
mod quat;
mod real;
mod rigid;
pub mod stats;
pub mod vec3;
mod vmath;
mod vocab;

pub use convert::euler::{Axis, EulerSeq, EulerSeqError, Frame};
pub use convert::matrix::{rotation_matrix_from_axis_angle, rotation_matrix_from_rotvec};
pub use quat::Quat;
pub use real::Real;
pub use rigid::Rigid;
pub use vec3::{Mat3, Vec3};
pub use vocab::{Unknown, Vocab};
