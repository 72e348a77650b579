//! The extension's allocator: the system's, asking for transparent huge pages on large blocks
//! (Linux).
//!
//! A comparison or a whole-log read of 1e6 rows allocates a few hundred MB that it fills once.
//! With 4 KiB pages, faulting them in (a fault and a zeroed page per 4 KiB) took about a third of
//! the comparison's time. `madvise(MADV_HUGEPAGE)` on a block of at least [`LARGE`] bytes lets the
//! kernel back its 2 MiB-aligned part with 2 MiB pages when transparent huge pages are in
//! `madvise` mode (most distributions' default) or `always`; in `never` mode, or on a kernel
//! without them, the call fails and nothing changes. It is what glibc's `glibc.malloc.hugetlb=1`
//! tunable does, which an extension module cannot set (glibc reads it at process start).
//! Measured on `quatkit compare` of two 1e6-pose files (median of 5): 1.24 s -> 1.14 s with the
//! huge pages, 1.04 s with [`keep_freed_memory`] as well.

use std::alloc::{GlobalAlloc, Layout, System};

/// Blocks from this size on are advised: two huge pages, so that at least one aligned huge page
/// lies inside.
pub const LARGE: usize = 4 << 20;

/// [`System`], with huge pages advised for blocks of [`LARGE`] bytes or more.
pub struct HugePages;

#[cfg(target_os = "linux")]
fn advise(p: *mut u8, size: usize) {
    const HUGE: usize = 2 << 20;
    if p.is_null() || size < LARGE {
        return;
    }
    let start = (p as usize).next_multiple_of(HUGE);
    let end = (p as usize + size) & !(HUGE - 1);
    if end > start {
        // SAFETY: the range lies inside the block just allocated, which this allocator owns;
        // the advice changes how pages are backed, never their contents. A failure (no THP)
        // is ignored: the block is still ordinary memory.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_: *mut u8, _: usize) {}

// SAFETY: every call is forwarded to `System` with the caller's layout unchanged; `advise`
// only touches memory inside the returned block.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) }
    }

    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new_size) };
        advise(q, new_size);
        q
    }
}

/// Keeps the memory this process frees for its own reuse, for the `quatkit` command (a library
/// leaves the host process's malloc alone). glibc hands blocks above its mmap threshold back to
/// the kernel when they are freed, so each stage of a comparison faults its arrays in afresh;
/// with both thresholds at 1 GiB the freed blocks stay in the heap and the next stage reuses
/// their pages. The cost: the process's memory does not shrink until it exits (the peak of a
/// 1e6-pose comparison: 600 -> 640 MB). A no-op off glibc.
#[pyo3::pyfunction]
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two of malloc's thresholds; any value is valid.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}
