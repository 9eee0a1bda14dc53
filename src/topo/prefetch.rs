//! A software prefetch hint, the core's one `unsafe` block.
//!
//! The insertion order is known in advance (the Hilbert sort), but the coordinates are
//! read in the caller's order: each point's first read would be a cache miss. Hinting the
//! point a few insertions ahead hides that latency: when the hint came, it took
//! `triangulate_into` at 1e6 points with 1,000 islets from 568 to 455 ms (CHANGELOG.md,
//! 0.1.0).
#![allow(unsafe_code)]

/// Asks the CPU to bring `p`'s cache line in; no effect on the program's results.
#[inline(always)]
pub fn read<T>(p: &T) {
    // A hint is speed, not results: the firmware build (`compact`) leaves it out, and the
    // reads that only compute what to hint go with it.
    #[cfg(all(target_arch = "x86_64", not(feature = "compact")))]
    // SAFETY: `_mm_prefetch` is only a hint: it never faults, does not read the value
    // into the program, and `p` is a valid reference anyway. SSE is part of the x86_64
    // baseline, so the instruction exists on every x86_64 CPU.
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(
            (p as *const T).cast(),
        );
    }
    #[cfg(any(not(target_arch = "x86_64"), feature = "compact"))]
    let _ = p;
}
