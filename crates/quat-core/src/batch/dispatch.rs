//! Run-time choice of the instruction set for the batch kernels.
//!
//! Each kernel is compiled three times on x86_64: for the baseline (SSE2), for AVX2 + FMA, and for
//! AVX-512 (F, VL, DQ, BW); the best that the CPU supports is detected once (feature `std`) and used
//! from then on. aarch64 always has NEON. Without `std` the choice is the one the target was compiled
//! for. A thread can force another supported path with [`force_path`] (tests and benchmarks do).

use core::fmt;

/// An instruction-set path of the batch kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdPath {
    /// Whatever the compilation target guarantees (SSE2 on x86_64).
    Baseline,
    /// x86_64 AVX2 and FMA (256-bit vectors).
    Avx2Fma,
    /// x86_64 AVX-512 F, VL, DQ and BW.
    Avx512,
    /// aarch64 NEON (always present there; the baseline of that target).
    Neon,
}

impl SimdPath {
    /// All paths, best last.
    pub const ALL: [SimdPath; 4] = [
        SimdPath::Baseline,
        SimdPath::Neon,
        SimdPath::Avx2Fma,
        SimdPath::Avx512,
    ];

    /// A short lower-case name: `baseline`, `avx2+fma`, `avx512`, `neon`.
    pub const fn name(self) -> &'static str {
        match self {
            SimdPath::Baseline => "baseline",
            SimdPath::Avx2Fma => "avx2+fma",
            SimdPath::Avx512 => "avx512",
            SimdPath::Neon => "neon",
        }
    }

    /// True when this CPU can run the path.
    ///
    /// ```
    /// use quat_core::batch::SimdPath;
    /// assert!(SimdPath::Baseline.is_supported());
    /// ```
    pub fn is_supported(self) -> bool {
        match self {
            SimdPath::Baseline => true,
            SimdPath::Neon => cfg!(target_arch = "aarch64"),
            SimdPath::Avx2Fma => has_avx2_fma(),
            SimdPath::Avx512 => has_avx512(),
        }
    }
}

impl fmt::Display for SimdPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn has_avx512() -> bool {
    has_avx2_fma()
        && std::is_x86_feature_detected!("avx512f")
        && std::is_x86_feature_detected!("avx512vl")
        && std::is_x86_feature_detected!("avx512dq")
        && std::is_x86_feature_detected!("avx512bw")
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
fn has_avx2_fma() -> bool {
    cfg!(all(
        target_arch = "x86_64",
        target_feature = "avx2",
        target_feature = "fma"
    ))
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
fn has_avx512() -> bool {
    cfg!(all(
        target_arch = "x86_64",
        target_feature = "avx512f",
        target_feature = "avx512vl",
        target_feature = "avx512dq",
        target_feature = "avx512bw"
    ))
}

/// The best path this CPU supports.
pub fn best_path() -> SimdPath {
    #[cfg(feature = "std")]
    {
        static BEST: std::sync::OnceLock<SimdPath> = std::sync::OnceLock::new();
        *BEST.get_or_init(detect)
    }
    #[cfg(not(feature = "std"))]
    {
        detect()
    }
}

fn detect() -> SimdPath {
    let mut best = SimdPath::Baseline;
    for p in SimdPath::ALL {
        if p.is_supported() {
            best = p;
        }
    }
    best
}

#[cfg(feature = "std")]
std::thread_local! {
    static FORCED: core::cell::Cell<Option<SimdPath>> = const { core::cell::Cell::new(None) };
}

/// The path the batch kernels use on this thread: the forced one if any, else [`best_path`].
///
/// ```
/// let p = quat_core::batch::active_path();
/// assert!(p.is_supported());
/// println!("batch kernels run on {p}");
/// ```
pub fn active_path() -> SimdPath {
    #[cfg(feature = "std")]
    {
        if let Some(p) = FORCED.with(|f| f.get()) {
            return p;
        }
    }
    best_path()
}

/// The path asked for is not supported by this CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnsupportedPath(pub SimdPath);

impl fmt::Display for UnsupportedPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the {} path is not supported by this CPU", self.0)
    }
}

/// Forces the batch kernels of the calling thread onto `path` (`None`: back to the best). An
/// unsupported path is refused, so a kernel never runs instructions the CPU lacks.
///
/// ```
/// use quat_core::batch::{active_path, force_path, SimdPath};
/// force_path(Some(SimdPath::Baseline)).unwrap();
/// assert_eq!(active_path(), SimdPath::Baseline);
/// force_path(None).unwrap();
/// ```
#[cfg(feature = "std")]
pub fn force_path(path: Option<SimdPath>) -> Result<(), UnsupportedPath> {
    if let Some(p) = path {
        if !p.is_supported() {
            return Err(UnsupportedPath(p));
        }
    }
    FORCED.with(|f| f.set(path));
    Ok(())
}

/// Defines a batch kernel: the body is compiled once per instruction-set path and the public
/// function dispatches on [`active_path`]. The body sees a `const FMA: bool`, true in the copies
/// compiled for FMA (AVX2, AVX-512), to pass to the helpers that use it for exact products, and
/// a `const AVX512: bool`, true in the AVX-512 copy only, for a loop whose best shape depends on
/// the vector width.
macro_rules! kernel {
    (
        $(#[$meta:meta])*
        pub fn $name:ident<T: Real>($($arg:ident : $ty:ty),* $(,)?) -> $ret:ty $body:block
    ) => {
        $(#[$meta])*
        #[allow(unsafe_code)]
        pub fn $name<T: Real>($($arg: $ty),*) -> $ret {
            #[inline(always)]
            fn body<T: Real, const FMA: bool, const AVX512: bool>($($arg: $ty),*) -> $ret $body

            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            fn avx2<T: Real>($($arg: $ty),*) -> $ret {
                body::<T, true, false>($($arg),*)
            }

            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw,avx2,fma")]
            fn avx512<T: Real>($($arg: $ty),*) -> $ret {
                body::<T, true, true>($($arg),*)
            }

            match $crate::batch::active_path() {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: active_path() returns only paths whose features this CPU has.
                $crate::batch::SimdPath::Avx2Fma => unsafe { avx2($($arg),*) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above.
                $crate::batch::SimdPath::Avx512 => unsafe { avx512($($arg),*) },
                _ => body::<T, { $crate::exact::HW_FMA }, false>($($arg),*),
            }
        }
    };
}
pub(crate) use kernel;
