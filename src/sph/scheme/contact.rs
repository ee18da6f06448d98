//! Contact SPH (Parshikov & Medin, J. Comput. Phys. 180 (2002) 358; the seed paper,
//! equations 4-6; shared/method.md "Pair equations"): every pair exchanges momentum and
//! energy through the solution (u*, P*) of a 1D Riemann problem along its axis:
//!
//!   drho_i/dt = -2 rho_i sum_j V_j (u_i - u*) W'
//!   dv_i/dt   =  (2 / rho_i) sum_j V_j P* W' n
//!   dE_i/dt   =  (2 / rho_i) sum_j V_j P* u* W'
//!
//! with n the unit vector from i to j, u_i = v_i . n, W' = dW/dr at h_ij = (d_i + d_j)/2.
//!
//! Two departures from the seed, both options, both on by default, both measured by
//! tests/exact_wall.rs (water at 2000 m/s onto a wall, exact P = 12.32 GPa):
//! - The continuity equation with u* lets density drift from the particle spacing inside
//!   a shock: u* carries the (P_i - P_j)/(Z_i + Z_j) term, whose sum over a front where
//!   the impedance Z rises does not vanish, and the bare kernel sum in 1D is 0.924. The
//!   shocked water then sits at 1445 kg/m3 instead of 1480.8 and 11.18 GPa (-9 %).
//!   [`DensityRate::Centred`] uses (u_i + u_j)/2 there instead; momentum and energy still
//!   exchange through (u*, P*), so the Riemann solver's dissipation stays.
//! - [`ContactConfig::normalise`] scales W' by a symmetric pair factor from the kernel's
//!   fourth moments ([`crate::sph::consistency`]), so pair sums are exact for linear
//!   fields on any uniform or affinely compressed lattice (the bare sum is 0.924 in 1D).
//!
//! Together: water 12.34 GPa (+0.1 %) in 1D and as a 3D column, shock speed 4161 m/s,
//! gold 175.9 GPa, water onto gold within 0.1 %.
//!
//! A third option, off by default: [`EnergySplit::Centred`]. With the centred density
//! rate, the seed's energy equation (P* u*) hands a pair's work to its two particles in
//! other shares than the volumes they change by, so a particle's internal energy no
//! longer follows its own P dV: in the sheared, jetting water between gold spheres it
//! is pumped up in some particles (+8 MJ/kg) and driven far below zero in others
//! (-15 MJ/kg), and gold compressed with falling energy reaches the seed EOS's
//! imaginary sound speed (paper.yaml failed so at 5.94 ns). Closing the energy equation
//! with the same centred velocity, P* (u_i + u_j)/2, gives each particle P* times its
//! own volume change (de_i = P*/rho_i^2 drho_i, pair by pair) and still conserves total
//! energy pair by pair (the two shares add up to the pair's work P* (u_j - u_i)).
//! tests/energy_split.rs measures both.
//! Each pair is solved in one canonical orientation (lower index on the left) and read
//! from both ends, so both particles see bit-identical (u*, P*): momentum and energy
//! cancel pairwise up to the rounding of the prefactors.

use super::reconstruct::Limiter;
use super::{PairSums, Rate, RateSummary, Scheme, in_chunks};
use crate::physics::kernel::WendlandC2;
use crate::physics::riemann::{Contact, solve_with_vertices};
use crate::sph::Vector;
use crate::sph::consistency::pair_factor;
use crate::sph::neighbourhood::{Neighbourhood, Point};

/// Spatial order of the states fed to the pair solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Order {
    /// Particle states as they are.
    #[default]
    First,
    /// P and normal velocity reconstructed to the contact point with limited slopes.
    Second,
}

/// Which velocity closes the continuity equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DensityRate {
    /// drho_i = -rho_i sum_j V_j (u_i - u_j) W' k_ij: the centred pair velocity
    /// (u_i + u_j)/2 in place of u*. Keeps the integrated density equal to the
    /// particle spacing through a shock (see the module doc); the default.
    #[default]
    Centred,
    /// drho_i = -2 rho_i sum_j V_j (u_i - u*) W': the seed's equation 4 as written.
    Contact,
}

