//! Impact: every particle and the right wall get -v0 along x at t = 0 (a shock tube,
//! geometry.initial, has v0 = 0: both walls stay fixed and its two states are
//! released); the run goes to t_end with snapshots at the requested times (each landed
//! on exactly; optionally counted from the moment the wall shock reaches the
//! suspension, computed from the fluid's Hugoniot) and records, every step, the wall
//! forces and work and the conserved totals. It writes checkpoints into its unfinished
//! folder at an interval of simulated time, keeping the previous one until the next is
//! complete; a rerun resumes from the newest checkpoint whose checksum holds and
//! produces the same bytes as an uninterrupted run (a step depends only on the state at
//! its start). The rates come from the scheme impact.scheme names: contact SPH (the
//! default) or the Monaghan baseline, on the same relaxed particles either way.
//!
//! A run that breaks down (a guard of the solver fires, or, in 1D, two particles pass
//! through each other, which no guard of the solver sees) ends with a located
//! [`Breakdown`] (step, time, particle, material, x), so a stability study can keep it
//! as its result.

use super::average::Bins;
use super::progress::Progress;
use super::series::SeriesRecorder;
use super::window::{self, Window, over_everyone};
use super::{as_pairs, output_attributes, scene};
use crate::config::{
    EnergySplitName, ImpactParams, IntegratorName, LimiterName, MonaghanFormName, OrderName,
    Outflow, PipelineConfig, SchemeKind,
};
use crate::engine::stage::{Breakdown, Stage, StageContext, StageError};
use crate::engine::work::{self, Verdict};
use crate::io::netcdf_file::{dimension_lengths, read_column};
use crate::io::particle_states::{
    Table, TableColumn, read_state, read_table, write_snapshots, write_state_with,
};
use crate::io::schema;
use crate::io::schema::VarSpec;
use crate::physics::mixture::contact_time;
use crate::sph::Vector;
use crate::sph::guard::PhysicsError;
use crate::sph::neighbourhood::Smoothing;
use crate::sph::particles::State;
use crate::sph::scheme::{
    ContactConfig, ContactSph, EnergySplit, Limiter, MonaghanConfig, MonaghanForm, MonaghanSph,
    Order, Scheme,
};
use crate::sph::solver::{Carried, Integrator, Observer, Outcome, Solver, StepEnd, StepReport};
use crate::sph::timestep::TimeStepRule;
use std::fs;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// The impact stage.
pub struct ImpactStage {
    /// Its parameters.
    pub params: ImpactParams,
    /// The whole configuration (materials and box; they enter the key through inputs).
    pub config: PipelineConfig,
}

/// Records the history, writes checkpoints and shows progress.
struct Recorder<'a, const D: usize> {
    work: &'a Path,
    names: [&'a str; 2],
    interval: f64,
    t_end: f64,
    last_checkpoint: f64,
    history: Vec<f64>,
    series: SeriesRecorder,
    error: Option<String>,
    progress: Progress,
    /// In 1D, the particles in the order of x at the start; a step that changes the
    /// order has let two particles pass through each other.
    order: Vec<usize>,
    crossed: Option<Breakdown>,
    /// The window's edges and books, for a window scene.
    window: Option<Window<D>>,
    /// The leapfrog's carried rates as columns ([`Carried::to_columns`]), set before a
    /// step that writes a checkpoint.
    carried: Option<(Vec<f64>, Vec<f64>)>,
    /// The centres of the time series' bins, which the output's `series_x` holds.
    series_x: Vec<f64>,
}

fn checkpoint_paths(work: &Path, step: u64) -> (PathBuf, PathBuf) {
    (
        work.join(format!("ckpt-{step:012}.nc")),
        work.join(format!("ckpt-{step:012}.b3")),
    )
}

