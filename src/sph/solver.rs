//! Time integration: SSP-RK2 (Heun, the default) or forward Euler with the Pade
//! density update rho_new = rho (2 - eps) / (2 + eps), eps = -dt (drho/dt) / rho
//! (docs/method.md, "Time integration"). The solver owns the scratch (neighbourhood,
//! rates, the saved stage state); the caller owns the [`State`], which is all a
//! checkpoint needs, so a resumed run repeats an uninterrupted one bit for bit.

use std::ops::ControlFlow;
use std::time::Instant;

use super::domain::{Axis, Domain};
use super::guard::{Failure, ParticleFailure, PhysicsError};
use super::neighbourhood::{Neighbourhood, Smoothing, check_state};
use super::particles::{Materials, State};
use super::scheme::{Rate, RateSummary, Scheme, WallExchange};
use super::timestep::{Choice, TimeStepRule};
use super::{CHUNK, Vector};
use rayon::prelude::*;

/// The time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Strong-stability-preserving RK2 (Heun): two evaluations per step.
    #[default]
    SspRk2,
    /// Forward Euler on v and E with the Pade density update: one evaluation per step.
    EulerPade,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport<const D: usize> {
    /// Step number just completed.
    pub step: u64,
    /// Time after the step, s.
    pub t: f64,
    /// The step taken, s.
    pub dt: f64,
    /// What limited it.
    pub choice: Choice,
    /// Impulse (N s) and work (J) delivered by each wall during the step, consistent
    /// with the integrator's own weights.
    pub walls: WallExchange<D>,
}

/// Receives every completed step: histories, snapshots, checkpoints, progress.
pub trait Observer<const D: usize> {
    /// Called after each step; `Break` stops the run after this step.
    fn after_step(&mut self, state: &State<D>, report: &StepReport<D>) -> ControlFlow<()>;
}

/// An observer that watches nothing.
pub struct NoObserver;

impl<const D: usize> Observer<D> for NoObserver {
    fn after_step(&mut self, _: &State<D>, _: &StepReport<D>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The target time was reached exactly.
    Reached,
    /// The observer asked to stop.
    Stopped,
}

/// Wall-clock seconds spent in each part of the evaluations, and how many of them
/// built the neighbour lists afresh (for the benchmark and the impact's log; never
/// part of any result).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Derived state, ghosts and cell lists.
    pub neighbour_search: f64,
    /// Pair normalisation and gradients.
    pub normalisation: f64,
    /// The scheme's pair loop.
    pub pair_loop: f64,
    /// Periodic wrap and the end-of-step guard.
    pub update: f64,
    /// Rate evaluations.
    pub evaluations: u64,
    /// Of those, the ones that built the neighbour lists afresh.
    pub list_builds: u64,
}

/// Saved stage-start state (RK2).
#[derive(Debug, Default)]
struct Saved<const D: usize> {
    x: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    rho: Vec<f64>,
    e_tot: Vec<f64>,
}

/// Advances a [`State`] in time.
pub struct Solver<const D: usize> {
    /// Material table indexed by particle material ids.
    pub materials: Materials,
    /// Boundaries.
    pub domain: Domain<D>,
    /// The rates.
    pub scheme: Box<dyn Scheme<D>>,
    /// The integrator.
    pub integrator: Integrator,
    /// The time-step rule.
    pub rule: TimeStepRule,
    hood: Neighbourhood<D>,
    rates: Vec<Rate<D>>,
    saved: Saved<D>,
    /// Where the time went.
    pub timings: Timings,
}

impl<const D: usize> Solver<D> {
    /// A solver; fails when the domain is not supported.
    pub fn new(
        materials: Materials,
        domain: Domain<D>,
        scheme: Box<dyn Scheme<D>>,
        integrator: Integrator,
        rule: TimeStepRule,
    ) -> Result<Self, String> {
        domain.validate()?;
        if !(rule.cfl > 0.0 && rule.cfl <= 1.0) {
            return Err(format!("CFL number {} must lie in (0, 1]", rule.cfl));
        }
        Ok(Self {
            materials,
            domain,
            scheme,
            integrator,
            rule,
            hood: Neighbourhood::default(),
            rates: Vec::new(),
            saved: Saved::default(),
            timings: Timings::default(),
        })
    }

    /// The same solver with smoothing length eta times the particle size (default 1).
    pub fn with_smoothing(mut self, eta: Smoothing) -> Self {
        self.hood.smoothing = eta;
        self
    }

