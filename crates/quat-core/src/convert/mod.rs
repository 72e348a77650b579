//! Conversions between quaternions and the other representations of a rotation, one file each.

mod arc;
mod axis_angle;
mod mrp;
mod rotvec;
mod spherical;
