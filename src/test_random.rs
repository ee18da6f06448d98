//! A tiny deterministic random source for unit tests that sweep many random cases
//! (xorshift64): the same cases on every run and machine, so a failure reproduces.

/// Uniform numbers in [0, 1) from `seed` (nonzero), 53 random bits each.
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
