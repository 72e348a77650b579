//! `bytemuck::Pod` and `Zeroable` for `Quat<f32>` and `Quat<f64>`: cast `&[Quat<f64>]` to
//! `&[f64]` (scalar first, `[w, x, y, z]` per quaternion) and back without copying.
//!
//! ```
//! use quat_core::Quat;
//! let qs = [Quat::new(1.0f64, 2.0, 3.0, 4.0)];
//! let flat: &[f64] = bytemuck::cast_slice(&qs);
//! assert_eq!(flat, &[1.0, 2.0, 3.0, 4.0]);
//! ```

use crate::Quat;

// Layout is checked at compile time: four fields of `T`, no padding, alignment of `T`.
const _: () = assert!(core::mem::size_of::<Quat<f32>>() == 4 * core::mem::size_of::<f32>());
const _: () = assert!(core::mem::size_of::<Quat<f64>>() == 4 * core::mem::size_of::<f64>());
const _: () = assert!(core::mem::align_of::<Quat<f32>>() == core::mem::align_of::<f32>());
const _: () = assert!(core::mem::align_of::<Quat<f64>>() == core::mem::align_of::<f64>());

// SAFETY: `Quat<T>` is `repr(C)` with exactly four fields, all of type `T`. With `T = f32` or
// `f64` the fields have the same size and alignment, so `repr(C)` lays them out back to back with
// no padding (checked by the asserts above), and the struct is `Copy + 'static`. Every bit
// pattern of an `f32`/`f64` is a valid value (NaNs included), hence every bit pattern of the struct
// is a valid `Quat`, and the all-zero pattern is `Quat { 0, 0, 0, 0 }`.
unsafe impl bytemuck::Zeroable for Quat<f32> {}
// SAFETY: as above.
unsafe impl bytemuck::Pod for Quat<f32> {}
// SAFETY: as above.
unsafe impl bytemuck::Zeroable for Quat<f64> {}
// SAFETY: as above.
unsafe impl bytemuck::Pod for Quat<f64> {}