impl<const D: usize> Recorder<'_, D> {
    /// The history and the time series (and a window's rows), as written to
    /// checkpoints and the output, each column a variable of its own; the series on
    /// (series_time, series_x) as the average stage writes it.
    fn tables(&self) -> Vec<Table<'_>> {
        let bins = self.series.bins();
        let mut series = vec![TableColumn::scalar(schema::SERIES_TIME)];
        series.extend(
            schema::SERIES_VARS
                .iter()
                .map(|spec| TableColumn::wide(*spec, schema::SERIES_X.name, bins)),
        );
        let mut tables = vec![
            Table {
                row_dim: "step",
                columns: of_time(&schema::history_columns(D), STEP_COORDINATE),
                data: &self.history,
            },
            Table {
                row_dim: schema::SERIES_X.name,
                columns: vec![TableColumn {
                    attrs: X_AXIS,
                    ..TableColumn::scalar(schema::SERIES_X)
                }],
                data: &self.series_x,
            },
            Table {
                row_dim: schema::SERIES_DIM,
                columns: series,
                data: &self.series.rows,
            },
        ];
        if let Some(w) = &self.window {
            tables.push(Table {
                row_dim: "window_record",
                columns: of_time(&window::window_columns(D), WINDOW_COORDINATE),
                data: &w.rows,
            });
        }
        tables
    }

    /// The tables of a checkpoint: [`Self::tables`], the window's identities and the
    /// leapfrog's carried rates.
    fn checkpoint_tables(&self) -> Vec<Table<'_>> {
        let mut tables = self.tables();
        if let Some(w) = &self.window {
            tables.push(identities(&w.ids));
        }
        if let Some((rates, summary)) = &self.carried {
            tables.push(Table {
                row_dim: "carried_particle",
                columns: vec![TableColumn::wide(
                    schema::CARRIED_RATES,
                    "carried_rate",
                    Carried::<D>::RATE_COLS,
                )],
                data: rates,
            });
            tables.push(Table {
                row_dim: "carried_summary_row",
                columns: vec![TableColumn::wide(
                    schema::CARRIED_SUMMARY,
                    "carried_summary_value",
                    Carried::<D>::SUMMARY_LEN,
                )],
                data: summary,
            });
        }
        tables
    }

    /// Whether the step that ends at `t` writes a checkpoint.
    fn checkpoint_due(&self, t: f64) -> bool {
        t >= self.last_checkpoint + self.interval
    }

    fn checkpoint(&self, state: &State<D>) -> Result<(), String> {
        let (nc, b3) = checkpoint_paths(self.work, state.step);
        let mut tables = self.checkpoint_tables();
        // A leapfrog window's boundaries for the next step, which its last step set.
        let next = self.window.as_ref().and_then(Window::next_step);
        if let Some(next) = &next {
            tables.push(Table {
                row_dim: "window_next_step",
                columns: vec![
                    TableColumn::scalar(schema::WINDOW_NEXT_VELOCITY),
                    TableColumn::scalar(schema::WINDOW_NEXT_PRESSURE),
                ],
                data: next,
            });
        }
        work::write_checked(&nc, |tmp| {
            write_state_with(
                tmp,
                state,
                &self.names,
                &[("stage", "impact checkpoint")],
                &tables,
                &[],
            )
        })?;
        // The new checkpoint is complete: older ones may go.
        for entry in fs::read_dir(self.work).map_err(|e| e.to_string())? {
            let p = entry.map_err(|e| e.to_string())?.path();
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.starts_with("ckpt-") && p != nc && p != b3 {
                let _ = fs::remove_file(&p);
            }
        }
        Ok(())
    }
}

/// The particle indices in the order of their x (1D only: empty otherwise).
fn x_order<const D: usize>(state: &State<D>) -> Vec<usize> {
    if D != 1 {
        return vec![];
    }
    let x = &state.particles.x;
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a][0].total_cmp(&x[b][0]).then(a.cmp(&b)));
    order
}

