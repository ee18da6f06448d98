//! Standard SPH with Monaghan artificial viscosity: the baseline most SPH codes would run
//! on this problem, behind the same trait as contact SPH, with the same EOS, kernel,
//! smoothing length h_ij = (d_i + d_j) / 2, pair normalisation, mirror-ghost walls and
//! integrator, so the two compare on the same particles and the same time-step rule.
//!
//! With grad_i W_ij = -W' k_ij n (n the unit vector from i to j, k_ij the pair factor of
//! [`crate::sph::consistency`]) and the viscosity Pi_ij below, two forms:
//!
//! [`MonaghanForm::Volume`] (the default), the volume-weighted form of multiphase SPH (e.g.
//! Colagrossi & Landrini, J. Comput. Phys. 191 (2003) 448), V_j = m_j / rho_j:
//!
//!   drho_i/dt = rho_i sum_j V_j (v_i - v_j) . grad_i W_ij
//!   dv_i/dt   = -sum_j m_j ((P_i + P_j) / (rho_i rho_j) + Pi_ij) grad_i W_ij
//!   dE_i/dt   = -sum_j m_j ((P_i + P_j) / (rho_i rho_j) + Pi_ij)
//!                          (v_i + v_j) / 2 . grad_i W_ij
//!
//! [`MonaghanForm::Standard`], the textbook single-phase form (Monaghan, Annu. Rev. Astron.
//! Astrophys. 30 (1992) 543):
//!
//!   drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij
//!   dv_i/dt   = -sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij
//!   dE_i/dt   = -sum_j m_j (P_i / rho_i^2 v_j + P_j / rho_j^2 v_i
//!                           + Pi_ij (v_i + v_j) / 2) . grad_i W_ij
//!
//! Each dE_i/dt is du_i/dt + v_i . dv_i/dt with the form's usual du_i/dt (sum_j m_j
//! (P_i / rho_i^2 + Pi_ij / 2) v_ij . grad_i W_ij for the standard form, the same with
//! (P_i + P_j) / (2 rho_i rho_j) for the volume form), written for the total specific
//! energy E that [`crate::sph::particles::Particles`] integrates so that the pair term is
//! antisymmetric: m_i dE_i + m_j dE_j = 0 pair by pair, as for momentum.
//!
//! Why the volume form is the default: the particles are contact SPH's, one lattice
//! spacing in every material, so masses jump with density (19.3 : 1 gold/water, 8 : 1 in
//! Sod's tube). The standard form's m_j-weighted continuity equation then overstates the
//! divergence seen by a light particle next to heavy ones by their mass ratio, and its
//! P_i / rho_i^2 term pushes it off a heavy neighbour as if its own pressure were that
//! ratio higher: in Sod's tube on the equal-spacing lattice the first light particle
//! expands to rho = 0.0003 (from 0.125) by t = 0.014 and the step collapses
//! (tests/baseline.rs). On equal-mass particles the standard form is fine. The volume
//! form weights by volume, like contact SPH: a uniform pressure at rest is an equilibrium
//! across any density jump, and it is contact SPH's pair equations with (u*, P*)
//! replaced by the pair means plus the viscosity, so the comparison isolates the
//! Riemann solver against artificial viscosity.
//!
//! Viscosity, for approaching pairs (v_ij . r_ij < 0) only, r_ij = x_i - x_j:
//!
//!   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
//!   mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2 h_ij^2),  eta^2 = 0.01,
//!
//! with c_ij and rho_ij the pair means (Monaghan 1992). Every pair scalar is
//! symmetric in i and j to the bit, so both ends of a pair see the same Pi_ij wherever
//! it is evaluated.
//!
//! Signal speed for the CFL limit (Monaghan, J. Comput. Phys. 136 (1997) 298):
//! v_sig,ij = c_i + c_j - 3 w_ij, w_ij = min(0, v_ij . r_ij / r_ij); the time scale of
//! particle i is d_i / max_j v_sig,ij, the same length and CFL number as contact SPH
//! (whose signal at rest is c_i, so at rest this rule takes half contact's step). The
//! pair-closing and density limits are the same as contact's.

use super::{PairSums, Rate, RateSummary, Scheme, in_chunks};
use crate::physics::kernel::WendlandC2;
use crate::sph::Vector;
use crate::sph::consistency::pair_factor;
use crate::sph::neighbourhood::{Neighbourhood, Point};