    fn locate(&self, state: &State<D>, (particle, failure): ParticleFailure) -> PhysicsError {
        let known = particle < state.particles.len() && !matches!(failure, Failure::Neighbours(_));
        PhysicsError {
            step: state.step + 1,
            time: state.t,
            particle: known.then_some(particle),
            material: known.then(|| {
                self.materials
                    .get(state.particles.material[particle])
                    .name
                    .clone()
            }),
            failure,
        }
    }

    /// Evaluate the rates of `state` at time t into the solver's rate buffer. The
    /// neighbour lists are kept from one evaluation to the next while they provably
    /// hold every pair within support ([`Neighbourhood::refresh`]); the passes see
    /// those pairs alone, so the rates are the same whichever build the lists come
    /// from. The pair normalisation is recomputed at every evaluation: keeping it over
    /// a step's two stages moved the wall-shock pressure by 0.25 %.
    fn evaluate(&mut self, state: &State<D>, t: f64) -> Result<RateSummary<D>, PhysicsError> {
        let parts = &state.particles;
        let clock = Instant::now();
        let kept = self
            .hood
            .refresh(parts, &self.materials, &self.domain, t)
            .map_err(|f| self.locate(state, f))?;
        self.timings.evaluations += 1;
        self.timings.list_builds += u64::from(!kept);
        let built = Instant::now();
        if self.scheme.needs_gradients() {
            self.hood.compute_gradients();
        }
        if self.scheme.needs_normalisers() {
            self.hood.compute_normalisers();
        }
        let prepared = Instant::now();
        self.rates.resize(parts.len(), Rate::default());
        let summary = self.scheme.rates(&self.hood, &parts.m, &mut self.rates);
        self.timings.neighbour_search += (built - clock).as_secs_f64();
        self.timings.normalisation += (prepared - built).as_secs_f64();
        self.timings.pair_loop += prepared.elapsed().as_secs_f64();
        Ok(summary)
    }

    /// The rates of `state` as it is (diagnostics and tests).
    pub fn rates(
        &mut self,
        state: &State<D>,
    ) -> Result<(&[Rate<D>], RateSummary<D>), PhysicsError> {
        let s = self.evaluate(state, state.t)?;
        Ok((&self.rates, s))
    }

    /// Take one step, never past `t_limit` (s). Landing on it sets t exactly. When the
    /// step fails, the error names the step and its start time; with SSP-RK2 the state
    /// is put back as it was at that time, with Euler/Pade it holds the failed update.
    pub fn step(
        &mut self,
        state: &mut State<D>,
        t_limit: f64,
    ) -> Result<StepReport<D>, PhysicsError> {
        let t0 = state.t;
        let s0 = self.evaluate(state, t0)?;
        let mut choice = self.rule.choose(&s0.scales);
        let floor = self.rule.floor(&s0.scales);
        if choice.dt < floor {
            let particle = choice.particle;
            let failure = Failure::TimeStepCollapse {
                dt: choice.dt,
                floor,
                limiter: choice.limiter,
            };
            return Err(self.locate(state, (particle, failure)));
        }
        let remaining = t_limit - t0;
        let lands = choice.dt >= remaining;
        if lands {
            choice.dt = remaining;
        }
        let dt = choice.dt;
        let mut walls = WallExchange::default();
        match self.integrator {
            Integrator::EulerPade => {
                euler_pade(state, &self.rates, dt);
                for k in 0..2 {
                    walls.force[k] = s0.walls.force[k] * dt;
                    walls.power[k] = s0.walls.power[k] * dt;
                }
            }
            Integrator::SspRk2 => {
                self.save(state);
                euler(state, &self.rates, dt);
                let mid = State {
                    particles: std::mem::take(&mut state.particles),
                    t: t0 + dt,
                    step: state.step,
                };
                let s1 = self.evaluate(&mid, t0 + dt);
                state.particles = mid.particles;
                let s1 = s1.map_err(|mut e| {
                    // The error belongs to the step that starts at t0; so does the state.
                    e.time = t0;
                    self.restore(state);
                    e
                })?;
                self.heun_combine(state, dt);
                for k in 0..2 {
                    walls.force[k] = (s0.walls.force[k] + s1.walls.force[k]) * (0.5 * dt);
                    walls.power[k] = (s0.walls.power[k] + s1.walls.power[k]) * (0.5 * dt);
                }
            }
        }
        let clock = Instant::now();
        state.t = if lands { t_limit } else { t0 + dt };
        self.wrap_periodic(state);
        if let Err(f) = check_state(&state.particles, &self.materials, &self.domain, state.t) {
            let mut e = self.locate(state, f);
            e.time = t0;
            if self.integrator == Integrator::SspRk2 {
                self.restore(state);
                state.t = t0;
            }
            return Err(e);
        }
        state.step += 1;
        self.timings.update += clock.elapsed().as_secs_f64();
        Ok(StepReport {
            step: state.step,
            t: state.t,
            dt,
            choice,
            walls,
        })
    }