/// The first pair (in `order`) whose particles have swapped places in `x`: the one
/// that is now behind the other, as a breakdown of step `step` (started at `t0`).
/// `material` names a particle's material.
fn crossing(
    order: &[usize],
    x: &[f64],
    material: impl Fn(usize) -> String,
    step: u64,
    t0: f64,
) -> Option<Breakdown> {
    let w = order.windows(2).find(|w| x[w[1]] <= x[w[0]])?;
    let (a, b) = (w[0], w[1]);
    let material = material(b);
    Some(Breakdown {
        kind: "crossing".into(),
        step,
        time: t0,
        particle: Some(b),
        material: Some(material.clone()),
        x: Some(x[b]),
        message: format!(
            "step {step}, t = {t0:.6e} s, particle {b} ({material}): passed through particle {a} (x = {:.6e} m, now behind it at {:.6e} m)",
            x[a], x[b]
        ),
    })
}

/// A guard's error as a located breakdown, with the particle's x in `state` (the
/// state at the start of the failed step, which the solver puts back).
fn breakdown<const D: usize>(e: &PhysicsError, state: &State<D>) -> Breakdown {
    Breakdown {
        kind: e.failure.kind().into(),
        step: e.step,
        time: e.time,
        particle: e.particle,
        material: e.material.clone(),
        x: e.particle
            .and_then(|i| state.particles.x.get(i))
            .map(|x| x[0]),
        message: e.to_string(),
    }
}

/// The window's particle identities as a table (one column).
fn identities(ids: &[f64]) -> Table<'_> {
    Table {
        row_dim: "window_particle",
        columns: vec![TableColumn::scalar(schema::WINDOW_IDENTITY)],
        data: ids,
    }
}

/// The per-step history of an impact output, rows of the columns of
/// [`schema::history_columns`], read back from their named variables.
pub fn read_history(impact: &Path) -> Result<Vec<f64>, String> {
    let [dims] = dimension_lengths(impact, ["dim"])?;
    read_table(
        impact,
        "step",
        &schema::history_columns(dims).map(|c| c.name),
    )
}

/// The history's columns are functions of its time.
const STEP_COORDINATE: &[(&str, &str)] = &[("coordinates", "step_time")];
/// The window's columns are functions of its time.
const WINDOW_COORDINATE: &[(&str, &str)] = &[("coordinates", "window_time")];
/// A bin-centre coordinate runs along x.
const X_AXIS: &[(&str, &str)] = &[("axis", "X")];

/// One-value columns `specs` whose `attrs` name the time they are functions of.
fn of_time(
    specs: &[VarSpec<'static>],
    attrs: &'static [(&'static str, &'static str)],
) -> Vec<TableColumn<'static>> {
    specs
        .iter()
        .map(|spec| TableColumn {
            attrs,
            ..TableColumn::scalar(*spec)
        })
        .collect()
}

/// The series' column names, in row order: its time, then each field.
fn series_names() -> Vec<&'static str> {
    std::iter::once(schema::SERIES_TIME.name)
        .chain(schema::SERIES_VARS.iter().map(|v| v.name))
        .collect()
}

impl<const D: usize> Observer<D> for Recorder<'_, D> {
    fn after_step(&mut self, state: &State<D>, r: &StepReport<D>) -> ControlFlow<()> {
        if !self.order.is_empty() {
            let p = &state.particles;
            let x: Vec<f64> = p.x.iter().map(|x| x[0]).collect();
            let names = self.names;
            let material = |i: usize| {
                let m = usize::from(p.material[i]);
                names
                    .get(m)
                    .map_or_else(|| m.to_string(), |n| n.to_string())
            };
            if let Some(b) = crossing(&self.order, &x, material, r.step, r.t - r.dt) {
                self.crossed = Some(b);
                return ControlFlow::Break(());
            }
        }
        let totals = state.particles.totals();
        self.history.extend_from_slice(&[
            r.t,
            r.dt,
            r.walls.force[0][0] / r.dt,
            r.walls.force[1][0] / r.dt,
            r.walls.power[0],
            r.walls.power[1],
            totals.energy,
            totals.momentum[0],
        ]);
        // A window's time series is of the window proper: a buffer behind it is outside.
        let observed = match self.window.as_ref().and_then(|w| w.interior(state)) {
            Some((inside, _)) => self.series.observe(&inside),
            None => self.series.observe(state),
        };
        if let Err(e) = observed {
            self.error = Some(e);
            return ControlFlow::Break(());
        }
        self.progress.update(state.t / self.t_end, || {
            format!(
                "t = {:.3} / {:.3} ns, step {}",
                state.t * 1e9,
                self.t_end * 1e9,
                state.step
            )
        });
        if self.checkpoint_due(state.t) {
            if let Err(e) = self.checkpoint(state) {
                self.error = Some(e);
                return ControlFlow::Break(());
            }
            self.last_checkpoint = state.t;
        }
        ControlFlow::Continue(())
    }
}

