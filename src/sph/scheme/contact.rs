//! Contact SPH (Parshikov & Medin, J. Comput. Phys. 180 (2002) 358; the seed paper,
//! equations 4-6; docs/method.md, "Pair equations"): every pair exchanges momentum and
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
use crate::physics::riemann::lanes::{ContactLanes, SideLanes, two_shock_lanes};
use crate::physics::riemann::solve_with_vertices;
use crate::sph::Vector;
use crate::sph::consistency::{Symmetric, pair_factor};
use crate::sph::neighbourhood::{Neighbourhood, OpenSums, PairVisitor, Point};
use crate::sph::pair_batch::{LANES, PairBatch};
use crate::sph::wide::{wide_or_portable, wide_vectors};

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

    /// The states of the pair (a, b), a < b, at the contact point, along n from a to
    /// b: (u_a, p_a, u_b, p_b) from the normal velocities `u_a`, `u_b` and the
    /// pressures, reconstructed with limited slopes at second order (unless the shock
    /// switch holds the pair at first order), as they are at first order.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn contact_states<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        a: usize,
        b: usize,
        n: &Vector<D>,
        r: f64,
        u_a: f64,
        u_b: f64,
    ) -> [f64; 4] {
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
        [u_l, p_l, u_r, p_r]
    }

    /// Every lane's pair quantities of `batch` into `s`: the unit normal, both normal
    /// velocities, the contact solution, W' (times the pair factor) and the closing
    /// time. The loops over all lanes carry no branch and no indexed load, so they
    /// vectorise; each lane's numbers are those of the pair computed alone.
    #[inline(always)]
    fn pair_lanes<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        batch: &PairBatch<D>,
        s: &mut Lanes<D>,
    ) {
        let (i, len) = (batch.i, batch.len);
        let pi = &hood.points[i];
        let normalise = self.config.normalise;
        let mut acoustic = pi.b <= 0.0;
        for k in 0..len {
            let pj = &hood.points[batch.j[k]];
            for c in 0..D {
                s.v_j[c][k] = pj.v[c];
            }
            s.right.rho[k] = pj.rho;
            s.right.p[k] = pj.p;
            s.right.b[k] = pj.b;
            s.right.du[k] = pj.vertex.du;
            s.right.dp[k] = pj.vertex.dp;
            acoustic |= pj.b <= 0.0;
            if normalise {
                s.b_j[k] = hood.normalisers[batch.j[k]];
            }
        }
        s.left.rho = [pi.rho; LANES];
        s.left.p = [pi.p; LANES];
        s.left.b = [pi.b; LANES];
        s.left.du = [pi.vertex.du; LANES];
        s.left.dp = [pi.vertex.dp; LANES];
        for k in 0..LANES {
            let n = batch.normal(k);
            let v_j = Vector::<D>::from_fn(|c, _| s.v_j[c][k]);
            for c in 0..D {
                s.n[c][k] = n[c];
            }
            s.u_i[k] = pi.v.dot(&n);
            s.u_j[k] = v_j.dot(&n);
            s.left.u[k] = s.u_i[k];
            s.right.u[k] = s.u_j[k];
            s.closing[k] = PairSums::<D>::closing_time(s.u_i[k] - s.u_j[k], batch.r[k]);
            s.w[k] = WendlandC2::<D>::dw_dr(batch.r[k], batch.h[k]);
        }
        if self.config.order == Order::Second {
            for k in 0..len {
                let n = Vector::<D>::from_fn(|c, _| s.n[c][k]);
                let [u_l, p_l, u_r, p_r] =
                    self.contact_states(hood, i, batch.j[k], &n, batch.r[k], s.u_i[k], s.u_j[k]);
                (s.left.u[k], s.left.p[k], s.right.u[k], s.right.p[k]) = (u_l, p_l, u_r, p_r);
            }
        }
        two_shock_lanes(&s.left, &s.right, &mut s.contact);
        if acoustic {
            // The solver's fallback for the lanes with a side without a Hugoniot slope.
            for k in 0..len {
                let pj = &hood.points[batch.j[k]];
                if pi.b > 0.0 && pj.b > 0.0 {
                    continue;
                }
                let c = solve_with_vertices(
                    &pi.riemann_side(s.left.u[k], s.left.p[k]),
                    &pj.riemann_side(s.right.u[k], s.right.p[k]),
                    &pi.vertex,
                    &pj.vertex,
                );
                (s.contact.u_star[k], s.contact.p_star[k]) = (c.u_star, c.p_star);
            }
        }
        if normalise {
            let b_i = hood.normalisers[i];
            for k in 0..LANES {
                let n = Vector::<D>::from_fn(|c, _| s.n[c][k]);
                s.w[k] *= pair_factor(&b_i, &s.b_j[k], &n);
            }
        }
    }
}

