//! The window that follows the transmitted shock (geometry.window). The box the
//! geometry describes is virtual: its times, positions and inclusions are the full
//! box's, but particles exist only in a window around the zone where something
//! happens. The window starts at the moment the wall shock reaches the suspension
//! (the full box's contact time), with the water next to the suspension already in its
//! exact wall-shock state (at rest, compressed along x as the shock leaves it) and the
//! unshocked suspension where the full box has it then.
//!
//! Behind, a piston closes the window: a mirror-ghost wall that moves, each step, as
//! the material beyond it would, were the window's material continued there. The
//! pressure of the material within a kernel support of the piston drives a wave into
//! that virtual medium, and the piston takes the velocity the wave gives it: on the
//! medium's Hugoniot from its state (the water column's wall-shock state at the start,
//! so the shock reflected from the contact goes out as into an endless column), and
//! after material has left, on the acoustic line of the mixture there (wood's sound
//! speed). A wall that merely followed the mean velocity next to it would not hold:
//! nothing would oppose a layer drifting towards it, and it ran away in the first
//! nanosecond. The reflection is measured in tests/window.rs. When more than `behind`
//! of material lies behind the front, the material farther back leaves and the piston
//! moves up to the cut. With the default outflow (a buffer), the piston stands only
//! until the first cut: from then on the cut material itself, two kernel supports deep
//! behind the cut plane, is the window's low end. Its particles are neighbours like
//! any other but are not stepped: each step they move on at their own velocity and
//! take what the window's edge had s / c earlier (s their depth), the edge held at
//! the first kept layer's pressure and the velocity the medium beyond answers it with
//! (the same answer the piston took). So a wave arriving from the window goes on into
//! them with its profile, and the kept particles see real neighbours where the removed
//! ones were, in a disordered 3D layer too. Cuts wait until the flow where they would
//! cut is quiet. Ahead, a wall moving with the undisturbed suspension (-v0) closes the
//! window; the lattice layers beyond it enter, at their full-box positions,
//! whenever fewer than `ahead` metres lie ahead of the front. At P0 = 0 the undisturbed
//! suspension exerts nothing on anything, so a layer's entry changes no rate.
//!
//! Everything entering and leaving is booked (mass, x momentum, total energy), with
//! the piston's position and the lattice layer next to enter, in one row per step;
//! the rows and the particles' identities (their order of entry) go into every
//! checkpoint, and each step's changes are made at its start from the state alone, so
//! a resumed window run repeats an uninterrupted one bit for bit.

use super::geometry::{fill_layers, initial_layers, lattice_shape, place_inclusions};
use super::inclusions::CentreIndex;
use crate::config::{GeometryParams, Outflow, WindowParams};
use crate::io::netcdf_file::dimension_lengths;
use crate::io::particle_states::read_table;
use crate::io::schema::{MASS_UNITS, VarSpec, per_extent};
use crate::physics::hugoniot::shock_from_reference;
use crate::physics::kernel::WendlandC2;
use crate::physics::material::Material;
use crate::physics::mixture::{contact_time, shock_from_state};
use crate::sph::Vector;
use crate::sph::domain::{Axis, Domain, Wall};
use crate::sph::particles::{Particles, State};
use crate::sph::solver::StepEnd;
use std::path::Path;

/// Columns of one window row, in order: t (s), piston position (m), piston velocity
/// (m/s), right wall position (m), particles held, next lattice layer to enter, next
/// particle identity, then the mass, x momentum and total energy that have entered and
/// that have left (cumulative; per unit cross-section area in 1D, length in 2D), then
/// the medium beyond the piston (see [`Beyond`]), the pressure the buffer behind the
/// window was last held at, the speed its waves move at relative to the window's edge,
/// the time it was last cut and the pressure and x velocity its delay line starts from
/// (NaN while the piston stands).
pub const WINDOW_COLS: usize = 24;

/// The column of a window row holding the cumulative mass that left.
pub const LEFT_MASS_COL: usize = 10;

/// The first column of a window row that records the buffer (its edge pressure; NaN
/// while the piston stands).
pub const BUFFER_COL: usize = 19;

/// The window's rows as named variables on dimension `window_record`, one per column
/// of [`WINDOW_COLS`], with the units of a `dims`-dimensional scene.
pub fn window_columns(dims: usize) -> [VarSpec<'static>; WINDOW_COLS] {
    let mass = per_extent(dims, MASS_UNITS);
    let momentum = per_extent(dims, ["kg m-1 s-1", "kg s-1", "kg m s-1"]);
    let energy = per_extent(dims, ["J m-2", "J m-1", "J"]);
    let spec = |name, units, long_name| VarSpec {
        name,
        units,
        long_name,
    };
    [
        spec(
            "window_time",
            "s",
            "simulated time of each window record (the start, then the end of each step)",
        ),
        spec(
            "piston_position",
            "m",
            "x of the piston behind the window (NaN while none stands)",
        ),
        spec(
            "piston_velocity",
            "m s-1",
            "x velocity of the piston behind the window",
        ),
        spec(
            "right_wall_position",
            "m",
            "x of the window's edge ahead, moving with the undisturbed suspension",
        ),
        spec("particles_held", "1", "particles in the window"),
        spec(
            "next_layer",
            "1",
            "index of the next lattice layer to enter the window",
        ),
        spec(
            "next_identity",
            "1",
            "identity the next particle to enter will take",
        ),
        spec(
            "mass_entered",
            mass,
            "mass that entered the window, cumulative",
        ),
        spec(
            "momentum_x_entered",
            momentum,
            "x momentum that entered the window, cumulative",
        ),
        spec(
            "energy_entered",
            energy,
            "total energy that entered the window, cumulative",
        ),
        spec("mass_left", mass, "mass that left the window, cumulative"),
        spec(
            "momentum_x_left",
            momentum,
            "x momentum that left the window, cumulative",
        ),
        spec(
            "energy_left",
            energy,
            "total energy that left the window, cumulative",
        ),
        spec(
            "beyond_material",
            "1",
            "the medium beyond the piston: its material id, or -1 for a mixture on its acoustic line",
        ),
        spec(
            "beyond_density",
            "kg m-3",
            "density of the material beyond the piston (NaN for a mixture)",
        ),
        spec(
            "beyond_specific_internal_energy",
            "J kg-1",
            "specific internal energy of the material beyond the piston (NaN for a mixture)",
        ),
        spec(
            "beyond_pressure",
            "Pa",
            "pressure of the medium beyond the piston",
        ),
        spec(
            "beyond_velocity_x",
            "m s-1",
            "x velocity of the medium beyond the piston",
        ),
        spec(
            "beyond_impedance",
            "kg m-2 s-1",
            "acoustic impedance of the mixture beyond the piston (NaN for one material)",
        ),
        spec(
            "buffer_pressure",
            "Pa",
            "pressure the buffer's edge behind the window is held at (NaN while the piston stands)",
        ),
        spec(
            "buffer_wave_speed",
            "m s-1",
            "speed of the buffer's waves relative to its edge",
        ),
        spec("buffer_cut_time", "s", "time the buffer was last cut"),
        spec(
            "buffer_cut_pressure",
            "Pa",
            "pressure the buffer's delay line starts from",
        ),
        spec(
            "buffer_cut_velocity_x",
            "m s-1",
            "x velocity the buffer's delay line starts from",
        ),
    ]
}