/// eta^2 of mu_ij: keeps mu finite for close pairs.
pub const ETA2: f64 = 0.01;

/// How the pair terms are weighted (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MonaghanForm {
    /// By volume: continuity rho_i V_j, pressure (P_i + P_j) / (rho_i rho_j). Consistent
    /// across the density jumps of equal-volume particles; the default.
    #[default]
    Volume,
    /// By mass: continuity m_j, pressure P_i / rho_i^2 + P_j / rho_j^2 (the textbook
    /// single-phase form; fails at a jump in both density and pressure on equal-volume
    /// particles).
    Standard,
}

/// Options of the Monaghan scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonaghanConfig {
    /// Volume or standard (mass) weighting.
    pub form: MonaghanForm,
    /// Linear (bulk) viscosity coefficient; the usual 1.
    pub alpha: f64,
    /// Quadratic (von Neumann-Richtmyer) coefficient, against interpenetration in strong
    /// shocks; the usual 2.
    pub beta: f64,
    /// Scale W' by the symmetric pair factor k_ij, as contact SPH does by default, so
    /// both schemes see the same kernel gradients (fair comparison).
    pub normalise: bool,
}

impl Default for MonaghanConfig {
    fn default() -> Self {
        Self {
            form: MonaghanForm::Volume,
            alpha: 1.0,
            beta: 2.0,
            normalise: true,
        }
    }
}

/// Standard SPH with Monaghan artificial viscosity.
#[derive(Clone, Copy, Debug, Default)]
pub struct MonaghanSph {
    /// Options.
    pub config: MonaghanConfig,
}

impl MonaghanSph {
    /// A Monaghan scheme with these options.
    pub fn new(config: MonaghanConfig) -> Self {
        Self { config }
    }

    /// Pi_ij of a pair with v_ij . r_ij = `vr` (0 unless approaching).
    #[inline]
    fn viscosity<const D: usize>(
        &self,
        pi: &Point<D>,
        pj: &Point<D>,
        vr: f64,
        r: f64,
        h: f64,
    ) -> f64 {
        if vr >= 0.0 {
            return 0.0;
        }
        let mu = h * vr / (r * r + ETA2 * h * h);
        let c = 0.5 * (pi.c + pj.c);
        let rho = 0.5 * (pi.rho + pj.rho);
        (-self.config.alpha * c * mu + self.config.beta * mu * mu) / rho
    }
}

