//! Conversions to and from the types of other crates, each behind the feature of the same name.
//!
//! | feature | what you get |
//! |---|---|
//! | `nalgebra` | `From` both ways for `Quaternion<T>` and `UnitQuaternion<T>`; `nalgebra::to_matrix3` and back |
//! | `glam` | `From` both ways for `glam::Quat` (`f32`) and `glam::DQuat` (`f64`); `glam::to_mat3`, `glam::to_dmat3` and back |
//! | `mint` | `From` both ways for `mint::Quaternion<T>`, `IntoMint`; row- and column-major matrix functions |
//! | `serde` | `Serialize` and `Deserialize` for [`Quat`](crate::Quat), as a struct `{w, x, y, z}` (for bit-exact JSON, turn on serde_json's `float_roundtrip`) |
//! | `bytemuck` | `Pod` and `Zeroable` for `Quat<f32>` and `Quat<f64>` (memory order `[w, x, y, z]`) |
//!
//! The functions live in the submodules of the same names (`quat_core::interop::nalgebra` and so
//! on), present when their feature is on.
//!
//! Every conversion only moves components: it is exact (0 eps), keeps the sign of the quaternion and
//! does not normalise. The other crates store `[x, y, z, w]` or `(s, v)` and some store matrices
//! column-major; the functions here take care of that, so a converted value always means the same
//! rotation. Each works with `std` and in `no_std` builds (`--no-default-features --features libm`).

#[cfg(feature = "bytemuck")]
#[allow(unsafe_code)]
mod bytemuck;
#[cfg(feature = "glam")]
pub mod glam;
#[cfg(feature = "mint")]
pub mod mint;
#[cfg(feature = "nalgebra")]
pub mod nalgebra;