/// A particle counts as disturbed (behind the front) when its x velocity differs from
/// the undisturbed -v0 by more than this share of v0.
const DISTURBED: f64 = 1e-3;

/// What the buffer computes, in the keys of window scenes that cut into one: one line
/// per revision, the history in CHANGELOG.md.
/// 2: into a mixture, a cut referred the medium beyond to the edge's own reading of
///    pressure; into the same material the edge's answer goes on across the cut.
/// 3: into a mixture, the cut material's own mean state again (2 drifted).
pub const BUFFER_REVISION: u32 = 3;

/// How a leapfrog step moves a window's boundaries, in the keys of leapfrog window
/// scenes: one line per revision, the history in CHANGELOG.md.
/// 1: each step's end sets the next step's piston velocity or buffer hold before its
///    one evaluation, which sees their mean with this step's (the rates it ends with
///    start the next step); before, every step started from a fresh evaluation.
pub const LEAPFROG_REVISION: u32 = 1;

/// A cut into a buffer waits until the layer means of x velocity where it would cut
/// lie within this share of v0 of each other (the analysis' finest slip threshold).
const QUIET: f64 = 0.02;

/// What has crossed the window's edges, cumulative.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Books {
    /// Mass, x momentum and total energy that entered (kg, kg m/s, J).
    pub entered: [f64; 3],
    /// The same that left.
    pub left: [f64; 3],
}

/// The medium the piston stands for: what lies beyond it, and how it answers a
/// pressure with a velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beyond {
    /// One material at rest density `rho` and energy `e` (pressure `p`), moving at `u`:
    /// its Hugoniot from that state.
    Material {
        /// Material id.
        id: u8,
        /// Density, kg/m3.
        rho: f64,
        /// Specific internal energy, J/kg.
        e: f64,
        /// Pressure, Pa.
        p: f64,
        /// Velocity, m/s.
        u: f64,
    },
    /// A mixture at pressure `p` moving at `u` with acoustic impedance `z` (kg m-2 s-1).
    Acoustic {
        /// Pressure, Pa.
        p: f64,
        /// Velocity, m/s.
        u: f64,
        /// Impedance rho c, kg m-2 s-1.
        z: f64,
    },
}

impl Beyond {
    /// The velocity of the medium beyond a low-side piston that presses on it with
    /// pressure `p`: a left-going wave pushes it towards -x as the pressure rises.
    fn velocity(&self, materials: [&Material; 2], p: f64) -> Result<f64, String> {
        match *self {
            Beyond::Material {
                id,
                rho,
                e,
                p: p1,
                u,
            } => {
                if p == p1 {
                    return Ok(u);
                }
                let m = materials[usize::from(id).min(1)];
                Ok(u - shock_from_state(m, rho, e, p)?.up)
            }
            Beyond::Acoustic { p: p1, u, z } => Ok(u - (p - p1) / z),
        }
    }

    /// The medium beyond once a cut has made `cut` (the cut material at its mean
    /// state) the low end. Into the same material as before nothing more comes in from
    /// beyond than before: its state moves at the velocity this medium answers its
    /// pressure with, so the answer goes on across the cut. Else it is `cut` itself.
    fn after_cut(&self, materials: [&Material; 2], cut: Beyond) -> Result<Beyond, String> {
        match (*self, cut) {
            (Beyond::Material { id: old, .. }, Beyond::Material { id, rho, e, p, .. })
                if old == id =>
            {
                let u = self.velocity(materials, p)?;
                Ok(Beyond::Material { id, rho, e, p, u })
            }
            _ => Ok(cut),
        }
    }

    /// The columns of a window row that record it, each of one meaning: material id
    /// (-1 for a mixture), density, specific internal energy, pressure, x velocity,
    /// impedance; NaN where a kind has no such number.
    fn as_row(&self) -> [f64; 6] {
        let nan = f64::NAN;
        match *self {
            Beyond::Material { id, rho, e, p, u } => [f64::from(id), rho, e, p, u, nan],
            Beyond::Acoustic { p, u, z } => [-1.0, nan, nan, p, u, z],
        }
    }

    fn from_row(r: &[f64]) -> Self {
        if r[0] < 0.0 {
            Beyond::Acoustic {
                p: r[3],
                u: r[4],
                z: r[5],
            }
        } else {
            Beyond::Material {
                id: r[0] as u8,
                rho: r[1],
                e: r[2],
                p: r[3],
                u: r[4],
            }
        }
    }
}

/// The mean state of the particles next to the piston: volume-weighted pressure,
/// mass-weighted x velocity, density and Wood's impedance of the mixture.
#[derive(Clone, Copy, Debug)]
struct Layer {
    p: f64,
    /// The pressure the piston answers: the mean over the first layer next to it, whose
    /// images it moves. Over the whole reach, the wall would move before the layer next
    /// to it is shocked (a rarefaction of 7 % of a reshock's jump in 1D); weighted by
    /// each particle's pair with its own image, one particle that came close to the
    /// wall in a disordered 3D layer would set it alone (a particle then reached the
    /// wall in the paper's window).
    drive: f64,
    u: f64,
    z: f64,
    /// Mass over volume, kg/m3.
    rho: f64,
    /// Where the layer is one material: its id, density (mass over volume) and
    /// mass-weighted specific internal energy.
    single: Option<(u8, f64, f64)>,
}

/// The buffer behind the window, once one stands: the particles below the window's
/// edge (the piston's position).
#[derive(Clone, Copy, Debug)]
struct Buffer {
    /// The pressure its edge was last held at, Pa.
    pressure: f64,
    /// The speed a wave moves down it relative to the edge, m/s: the sound speed of its
    /// mean state at the cut (Wood's for a mixture).
    wave_speed: f64,
    /// When it was last cut, s: the rows of the steps from then on trace the pressure
    /// and velocity its edge was held at.
    cut_time: f64,
    /// Where the delay line starts, so the buffer's particles go from their own state
    /// to what the edge is held at: the cut material's mean pressure (Pa) and x
    /// velocity (m/s), which the medium beyond need not share (into the same material
    /// it moves on as before).
    cut_state: (f64, f64),
}

/// How deep the buffer behind a cut is, in kernel supports: its particles within the
/// window's reach have their own neighbours all round, so the buffer's far side, which
/// has none beyond it, never shows in the window.
const BUFFER_SUPPORTS: f64 = 2.0;

