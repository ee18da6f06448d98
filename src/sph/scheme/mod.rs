//! Schemes turn a neighbourhood into rates (drho/dt, dv/dt, dE/dt per particle). Contact
//! SPH is the method; standard SPH with Monaghan artificial viscosity is the baseline it
//! is compared with, behind the same trait, reusing the neighbourhood, the walls and the
//! integrator.

mod contact;
mod monaghan;
mod reconstruct;

pub use contact::{ContactConfig, ContactSph, DensityRate, EnergySplit, Order};
pub use monaghan::{MonaghanConfig, MonaghanForm, MonaghanSph};
pub use reconstruct::Limiter;

use super::Vector;
use super::neighbourhood::{Neighbourhood, Point};
use super::timestep::TimeScales;

/// The rates of one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate<const D: usize> {
    /// drho/dt, kg/m^D/s.
    pub drho: f64,
    /// dv/dt, m/s2.
    pub dv: Vector<D>,
    /// dE/dt (total specific energy), W/kg.
    pub de: f64,
}

impl<const D: usize> Default for Rate<D> {
    fn default() -> Self {
        Self {
            drho: 0.0,
            dv: Vector::zeros(),
            de: 0.0,
        }
    }
}

/// What the walls did to the particles in one evaluation: force (N, per unit area in
/// 1D) and power (W), indexed by [`super::boundary::Side`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallExchange<const D: usize> {
    /// Force on the particles from each wall.
    pub force: [Vector<D>; 2],
    /// Power delivered to the particles by each wall.
    pub power: [f64; 2],
}

impl<const D: usize> Default for WallExchange<D> {
    fn default() -> Self {
        Self {
            force: [Vector::zeros(); 2],
            power: [0.0; 2],
        }
    }
}

/// Everything an evaluation reports besides the rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RateSummary<const D: usize> {
    /// Raw time scales for the step rule.
    pub scales: TimeScales,
    /// Wall force and power.
    pub walls: WallExchange<D>,
}

impl<const D: usize> RateSummary<D> {
    /// Combine a later chunk's summary into this one (wall sums in chunk order).
    fn absorb(&mut self, o: &RateSummary<D>) {
        self.scales = self.scales.min(o.scales);
        for k in 0..2 {
            self.walls.force[k] += o.walls.force[k];
            self.walls.power[k] += o.walls.power[k];
        }
    }
}

/// A way of computing rates from a neighbourhood.
pub trait Scheme<const D: usize>: Send + Sync {
    /// Name for reports.
    fn name(&self) -> &'static str;
    /// Whether the neighbourhood must carry gradients.
    fn needs_gradients(&self) -> bool;
    /// Whether the neighbourhood must carry the pair normalisation tensors.
    fn needs_normalisers(&self) -> bool {
        false
    }
    /// Rates of the real particles of `hood` (masses `m`) into `out`.
    fn rates(&self, hood: &Neighbourhood<D>, m: &[f64], out: &mut [Rate<D>]) -> RateSummary<D>;
}

/// Combine per-chunk summaries in chunk order (wall sums are then the same for any
/// thread count, because the chunking is fixed).
pub fn combine<const D: usize>(partials: &[RateSummary<D>]) -> RateSummary<D> {
    let mut total = RateSummary::default();
    for p in partials {
        total.absorb(p);
    }
    total
}

/// Rates of every particle, pair chunk by pair chunk in parallel: `chunk(first, out)`
/// fills the rates of particles first..first + out.len() and returns its summary. The
/// chunking depends on the particle count alone and the summaries combine in chunk
/// order, so the result does not depend on the thread count.
fn in_chunks<const D: usize>(
    hood: &Neighbourhood<D>,
    out: &mut [Rate<D>],
    chunk: impl Fn(usize, &mut [Rate<D>]) -> RateSummary<D> + Sync,
) -> RateSummary<D> {
    combine(&hood.in_pair_chunks(out, chunk))
}

/// What every scheme sums over one particle's pairs: the rate terms (before the
/// scheme's own prefactors), the largest signal speed and the shortest pair-closing
/// time.
#[derive(Clone, Copy, Debug)]
struct PairSums<const D: usize> {
    drho: f64,
    dv: Vector<D>,
    de: f64,
    signal: f64,
    closing_dt: f64,
}

impl<const D: usize> Default for PairSums<D> {
    fn default() -> Self {
        Self {
            drho: 0.0,
            dv: Vector::zeros(),
            de: 0.0,
            signal: 0.0,
            closing_dt: f64::INFINITY,
        }
    }
}

impl<const D: usize> PairSums<D> {
    /// Note a pair's signal speed and its closing time ([`Self::closing_time`], the
    /// same for both ends, so computed once per pair).
    #[inline]
    fn note(&mut self, signal: f64, closing_dt: f64) {
        self.signal = self.signal.max(signal);
        self.closing_dt = self.closing_dt.min(closing_dt);
    }

    /// The time a pair approaching at `closing` (m/s) needs to close its distance r;
    /// infinite when it does not approach.
    #[inline]
    fn closing_time(closing: f64, r: f64) -> f64 {
        if closing > 0.0 {
            r / closing
        } else {
            f64::INFINITY
        }
    }

    /// Tighten `summary`'s time scales with particle i's (point `pi`, final density
    /// rate `drho`, smoothing `eta`): its size d / the largest signal speed (d / c with
    /// no pair), the pair-closing time, and rho / |drho/dt|. The size is the particle's
    /// own, not its smoothing size, so the CFL step does not grow with eta.
    fn tighten(&self, summary: &mut RateSummary<D>, i: usize, pi: &Point<D>, drho: f64, eta: f64) {
        let d = pi.d / eta;
        if self.signal > 0.0 {
            summary.scales.signal.tighten(d / self.signal, i);
        } else if pi.c > 0.0 {
            summary.scales.signal.tighten(d / pi.c, i);
        }
        summary.scales.pair.tighten(self.closing_dt, i);
        if drho != 0.0 {
            summary.scales.density.tighten(pi.rho / drho.abs(), i);
        }
    }
}
