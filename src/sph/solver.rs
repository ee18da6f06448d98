//! Time integration: SSP-RK2 (Heun, the default), the kick-drift-kick leapfrog with
//! one rate evaluation a step, or forward Euler with the Pade density update
//! rho_new = rho (2 - eps) / (2 + eps), eps = -dt (drho/dt) / rho (docs/method.md,
//! "Time integration"). The solver owns the scratch (neighbourhood, rates, the saved
//! stage state); the caller owns the [`State`], which with the leapfrog's carried
//! rates ([`Solver::carried`]) is all a checkpoint needs, so a resumed run repeats an
//! uninterrupted one bit for bit.

use std::ops::ControlFlow;
use std::time::Instant;

use super::domain::{Axis, Domain};
use super::guard::{Failure, ParticleFailure, PhysicsError};
use super::neighbourhood::{Neighbourhood, Smoothing, check_state};
use super::particles::{Materials, State};
use super::scheme::{Rate, RateSummary, Scheme, WallExchange};
use super::timestep::{Choice, Limit, TimeScales, TimeStepRule};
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
    /// Kick-drift-kick leapfrog: one evaluation per step. The step moves x by
    /// v dt + a dt^2 / 2, evaluates the rates there with v, rho and E predicted by
    /// Euler, and corrects v, rho and E with the mean of the two rates (Heun's update,
    /// with the second evaluation where the step ends); those rates start the next
    /// step instead of a fresh evaluation. Second order, as SSP-RK2.
    Leapfrog,
}

/// The rates a leapfrog step ends with, which start the next step: evaluated where
/// the step's positions end, with its predicted velocity, density and energy.
#[derive(Clone, Debug, PartialEq)]
pub struct Carried<const D: usize> {
    /// One per particle.
    pub rates: Vec<Rate<D>>,
    /// Their time scales and wall exchange.
    pub summary: RateSummary<D>,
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

impl<const D: usize> Carried<D> {
    /// Values a row per particle: drho/dt, dv/dt (one per axis), dE/dt.
    pub const RATE_COLS: usize = D + 2;
    /// Values of the summary: each time scale and its particle (-1 for none), then
    /// each wall's force (one per axis) and power.
    pub const SUMMARY_LEN: usize = 6 + 2 * (D + 1);

    /// As two flat columns (rates row by row, then the summary), for a checkpoint.
    pub fn to_columns(&self) -> (Vec<f64>, Vec<f64>) {
        let mut rates = Vec::with_capacity(self.rates.len() * Self::RATE_COLS);
        for r in &self.rates {
            rates.push(r.drho);
            rates.extend(r.dv.iter());
            rates.push(r.de);
        }
        let t = &self.summary.scales;
        let mut summary = Vec::with_capacity(Self::SUMMARY_LEN);
        for l in [t.signal, t.pair, t.density] {
            let particle = if l.particle == usize::MAX {
                -1.0
            } else {
                l.particle as f64
            };
            summary.extend([l.dt, particle]);
        }
        for k in 0..2 {
            summary.extend(self.summary.walls.force[k].iter());
            summary.push(self.summary.walls.power[k]);
        }
        (rates, summary)
    }