/// A buffer particle as it was held at the start of a step: where its step puts it
/// back, whatever the step's rates did to it.
#[derive(Clone, Copy, Debug)]
struct Held<const D: usize> {
    i: usize,
    x: Vector<D>,
    v: Vector<D>,
    rho: f64,
    e_tot: f64,
}

impl<const D: usize> Held<D> {
    /// Put particle `i` of `p` back to its held state, moved on by its own x velocity
    /// over `drift` seconds.
    fn put_back(&self, p: &mut Particles<D>, drift: f64) {
        let i = self.i;
        p.x[i] = self.x;
        p.x[i][0] += self.v[0] * drift;
        p.v[i] = self.v;
        p.rho[i] = self.rho;
        p.e_tot[i] = self.e_tot;
    }
}

/// What prepared the step about to start ([`Window::prepare`]).
pub struct Prepared {
    /// Whether particles entered or left.
    pub changed: bool,
    /// Whether the boundaries a leapfrog step's end set were kept and no particle
    /// changed: then the rates that step ended with hold for the step about to start.
    pub rates_hold: bool,
}

/// What a leapfrog step's end set for the step after it ([`StepEnd`]): the velocity
/// the piston or the buffer's edge moves at, the pressure the edge is held at (NaN
/// while the piston stands), and the buffer's particles as held.
#[derive(Clone, Debug)]
struct NextStep<const D: usize> {
    velocity: f64,
    pressure: f64,
    held: Vec<Held<D>>,
}

/// The window's own state beside the particles.
pub struct Window<const D: usize> {
    geometry: GeometryParams,
    params: WindowParams,
    fluid: Material,
    metal: Material,
    centres: Vec<Vector<D>>,
    spacing: f64,
    layers: usize,
    v0: f64,
    /// Width over which the piston takes the mean state next to it, m.
    reach: f64,
    /// The piston: position (m) and the velocity it moves at this step (m/s). Once a
    /// buffer stands, its position is the cut plane, the window's low edge, which
    /// moves at the buffer's velocity.
    pub piston: (f64, f64),
    /// The buffer, once one stands (outflow: buffer, after the first cut).
    buffer: Option<Buffer>,
    /// The buffer's particles as held at the start of the step under way.
    held: Vec<Held<D>>,
    /// Set by a leapfrog step's end for the step after it, until that step's `stepped`.
    next: Option<NextStep<D>>,
    /// Whether the step about to start has its boundaries from the last step's end
    /// (so the rates that step ended with hold for it), until its `prepare`.
    ready: bool,
    /// The first lattice layer not yet in the window.
    pub next_layer: usize,
    /// The medium the piston stands for.
    pub beyond: Beyond,
    /// Each particle's identity (its order of entry), aligned with the particles.
    pub ids: Vec<f64>,
    /// The identity the next particle to enter gets.
    pub next_id: u64,
    /// What has entered and left.
    pub books: Books,
    /// One row of [`WINDOW_COLS`] per step (and one at the start).
    pub rows: Vec<f64>,
}

impl<const D: usize> Window<D> {
    /// The window of `geometry` (which has one) hit at `v0`, with the kernel support
    /// factor `smoothing`.
    pub fn new(
        geometry: &GeometryParams,
        materials: [&Material; 2],
        v0: f64,
        smoothing: f64,
    ) -> Result<Self, String> {
        let params = geometry
            .window
            .ok_or("the scene has no window (geometry.window)")?;
        let centres = if geometry.has_inclusions() {
            place_inclusions::<D>(geometry, geometry.seed)?
        } else {
            vec![]
        };
        let (spacing, layers, _) = lattice_shape(geometry);
        Ok(Self {
            geometry: geometry.clone(),
            params,
            fluid: materials[0].clone(),
            metal: materials[1].clone(),
            centres,
            spacing,
            layers,
            v0,
            reach: WendlandC2::<D>::support(smoothing * spacing),
            piston: (f64::NAN, 0.0),
            buffer: None,
            held: Vec::new(),
            next: None,
            ready: false,
            beyond: Beyond::Acoustic {
                p: 0.0,
                u: 0.0,
                z: f64::INFINITY,
            },
            next_layer: initial_layers(geometry).end,
            ids: Vec::new(),
            next_id: 0,
            books: Books::default(),
            rows: Vec::new(),
        })
    }

    /// The moment the window starts: when the wall shock reaches the suspension, s.
    pub fn start_time(&self) -> Result<f64, String> {
        contact_time(&self.fluid, self.v0, self.geometry.fluid_length)
    }

    /// The full box's state at the start time, over the window: the relaxed lattice
    /// of the window's initial layers with its water in the wall-shock state (at rest,
    /// each node where the shock has compressed the column towards the wall) and its
    /// suspension moved on at -v0.
    pub fn start(&mut self, mut relaxed: State<D>) -> Result<State<D>, String> {
        let t0 = self.start_time()?;
        let g = &self.geometry;
        let shocked = shock_from_reference(&self.fluid, self.v0)?;
        let rho0 = self
            .fluid
            .eos
            .reference_density()
            .ok_or_else(|| format!("'{}' has no reference density", self.fluid.name))?;
        let squeeze = rho0 / shocked.rho;
        let wall = -g.fluid_length;
        let p = &mut relaxed.particles;
        for i in 0..p.len() {
            if p.x[i][0] < 0.0 {
                p.x[i][0] = wall + (p.x[i][0] - wall) * squeeze;
                p.rho[i] = shocked.rho;
                p.v[i] = Vector::zeros();
                p.e_tot[i] = shocked.e;
            } else {
                let e = p.internal_energy(i);
                p.x[i][0] -= self.v0 * t0;
                p.v[i][0] = -self.v0;
                p.e_tot[i] = e + 0.5 * p.v[i].norm_squared();
            }
        }
        let first = initial_layers(g).start;
        self.piston = (wall + first as f64 * self.spacing * squeeze, 0.0);
        self.beyond = Beyond::Material {
            id: 0,
            rho: shocked.rho,
            e: shocked.e,
            p: shocked.p,
            u: 0.0,
        };
        self.ids = (0..p.len()).map(|i| i as f64).collect();
        self.next_id = p.len() as u64;
        relaxed.t = t0;
        relaxed.step = 0;
        self.record(&relaxed);
        Ok(relaxed)
    }