    /// Step until `t_target` (s), telling `observer` after every step.
    pub fn advance_to(
        &mut self,
        state: &mut State<D>,
        t_target: f64,
        observer: &mut dyn Observer<D>,
    ) -> Result<Outcome, PhysicsError> {
        while state.t < t_target {
            let report = self.step(state, t_target)?;
            if observer.after_step(state, &report).is_break() {
                return Ok(Outcome::Stopped);
            }
        }
        Ok(Outcome::Reached)
    }

    fn save(&mut self, state: &State<D>) {
        let p = &state.particles;
        self.saved.x.clone_from(&p.x);
        self.saved.v.clone_from(&p.v);
        self.saved.rho.clone_from(&p.rho);
        self.saved.e_tot.clone_from(&p.e_tot);
    }

    fn restore(&self, state: &mut State<D>) {
        let p = &mut state.particles;
        p.x.clone_from(&self.saved.x);
        p.v.clone_from(&self.saved.v);
        p.rho.clone_from(&self.saved.rho);
        p.e_tot.clone_from(&self.saved.e_tot);
    }

    /// y = (y0 + y1 + dt f(y1)) / 2, with y1 in `state` and f(y1) in the rate buffer.
    fn heun_combine(&self, state: &mut State<D>, dt: f64) {
        let (s, rates) = (&self.saved, &self.rates);
        update_each(state, |i, x, v, rho, e| {
            let r = &rates[i];
            *x = (s.x[i] + *x + *v * dt) * 0.5;
            *v = (s.v[i] + *v + r.dv * dt) * 0.5;
            *rho = 0.5 * (s.rho[i] + *rho + r.drho * dt);
            *e = 0.5 * (s.e_tot[i] + *e + r.de * dt);
        });
    }

    fn wrap_periodic(&self, state: &mut State<D>) {
        for k in 0..D {
            if let Axis::Periodic { lo, length } = self.domain.axes[k] {
                for x in state.particles.x.iter_mut() {
                    if x[k] < lo || x[k] >= lo + length {
                        x[k] = lo + (x[k] - lo).rem_euclid(length);
                    }
                }
            }
        }
    }

    /// Bytes of scratch the solver holds, by part.
    pub fn scratch_parts(&self) -> Vec<(&'static str, usize)> {
        let s = &self.saved;
        let mut parts = self.hood.byte_parts().to_vec();
        parts.push((
            "rates",
            self.rates.capacity() * std::mem::size_of::<Rate<D>>(),
        ));
        parts.push((
            "saved stage",
            (s.x.capacity() + s.v.capacity()) * std::mem::size_of::<Vector<D>>()
                + (s.rho.capacity() + s.e_tot.capacity()) * 8,
        ));
        parts
    }
}

/// Apply `f(i, x, v, rho, e_tot)` to every particle, in parallel over fixed chunks.
fn update_each<const D: usize>(
    state: &mut State<D>,
    f: impl Fn(usize, &mut Vector<D>, &mut Vector<D>, &mut f64, &mut f64) + Sync,
) {
    let p = &mut state.particles;
    p.x.par_chunks_mut(CHUNK)
        .zip(p.v.par_chunks_mut(CHUNK))
        .zip(p.rho.par_chunks_mut(CHUNK))
        .zip(p.e_tot.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (((x, v), rho), e))| {
            for k in 0..x.len() {
                f(c * CHUNK + k, &mut x[k], &mut v[k], &mut rho[k], &mut e[k]);
            }
        });
}

/// y1 = y0 + dt f(y0) for every variable (the first RK2 stage).
fn euler<const D: usize>(state: &mut State<D>, rates: &[Rate<D>], dt: f64) {
    update_each(state, |i, x, v, rho, e| {
        let r = &rates[i];
        *x += *v * dt;
        *v += r.dv * dt;
        *rho += r.drho * dt;
        *e += r.de * dt;
    });
}

/// Forward Euler on x, v, E; Pade on rho.
fn euler_pade<const D: usize>(state: &mut State<D>, rates: &[Rate<D>], dt: f64) {
    update_each(state, |i, x, v, rho, e| {
        let r = &rates[i];
        *x += *v * dt;
        *v += r.dv * dt;
        let eps = -dt * r.drho / *rho;
        *rho *= (2.0 - eps) / (2.0 + eps);
        *e += r.de * dt;
    });
}
