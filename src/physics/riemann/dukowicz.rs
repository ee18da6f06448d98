//! Dukowicz's two-shock Riemann solver in closed form (J. K. Dukowicz, J. Comput. Phys.
//! 61 (1985) 119; docs/method.md, "The pair Riemann solver").
//!
//! Each side is a shock with mass flux rho (A + B |u* - u|). Completing the square gives
//! one monotone curve per side with a vertex:
//!   right: P = Ps_R + b_R |u - us_R| (u - us_R), us_R = u_R - A_R / (2 B_R),
//!   left:  P = Ps_L - b_L |u - us_L| (u - us_L), us_L = u_L + A_L / (2 B_L),
//! Ps = P - rho A^2 / (4 B), b = rho B. Their difference is increasing and piecewise
//! quadratic with breakpoints us_L, us_R: the sign at the breakpoints picks the piece,
//! whose quadratic is solved in a cancellation-free form. For a linear Us = c + s Up
//! Hugoniot from rest (A = c, B = s) the compressive branch is exact.
//! A side with B = 0 selects the acoustic solution for the pair.

use super::acoustic::acoustic;
use super::{Contact, PairSolver, RiemannSide};

/// The two-shock solver with the acoustic fallback.
#[derive(Clone, Copy, Debug, Default)]
pub struct Dukowicz;

impl PairSolver for Dukowicz {
    #[inline]
    fn solve(&self, l: &RiemannSide, r: &RiemannSide) -> Contact {
        dukowicz(l, r)
    }
}

/// |y| y, the signed square.
#[inline]
fn signed_square(y: f64) -> f64 {
    y.abs() * y
}

#[inline]
fn dukowicz(l: &RiemannSide, r: &RiemannSide) -> Contact {
    solve_with_vertices(l, r, &Vertex::of(l), &Vertex::of(r))
}

/// [`Dukowicz`]'s solution given the two sides' vertices ([`Vertex::of`], computed once
/// per particle by a pair loop): the same bits, and the same acoustic fallback for a
/// side with B = 0.
#[inline]
pub fn solve_with_vertices(
    l: &RiemannSide,
    r: &RiemannSide,
    v_l: &Vertex,
    v_r: &Vertex,
) -> Contact {
    if l.b <= 0.0 || r.b <= 0.0 {
        return acoustic(l, r);
    }
    two_shock(l, r, v_l, v_r)
}

/// Where one side's completed square has its vertex, relative to the side's state:
/// A / (2 B) in velocity and rho A^2 / (4 B) in pressure. They depend on the particle
/// alone, so a pair loop computes them once per particle rather than once per pair
/// (four divisions a pair saved, same bits).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vertex {
    /// A / (2 B), m/s.
    pub du: f64,
    /// rho A^2 / (4 B), Pa.
    pub dp: f64,
}

impl Vertex {
    /// The vertex offsets of a side with B > 0 (zero otherwise: the acoustic solver
    /// takes such pairs).
    #[inline]
    pub fn of(s: &RiemannSide) -> Self {
        Self::new(s.rho, s.a, s.b)
    }

    /// The vertex offsets of a state of density rho, sound speed a and Hugoniot slope b.
    #[inline]
    pub fn new(rho: f64, a: f64, b: f64) -> Self {
        if b > 0.0 {
            Self {
                du: a / (2.0 * b),
                dp: rho * a * a / (4.0 * b),
            }
        } else {
            Self::default()
        }
    }
}

/// The two-shock solution of two sides with B > 0, given their vertices.
#[inline]
fn two_shock(l: &RiemannSide, r: &RiemannSide, v_l: &Vertex, v_r: &Vertex) -> Contact {
    two_shock_curves(&Curve::of(l, v_l), &Curve::of(r, v_r))
}

/// What one side's two-shock curve needs: its state, B and vertex offsets.
#[derive(Clone, Copy, Debug)]
pub(super) struct Curve {
    /// Density, kg/m3.
    pub rho: f64,
    /// Normal velocity, m/s.
    pub u: f64,
    /// Pressure, Pa.
    pub p: f64,
    /// Dukowicz B.
    pub b: f64,
    /// Vertex offset A / (2 B), m/s.
    pub du: f64,
    /// Vertex offset rho A^2 / (4 B), Pa.
    pub dp: f64,
}

impl Curve {
    #[inline(always)]
    fn of(s: &RiemannSide, v: &Vertex) -> Self {
        Self {
            rho: s.rho,
            u: s.u,
            p: s.p,
            b: s.b,
            du: v.du,
            dp: v.dp,
        }
    }
}