    /// Take the window's state from a checkpoint's rows and identities.
    pub fn resume(&mut self, rows: Vec<f64>, ids: Vec<f64>) -> Result<(), String> {
        let last = rows
            .chunks_exact(WINDOW_COLS)
            .next_back()
            .ok_or("the checkpoint holds no window row")?;
        self.piston = (last[1], last[2]);
        self.next_layer = last[5] as usize;
        self.next_id = last[6] as u64;
        self.books = Books {
            entered: [last[7], last[8], last[9]],
            left: [last[10], last[11], last[12]],
        };
        self.beyond = Beyond::from_row(&last[13..BUFFER_COL]);
        let buffer = &last[BUFFER_COL..];
        self.buffer = buffer[0].is_finite().then_some(Buffer {
            pressure: buffer[0],
            wave_speed: buffer[1],
            cut_time: buffer[2],
            cut_state: (buffer[3], buffer[4]),
        });
        self.ids = ids;
        self.rows = rows;
        Ok(())
    }

    /// Position of the wall ahead at time t, m: the lower face of the next layer to
    /// enter, moving with the undisturbed suspension.
    fn right_wall(&self, t: f64) -> f64 {
        -self.geometry.fluid_length + self.next_layer as f64 * self.spacing - self.v0 * t
    }

    /// The front: the farthest particle whose velocity the shock has changed, m.
    fn front(&self, p: &Particles<D>) -> Option<f64> {
        (0..p.len())
            .filter(|&i| (p.v[i][0] + self.v0).abs() > DISTURBED * self.v0)
            .map(|i| p.x[i][0])
            .max_by(f64::total_cmp)
    }

    /// Make the window ready for the step that starts at `state`: let layers in and
    /// material out as the front requires, set the piston's velocity, and put both
    /// walls into `domain`.
    ///
    /// After a leapfrog step that set the boundaries for this one ([`StepEnd`]), they
    /// are kept unless a cut moves them.
    pub fn prepare(
        &mut self,
        state: &mut State<D>,
        domain: &mut Domain<D>,
    ) -> Result<Prepared, String> {
        let t = state.t;
        let ready = std::mem::take(&mut self.ready);
        let mut changed = false;
        let mut cut = false;
        if let Some(front) = self.front(&state.particles) {
            changed |= self.let_in(state, front + self.params.ahead)?;
            cut = self.let_out(state, front)?;
            changed |= cut;
        }
        let keep = ready && !cut;
        let lo = if let Some(buffer) = self.buffer {
            if keep {
                self.held = self.held_as_they_are(&state.particles);
            } else {
                self.hold_buffer(state, buffer)?;
            }
            None
        } else {
            changed |= self.let_through(state);
            if !keep && let Some(drive) = self.edge_drive(&state.particles, self.piston.0)? {
                self.piston.1 = self.beyond.velocity([&self.fluid, &self.metal], drive)?;
            }
            let (x, u) = self.piston;
            Some(Wall {
                x0: x - u * t,
                velocity: u,
            })
        };
        domain.axes[0] = Axis::Walls {
            lo,
            hi: Some(Wall {
                x0: self.right_wall(0.0),
                velocity: -self.v0,
            }),
        };
        Ok(Prepared {
            changed,
            rates_hold: keep && !changed,
        })
    }

    /// The pressure the piston, or the buffer's edge, at `edge` (m) answers: that of
    /// the first layer next to it (None where there is none).
    fn edge_drive(&self, p: &Particles<D>, edge: f64) -> Result<Option<f64>, String> {
        let layer = match self.buffer {
            Some(_) => self.mean_state(p, edge, |x| x >= edge && x < edge + self.reach)?,
            None => self.layer_at_piston(p, edge)?,
        };
        Ok(layer.map(|l| l.drive))
    }

    /// The buffer's particles (those below the edge) as they are, as held.
    fn held_as_they_are(&self, p: &Particles<D>) -> Vec<Held<D>> {
        (0..p.len())
            .filter(|&i| p.x[i][0] < self.piston.0)
            .map(|i| Held {
                i,
                x: p.x[i],
                v: p.v[i],
                rho: p.rho[i],
                e_tot: p.e_tot[i],
            })
            .collect()
    }

    /// What a checkpoint needs to resume a leapfrog window between steps: the
    /// velocity and edge pressure the last step's end set for the next (None unless
    /// it set them).
    pub fn next_step(&self) -> Option<[f64; 2]> {
        self.ready.then(|| {
            let pressure = self.buffer.map_or(f64::NAN, |b| b.pressure);
            [self.piston.1, pressure]
        })
    }

    /// Resume between two leapfrog steps with what [`Self::next_step`] gave (after
    /// [`Self::resume`]).
    pub fn resume_next_step(&mut self, next: [f64; 2]) {
        self.piston.1 = next[0];
        if let Some(b) = self.buffer.as_mut() {
            b.pressure = next[1];
        }
        self.ready = true;
    }

    /// Let in the lattice layers that lie below `need` (m) at the state's time, each
    /// node where the full box has it then, at rest relative to the suspension.
    fn let_in(&mut self, state: &mut State<D>, need: f64) -> Result<bool, String> {
        let t = state.t;
        let first = self.next_layer;
        let mut end = first;
        while end < self.layers
            && -self.geometry.fluid_length + end as f64 * self.spacing - self.v0 * t < need
        {
            end += 1;
        }
        if end == first {
            return Ok(false);
        }
        let index = CentreIndex::new(
            &self.centres,
            self.geometry.diameter,
            self.geometry.cross_section,
        );
        let mut layers = fill_layers(&self.geometry, &self.fluid, &self.metal, &index, first..end)?;
        let p = &mut state.particles;
        for i in 0..layers.len() {
            let e = layers.internal_energy(i);
            layers.x[i][0] -= self.v0 * t;
            layers.v[i][0] = -self.v0;
            layers.e_tot[i] = e + 0.5 * layers.v[i].norm_squared();
            let (m, v, e_tot) = (layers.m[i], layers.v[i][0], layers.e_tot[i]);
            self.books.entered[0] += m;
            self.books.entered[1] += m * v;
            self.books.entered[2] += m * e_tot;
            p.x.push(layers.x[i]);
            p.v.push(layers.v[i]);
            p.m.push(m);
            p.rho.push(layers.rho[i]);
            p.e_tot.push(e_tot);
            p.material.push(layers.material[i]);
            self.ids.push(self.next_id as f64);
            self.next_id += 1;
        }
        self.next_layer = end;
        Ok(true)
    }