/// How a pair's work is shared between its two particles in the energy equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EnergySplit {
    /// dE_i = (2 / rho_i) sum_j V_j P* u* W': the seed's equation 6, the work split at
    /// the contact velocity; the default.
    #[default]
    Star,
    /// P* (u_i + u_j) / 2 in place of P* u*: the velocity the centred density rate
    /// uses, so each particle's internal energy follows its own volume change.
    Centred,
}

/// Options of the contact scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactConfig {
    /// First or second order.
    pub order: Order,
    /// Slope limiter (second order).
    pub limiter: Limiter,
    /// Second order only: fall back to first order for a pair approaching faster than
    /// min(c_i, c_j) / 3. On by default: without it, gold hitting a wall at 2000 m/s
    /// over-compresses the first particle past its EOS limit within 25 steps at any
    /// CFL (the reconstruction shrinks the particle-ghost jump, so the wall pushes back
    /// too softly); with it the plateau is within 0.1 % of 175.7 GPa.
    pub shock_switch: bool,
    /// Scale each pair's W' by k_ij = n.(B_i + B_j)n / 2 (symmetric in i and j, so still
    /// conservative): exact consistency on any uniform or affinely deformed lattice,
    /// where the bare Wendland sum is 0.924 (1D) or 0.964 (3D). See [`crate::sph::consistency`].
    pub normalise: bool,
    /// The continuity equation's closure.
    pub density_rate: DensityRate,
    /// The energy equation's share of each pair's work.
    pub energy: EnergySplit,
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            order: Order::First,
            limiter: Limiter::Minmod,
            shock_switch: true,
            normalise: true,
            density_rate: DensityRate::Centred,
            energy: EnergySplit::Star,
        }
    }
}

/// The contact-SPH scheme.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactSph {
    /// Options.
    pub config: ContactConfig,
}

impl ContactSph {
    /// A contact scheme with these options.
    pub fn new(config: ContactConfig) -> Self {
        Self { config }
    }

    /// The Riemann problem of the pair (a, b), a < b, along n from a to b, with normal
    /// velocities `u_a`, `u_b`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn solve<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        a: usize,
        b: usize,
        n: &Vector<D>,
        r: f64,
        u_a: f64,
        u_b: f64,
    ) -> Contact {
        let pa: &Point<D> = &hood.points[a];
        let pb: &Point<D> = &hood.points[b];
        let mut u_l = u_a;
        let mut u_r = u_b;
        let mut p_l = pa.p;
        let mut p_r = pb.p;
        let second = self.config.order == Order::Second
            && !(self.config.shock_switch && u_l - u_r > pa.c.min(pb.c) / 3.0);
        if second {
            let (ga, gb) = (&hood.gradients[a], &hood.gradients[b]);
            let lim = self.config.limiter;
            let frac_a = pa.d / (pa.d + pb.d) * r;
            let frac_b = pb.d / (pa.d + pb.d) * r;
            let slope_p = (p_r - p_l) / r;
            let slope_u = (u_r - u_l) / r;
            let (sa_p, sb_p) = (ga.p.dot(n), gb.p.dot(n));
            let (sa_u, sb_u) = ((ga.v * n).dot(n), (gb.v * n).dot(n));
            p_l += lim.limit(sa_p, slope_p) * frac_a;
            p_r -= lim.limit(sb_p, slope_p) * frac_b;
            let (ul0, ur0) = (u_l, u_r);
            u_l = ul0 + lim.limit(sa_u, slope_u) * frac_a;
            u_r = ur0 - lim.limit(sb_u, slope_u) * frac_b;
        }
        solve_with_vertices(
            &pa.riemann_side(u_l, p_l),
            &pb.riemann_side(u_r, p_r),
            &pa.vertex,
            &pb.vertex,
        )
    }
}

impl<const D: usize> Scheme<D> for ContactSph {
    fn name(&self) -> &'static str {
        match self.config.order {
            Order::First => "contact-1",
            Order::Second => "contact-2",
        }
    }

    fn needs_gradients(&self) -> bool {
        self.config.order == Order::Second
    }

    fn needs_normalisers(&self) -> bool {
        self.config.normalise
    }

    fn rates(&self, hood: &Neighbourhood<D>, m: &[f64], out: &mut [Rate<D>]) -> RateSummary<D> {
        in_chunks(hood, out, |first, chunk| {
            self.chunk_rates(hood, m, first, chunk)
        })
    }
}