/// What a checkpoint holds: the state, the history and time-series rows, a window's
/// rows and particle identities (None for the full box), and the leapfrog's carried
/// rates (None for the other integrators).
struct Checkpoint<const D: usize> {
    state: State<D>,
    history: Vec<f64>,
    series: Vec<f64>,
    window: Option<(Vec<f64>, Vec<f64>)>,
    /// A leapfrog window's boundaries for the next step, where its last step set them.
    window_next: Option<[f64; 2]>,
    carried: Option<Carried<D>>,
}

/// The newest checkpoint in `work` whose checksum holds and which has what the run
/// needs: a window's rows for a window, the carried rates for the leapfrog and, in a
/// window, the next step's boundaries (without them its next step would differ from
/// the uninterrupted run's).
fn newest_checkpoint<const D: usize>(
    work: &Path,
    window: bool,
    leapfrog: bool,
) -> Option<Checkpoint<D>> {
    let mut steps: Vec<u64> = fs::read_dir(work)
        .ok()?
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_prefix("ckpt-")?
                .strip_suffix(".b3")?
                .parse()
                .ok()
        })
        .collect();
    steps.sort_unstable_by(|a, b| b.cmp(a));
    steps.into_iter().find_map(|step| {
        let (nc, _) = checkpoint_paths(work, step);
        if work::verify(&nc) != Verdict::Whole {
            return None;
        }
        let state = read_state::<D>(&nc).ok()?;
        let history = read_history(&nc).ok()?;
        let series = read_table(&nc, schema::SERIES_DIM, &series_names()).ok()?;
        let window = if window {
            Some((
                window::read_rows(&nc).ok()?,
                read_column(&nc, schema::WINDOW_IDENTITY.name).ok()?,
            ))
        } else {
            None
        };
        // Every step of a leapfrog window sets the next one's boundaries, so its
        // checkpoints hold them; without them the resumed run would differ.
        let window_next = if leapfrog && window.is_some() {
            let v = read_column(&nc, schema::WINDOW_NEXT_VELOCITY.name).ok()?;
            let p = read_column(&nc, schema::WINDOW_NEXT_PRESSURE.name).ok()?;
            match (v.as_slice(), p.as_slice()) {
                (&[v], &[p]) => Some([v, p]),
                _ => return None,
            }
        } else {
            None
        };
        let carried = if leapfrog {
            let rates = read_column(&nc, schema::CARRIED_RATES.name).ok()?;
            let summary = read_column(&nc, schema::CARRIED_SUMMARY.name).ok()?;
            Some(Carried::from_columns(
                state.particles.len(),
                &rates,
                &summary,
            )?)
        } else {
            None
        };
        Some(Checkpoint {
            state,
            history,
            series,
            window,
            window_next,
            carried,
        })
    })
}

