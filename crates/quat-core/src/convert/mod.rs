//! Conversions between quaternions and the other representations of a rotation, one file each.

mod arc;
mod axis_angle;
pub(crate) mod euler;
mod euler_seq;
pub(crate) mod matrix;
mod mrp;
mod rotvec;
mod spherical;