    /// Remove the material more than `behind` behind `front` once a diameter more than
    /// that has gathered, and move the piston up to the cut: half a layer's width
    /// (as compressed there) below it, so its images stand where the removed layer was.
    fn let_out(&mut self, state: &mut State<D>, front: f64) -> Result<bool, String> {
        if front - self.piston.0 <= self.params.behind + self.geometry.diameter {
            return Ok(false);
        }
        let cut = front - self.params.behind;
        if self.params.outflow == Outflow::Buffer {
            if !self.quiet(&state.particles, cut) {
                return Ok(false);
            }
            return self.cut_to_buffer(state, cut).map(|()| true);
        }
        let p = &mut state.particles;
        // The piston goes halfway between the last layer below the cut and the first
        // above it (each the mean x of the particles within a layer's width of the
        // cut, that width as compressed there), so the images of the first kept layer
        // stand where the removed one was. What lies less than 0.3 of a layer above it
        // leaves: in a disordered layer a particle may stand below the halfway plane,
        // and none may stand at the wall.
        let near: Vec<usize> = (0..p.len())
            .filter(|&i| (p.x[i][0] - cut).abs() < self.reach)
            .collect();
        let gap = self.mean_layer_width(p, near.iter().copied());
        let mean_x = |above: bool| {
            let xs: Vec<f64> = near
                .iter()
                .map(|&i| p.x[i][0])
                .filter(|&x| (x >= cut) == above && (x - cut).abs() < gap)
                .collect();
            (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
        };
        let piston = match (mean_x(false), mean_x(true)) {
            (Some(a), Some(b)) => 0.5 * (a + b),
            _ => cut - 0.5 * gap,
        };
        let keep: Vec<bool> = p.x.iter().map(|x| x[0] >= piston + 0.3 * gap).collect();
        self.remove(p, &keep);
        self.piston.0 = piston;
        if let Some(layer) = self.layer_at_piston(p, piston)? {
            self.beyond = self.beyond_of(&layer)?;
        }
        Ok(true)
    }

    /// What lies beyond a cut through `layer`: the material it cut, continued at its
    /// mean state, on its own Hugoniot where it is one material, else acoustically.
    fn beyond_of(&self, layer: &Layer) -> Result<Beyond, String> {
        Ok(match layer.single {
            Some((id, rho, e)) => Beyond::Material {
                id,
                rho,
                e,
                // The pressure of that mean state, so that it answers itself with u.
                p: [&self.fluid, &self.metal][usize::from(id)]
                    .eos
                    .state(rho, e)
                    .map_err(|err| format!("window: the state beyond the cut: {err:?}"))?
                    .p,
                u: layer.u,
            },
            None => Beyond::Acoustic {
                p: layer.p,
                u: layer.u,
                z: layer.z,
            },
        })
    }

    /// The particles that have come within a tenth of a layer of the piston leave
    /// through it, as at an outflow: a mirror image pushes a particle back less the
    /// closer it comes (the kernel's gradient vanishes at zero distance), so one that
    /// outruns the wall would otherwise reach it and stop the run.
    fn let_through(&mut self, state: &mut State<D>) -> bool {
        let p = &mut state.particles;
        let close = |i: usize| p.x[i][0] - self.piston.0 < 0.1 * self.layer_width(p, i);
        if !(0..p.len()).any(close) {
            return false;
        }
        let keep: Vec<bool> = (0..p.len()).map(|i| !close(i)).collect();
        self.remove(p, &keep);
        true
    }

    /// The width along x of particle i's lattice layer, as compressed where it is, m.
    fn layer_width(&self, p: &Particles<D>, i: usize) -> f64 {
        p.m[i] / (p.rho[i] * self.spacing.powi(D as i32 - 1))
    }

    /// The mean layer width of `particles`, or the lattice spacing when there are none.
    fn mean_layer_width(&self, p: &Particles<D>, particles: impl Iterator<Item = usize>) -> f64 {
        let (sum, count) = particles.fold((0.0, 0usize), |(s, n), i| {
            (s + self.layer_width(p, i), n + 1)
        });
        if count > 0 {
            sum / count as f64
        } else {
            self.spacing
        }
    }

    /// Remove the particles whose flag is not set, booking what they carry.
    fn remove(&mut self, p: &mut Particles<D>, keep: &[bool]) {
        for i in (0..p.len()).filter(|&i| !keep[i]) {
            self.books.left[0] += p.m[i];
            self.books.left[1] += p.m[i] * p.v[i][0];
            self.books.left[2] += p.m[i] * p.e_tot[i];
        }
        retain(p, keep);
        let mut k = 0;
        self.ids.retain(|_| {
            k += 1;
            keep[k - 1]
        });
    }

    /// The mean state of the particles within the kernel's reach of the piston at
    /// `piston` (m; None when there are none).
    fn layer_at_piston(&self, p: &Particles<D>, piston: f64) -> Result<Option<Layer>, String> {
        self.mean_state(p, piston, |x| x < piston + self.reach)
    }

    /// The mean state of the particles whose x satisfies `among` (None when there are
    /// none); its drive is that of the layer of them next to the piston at `piston` (m).
    fn mean_state(
        &self,
        p: &Particles<D>,
        piston: f64,
        among: impl Fn(f64) -> bool,
    ) -> Result<Option<Layer>, String> {
        let materials = [&self.fluid, &self.metal];
        let (mut volume, mut mass, mut pv, mut momentum, mut compliance, mut energy) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut ids = [false; 2];
        // The first layer: the particles within one layer's width (as compressed there)
        // of the piston, whose images it moves.
        let first_layer = self.mean_layer_width(p, (0..p.len()).filter(|&i| among(p.x[i][0])));
        let (mut weights, mut weighted_p) = (0.0, 0.0);
        for i in 0..p.len() {
            if !among(p.x[i][0]) {
                continue;
            }
            let m = materials[usize::from(p.material[i]).min(1)];
            let e = p.internal_energy(i);
            ids[usize::from(p.material[i]).min(1)] = true;
            energy += p.m[i] * e;
            let s = m.eos.state(p.rho[i], e).map_err(|e| {
                format!(
                    "window: particle {i} ({}) next to the piston: {e:?}",
                    m.name
                )
            })?;
            let v = p.m[i] / p.rho[i];
            volume += v;
            mass += p.m[i];
            pv += s.p * v;
            momentum += p.m[i] * p.v[i][0];
            compliance += v / (p.rho[i] * s.c * s.c);
            // The weight of the particle's pair with its own image.
            if p.x[i][0] - piston < first_layer {
                weights += v;
                weighted_p += v * s.p;
            }
        }
        if mass == 0.0 {
            return Ok(None);
        }
        let rho = mass / volume;
        // Wood: the mixture's compressibility is the volume-weighted mean of its phases'.
        let bulk = volume / compliance;
        let single = match ids {
            [true, false] => Some(0),
            [false, true] => Some(1),
            _ => None,
        };
        Ok(Some(Layer {
            p: pv / volume,
            drive: if weights > 0.0 {
                weighted_p / weights
            } else {
                pv / volume
            },
            u: momentum / mass,
            z: (rho * bulk).sqrt(),
            rho,
            single: single.map(|id| (id, rho, energy / mass)),
        }))
    }

    /// After a step of `dt` that ended at `state`: put the buffer where its own
    /// motion takes it, as held (booking what that changes as having entered), move
    /// the piston on and book the row.
    ///
    /// After a leapfrog step whose end set the next step's boundaries ([`StepEnd`]),
    /// the buffer is put where that set it instead (already where the step ends), and
    /// the piston's or edge's new velocity and pressure take over once the row is
    /// booked.
    pub fn stepped(&mut self, state: &mut State<D>, dt: f64) {
        // The next hold's particles already stand where the step ends.
        let (held, drift, next) = match self.next.take() {
            Some(n) => (n.held, 0.0, Some((n.velocity, n.pressure))),
            None => (std::mem::take(&mut self.held), dt, None),
        };
        let p = &mut state.particles;
        for h in held {
            let i = h.i;
            self.books.entered[1] += p.m[i] * (h.v[0] - p.v[i][0]);
            self.books.entered[2] += p.m[i] * (h.e_tot - p.e_tot[i]);
            h.put_back(p, drift);
        }
        self.piston.0 += self.piston.1 * dt;
        self.record(state);
        if let Some((velocity, pressure)) = next {
            self.piston.1 = velocity;
            if let Some(b) = self.buffer.as_mut() {
                b.pressure = pressure;
            }
            self.ready = true;
        }
    }

    /// Cut at `cut` (m) into a buffer [`BUFFER_SUPPORTS`] kernel supports deep: what
    /// lies deeper leaves, and the medium beyond is the buffer's mean state, which its
    /// edge is held against until the next cut.
    fn cut_to_buffer(&mut self, state: &mut State<D>, cut: f64) -> Result<(), String> {
        let depth = BUFFER_SUPPORTS * self.reach;
        let p = &mut state.particles;
        let keep: Vec<bool> = p.x.iter().map(|x| x[0] >= cut - depth).collect();
        self.remove(p, &keep);
        self.piston.0 = cut;
        let Some(layer) = self.mean_state(p, cut, |x| x < cut)? else {
            return Err(format!(
                "window: nothing lies within {depth:e} m below the cut at {cut:e} m"
            ));
        };
        // Into the same material the answer goes on ([`Beyond::after_cut`]): the cut
        // water's own mean velocity froze whatever wave was passing, a reshock's
        // overshoot, into every later answer. Into another medium, and from one
        // stretch of a suspension to the next, the cut material's own mean state: the
        // water's Hugoniot answers the suspension's mean pressure with a velocity
        // 85 m/s off (the phases stand apart in pressure), and referring a suspension
        // to the edge's own reading at each cut drifted to 5 % of the pressure in
        // 10 ns. The edge's velocity is set by `hold_buffer`, which follows every cut.
        self.beyond = self
            .beyond
            .after_cut([&self.fluid, &self.metal], self.beyond_of(&layer)?)?;
        self.buffer = Some(Buffer {
            pressure: layer.p,
            wave_speed: layer.z / layer.rho,
            cut_time: state.t,
            cut_state: (layer.p, layer.u),
        });
        Ok(())
    }

    /// Whether a cut at `cut` (m) finds the material it would make the buffer, and
    /// the kept layers within reach above it, at one velocity: the layer means of x
    /// velocity there within [`QUIET`] of v0 of each other. A wave inside the buffer
    /// when it is cut would stand there with nothing to carry it on (the buffer
    /// carries on only what crosses its edge), and its particles, which no force
    /// slows, would run into each other.
    fn quiet(&self, p: &Particles<D>, cut: f64) -> bool {
        let (lo, hi) = (cut - BUFFER_SUPPORTS * self.reach, cut + self.reach);
        let among: Vec<usize> = (0..p.len())
            .filter(|&i| p.x[i][0] >= lo && p.x[i][0] < hi)
            .collect();
        let width = self.mean_layer_width(p, among.iter().copied());
        let bins = ((hi - lo) / width).ceil().max(1.0) as usize;
        let mut sums = vec![(0.0, 0.0); bins];
        for &i in &among {
            let k = (((p.x[i][0] - lo) / width) as usize).min(bins - 1);
            sums[k].0 += p.m[i] * p.v[i][0];
            sums[k].1 += p.m[i];
        }
        let means: Vec<f64> = sums
            .iter()
            .filter(|s| s.1 > 0.0)
            .map(|s| s.0 / s.1)
            .collect();
        let spread = means.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - means.iter().cloned().fold(f64::INFINITY, f64::min);
        spread < QUIET * self.v0
    }

    /// Hold the buffer for the step about to start. Its edge takes the pressure of
    /// the first kept layer above it and the velocity the medium beyond answers that
    /// with; a buffer particle at depth s below the edge takes what the edge had s / c
    /// earlier (c the buffer's sound speed), as an outgoing wave would bring it there,
    /// so the buffer goes on with the wave's profile rather than standing flat against
    /// it. Each particle keeps its own departure from the mean (water and gold at
    /// their own pressures): the changes since the last step are shifted onto it, its
    /// density along its isentrope (dp = c^2 drho). What the shift changes is booked
    /// as having entered.
    fn hold_buffer(&mut self, state: &mut State<D>, buffer: Buffer) -> Result<(), String> {
        let edge = self.piston.0;
        let drive = self
            .edge_drive(&state.particles, edge)?
            .unwrap_or(buffer.pressure);
        let (u, held) = self.buffer_hold(&state.particles, buffer, (edge, state.t), drive, None)?;
        let p = &mut state.particles;
        for h in &held {
            let i = h.i;
            self.books.entered[1] += p.m[i] * h.v[0] - p.m[i] * p.v[i][0];
            self.books.entered[2] += p.m[i] * h.e_tot - p.m[i] * p.e_tot[i];
            p.v[i] = h.v;
            p.rho[i] = h.rho;
            p.e_tot[i] = h.e_tot;
        }
        self.held = held;
        self.buffer = Some(Buffer {
            pressure: drive,
            ..buffer
        });
        self.piston.1 = u;
        Ok(())
    }

    /// How [`Self::hold_buffer`] holds the buffer of `p` for a step that starts at time
    /// t with the edge at x, `(x, t)`, held at pressure `drive`: the edge's velocity and
    /// each buffer particle's held state (its position as it is). `in_step` is the step
    /// under way when the rows do not yet hold it (its start time, edge pressure and
    /// velocity).
    fn buffer_hold(
        &self,
        p: &Particles<D>,
        buffer: Buffer,
        (edge, t): (f64, f64),
        drive: f64,
        in_step: Option<(f64, f64, f64)>,
    ) -> Result<(f64, Vec<Held<D>>), String> {
        let c = buffer.wave_speed;
        let u = self.beyond.velocity([&self.fluid, &self.metal], drive)?;
        // What the edge was held at since the cut (each step's start time, pressure and
        // velocity), and now; before it, the state its delay line starts from.
        let reference = buffer.cut_state;
        // Only as far back as the deepest particle's delay (with a margin) is needed.
        let row = |r: usize| &self.rows[r * WINDOW_COLS..(r + 1) * WINDOW_COLS];
        let sample = |r: usize| (row(r - 1)[0], row(r)[BUFFER_COL], row(r)[2]);
        let horizon = t - 4.0 * self.reach / c;
        let mut start = self.rows.len() / WINDOW_COLS;
        while start > 1 && sample(start - 1).0 >= buffer.cut_time {
            start -= 1;
            if sample(start).0 < horizon {
                break;
            }
        }
        let mut trace: Vec<(f64, f64, f64)> =
            (start..self.rows.len() / WINDOW_COLS).map(sample).collect();
        trace.extend(in_step);
        let t_prev = trace.last().map_or(f64::NEG_INFINITY, |s| s.0);
        trace.push((t, drive, u));
        let at = |tau: f64| -> (f64, f64) {
            let k = trace.partition_point(|s| s.0 <= tau);
            if k == 0 {
                return reference;
            }
            let (t0, p0, u0) = trace[k - 1];
            match trace.get(k) {
                Some(&(t1, p1, u1)) => {
                    let w = (tau - t0) / (t1 - t0);
                    (p0 + w * (p1 - p0), u0 + w * (u1 - u0))
                }
                None => (p0, u0),
            }
        };
        let materials = [&self.fluid, &self.metal];
        let mut held = Vec::new();
        for i in (0..p.len()).filter(|&i| p.x[i][0] < edge) {
            let delay = (edge - p.x[i][0]) / c;
            let (p1, u1) = at(t - delay);
            let (p0, u0) = at(t_prev - delay);
            let (dp, du) = (p1 - p0, u1 - u0);
            let mut e = p.internal_energy(i);
            let mut rho = p.rho[i];
            if dp != 0.0 {
                let m = materials[usize::from(p.material[i]).min(1)];
                let s = m
                    .eos
                    .state(rho, e)
                    .map_err(|err| format!("window: buffer particle {i} ({}): {err:?}", m.name))?;
                let drho = dp / (s.c * s.c);
                e += s.p / (rho * rho) * drho;
                rho += drho;
            }
            let mut v = p.v[i];
            v[0] += du;
            held.push(Held {
                i,
                x: p.x[i],
                v,
                rho,
                e_tot: e + 0.5 * v.norm_squared(),
            });
        }
        Ok((u, held))
    }

    /// The window's low edge where a buffer stands behind it: the particles below it
    /// are the buffer, outside the window (None while the piston stands).
    fn buffer_edge(&self) -> Option<f64> {
        self.buffer.map(|_| self.piston.0)
    }

    /// The state and identities of the particles in the window proper, those above the
    /// edge, once a buffer stands behind it (None while the piston stands: then every
    /// particle is in the window).
    pub fn interior(&self, state: &State<D>) -> Option<(State<D>, Vec<f64>)> {
        let edge = self.buffer_edge()?;
        let keep: Vec<bool> = state.particles.x.iter().map(|x| x[0] >= edge).collect();
        let mut inside = state.clone();
        retain(&mut inside.particles, &keep);
        let ids = self
            .ids
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(id, _)| *id)
            .collect();
        Some((inside, ids))
    }

