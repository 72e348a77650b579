//! Shared code of the quat-core benchmarks: the same work done by quat-core's batch kernels and by
//! loops over the peers (glam, nalgebra, ultraviolet's wide SoA types, quaternion-core), the
//! memory floor, and deterministic inputs.
//!
//! Every implementation of an operation has the same signature and reads and writes the same
//! arrays, laid out as numpy's C order:
//! - quaternions `[[T; 4]]` in **xyzw** order (scipy / ROS; glam's and nalgebra's storage order;
//!   quat-core is called with `Order::Xyzw`),
//! - vectors and angle triples `[[T; 3]]`, matrices `[[T; 9]]` row-major (glam and nalgebra are
//!   column-major: their loops convert, which is part of the work a numpy user needs),
//! - ultraviolet's wide types load 8 (f32) or 4 (f64) rows into SoA lanes and store them back: the
//!   AoS -> SoA -> AoS conversion is **included** in its timings.
//!
//! An operation a peer does not have is missing from its list ("n/a" in RESULTS.md). `resample`
//! and `unflip` have no peer API: the peers get the obvious hand-written loop around their own
//! `slerp` / `dot` (stated in RESULTS.md).

pub mod data;
/// The reference arithmetic of the accuracy probe, shared with quat-core's tests.
pub use quat_testkit as hp;
mod peers;

pub use peers::{glam_impl, nalgebra_impl, ours, qcore_impl, uv_impl};

use quat_core::Real;

/// A quaternion row `[x, y, z, w]`.
pub type Q<T> = [T; 4];
/// A vector or an angle triple.
pub type V<T> = [T; 3];
/// A row-major 3x3 matrix.
pub type M<T> = [T; 9];

pub type Compose<T> = fn(&[Q<T>], &[Q<T>], &mut [Q<T>]);
pub type Rotate<T> = fn(&[Q<T>], &[V<T>], &mut [V<T>]);
pub type RotateByOne<T> = fn(Q<T>, &[V<T>], &mut [V<T>]);
pub type QuatToMatrix<T> = fn(&[Q<T>], &mut [M<T>]);
pub type MatrixToQuat<T> = fn(&[M<T>], &mut [Q<T>]);
pub type QuatToV<T> = fn(&[Q<T>], &mut [V<T>]);
pub type VToQuat<T> = fn(&[V<T>], &mut [Q<T>]);
pub type Slerp<T> = fn(&[Q<T>], &[Q<T>], &[T], &mut [Q<T>]);
pub type Resample<T> = fn(&[i64], &[Q<T>], &[i64], &mut [Q<T>]);
pub type QuatToQuat<T> = fn(&[Q<T>], &mut [Q<T>]);