/// Step `state` until `target` (s), as [`Solver::advance_to`] does, with a window's
/// edges made ready at the start of every step (from the state alone, so a resumed run
/// repeats the steps) and its piston moved on after it.
fn advance<const D: usize>(
    solver: &mut Solver<D>,
    state: &mut State<D>,
    target: f64,
    recorder: &mut Recorder<'_, D>,
) -> Result<Result<Outcome, PhysicsError>, String> {
    while state.t < target {
        if let Some(w) = recorder.window.as_mut() {
            let prepared = w.prepare(state, &mut solver.domain)?;
            if prepared.changed {
                recorder.order = x_order(state);
            }
            // The window moves its boundaries between steps (the piston's velocity,
            // the buffer's held state): a leapfrog step's end sets them for the next
            // step before its evaluation, so the rates it carries hold, unless the
            // window then let particles in or out or cut (docs/method.md).
            if !prepared.rates_hold {
                solver.discard_carried();
            }
        }
        let end = recorder.window.as_mut().map(|w| w as &mut dyn StepEnd<D>);
        let report = match solver.step_with(state, target, end) {
            Ok(r) => r,
            Err(e) => return Ok(Err(e)),
        };
        recorder.carried = solver
            .carried()
            .filter(|_| recorder.checkpoint_due(state.t))
            .map(Carried::to_columns);
        if let Some(w) = recorder.window.as_mut() {
            w.stepped(state, report.dt);
        }
        if recorder.after_step(state, &report).is_break() {
            return Ok(Ok(Outcome::Stopped));
        }
    }
    Ok(Ok(Outcome::Reached))
}

impl ImpactStage {
    /// The scheme impact.scheme names, each with its own options and the defaults of
    /// the rest (the pair normalisation on for both).
    fn scheme<const D: usize>(&self) -> Box<dyn Scheme<D>> {
        let s = &self.params.scheme;
        match s.kind {
            SchemeKind::Contact => Box::new(ContactSph::new(ContactConfig {
                order: match s.order {
                    OrderName::First => Order::First,
                    OrderName::Second => Order::Second,
                },
                limiter: match s.limiter {
                    LimiterName::Minmod => Limiter::Minmod,
                    LimiterName::VanLeer => Limiter::VanLeer,
                },
                shock_switch: s.shock_switch,
                energy: match s.energy {
                    EnergySplitName::Star => EnergySplit::Star,
                    EnergySplitName::Centred => EnergySplit::Centred,
                },
                ..ContactConfig::default()
            })),
            SchemeKind::Monaghan => Box::new(MonaghanSph::new(MonaghanConfig {
                form: match s.form {
                    MonaghanFormName::Volume => MonaghanForm::Volume,
                    MonaghanFormName::Standard => MonaghanForm::Standard,
                },
                alpha: s.alpha,
                beta: s.beta,
                ..MonaghanConfig::default()
            })),
        }
    }

