//! Clearing the upper halves of the vector registers after faer's kernels.
//!
//! faer's sparse factorisations and triangular solves run AVX-512 kernels (its `gemm`
//! microkernels) that return with the upper halves of the vector registers still in use. Until
//! those are cleared, every legacy-SSE instruction the rest of the program executes on that
//! thread (all of our code, built for baseline x86-64, and libm's scalar functions) pays a
//! dependency on the dirty upper state. Measured: after the single-precision `LDL^T`, a tracking
//! step of 1900 tracers went from 30 ms to 95-110 ms in the same process, and back to 32 ms once
//! the registers were cleared. [`settle`] clears them (`vzeroupper`) on the calling thread and on
//! every thread of rayon's pool, which faer's parallel kernels use.

/// Clears the upper vector state on this thread and, when called from outside rayon's pool, on
/// every thread of the pool (a few microseconds). Inside the pool only this thread is cleared: a
/// broadcast from a worker would wait on workers busy with long tasks.
pub(crate) fn settle() {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            if rayon::current_thread_index().is_none() {
                // SAFETY: AVX is present (checked above).
                rayon::broadcast(|_| unsafe { zero_upper() });
            }
            // SAFETY: AVX is present (checked above).
            unsafe { zero_upper() };
        }
    }
}

/// `vzeroupper`.
///
/// # Safety
/// The processor must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn zero_upper() {
    std::arch::x86_64::_mm256_zeroupper();
}