/// The two-shock contact of curves `l` and `r` (B > 0 on both). Every branch is a
/// select (both sides computed, one kept), so the batch solver ([`super::lanes`]),
/// which runs this for each lane, vectorises.
#[inline(always)]
pub(super) fn two_shock_curves(l: &Curve, r: &Curve) -> Contact {
    let b_l = l.rho * l.b;
    let b_r = r.rho * r.b;
    let us_l = l.u + l.du;
    let us_r = r.u - r.du;
    let ps_l = l.p - l.dp;
    let ps_r = r.p - r.dp;

    // Work in t = u - mid so that the quadratic's coefficients stay small.
    let mid = 0.5 * (us_l + us_r);
    let d_l = us_l - mid;
    let d_r = us_r - mid;
    let jump = ps_r - ps_l;
    let f = |t: f64| jump + b_r * signed_square(t - d_r) + b_l * signed_square(t - d_l);

    let l_first = d_l < d_r;
    let lo = if l_first { d_l } else { d_r };
    let hi = if l_first { d_r } else { d_l };
    // The piece that holds the root: below both vertices, above both, or between.
    let below = f(lo) >= 0.0;
    let above = !below && f(hi) <= 0.0;
    let between = !below && !above;
    let r_first = d_r < d_l;
    // Signs of (t - d_r) and (t - d_l) on that piece, and its ends.
    let sigma_r = if below || (between && !r_first) {
        -1.0
    } else {
        1.0
    };
    let sigma_l = if below || (between && r_first) {
        -1.0
    } else {
        1.0
    };
    let t_min = if below {
        f64::NEG_INFINITY
    } else if above {
        hi
    } else {
        lo
    };
    let t_max = if below {
        lo
    } else if above {
        f64::INFINITY
    } else {
        hi
    };
    // f(t) = qa t^2 + qb t + qc on this piece.
    let qa = sigma_r * b_r + sigma_l * b_l;
    let qb = -2.0 * (sigma_r * b_r * d_r + sigma_l * b_l * d_l);
    let qc = jump + sigma_r * b_r * d_r * d_r + sigma_l * b_l * d_l * d_l;
    // f64::clamp's own steps, without its assertion (t_min <= t_max holds).
    let mut t = increasing_root(qa, qb, qc);
    t = if t < t_min { t_min } else { t };
    t = if t > t_max { t_max } else { t };

    let p_right = ps_r + b_r * signed_square(t - d_r);
    let p_left = ps_l - b_l * signed_square(t - d_l);
    Contact {
        u_star: mid + t,
        p_star: 0.5 * (p_right + p_left),
    }
}

