//! The acoustic (linearised) Riemann solution with impedances Z = rho c
//! (docs/method.md, "The pair Riemann solver", B = 0 case).

use super::{Contact, PairSolver, RiemannSide};

/// Linear acoustic solver; exact for small jumps, used where a side has no Hugoniot slope.
#[derive(Clone, Copy, Debug, Default)]
pub struct Acoustic;

impl PairSolver for Acoustic {
    #[inline]
    fn solve(&self, l: &RiemannSide, r: &RiemannSide) -> Contact {
        acoustic(l, r)
    }
}

/// u* = (Z_L u_L + Z_R u_R + P_L - P_R) / (Z_L + Z_R),
/// P* = (Z_R P_L + Z_L P_R + Z_L Z_R (u_L - u_R)) / (Z_L + Z_R).
#[inline]
pub(super) fn acoustic(l: &RiemannSide, r: &RiemannSide) -> Contact {
    let z_l = l.rho * l.a;
    let z_r = r.rho * r.a;
    let z = z_l + z_r;
    if z <= 0.0 {
        // Two sides without stiffness (cold gas at rest): no wave, mean state.
        return Contact {
            u_star: 0.5 * (l.u + r.u),
            p_star: 0.5 * (l.p + r.p),
        };
    }
    Contact {
        u_star: (z_l * l.u + z_r * r.u + l.p - r.p) / z,
        p_star: (z_r * l.p + z_l * r.p + z_l * z_r * (l.u - r.u)) / z,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_impedances_split_the_jump() {
        let s = |u, p| RiemannSide {
            rho: 1000.0,
            u,
            p,
            a: 1480.0,
            b: 0.0,
        };
        let c = Acoustic.solve(&s(1.0, 2.0e5), &s(-1.0, 0.0));
        assert!((c.u_star - (0.0 + 2.0e5 / 2.96e6)).abs() < 1e-12);
        assert!((c.p_star - (1.0e5 + 1.48e6)).abs() < 1e-6);
    }
}