/// One batch's lane-by-lane quantities ([`ContactSph::pair_lanes`]).
struct Lanes<const D: usize> {
    v_j: [[f64; LANES]; D],
    b_j: [Symmetric<D>; LANES],
    n: [[f64; LANES]; D],
    u_i: [f64; LANES],
    u_j: [f64; LANES],
    left: SideLanes,
    right: SideLanes,
    contact: ContactLanes,
    w: [f64; LANES],
    closing: [f64; LANES],
}

impl<const D: usize> Default for Lanes<D> {
    fn default() -> Self {
        Self {
            v_j: [[0.0; LANES]; D],
            b_j: [Symmetric::default(); LANES],
            n: [[0.0; LANES]; D],
            u_i: [0.0; LANES],
            u_j: [0.0; LANES],
            left: SideLanes::default(),
            right: SideLanes::default(),
            contact: ContactLanes::default(),
            w: [0.0; LANES],
            closing: [0.0; LANES],
        }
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
        let wide = wide_vectors();
        in_chunks(hood, out, |first, chunk| {
            wide_or_portable!(
                wide,
                self.chunk_rates_wide(hood, m, first, chunk),
                self.chunk_rates(hood, m, first, chunk)
            )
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
    /// [`Self::chunk_rates`] compiled for AVX2 ([`crate::sph::wide`]): the same bits.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
    fn chunk_rates_wide<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        m: &[f64],
        first: usize,
        out: &mut [Rate<D>],
    ) -> RateSummary<D> {
        self.chunk_rates(hood, m, first, out)
    }

    /// Rates of particles first..first + out.len() (one pair chunk). A pair with both
    /// ends in this chunk is solved once and read from both ends; a pair reaching into
    /// another chunk is solved here and again by that chunk, in the same canonical
    /// orientation (lower index on the left), so both ends see the same bits. Which
    /// pairs are shared depends on the particle count's fixed chunking only. The pairs
    /// come in batches of one particle's list ([`PairBatch`]), solved lane by lane, and
    /// their terms are added to the sums in pair order. Inlined into its callers, so
    /// [`Self::chunk_rates_wide`] compiles it for AVX2.
    #[inline(always)]
    fn chunk_rates<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        m: &[f64],
        first: usize,
        out: &mut [Rate<D>],
    ) -> RateSummary<D> {
        let mut visitor = RatesVisitor {
            scheme: self,
            hood,
            m,
            centred: self.config.density_rate == DensityRate::Centred,
            acc: hood.open_sums::<PairSums<D>>(first, out.len()),
            summary: RateSummary::default(),
            lanes: Box::default(),
            first,
            out,
        };
        hood.for_each_chunk_batch(first, first + visitor.out.len(), &mut visitor);
        visitor.summary
    }
}

/// The rate sums of one pair chunk ([`ContactSph::chunk_rates`]).
struct RatesVisitor<'a, const D: usize> {
    scheme: &'a ContactSph,
    hood: &'a Neighbourhood<D>,
    m: &'a [f64],
    centred: bool,
    acc: OpenSums<PairSums<D>>,
    summary: RateSummary<D>,
    lanes: Box<Lanes<D>>,
    first: usize,
    out: &'a mut [Rate<D>],
}