    fn record(&mut self, state: &State<D>) {
        let b = &self.books;
        self.rows.extend_from_slice(&[
            state.t,
            self.piston.0,
            self.piston.1,
            self.right_wall(state.t),
            state.particles.len() as f64,
            self.next_layer as f64,
            self.next_id as f64,
            b.entered[0],
            b.entered[1],
            b.entered[2],
            b.left[0],
            b.left[1],
            b.left[2],
        ]);
        self.rows.extend_from_slice(&self.beyond.as_row());
        self.rows.extend_from_slice(&match self.buffer {
            Some(b) => [
                b.pressure,
                b.wave_speed,
                b.cut_time,
                b.cut_state.0,
                b.cut_state.1,
            ],
            None => [f64::NAN; 5],
        });
    }
}

/// A leapfrog step's end in a window: the buffer put back where its own motion takes
/// it (the predictor moved it by the rates, which it does not follow), then the
/// buffer held, or the piston's velocity set, for the step after this one, from the
/// predicted state where this one ends. The evaluation there gives both this step's
/// end rates and the next step's start rates, so it sees the mean of the two steps'
/// boundaries (the buffer's states, the piston's velocity): each step's two rates
/// then see its own on average. Nothing is booked here: the corrector updates every
/// particle from the step's start, and [`Window::stepped`] puts the buffer back to
/// what this held, booking that.
impl<const D: usize> StepEnd<D> for Window<D> {
    fn before_end_evaluation(
        &mut self,
        predicted: &mut State<D>,
        domain: &mut Domain<D>,
        t0: f64,
        dt: f64,
    ) -> Result<(), String> {
        let p = &mut predicted.particles;
        for h in &self.held {
            h.put_back(p, dt);
        }
        let (edge, t) = (self.piston.0 + self.piston.1 * dt, t0 + dt);
        let drive = self.edge_drive(p, edge)?;
        let next = match self.buffer {
            Some(buffer) => {
                let step = (t0, buffer.pressure, self.piston.1);
                let pressure = drive.unwrap_or(buffer.pressure);
                let (velocity, held) =
                    self.buffer_hold(p, buffer, (edge, t), pressure, Some(step))?;
                // Where the step ends the buffer goes from this step's hold to the
                // next's; the evaluation there ends this step and starts the next, so it
                // sees their mean (a step's two rates then see its own hold on average).
                for h in &held {
                    let i = h.i;
                    p.v[i] = (p.v[i] + h.v) * 0.5;
                    p.rho[i] = 0.5 * (p.rho[i] + h.rho);
                    p.e_tot[i] = 0.5 * (p.e_tot[i] + h.e_tot);
                }
                NextStep {
                    velocity,
                    pressure,
                    held,
                }
            }
            None => {
                let velocity = match drive {
                    Some(drive) => self.beyond.velocity([&self.fluid, &self.metal], drive)?,
                    None => self.piston.1,
                };
                // The piston's velocity changes where the step ends: the evaluation there
                // ends this step and starts the next, so its images move at the mean of
                // the two (a step's two rates then see its own velocity on average; either
                // side's alone put the pressure 1-3 % off SSP-RK2's in a 1.5 D column).
                let mean = 0.5 * (self.piston.1 + velocity);
                if let Axis::Walls { hi, .. } = domain.axes[0] {
                    domain.axes[0] = Axis::Walls {
                        lo: Some(Wall {
                            x0: edge - mean * t,
                            velocity: mean,
                        }),
                        hi,
                    };
                }
                NextStep {
                    velocity,
                    pressure: f64::NAN,
                    held: Vec::new(),
                }
            }
        };
        self.next = Some(next);
        Ok(())
    }
}

