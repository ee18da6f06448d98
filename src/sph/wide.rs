//! The pair loops compiled a second time for 256-bit vectors (AVX2), chosen at run
//! time where the CPU has them: the lane loops ([`super::pair_batch`]) then run four
//! pairs an instruction instead of two. Each such loop is an `#[inline(always)]`
//! function with a thin `#[target_feature(enable = "avx2")]` twin that calls it, so
//! the whole loop is compiled again with the wider instructions. The build stays
//! portable (no target-cpu flag) and the bits stay the same: both versions perform the
//! same IEEE operations (no fused multiply-add is enabled, and Rust never contracts
//! a * b + c), which tests/threads_bitwise.rs checks on a suspension scene with the
//! wide path on and off.

use std::sync::atomic::{AtomicBool, Ordering};

/// Whether the wide path may be taken (where the CPU has it); tests switch it off to
/// compare bits.
static ALLOWED: AtomicBool = AtomicBool::new(true);

/// Allow or forbid the wide path, for every thread (results do not depend on it).
pub fn allow_wide_vectors(allowed: bool) {
    ALLOWED.store(allowed, Ordering::Relaxed);
}

/// Whether a pair loop takes its AVX2 version: the CPU has AVX2 and it is allowed.
pub fn wide_vectors() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        ALLOWED.load(Ordering::Relaxed) && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `$wide` (a call of a pass's AVX2 twin) where `$allowed` (from [`wide_vectors`], read
/// once per pass), else `$portable` (the same call of the portable body).
macro_rules! wide_or_portable {
    ($allowed:expr, $wide:expr, $portable:expr) => {
        if $allowed {
            // SAFETY: `wide_vectors` found AVX2 on this CPU, all the twin needs.
            #[allow(unused_unsafe)]
            unsafe {
                $wide
            }
        } else {
            $portable
        }
    };
}
pub(crate) use wide_or_portable;