impl<const D: usize> PairVisitor<D> for RatesVisitor<'_, D> {
    #[inline(always)]
    fn batch(&mut self, batch: &PairBatch<D>) {
        let (hood, centred, split) = (self.hood, self.centred, self.scheme.config.energy);
        let s = &mut self.lanes;
        self.scheme.pair_lanes(hood, batch, s);
        let i = batch.i;
        let pi = &hood.points[i];
        // The lower end's sums stay local over the batch (j > i: no lane touches them).
        let mut low = *self.acc.at(i);
        for k in 0..batch.len {
            let j = batch.j[k];
            let pj = &hood.points[j];
            let n = Vector::<D>::from_fn(|c, _| s.n[c][k]);
            let (u_star, p_star) = (s.contact.u_star[k], s.contact.p_star[k]);
            let (w, closing_dt) = (s.w[k], s.closing[k]);
            let end_i = End {
                u_me: s.u_i[k],
                u_other: s.u_j[k],
                u_star,
                p_star,
            };
            let ends = batch.ends[k];
            if ends.low() {
                let wv = w * pj.vol;
                low.add(pi, &n, end_i, wv, closing_dt, centred, split);
                if j >= hood.n_real {
                    let side = hood.ghosts[j - hood.n_real].side as usize;
                    let weight = 2.0 * self.m[i] / pi.rho * w * pj.vol;
                    self.summary.walls.force[side] += n * (weight * p_star);
                    self.summary.walls.power[side] += weight * p_star * u_star;
                }
            }
            if ends.high() {
                let wv = w * pi.vol;
                let end_j = end_i.flipped();
                self.acc
                    .at(j)
                    .add(pj, &(-n), end_j, wv, closing_dt, centred, split);
            }
        }
        *self.acc.at(i) = low;
    }

    #[inline(always)]
    fn done(&mut self, i: usize) {
        let a = self.acc.take(i);
        let pi = &self.hood.points[i];
        let rate = &mut self.out[i - self.first];
        let two_over_rho = 2.0 / pi.rho;
        rate.drho = -2.0 * pi.rho * a.drho;
        rate.dv = a.dv * two_over_rho;
        rate.de = a.de * two_over_rho;
        a.tighten(&mut self.summary, i, pi, rate.drho, self.hood.smoothing.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::GruneisenForm;
    use crate::physics::material::Material;
    use crate::physics::riemann::RiemannSide;
    use crate::sph::domain::{Axis, Domain, Wall};
    use crate::sph::lattice::{Initial, Lattice};
    use crate::sph::particles::Materials;

    /// The batched pass against a brute-force pair loop written from the pair equations
    /// alone: every pair within support found by testing all points, each solved in the
    /// canonical orientation, summed in any order. On a jittered 3D lattice between a
    /// fixed and a moving wall (ghost pairs), water and a material with no Hugoniot
    /// slope (s = 0: the acoustic fallback lanes), shocked and sheared velocities, both
    /// orders of the density rate and energy split. Agreement to 1e-12 of each rate's
    /// scale (the sums run in another order).
    #[test]
    fn batched_rates_match_a_brute_force_pair_loop() {
        let materials = Materials(vec![
            Material::water(),
            Material::mie_gruneisen("stiff", 3000.0, 4000.0, 0.0, 1.5, GruneisenForm::GammaRho),
        ]);
        let lattice = Lattice::<3> {
            spacing: 1.0,
            lo: Vector::zeros(),
            counts: [14, 6, 6],
        };
        let mut parts = lattice
            .fill(&materials, |x| {
                let material = u8::from((x[0] + x[1]) as i64 % 5 == 0);
                Initial {
                    material,
                    rho: [1000.0, 3000.0][material as usize] * (1.0 + 0.03 * (x[0] * 1.3).sin()),
                    p: 1e8 * (x[2] * 0.9).sin().abs(),
                    v: Vector::<3>::new(
                        -300.0 * (x[0] * 0.4).cos(),
                        50.0 * x[1].sin(),
                        20.0 * x[0].cos(),
                    ),
                }
            })
            .unwrap();
        for i in 0..parts.len() {
            let x = parts.x[i];
            parts.x[i] +=
                Vector::<3>::new(0.08 * (x[1] * 1.7).sin(), 0.05 * (x[0] * 0.7).cos(), 0.0);
            // Densities off the lattice's, so the volumes m / rho differ.
            parts.rho[i] *= 1.0 + 0.04 * (x[1] * 2.3 + x[2]).sin();
        }
        let per = Axis::Periodic {
            lo: 0.0,
            length: 6.0,
        };
        let domain = Domain {
            axes: [
                Axis::Walls {
                    lo: Some(Wall::fixed(-0.5)),
                    hi: Some(Wall {
                        x0: 13.8,
                        velocity: -400.0,
                    }),
                },
                per,
                per,
            ],
        };
        let mut hood = Neighbourhood::<3>::default();
        hood.build(&parts, &materials, &domain, 0.0).unwrap();
        hood.compute_normalisers();
        let n = hood.n_real;
        assert!(hood.points.len() > n, "no ghosts");
        for (centred, split) in [
            (DensityRate::Centred, EnergySplit::Star),
            (DensityRate::Contact, EnergySplit::Centred),
        ] {
            let scheme = ContactSph::new(ContactConfig {
                density_rate: centred,
                energy: split,
                ..ContactConfig::default()
            });
            let mut got = vec![Rate::<3>::default(); n];
            Scheme::<3>::rates(&scheme, &hood, &parts.m, &mut got);
            let mut acoustic_pairs = 0;
            for (i, g) in got.iter().enumerate() {
                let pi = &hood.points[i];
                let (mut drho, mut dv, mut de) = (0.0, Vector::<3>::zeros(), 0.0);
                for j in 0..hood.points.len() {
                    let pj = &hood.points[j];
                    let dx = hood.grid.displacement(&pi.x, &pj.x);
                    let r = dx.norm();
                    let h = 0.5 * (pi.d + pj.d);
                    if j == i || r >= WendlandC2::<3>::support(h) {
                        continue;
                    }
                    // Canonical orientation: the lower index on the left.
                    let (a, b, sign) = if i < j { (pi, pj, 1.0) } else { (pj, pi, -1.0) };
                    let nab = dx / r * sign;
                    let side = |p: &Point<3>| RiemannSide {
                        rho: p.rho,
                        u: p.v.dot(&nab),
                        p: p.p,
                        a: p.c,
                        b: p.b,
                    };
                    acoustic_pairs += usize::from(a.b <= 0.0 || b.b <= 0.0);
                    let c = solve_with_vertices(&side(a), &side(b), &a.vertex, &b.vertex);
                    // Seen from i, along n from i to j.
                    let (u_star, n) = (c.u_star * sign, dx / r);
                    let (u_i, u_j) = (pi.v.dot(&n), pj.v.dot(&n));
                    let k = pair_factor(&hood.normalisers[i], &hood.normalisers[j], &n);
                    let w = WendlandC2::<3>::dw_dr(r, h) * k * pj.vol;
                    drho += match centred {
                        DensityRate::Centred => 0.5 * (u_i - u_j) * w,
                        DensityRate::Contact => (u_i - u_star) * w,
                    };
                    dv += n * (c.p_star * w);
                    de += match split {
                        EnergySplit::Star => c.p_star * u_star * w,
                        EnergySplit::Centred => c.p_star * 0.5 * (u_i + u_j) * w,
                    };
                }
                let want = Rate {
                    drho: -2.0 * pi.rho * drho,
                    dv: dv * (2.0 / pi.rho),
                    de: de * (2.0 / pi.rho),
                };
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                let dv_scale = want.dv.norm().max(g.dv.norm()) + 1e6;
                assert!(
                    close(g.drho, want.drho, want.drho.abs() + 1e6),
                    "drho {i}: {} vs {}",
                    g.drho,
                    want.drho
                );
                assert!(
                    (g.dv - want.dv).norm() <= 1e-12 * dv_scale,
                    "dv {i}: {} vs {}",
                    g.dv,
                    want.dv
                );
                assert!(
                    close(g.de, want.de, want.de.abs() + 1e9),
                    "de {i}: {} vs {}",
                    g.de,
                    want.de
                );
            }
            assert!(acoustic_pairs > 100, "only {acoustic_pairs} acoustic pairs");
        }
    }
}
