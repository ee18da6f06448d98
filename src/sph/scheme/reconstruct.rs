//! Second-order reconstruction to the contact point (docs/method.md, "Second order"):
//! each side's slope along the pair axis, limited against the pair slope.

/// Slope limiter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Limiter {
    /// minmod: the smaller slope when both agree in sign, else zero (most diffusive).
    #[default]
    Minmod,
    /// van Leer: the harmonic mean when both agree in sign, else zero.
    VanLeer,
}

impl Limiter {
    /// Limit `side` (a particle's own slope along n) against `pair` ((q_j - q_i) / r).
    #[inline]
    pub fn limit(self, side: f64, pair: f64) -> f64 {
        if side * pair <= 0.0 {
            return 0.0;
        }
        match self {
            Limiter::Minmod => {
                if side.abs() < pair.abs() {
                    side
                } else {
                    pair
                }
            }
            Limiter::VanLeer => 2.0 * side * pair / (side + pair),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limiters_vanish_at_extrema_and_agree_on_smooth_data() {
        for l in [Limiter::Minmod, Limiter::VanLeer] {
            assert_eq!(l.limit(1.0, -1.0), 0.0);
            assert_eq!(l.limit(0.0, 3.0), 0.0);
            assert!((l.limit(2.0, 2.0) - 2.0).abs() < 1e-15);
        }
        assert_eq!(Limiter::Minmod.limit(1.0, 3.0), 1.0);
        assert!((Limiter::VanLeer.limit(1.0, 3.0) - 1.5).abs() < 1e-15);
        // Van Leer never exceeds twice the smaller slope (TVD region).
        assert!(Limiter::VanLeer.limit(1.0, 100.0) <= 2.0);
    }
}
