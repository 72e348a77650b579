//! The one definition of a row near gimbal lock, shared by `info`, `plot` and the summary of
//! an Euler conversion (a leaf module: both the pipeline and `info` use it).

use quat_core::EulerSeq;

/// The band of [`near_gimbal_lock`] that the log tools use unless told otherwise (degrees).
pub const GIMBAL_BAND_DEG: f64 = 0.5;

/// The one definition of a row near gimbal lock, for `info`, `plot` and the summary of an Euler
/// conversion: the middle angle (radians) of `seq` within `band_deg` degrees of its lock
/// ([`EulerSeq::lock_distance`]).
///
/// ```
/// use quat_core::EulerSeq;
/// use quat_io::gimbal::near_gimbal_lock;
/// assert!(near_gimbal_lock(EulerSeq::INTRINSIC_ZYX, 89.6f64.to_radians(), 0.5));
/// assert!(!near_gimbal_lock(EulerSeq::INTRINSIC_ZYX, 89.4f64.to_radians(), 0.5));
/// ```
pub fn near_gimbal_lock(seq: EulerSeq, middle: f64, band_deg: f64) -> bool {
    seq.lock_distance(middle).to_degrees() <= band_deg
}