/// The root of a t^2 + b t + c where the quadratic increases (2 a t + b > 0),
/// without cancellation; linear when a vanishes. Every candidate is computed and one
/// selected, so the batch solver ([`super::lanes`]) vectorises it.
#[inline]
fn increasing_root(a: f64, b: f64, c: f64) -> f64 {
    let sq = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let den = b + sq;
    let from_above = if den > 0.0 { -2.0 * c / den } else { 0.0 };
    let quadratic = (-b + sq) / (2.0 * a);
    let linear = -c / b;
    if b >= 0.0 {
        from_above
    } else if a != 0.0 {
        quadratic
    } else {
        linear
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::riemann::Acoustic;

    fn water(u: f64, p: f64) -> RiemannSide {
        RiemannSide {
            rho: 1000.0,
            u,
            p,
            a: 2560.0,
            b: 1.8,
        }
    }
    fn gold(u: f64) -> RiemannSide {
        RiemannSide {
            rho: 19320.0,
            u,
            p: 0.0,
            a: 1593.0,
            b: 1.477,
        }
    }

    fn mirrored(c: &RiemannSide) -> RiemannSide {
        RiemannSide { u: -c.u, ..*c }
    }

    /// The method's test vector (docs/validation.md): the Hugoniot intersection of water at 1000 m/s on gold.
    #[test]
    fn water_onto_gold_matches_hugoniot_intersection() {
        let c = Dukowicz.solve(&water(1000.0, 0.0), &gold(0.0));
        assert!((c.u_star - 109.380).abs() < 5e-4, "u* {}", c.u_star);
        assert!((c.p_star - 3.7078e9).abs() < 5e5, "P* {}", c.p_star);
        // The exact intersection: both linear Hugoniots give the same pressure at u*.
        let p_water = 1000.0 * (2560.0 + 1.8 * (1000.0 - c.u_star)) * (1000.0 - c.u_star);
        let p_gold = 19320.0 * (1593.0 + 1.477 * c.u_star) * c.u_star;
        assert!((p_water - c.p_star).abs() < 1e-9 * c.p_star);
        assert!((p_gold - c.p_star).abs() < 1e-9 * c.p_star);
    }

    #[test]
    fn water_onto_its_mirror() {
        let c = Dukowicz.solve(&water(500.0, 0.0), &water(-500.0, 0.0));
        assert_eq!(c.u_star, 0.0);
        assert!(
            (c.p_star - 1.7300e9).abs() < 1e-6 * 1.73e9,
            "P* {}",
            c.p_star
        );
    }

    /// A small jump: the two-shock form must reduce to acoustics plus its quadratic term,
    /// P* = P + Z du/2 + rho B (du/2)^2 = P + 7400.045.
    #[test]
    fn acoustic_limit() {
        let side = |u| RiemannSide {
            rho: 1000.0,
            u,
            p: 1.0e5,
            a: 1480.0,
            b: 1.8,
        };
        let c = Dukowicz.solve(&side(0.01), &side(0.0));
        assert!((c.u_star - 0.005).abs() < 1e-12, "u* {}", c.u_star);
        assert!(
            (c.p_star - (1.0e5 + 7400.045)).abs() < 1e-6,
            "P* {}",
            c.p_star
        );
        let lin = Acoustic.solve(&side(0.01), &side(0.0));
        assert!((lin.p_star - (1.0e5 + 7400.0)).abs() < 1e-6);
    }

    #[test]
    fn zero_slope_side_falls_back_to_acoustic() {
        let l = RiemannSide {
            b: 0.0,
            ..water(10.0, 1.0e6)
        };
        let r = gold(0.0);
        assert_eq!(Dukowicz.solve(&l, &r), Acoustic.solve(&l, &r));
    }

    fn cases() -> Vec<(RiemannSide, RiemannSide)> {
        vec![
            (water(1000.0, 0.0), gold(0.0)),
            (water(-300.0, 2.0e9), gold(40.0)),
            (water(0.0, 5.0e9), water(0.0, 1.0e5)),
            (gold(-800.0), water(900.0, 0.0)),
            (water(2000.0, 0.0), water(-2000.0, 0.0)),
            (water(-1.0e3, 0.0), water(1.0e3, 0.0)),
        ]
    }

    /// Swapping the sides and flipping the normal keeps P* and negates u*.
    #[test]
    fn swap_and_flip_symmetry() {
        for (l, r) in cases() {
            let a = Dukowicz.solve(&l, &r);
            let b = Dukowicz.solve(&mirrored(&r), &mirrored(&l));
            assert!((a.u_star + b.u_star).abs() <= 1e-12 * (1.0 + a.u_star.abs()) * 1e3);
            assert!((a.p_star - b.p_star).abs() <= 1e-12 * a.p_star.abs().max(1e5));
        }
    }

    /// Adding U to both velocities adds U to u* and leaves P*.
    #[test]
    fn galilean_invariance() {
        for (l, r) in cases() {
            let a = Dukowicz.solve(&l, &r);
            let shift = 1234.5;
            let l2 = RiemannSide {
                u: l.u + shift,
                ..l
            };
            let r2 = RiemannSide {
                u: r.u + shift,
                ..r
            };
            let b = Dukowicz.solve(&l2, &r2);
            assert!((b.u_star - a.u_star - shift).abs() < 1e-9 * 1e4);
            assert!((a.p_star - b.p_star).abs() <= 1e-9 * a.p_star.abs().max(1e5));
        }
    }

    /// The contact state lies on both sides' curves: the pressure from the right curve
    /// and from the left curve agree, and u* moves monotonically with the left velocity.
    #[test]
    fn solution_lies_on_both_curves_and_is_monotone() {
        let mut last = f64::NEG_INFINITY;
        for k in -20..=20 {
            let l = water(200.0 * k as f64, 1.0e8);
            let r = gold(0.0);
            let c = Dukowicz.solve(&l, &r);
            let right = r.p + r.rho * (r.a + r.b * (c.u_star - r.u).abs()) * (c.u_star - r.u);
            assert!(c.u_star > last);
            last = c.u_star;
            // Compressive right side: exact two-shock relation.
            if c.u_star > r.u {
                assert!((right - c.p_star).abs() < 1e-9 * c.p_star.abs().max(1e5));
            }
        }
    }
}
