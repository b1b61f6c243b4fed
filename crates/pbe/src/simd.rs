//! Kernels compiled twice: for the x86-64 baseline (SSE2) and for AVX2, the copy chosen at run
//! time where the processor has AVX2 (every x86-64 processor since about 2013-2015).
//!
//! The AVX2 copy has twice the vector lanes and three-operand instructions, for the same
//! operations in the same order; fused multiply-adds are not enabled, so the numbers are bit for
//! bit those of the baseline (and on other architectures there is only the baseline).
//!
//! Used for the vectorised O(q n) passes of the Adams step (`ode/{pascal,update,corrector,norm}`),
//! where it took the paper case from 0.57 to 0.55 ms. The scalar passes of the ternary operator
//! (`kernel/ternary.rs`) keep one copy: their AVX2 copy measured slower (0.50 -> 0.52 ms).

/// `fn $name<consts>(args) -> ret`, which calls `$kernel` (an `#[inline(always)]` function of
/// the same signature) compiled for AVX2 when the processor has it (a run-time check, cached by
/// the standard library), else as compiled for the baseline.
macro_rules! avx2_dispatch {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident<$(const $c:ident: $ct:ty),*>($($a:ident: $t:ty),* $(,)?) $(-> $r:ty)?
            => $kernel:ident
    ) => {
        $(#[$meta])*
        #[inline]
        $vis fn $name<$(const $c: $ct),*>($($a: $t),*) $(-> $r)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2<$(const $c: $ct),*>($($a: $t),*) $(-> $r)? {
                    $kernel::<$($c),*>($($a),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the processor has AVX2, checked just above.
                    return unsafe { avx2::<$($c),*>($($a),*) };
                }
            }
            $kernel::<$($c),*>($($a),*)
        }
    };
}
pub(crate) use avx2_dispatch;