/// Every particle that was ever in the window of `geometry`, `count` of them, in order
/// of entry (the order of the output's particle axis): the lattice layers from the
/// window's first to the last that entered, at the start state of the lattice (its
/// masses and materials never change; its positions are where the full box has them
/// at t = 0, which is what the inclusions' membership is read from).
pub fn everyone<const D: usize>(
    geometry: &GeometryParams,
    [fluid, metal]: [&Material; 2],
    count: usize,
) -> Result<Particles<D>, String> {
    let (_, nx, ny) = lattice_shape(geometry);
    let per_layer = ny.pow(D as u32 - 1);
    let first = initial_layers(geometry).start;
    if !count.is_multiple_of(per_layer) || first + count / per_layer > nx {
        return Err(format!(
            "a window of {count} particles is not a run of whole lattice layers ({per_layer} nodes each) from layer {first} of {nx}"
        ));
    }
    let centres = if geometry.has_inclusions() {
        place_inclusions::<D>(geometry, geometry.seed)?
    } else {
        vec![]
    };
    let index = CentreIndex::new(&centres, geometry.diameter, geometry.cross_section);
    fill_layers(
        geometry,
        fluid,
        metal,
        &index,
        first..first + count / per_layer,
    )
}

/// The rows of [`WINDOW_COLS`] an impact output (or checkpoint) of a window scene
/// holds, read back from their named variables.
pub fn read_rows(impact: &Path) -> Result<Vec<f64>, String> {
    let [dims] = dimension_lengths(impact, ["dim"])?;
    read_table(
        impact,
        "window_record",
        &window_columns(dims).map(|c| c.name),
    )
}