/// A named implementation.
pub type Named<F> = Vec<(&'static str, F)>;

/// Every implementation of every benchmarked operation, for one float type. The Euler operations
/// use intrinsic `ZYX` (Tait-Bryan: yaw, pitch, roll; glam `EulerRot::ZYX`, nalgebra's
/// `euler_angles`) and intrinsic `ZYZ` (proper Euler). nalgebra has no proper-Euler conversion:
/// `Rotation3::euler_angles_ordered` asserts that the first and third axes are orthogonal (it
/// panics for `[z, y, z]`), so its `ZYZ` entries are missing.
#[derive(Default)]
pub struct Impls<T> {
    pub compose: Named<Compose<T>>,
    pub rotate: Named<Rotate<T>>,
    pub rotate_by_one: Named<RotateByOne<T>>,
    pub quat_to_matrix: Named<QuatToMatrix<T>>,
    pub matrix_to_quat: Named<MatrixToQuat<T>>,
    pub quat_to_euler_zyx: Named<QuatToV<T>>,
    pub quat_to_euler_zyz: Named<QuatToV<T>>,
    pub euler_to_quat_zyx: Named<VToQuat<T>>,
    /// Used by the accuracy probe's round trip (not benchmarked).
    pub euler_to_quat_zyz: Named<VToQuat<T>>,
    pub quat_to_rotvec: Named<QuatToV<T>>,
    pub rotvec_to_quat: Named<VToQuat<T>>,
    pub slerp: Named<Slerp<T>>,
    pub resample: Named<Resample<T>>,
    pub unflip: Named<QuatToQuat<T>>,
    pub normalize: Named<QuatToQuat<T>>,
}

/// The float types benchmarked: `f32` and `f64`.
pub trait Float: Real {
    /// `"f32"` or `"f64"`.
    const NAME: &'static str;
    /// All implementations, ours first.
    fn impls() -> Impls<Self>;
}

/// `(name, function)` of the operation `$op` of `$t` for each peer listed, in that order.
macro_rules! named {
    ($t:ident, $op:ident, [$($peer:ident)+]) => {
        vec![$(named!(@fn $t, $op, $peer)),+]
    };
    (@fn $t:ident, $op:ident, ours) => { ("ours", ours::$op::<$t> as _) };
    (@fn $t:ident, $op:ident, glam) => { ("glam", glam_impl::$t::$op as _) };
    (@fn $t:ident, $op:ident, nalgebra) => { ("nalgebra", nalgebra_impl::$op::<$t> as _) };
    (@fn $t:ident, $op:ident, uv) => { ("uv", uv_impl::$t::$op as _) };
    (@fn $t:ident, $op:ident, qcore) => { ("qcore", qcore_impl::$op::<$t> as _) };
}

/// Sets the operations of `$im` (an [`Impls`] of `$t`) from lists of the peers that have them:
/// `[peers] => operations;`.
macro_rules! by_peers {
    ($im:ident, $t:ident:) => {};
    ($im:ident, $t:ident: $peers:tt => $($op:ident)+; $($rest:tt)*) => {
        $($im.$op = named!($t, $op, $peers);)+
        by_peers!($im, $t: $($rest)*);
    };
}

macro_rules! float_impls {
    ($t:ident) => {
        impl Float for $t {
            const NAME: &'static str = stringify!($t);
            fn impls() -> Impls<$t> {
                let mut im = Impls::default();
                by_peers! { im, $t:
                    [ours glam nalgebra uv qcore] => compose rotate rotate_by_one quat_to_matrix
                        matrix_to_quat slerp normalize;
                    [ours glam nalgebra qcore] => quat_to_euler_zyx quat_to_rotvec rotvec_to_quat
                        resample unflip;
                    [ours glam qcore] => quat_to_euler_zyz euler_to_quat_zyz;
                }
                // ultraviolet's Euler order is named from its own axes: its `yxz` is our `ZYX`.
                im.euler_to_quat_zyx = named!($t, euler_to_quat_zyx, [ours glam nalgebra]);
                im.euler_to_quat_zyx.push(("uv", uv_impl::$t::euler_to_quat_yxz));
                im.euler_to_quat_zyx.push(("qcore", qcore_impl::euler_to_quat_zyx::<$t>));
                im
            }
        }
    };
}

float_impls!(f32);
float_impls!(f64);

/// The memory floor: reads every byte of `src` once and writes every byte of `dst` once, as
/// a kernel reading `src.len()` bytes and writing `dst.len()` bytes must. The common
/// `min(src, dst)` bytes are a `copy_from_slice` (memcpy); extra output bytes are a `fill`
/// (memset); extra input bytes are read by a sum over `u64` words.
pub fn memory_floor(src: &[u8], dst: &mut [u8]) -> u64 {
    let k = src.len().min(dst.len());
    dst[..k].copy_from_slice(&src[..k]);
    if dst.len() > k {
        dst[k..].fill(0x3f);
        0
    } else {
        let rest = &src[k..];
        let mut words = rest.chunks_exact(8);
        let mut s = [0u64; 4];
        for (i, w) in (&mut words).enumerate() {
            s[i & 3] = s[i & 3].wrapping_add(u64::from_le_bytes(w.try_into().unwrap()));
        }
        let tail: u64 = words.remainder().iter().map(|&b| b as u64).sum();
        s[0].wrapping_add(s[1])
            .wrapping_add(s[2])
            .wrapping_add(s[3])
            .wrapping_add(tail)
    }
}