/// One end's view of a pair: the normal velocities along n (from this end to the
/// other) of this end and of the other, and the contact solution along n.
#[derive(Clone, Copy, Debug)]
struct End {
    u_me: f64,
    u_other: f64,
    u_star: f64,
    p_star: f64,
}

impl End {
    /// The same pair seen from the other end (n reversed): exact negations.
    #[inline]
    fn flipped(self) -> Self {
        Self {
            u_me: -self.u_other,
            u_other: -self.u_me,
            u_star: -self.u_star,
            p_star: self.p_star,
        }
    }
}

impl<const D: usize> PairSums<D> {
    /// Add the pair term of `me` (end `e`, n from me to the other end), with
    /// w = W' k V_other and the pair's closing time `closing_dt`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        me: &Point<D>,
        n: &Vector<D>,
        e: End,
        w: f64,
        closing_dt: f64,
        centred: bool,
        split: EnergySplit,
    ) {
        let End {
            u_me,
            u_other,
            u_star,
            p_star,
        } = e;
        self.drho += if centred {
            0.5 * (u_me - u_other) * w
        } else {
            (u_me - u_star) * w
        };
        self.dv += n * (p_star * w);
        self.de += match split {
            EnergySplit::Star => p_star * u_star * w,
            EnergySplit::Centred => p_star * 0.5 * (u_me + u_other) * w,
        };
        self.note(me.c + me.b * (u_star - u_me).abs(), closing_dt);
    }
}

impl ContactSph {
    /// Rates of particles first..first + out.len() (one pair chunk). A pair with both
    /// ends in this chunk is solved once and read from both ends; a pair reaching into
    /// another chunk is solved here and again by that chunk, in the same canonical
    /// orientation (lower index on the left), so both ends see the same bits. Which
    /// pairs are shared depends on the particle count's fixed chunking only.
    fn chunk_rates<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        m: &[f64],
        first: usize,
        out: &mut [Rate<D>],
    ) -> RateSummary<D> {
        let n_real = hood.n_real;
        let end = first + out.len();
        let normalise = self.config.normalise;
        let centred = self.config.density_rate == DensityRate::Centred;
        let split = self.config.energy;
        let mut acc = vec![PairSums::<D>::default(); out.len()];
        let mut summary = RateSummary::default();
        hood.for_each_chunk_pair(first, end, |i, j, dx, r, h, ends| {
            let n = dx / r;
            let (pi, pj) = (&hood.points[i], &hood.points[j]);
            let (u_i, u_j) = (pi.v.dot(&n), pj.v.dot(&n));
            let Contact { u_star, p_star } = self.solve(hood, i, j, &n, r, u_i, u_j);
            let mut w = WendlandC2::<D>::dw_dr(r, h);
            if normalise {
                w *= pair_factor(&hood.normalisers[i], &hood.normalisers[j], &n);
            }
            let closing_dt = PairSums::<D>::closing_time(u_i - u_j, r);
            let end_i = End {
                u_me: u_i,
                u_other: u_j,
                u_star,
                p_star,
            };
            if ends.low() {
                let wv = w * pj.vol;
                acc[i - first].add(pi, &n, end_i, wv, closing_dt, centred, split);
                if j >= n_real {
                    let side = hood.ghosts[j - n_real].side as usize;
                    let k = 2.0 * m[i] / pi.rho * w * pj.vol;
                    summary.walls.force[side] += n * (k * p_star);
                    summary.walls.power[side] += k * p_star * u_star;
                }
            }
            if ends.high() {
                let wv = w * pi.vol;
                let end_j = end_i.flipped();
                acc[j - first].add(pj, &(-n), end_j, wv, closing_dt, centred, split);
            }
        });
        for (k, (rate, a)) in out.iter_mut().zip(&acc).enumerate() {
            let i = first + k;
            let pi = &hood.points[i];
            let two_over_rho = 2.0 / pi.rho;
            rate.drho = -2.0 * pi.rho * a.drho;
            rate.dv = a.dv * two_over_rho;
            rate.de = a.de * two_over_rho;
            a.tighten(&mut summary, i, pi, rate.drho, hood.smoothing.0);
        }
        summary
    }
}
