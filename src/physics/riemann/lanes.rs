//! The two-shock solver over a batch of pairs at once, lane by lane, for the pair loops:
//! the scalar solver's own arithmetic (written with selects, not branches) for each
//! lane, so the compiler can run the lanes as SIMD vectors and every lane still gives
//! [`super::solve_with_vertices`]'s bits (`lanes_match_the_scalar_solver`).
//! A pair with a side of B <= 0 (the acoustic fallback) is left to the caller.

use super::dukowicz::{Curve, two_shock_curves};
use super::{RiemannSide, Vertex};

/// Pairs per batch: a particle's forward list within support is about 13 pairs in 3D.
pub const LANES: usize = 16;

/// One side of each lane's Riemann problem: what the two-shock curve needs.
#[derive(Clone, Copy, Debug)]
pub struct SideLanes {
    /// Density, kg/m3.
    pub rho: [f64; LANES],
    /// Normal velocity, m/s.
    pub u: [f64; LANES],
    /// Pressure, Pa.
    pub p: [f64; LANES],
    /// Dukowicz B.
    pub b: [f64; LANES],
    /// Vertex offset A / (2 B), m/s ([`super::Vertex`]).
    pub du: [f64; LANES],
    /// Vertex offset rho A^2 / (4 B), Pa.
    pub dp: [f64; LANES],
}

impl Default for SideLanes {
    /// Benign values (a gas at rest) in every lane, so lanes past a batch's length
    /// compute finite numbers that nobody reads.
    fn default() -> Self {
        Self {
            rho: [1.0; LANES],
            u: [0.0; LANES],
            p: [1.0; LANES],
            b: [1.0; LANES],
            du: [1.0; LANES],
            dp: [0.25; LANES],
        }
    }
}

impl SideLanes {
    /// Put `side`, with its curve's `vertex`, in lane k.
    #[inline]
    pub fn set(&mut self, k: usize, side: &RiemannSide, vertex: &Vertex) {
        self.rho[k] = side.rho;
        self.u[k] = side.u;
        self.p[k] = side.p;
        self.b[k] = side.b;
        self.du[k] = vertex.du;
        self.dp[k] = vertex.dp;
    }
}

/// Each lane's contact velocity and pressure.
#[derive(Clone, Copy, Debug)]
pub struct ContactLanes {
    /// u*, m/s.
    pub u_star: [f64; LANES],
    /// P*, Pa.
    pub p_star: [f64; LANES],
}

impl Default for ContactLanes {
    fn default() -> Self {
        Self {
            u_star: [0.0; LANES],
            p_star: [0.0; LANES],
        }
    }
}

/// The two-shock solution of every lane (left `l`, right `r`, both with B > 0), all
/// lanes computed: a fixed trip count and the scalar solver's select form, so it
/// vectorises.
#[inline(always)]
pub fn two_shock_lanes(l: &SideLanes, r: &SideLanes, out: &mut ContactLanes) {
    let curve = |s: &SideLanes, k: usize| Curve {
        rho: s.rho[k],
        u: s.u[k],
        p: s.p[k],
        b: s.b[k],
        du: s.du[k],
        dp: s.dp[k],
    };
    for k in 0..LANES {
        let c = two_shock_curves(&curve(l, k), &curve(r, k));
        out.u_star[k] = c.u_star;
        out.p_star[k] = c.p_star;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::riemann::solve_with_vertices;

    /// Bit for bit the scalar solver, on random pairs spanning rarefactions, strong
    /// shocks, equal states, tension and both materials' scales, and on pairs whose
    /// vertices coincide (the quadratic's a = 0 and b = 0 cases).
    #[test]
    fn lanes_match_the_scalar_solver() {
        let mut next = crate::test_random::uniform(0x2545_f491_4f6c_dd1du64);
        let side = |next: &mut dyn FnMut() -> f64| RiemannSide {
            rho: 1000.0 + 18_000.0 * next(),
            u: 4000.0 * (next() - 0.5) * if next() < 0.1 { 0.0 } else { 1.0 },
            p: 2e11 * (next() - 0.1) * if next() < 0.1 { 0.0 } else { 1.0 },
            a: 1500.0 + 2000.0 * next(),
            b: 1.0 + 1.5 * next(),
        };
        let mut pairs = vec![];
        for _ in 0..20_000 {
            let l = side(&mut next);
            let r = if next() < 0.1 { l } else { side(&mut next) };
            pairs.push((l, r));
        }
        let water = RiemannSide {
            rho: 1000.0,
            u: 0.0,
            p: 0.0,
            a: 1483.0,
            b: 2.0,
        };
        pairs.push((water, water));
        pairs.push((
            RiemannSide { u: 2000.0, ..water },
            RiemannSide {
                u: -2000.0,
                ..water
            },
        ));
        pairs.push((
            RiemannSide { u: -10.0, ..water },
            RiemannSide { u: 10.0, ..water },
        ));
        for batch in pairs.chunks(LANES) {
            let (mut l, mut r) = (SideLanes::default(), SideLanes::default());
            for (k, (a, b)) in batch.iter().enumerate() {
                l.set(k, a, &Vertex::of(a));
                r.set(k, b, &Vertex::of(b));
            }
            let mut out = ContactLanes::default();
            two_shock_lanes(&l, &r, &mut out);
            for (k, (a, b)) in batch.iter().enumerate() {
                let want = solve_with_vertices(a, b, &Vertex::of(a), &Vertex::of(b));
                assert_eq!(
                    (out.u_star[k].to_bits(), out.p_star[k].to_bits()),
                    (want.u_star.to_bits(), want.p_star.to_bits()),
                    "{a:?} | {b:?}: lanes {} {}, scalar {want:?}",
                    out.u_star[k],
                    out.p_star[k]
                );
            }
        }
    }
}