/// The window's outflows that disturb it, read back from its rows ([`WINDOW_COLS`]
/// columns each): the time and piston position of every step in which material left
/// through a mirror piston (a cut, or particles let through). Each sends a wave into
/// the window from behind, which the analysis keeps its measures ahead of. A cut into
/// a buffer (the row after it holds the buffer's pressure) is not one: over the
/// suspension it disturbs the window's pressure by about 1 % of the jump and its
/// velocity by under 1 %, uniformly, which moves no phase against the other
/// (tests/window.rs, docs/window.md).
pub fn outflows(rows: &[f64]) -> Vec<(f64, f64)> {
    let rows: Vec<&[f64]> = rows.chunks_exact(WINDOW_COLS).collect();
    rows.windows(2)
        .filter(|w| w[1][LEFT_MASS_COL] > w[0][LEFT_MASS_COL] && !w[1][BUFFER_COL].is_finite())
        .map(|w| (w[1][0], w[1][1]))
        .collect()
}

/// Keep the particles whose flag is set, in order.
fn retain<const D: usize>(p: &mut Particles<D>, keep: &[bool]) {
    fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
        let mut k = 0;
        v.retain(|_| {
            k += 1;
            keep[k - 1]
        });
    }
    filter(&mut p.x, keep);
    filter(&mut p.v, keep);
    filter(&mut p.m, keep);
    filter(&mut p.rho, keep);
    filter(&mut p.e_tot, keep);
    filter(&mut p.material, keep);
}

/// A snapshot over every particle that was ever in the window (`m`, `material` by
/// identity): those in it at that moment (`ids`) where they are, the others with NaN
/// position, velocity, density and energy.
pub fn over_everyone<const D: usize>(
    state: &State<D>,
    ids: &[f64],
    m: &[f64],
    material: &[u8],
) -> Result<State<D>, String> {
    let n = m.len();
    let nan = Vector::<D>::repeat(f64::NAN);
    let mut p = Particles {
        x: vec![nan; n],
        v: vec![nan; n],
        m: m.to_vec(),
        rho: vec![f64::NAN; n],
        e_tot: vec![f64::NAN; n],
        material: material.to_vec(),
    };
    if ids.len() != state.particles.len() {
        return Err(format!(
            "window snapshot: {} identities for {} particles",
            ids.len(),
            state.particles.len()
        ));
    }
    let s = &state.particles;
    for (i, &id) in ids.iter().enumerate() {
        let j = id as usize;
        if j >= n || s.material[i] != material[j] || s.m[i] != m[j] {
            return Err(format!(
                "window snapshot: particle {i} has no identity {id} in the window's record"
            ));
        }
        p.x[j] = s.x[i];
        p.v[j] = s.v[i];
        p.rho[j] = s.rho[i];
        p.e_tot[j] = s.e_tot[i];
    }
    Ok(State {
        particles: p,
        t: state.t,
        step: state.step,
    })
}

#[cfg(test)]
mod tests {
    use super::{BUFFER_COL, LEFT_MASS_COL, WINDOW_COLS, outflows, window_columns};

    /// A window row at time t with the piston at x and `left` kg gone, no buffer.
    fn row(t: f64, x: f64, left: f64) -> Vec<f64> {
        let mut r = vec![0.0; WINDOW_COLS];
        (r[0], r[1], r[LEFT_MASS_COL]) = (t, x, left);
        r[BUFFER_COL..BUFFER_COL + 3].fill(f64::NAN);
        r
    }

    /// The same row with a buffer held at 20 GPa behind the window.
    fn buffered(t: f64, x: f64, left: f64) -> Vec<f64> {
        let mut r = row(t, x, left);
        r[BUFFER_COL..BUFFER_COL + 3].copy_from_slice(&[20e9, 3000.0, 2.0]);
        r
    }

    /// The named columns are where the row puts them.
    #[test]
    fn columns_name_the_row() {
        let names = window_columns(3).map(|c| c.name);
        assert_eq!(names[LEFT_MASS_COL], "mass_left");
        assert_eq!(names[BUFFER_COL], "buffer_pressure");
        assert_eq!(names[WINDOW_COLS - 1], "buffer_cut_velocity_x");
        assert_eq!(window_columns(1)[7].units, "kg m-2");
    }

    #[test]
    fn outflows_are_the_rows_where_mass_left() {
        let rows: Vec<f64> = [
            row(0.0, -1.0, 0.0),
            row(1.0, -0.9, 0.0),
            row(2.0, 0.5, 3.0),
            row(3.0, 0.6, 3.0),
            row(4.0, 0.7, 3.5),
        ]
        .concat();
        assert_eq!(outflows(&rows), [(2.0, 0.5), (4.0, 0.7)]);
        assert!(outflows(&row(0.0, 0.0, 0.0)).is_empty());
        assert!(outflows(&[]).is_empty());
    }

    #[test]
    fn cuts_into_a_buffer_are_no_outflows() {
        let rows: Vec<f64> = [
            row(0.0, -1.0, 0.0),
            row(1.0, -0.9, 0.5),
            buffered(2.0, 0.5, 3.0),
            buffered(3.0, 0.6, 3.0),
            buffered(4.0, 0.7, 3.5),
        ]
        .concat();
        assert_eq!(outflows(&rows), [(1.0, -0.9)]);
    }
}