impl<const D: usize> Scheme<D> for MonaghanSph {
    fn name(&self) -> &'static str {
        match self.config.form {
            MonaghanForm::Volume => "monaghan",
            MonaghanForm::Standard => "monaghan-standard",
        }
    }

    fn needs_gradients(&self) -> bool {
        false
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

/// The symmetric scalars of one pair, as both ends use them.
#[derive(Clone, Copy, Debug)]
struct Pair {
    /// W' k_ij (<= 0), 1/m^(D+1).
    w: f64,
    /// The pressure term plus Pi_ij: (P_i + P_j) / (rho_i rho_j) or P_i / rho_i^2 +
    /// P_j / rho_j^2, J m^D / kg^2.
    force: f64,
    /// Pi_ij.
    visc: f64,
    /// Monaghan's signal speed, m/s.
    signal: f64,
}

/// One end's contributions: (drho, dv, dE) of `me` from `other` of mass `m_other`, n from
/// me to other. grad_me W = -w n, so each term below is the module doc's with that
/// substitution.
#[inline]
fn terms<const D: usize>(
    form: MonaghanForm,
    me: &Point<D>,
    other: &Point<D>,
    n: &Vector<D>,
    m_other: f64,
    pair: &Pair,
) -> (f64, Vector<D>, f64) {
    let u_me = me.v.dot(n);
    let u_other = other.v.dot(n);
    let mw = m_other * pair.w;
    let dv = n * (mw * pair.force);
    match form {
        MonaghanForm::Volume => {
            let drho = -me.rho * other.vol * pair.w * (u_me - u_other);
            let de = mw * pair.force * (0.5 * (u_me + u_other));
            (drho, dv, de)
        }
        MonaghanForm::Standard => {
            let drho = -mw * (u_me - u_other);
            let de = mw
                * (me.p / (me.rho * me.rho) * u_other
                    + other.p / (other.rho * other.rho) * u_me
                    + 0.5 * pair.visc * (u_me + u_other));
            (drho, dv, de)
        }
    }
}

impl<const D: usize> PairSums<D> {
    /// Add one end's (drho, dv, dE) terms and the pair's limits.
    #[inline]
    fn add_terms(&mut self, t: (f64, Vector<D>, f64), signal: f64, closing_dt: f64) {
        self.drho += t.0;
        self.dv += t.1;
        self.de += t.2;
        self.note(signal, closing_dt);
    }
}

impl MonaghanSph {
    /// The pair scalars of (i, j) at separation dx = x_j - x_i.
    #[inline]
    fn pair<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        i: usize,
        j: usize,
        n: &Vector<D>,
        r: f64,
        h: f64,
    ) -> Pair {
        let (pi, pj) = (&hood.points[i], &hood.points[j]);
        // v_ij . r_ij with r_ij = x_i - x_j = -r n: the same bits from either end.
        let vr = -(pi.v - pj.v).dot(n) * r;
        let visc = self.viscosity(pi, pj, vr, r, h);
        let mut w = WendlandC2::<D>::dw_dr(r, h);
        if self.config.normalise {
            w *= pair_factor(&hood.normalisers[i], &hood.normalisers[j], n);
        }
        let w_ij = (vr / r).min(0.0);
        Pair {
            w,
            force: visc
                + match self.config.form {
                    MonaghanForm::Volume => (pi.p + pj.p) / (pi.rho * pj.rho),
                    MonaghanForm::Standard => pi.p / (pi.rho * pi.rho) + pj.p / (pj.rho * pj.rho),
                },
            visc,
            signal: pi.c + pj.c - 3.0 * w_ij,
        }
    }

    /// Rates of particles first..first + out.len() (one pair chunk). A pair with both
    /// ends in this chunk is evaluated once and read from both ends; a pair reaching
    /// into another chunk is evaluated here and again by that chunk, from symmetric
    /// scalars, so both ends see the same bits. Sums run in the fixed pair order of
    /// [`Neighbourhood::for_each_chunk_pair`].
    fn chunk_rates<const D: usize>(
        &self,
        hood: &Neighbourhood<D>,
        m: &[f64],
        first: usize,
        out: &mut [Rate<D>],
    ) -> RateSummary<D> {
        let n_real = hood.n_real;
        let end = first + out.len();
        let mut acc = vec![PairSums::<D>::default(); out.len()];
        let mut summary = RateSummary::default();
        hood.for_each_chunk_pair(first, end, |i, j, dx, r, h, ends| {
            let n = dx / r;
            let pair = self.pair(hood, i, j, &n, r, h);
            let (pi, pj) = (&hood.points[i], &hood.points[j]);
            let closing_dt = PairSums::<D>::closing_time(pi.v.dot(&n) - pj.v.dot(&n), r);
            if ends.low() {
                let mine = terms(self.config.form, pi, pj, &n, m_of(m, hood, j), &pair);
                acc[i - first].add_terms(mine, pair.signal, closing_dt);
                if j >= n_real {
                    let side = hood.ghosts[j - n_real].side as usize;
                    summary.walls.force[side] += mine.1 * m[i];
                    summary.walls.power[side] += mine.2 * m[i];
                }
            }
            if ends.high() {
                let theirs = terms(self.config.form, pj, pi, &(-n), m[i], &pair);
                acc[j - first].add_terms(theirs, pair.signal, closing_dt);
            }
        });
        for (k, (rate, a)) in out.iter_mut().zip(&acc).enumerate() {
            let i = first + k;
            let pi = &hood.points[i];
            rate.drho = a.drho;
            rate.dv = a.dv;
            rate.de = a.de;
            a.tighten(&mut summary, i, pi, rate.drho, hood.smoothing.0);
        }
        summary
    }
}

/// Mass of point j: a real particle's own, a ghost's its source's.
#[inline]
fn m_of<const D: usize>(m: &[f64], hood: &Neighbourhood<D>, j: usize) -> f64 {
    if j < hood.n_real {
        m[j]
    } else {
        m[hood.ghosts[j - hood.n_real].source as usize]
    }
}