    /// Read back from [`Carried::to_columns`]'s columns for `n` particles; None when
    /// their lengths do not fit.
    pub fn from_columns(n: usize, rates: &[f64], summary: &[f64]) -> Option<Self> {
        if rates.len() != n * Self::RATE_COLS || summary.len() != Self::SUMMARY_LEN {
            return None;
        }
        let rates = rates
            .chunks_exact(Self::RATE_COLS)
            .map(|r| Rate {
                drho: r[0],
                dv: Vector::from_fn(|k, _| r[1 + k]),
                de: r[D + 1],
            })
            .collect();
        let limit = |k: usize| Limit {
            dt: summary[2 * k],
            particle: if summary[2 * k + 1] < 0.0 {
                usize::MAX
            } else {
                summary[2 * k + 1] as usize
            },
        };
        let mut walls = WallExchange::default();
        for k in 0..2 {
            let at = 6 + k * (D + 1);
            walls.force[k] = Vector::from_fn(|a, _| summary[at + a]);
            walls.power[k] = summary[at + D];
        }
        Some(Self {
            rates,
            summary: RateSummary {
                scales: TimeScales {
                    signal: limit(0),
                    pair: limit(1),
                    density: limit(2),
                },
                walls,
            },
        })
    }
}

/// What a caller whose boundaries move between steps (a window's piston, the buffer
/// it holds) does inside a leapfrog step, so the rates the step ends with, which start
/// the next step, see the boundaries that step will start from: called with the
/// step's predicted state (positions where the step ends, velocity, density and energy
/// predicted) just before its one evaluation, it may set the particles it holds and
/// the walls of `domain` for the step's end. The state it sets is what the evaluation
/// sees; the corrector then updates every particle from the step's start as usual, and
/// the caller puts its held particles back after the step.
pub trait StepEnd<const D: usize> {
    /// Make the boundaries ready for the end of the step from `t0` to `t0 + dt`.
    fn before_end_evaluation(
        &mut self,
        predicted: &mut State<D>,
        domain: &mut Domain<D>,
        t0: f64,
        dt: f64,
    ) -> Result<(), String>;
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
    carried: Option<Carried<D>>,
    /// A rate buffer kept for the leapfrog's next end-of-step rates.
    spare: Vec<Rate<D>>,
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
            carried: None,
            spare: Vec::new(),
            timings: Timings::default(),
        })
    }

    /// The same solver with smoothing length eta times the particle size (default 1).
    pub fn with_smoothing(mut self, eta: Smoothing) -> Self {
        self.hood.smoothing = eta;
        self
    }

    fn locate(&self, state: &State<D>, (particle, failure): ParticleFailure) -> PhysicsError {
        let known = particle < state.particles.len()
            && !matches!(failure, Failure::Neighbours(_) | Failure::Boundary(_));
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
    /// step fails, the error names the step and its start time; with SSP-RK2 and the
    /// leapfrog the state is put back as it was at that time, with Euler/Pade it holds
    /// the failed update.
    pub fn step(
        &mut self,
        state: &mut State<D>,
        t_limit: f64,
    ) -> Result<StepReport<D>, PhysicsError> {
        self.step_with(state, t_limit, None)
    }

    /// [`Self::step`], with `end` setting the boundaries where a leapfrog step ends
    /// before its one evaluation ([`StepEnd`]; the other integrators never call it).
    pub fn step_with(
        &mut self,
        state: &mut State<D>,
        t_limit: f64,
        end: Option<&mut dyn StepEnd<D>>,
    ) -> Result<StepReport<D>, PhysicsError> {
        let t0 = state.t;
        let s0 = match self.take_carried(state) {
            Some(c) => {
                self.spare = std::mem::replace(&mut self.rates, c.rates);
                c.summary
            }
            None => self.evaluate(state, t0)?,
        };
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
        let walls = match self.integrator {
            Integrator::EulerPade => {
                euler_pade(state, &self.rates, dt);
                let mut walls = WallExchange::default();
                for k in 0..2 {
                    walls.force[k] = s0.walls.force[k] * dt;
                    walls.power[k] = s0.walls.power[k] * dt;
                }
                walls
            }
            Integrator::Leapfrog => {
                self.save(state);
                // The step's start rates stand aside; the end's go into the spare buffer.
                let start_rates =
                    std::mem::replace(&mut self.rates, std::mem::take(&mut self.spare));
                leapfrog_predict(state, &start_rates, dt);
                if let Some(end) = end
                    && let Err(msg) = end.before_end_evaluation(state, &mut self.domain, t0, dt)
                {
                    self.restore(state);
                    self.rates = start_rates;
                    let mut e = self.locate(state, (0, Failure::Boundary(msg)));
                    e.time = t0;
                    return Err(e);
                }
                let s1 = self.evaluate_trial(state, t0, t0 + dt)?;
                self.trapezoid_correct(state, &start_rates, dt);
                self.carried = Some(Carried {
                    rates: std::mem::replace(&mut self.rates, start_rates),
                    summary: s1,
                });
                trapezoid_walls(&s0.walls, &s1.walls, dt)
            }
            Integrator::SspRk2 => {
                self.save(state);
                euler(state, &self.rates, dt);
                let s1 = self.evaluate_trial(state, t0, t0 + dt)?;
                self.heun_combine(state, dt);
                trapezoid_walls(&s0.walls, &s1.walls, dt)
            }
        };
        let clock = Instant::now();
        state.t = if lands { t_limit } else { t0 + dt };
        self.wrap_periodic(state);
        if let Err(f) = check_state(&state.particles, &self.materials, &self.domain, state.t) {
            let mut e = self.locate(state, f);
            e.time = t0;
            if self.integrator != Integrator::EulerPade {
                self.restore(state);
                state.t = t0;
                self.carried = None;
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

    /// The rates the last leapfrog step ended with, which start the next one (for a
    /// checkpoint: a run resumed with them repeats the uninterrupted one).
    pub fn carried(&self) -> Option<&Carried<D>> {
        self.carried.as_ref()
    }

    /// Start the next leapfrog step from `carried` (read back from a checkpoint).
    pub fn carry(&mut self, carried: Carried<D>) {
        self.carried = Some(carried);
    }

    /// Start the next step from a fresh evaluation: for a caller that changed the
    /// state or the walls since the last step (a window's boundaries), whose carried
    /// rates no longer describe what the step starts from.
    pub fn discard_carried(&mut self) {
        self.carried = None;
    }

    /// The carried rates, if they are for `state`'s particles (a caller that changed
    /// their number has, and must have, discarded them as well).
    fn take_carried(&mut self, state: &State<D>) -> Option<Carried<D>> {
        let c = self.carried.take()?;
        (self.integrator == Integrator::Leapfrog && c.rates.len() == state.particles.len())
            .then_some(c)
    }

    /// The rates at the trial state `state` holds for time `t` (the second stage of a
    /// step that starts at `t0`). On failure the error belongs to the step, so it is
    /// dated `t0`, and the state is put back as it was then.
    fn evaluate_trial(
        &mut self,
        state: &mut State<D>,
        t0: f64,
        t: f64,
    ) -> Result<RateSummary<D>, PhysicsError> {
        let trial = State {
            particles: std::mem::take(&mut state.particles),
            t,
            step: state.step,
        };
        let summary = self.evaluate(&trial, t);
        state.particles = trial.particles;
        summary.map_err(|mut e| {
            e.time = t0;
            self.restore(state);
            e
        })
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

    /// v, rho and E = y0 + dt (f(y0) + f(y1)) / 2, with y0 saved, f(y0) in `start` and
    /// f(y1) in the rate buffer; x stays where the drift put it.
    fn trapezoid_correct(&self, state: &mut State<D>, start: &[Rate<D>], dt: f64) {
        let (s, rates) = (&self.saved, &self.rates);
        let half = 0.5 * dt;
        update_each(state, |i, _, v, rho, e| {
            let (r0, r1) = (&start[i], &rates[i]);
            *v = s.v[i] + (r0.dv + r1.dv) * half;
            *rho = s.rho[i] + (r0.drho + r1.drho) * half;
            *e = s.e_tot[i] + (r0.de + r1.de) * half;
        });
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
        let carried = self.carried.as_ref().map_or(0, |c| c.rates.capacity());
        parts.push((
            "carried rates",
            (carried + self.spare.capacity()) * std::mem::size_of::<Rate<D>>(),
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

/// What the walls exchanged over a step of `dt` by the trapezoidal rule on the rates
/// at its two ends.
fn trapezoid_walls<const D: usize>(
    start: &WallExchange<D>,
    end: &WallExchange<D>,
    dt: f64,
) -> WallExchange<D> {
    let mut walls = WallExchange::default();
    for k in 0..2 {
        walls.force[k] = (start.force[k] + end.force[k]) * (0.5 * dt);
        walls.power[k] = (start.power[k] + end.power[k]) * (0.5 * dt);
    }
    walls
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

/// The leapfrog's drift and prediction: x += v dt + a dt^2 / 2, and v, rho, E by
/// forward Euler.
fn leapfrog_predict<const D: usize>(state: &mut State<D>, rates: &[Rate<D>], dt: f64) {
    let half_dt2 = 0.5 * dt * dt;
    update_each(state, |i, x, v, rho, e| {
        let r = &rates[i];
        *x += *v * dt + r.dv * half_dt2;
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