    fn run_dim<const D: usize>(&self, ctx: &StageContext) -> Result<(), StageError> {
        let p = &self.params;
        let materials = scene::materials(&self.config)?;
        let shift = if p.snapshots_from_contact {
            contact_time(&materials.0[0], p.v0, self.config.geometry.fluid_length)?
        } else {
            0.0
        };
        let names = [materials.0[0].name.as_str(), materials.0[1].name.as_str()];
        let work = ctx.work_dir;
        let mut window = match self.config.geometry.is_window() {
            true => Some(Window::<D>::new(
                &self.config.geometry,
                [&materials.0[0], &materials.0[1]],
                p.v0,
                p.smoothing,
            )?),
            false => None,
        };
        let leapfrog = p.scheme.integrator == IntegratorName::Leapfrog;
        let mut carried = None;
        let (mut state, history, series) =
            match newest_checkpoint::<D>(work, window.is_some(), leapfrog) {
                Some(c) => {
                    note!(
                        "impact: resuming from the checkpoint at step {} (t = {:e} s)",
                        c.state.step,
                        c.state.t
                    );
                    if let (Some(w), Some((rows, ids))) = (window.as_mut(), c.window) {
                        w.resume(rows, ids)?;
                        if let Some(next) = c.window_next {
                            w.resume_next_step(next);
                        }
                    }
                    carried = c.carried;
                    (c.state, c.history, c.series)
                }
                None => {
                    let mut s: State<D> = read_state(&ctx.inputs[0])?;
                    match window.as_mut() {
                        Some(w) => s = w.start(s)?,
                        None => {
                            let mut dv = Vector::<D>::zeros();
                            dv[0] = -p.v0;
                            s.particles.boost(dv);
                        }
                    }
                    (s, Vec::new(), Vec::new())
                }
            };
        let start = match &window {
            Some(w) => w.start_time()?,
            None => 0.0,
        };
        let bins = Bins::of(&self.config, p.series_bin_width);
        let bins_centres = bins.centres();
        let mut series = SeriesRecorder::new(
            bins,
            materials.clone(),
            (start, p.t_end),
            p.series_count,
            series,
        );
        if state.step == 0 {
            series.observe(&state)?;
        }

        let mut solver = Solver::new(
            materials.clone(),
            scene::domain::<D>(&self.config, -p.v0),
            self.scheme::<D>(),
            match p.scheme.integrator {
                IntegratorName::Rk2 => Integrator::SspRk2,
                IntegratorName::Leapfrog => Integrator::Leapfrog,
            },
            TimeStepRule {
                cfl: p.cfl,
                ..TimeStepRule::default()
            },
        )?
        .with_smoothing(Smoothing(p.smoothing));
        if let Some(c) = carried {
            solver.carry(c);
        }
        let mut targets: Vec<f64> = p.snapshots.iter().map(|t| t + shift).collect();
        targets.push(p.t_end);
        targets.sort_by(f64::total_cmp);
        targets.dedup();
        let snapshot = |k: usize| work.join(format!("snap-{k:04}.nc"));
        // The snapshots an interrupted run finished: a damaged one is set aside; if the
        // checkpoint is already past it, the run starts again from the relaxed state.
        let mut redo_from_start = false;
        for (k, &target) in targets.iter().enumerate() {
            let verdict = work::verify(&snapshot(k));
            if let Verdict::Damaged(why) = &verdict {
                let aside = work::set_aside(&snapshot(k))?;
                note!(
                    "impact: snapshot {k} is damaged ({why}): set aside as {}",
                    aside.display()
                );
            }
            redo_from_start |= verdict != Verdict::Whole && state.t > target;
        }
        if redo_from_start {
            note!(
                "impact: a snapshot before the checkpoint must be computed again: from the start"
            );
            for entry in fs::read_dir(work).map_err(|e| e.to_string())?.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                if name.starts_with("ckpt-") || name.starts_with("snap-") {
                    let _ = fs::remove_file(entry.path());
                }
            }
            return self.run_dim::<D>(ctx);
        }
        let mut recorder = Recorder {
            work,
            names,
            interval: p.checkpoint_interval.unwrap_or(p.t_end / 10.0),
            t_end: p.t_end,
            last_checkpoint: state.t,
            history,
            series,
            error: None,
            progress: Progress::new("impact", state.t / p.t_end),
            order: x_order(&state),
            crossed: None,
            window,
            carried: None,
            series_x: bins_centres,
        };
        for (k, &target) in targets.iter().enumerate() {
            let snap = snapshot(k);
            if state.t >= target && work::verify(&snap) == Verdict::Whole {
                continue;
            }
            let reached = advance(&mut solver, &mut state, target, &mut recorder)?;
            reached.map_err(|e| StageError::Breakdown(breakdown(&e, &state)))?;
            if let Some(b) = recorder.crossed.take() {
                return Err(StageError::Breakdown(b));
            }
            if let Some(e) = recorder.error.take() {
                return Err(format!("checkpoint: {e}").into());
            }
            // A window's snapshot holds the window proper: a buffer behind it is outside.
            let inside = recorder.window.as_ref().and_then(|w| w.interior(&state));
            let (shown, ids) = match (&recorder.window, &inside) {
                (_, Some((s, ids))) => (s, Some(identities(ids))),
                (Some(w), None) => (&state, Some(identities(&w.ids))),
                (None, None) => (&state, None),
            };
            work::write_checked(&snap, |tmp| {
                write_state_with(tmp, shown, &names, &[], ids.as_slice(), &[])
            })?;
        }
        recorder.progress.finish();
        let t = solver.timings;
        if t.evaluations > 0 {
            note!(
                "impact: neighbour lists built at {} of {} evaluations",
                t.list_builds,
                t.evaluations
            );
        }
        // Only one snapshot at a time in memory from here on.
        drop((solver, state));
        let attrs = output_attributes(self.name(), ctx.key, &self.params, &[])?;
        let everyone = match &recorder.window {
            Some(w) => {
                let all = window::everyone::<D>(
                    &self.config.geometry,
                    [&materials.0[0], &materials.0[1]],
                    w.next_id as usize,
                )?;
                Some((all.m, all.material))
            }
            None => None,
        };
        let load = |k: usize| {
            let state = read_state::<D>(&snapshot(k))?;
            match &everyone {
                Some((m, material)) => {
                    let ids = read_column(&snapshot(k), schema::WINDOW_IDENTITY.name)?;
                    over_everyone(&state, &ids, m, material)
                }
                None => Ok(state),
            }
        };
        Ok(write_snapshots(
            &ctx.output_path(self),
            targets.len(),
            load,
            &names,
            &as_pairs(&attrs),
            &recorder.tables(),
        )?)
    }
}

impl Stage for ImpactStage {
    fn name(&self) -> &str {
        "impact"
    }
    fn version(&self) -> u32 {
        // One line per bump; the whole history is in CHANGELOG.md.
        // 2: in 1D two particles passing through each other end the run.
        // 3: pairs visited once, from sorted forward lists: other last bits.
        // 4: CF layout: time coordinates, one variable per table column.
        4
    }
    fn params(&self) -> serde_yaml::Value {
        let mut params = serde_yaml::to_value(&self.params).expect("parameters serialise");
        // A window that cuts into a buffer computes what its buffer revision says
        // (CHANGELOG.md): a change there changes window results only, so it enters
        // their keys alone and leaves every full-box cache valid.
        let buffered = self
            .config
            .geometry
            .window
            .as_ref()
            .is_some_and(|w| w.outflow == Outflow::Buffer);
        // The same for how a leapfrog step moves a window's boundaries.
        let leapfrog_window = self.config.geometry.window.is_some()
            && self.params.scheme.integrator == IntegratorName::Leapfrog;
        if let serde_yaml::Value::Mapping(m) = &mut params {
            if buffered {
                m.insert("buffer_revision".into(), window::BUFFER_REVISION.into());
            }
            if leapfrog_window {
                m.insert("leapfrog_revision".into(), window::LEAPFROG_REVISION.into());
            }
        }
        params
    }
    fn inputs(&self) -> Vec<String> {
        vec!["relax".into()]
    }
    fn run(&self, ctx: &StageContext) -> Result<(), String> {
        self.run_checked(ctx).map_err(|e| e.to_string())
    }
    fn run_checked(&self, ctx: &StageContext) -> Result<(), StageError> {
        in_dimension!(self.config.geometry.dims, self, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn particles_passing_through_each_other_are_a_located_breakdown() {
        // Particles 0, 2, 1 from left to right at the start; then 1 is behind 2.
        let order = [0, 2, 1];
        let name = |i: usize| if i < 2 { "water".into() } else { "gold".into() };
        assert_eq!(crossing(&order, &[0.0, 3.0, 2.0], name, 7, 1e-9), None);
        let b = crossing(&order, &[0.0, 1.5, 2.0], name, 7, 1e-9).unwrap();
        assert_eq!(
            (b.kind.as_str(), b.step, b.time, b.particle, b.x),
            ("crossing", 7, 1e-9, Some(1), Some(1.5))
        );
        assert_eq!(b.material.as_deref(), Some("water"));
        assert!(
            b.message.contains("passed through particle 2"),
            "{}",
            b.message
        );
    }
}
