//! Analysis: what the run says about the physics, each number beside its analytic
//! value. From the section-averaged profiles: the shock front at every snapshot (where
//! the mixture velocity crosses halfway between the states ahead and behind) and its
//! speed in the fluid and in the suspension; the post-shock plateau in the fluid
//! against its Hugoniot and in the suspension against the equilibrium-mixture
//! Hugoniot; the relaxation length (how far behind the front |u_f - u_M| still exceeds
//! each threshold times v0, in D); the metal volume fraction ahead of and behind the
//! front (unchanged but for each phase's own compression means no compaction). From
//! the particles: the aspect ratio of the inclusions behind and ahead of the front.
//! Every snapshot that waves reflected from a wall may already have reached is flagged
//! (stages::waves), and the headline results come from the last unflagged one.
//!
//! The exact validation scenes (experiments/validation/) reuse the same comparison
//! table: a solid slab (phi = 1) is the suspension case with the metal alone, and has
//! no relaxation zone or inclusions; it, a fluid column (phi = 0, [`super::column`])
//! and a shock tube ([`super::tube`]) have exact whole-box solutions (the slab's in
//! [`super::slab`]), against which the particles' L1 errors are reported too
//! ([`super::profile_error`]).

use super::geometry::lattice_shape;
use super::inclusions::{CentreIndex, Membership, shape};
use super::integrity::{self, Integrity};
use super::layers::Layers;
use super::profile_error::{ProfileErrors, l1_errors};
use super::scene::{self, SceneKind};
use super::slab::SlabExact;
use super::waves::Waves;
use super::{as_pairs, column, output_attributes, tube, window};
use crate::config::{AnalysisParams, PipelineConfig};
use crate::engine::stage::{Stage, StageContext};
use crate::io::nc::{dimension_lengths, read_column, read_number};
use crate::io::netcdf::{read_snapshot, read_state};
use crate::io::profiles::{ProfileSet, read_profiles, read_series};
use crate::io::results::{Column, write_results};
use crate::io::schema;
use crate::physics::eos::Eos;
use crate::sph::Vector;
use crate::sph::particles::State;
use nalgebra::DMatrix;

/// The analysis stage.
pub struct AnalysisStage {
    /// Its parameters.
    pub params: AnalysisParams,
    /// The whole configuration (scene, materials, v0 for the analytic values).
    pub config: PipelineConfig,
}

/// What one snapshot shows.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotResult {
    /// Time, s.
    pub t: f64,
    /// Measured front position, m (NaN when none is found).
    pub front: f64,
    /// Relaxation length for each threshold, in D (NaN before the front is in the
    /// suspension).
    pub lengths: Vec<f64>,
    /// For each threshold, whether that length is only a lower bound (the zone
    /// reaches back to the end of the shocked suspension).
    pub at_least: Vec<bool>,
    /// Whether a reflected wave may have reached the front or the zone behind it.
    pub reflected: bool,
    /// Mean aspect ratio of the inclusions behind the front (NaN if none).
    pub shape_behind: f64,
    /// Mean aspect ratio of the inclusions ahead of the front (NaN if none).
    pub shape_ahead: f64,
    /// How whole the inclusions are behind and ahead of the front (more than D / 2
    /// from it), from the metal particles there.
    pub integrity: [Integrity; 2],
}

impl SnapshotResult {
    /// A snapshot of a scene without inclusions (a fluid column, a shock tube): a time,
    /// a front and a flag, no zone and no shapes, for `thresholds` thresholds.
    pub fn without_zone(t: f64, front: f64, reflected: bool, thresholds: usize) -> Self {
        Self {
            t,
            front,
            lengths: vec![f64::NAN; thresholds],
            at_least: vec![false; thresholds],
            reflected,
            shape_behind: f64::NAN,
            shape_ahead: f64::NAN,
            integrity: [Integrity::none(), Integrity::none()],
        }
    }

    /// The longest relaxation length, in D (0 before the front is in the suspension).
    pub fn zone(&self) -> f64 {
        self.lengths.iter().copied().fold(0.0, f64::max)
    }
}

/// A relaxation length over the snapshots that measure it: one snapshot's length moves
/// by 15-30 % from the next as the zone's tail passes single spheres, so a steady
/// zone's length is best read as the mean over every snapshot that sees all of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneSpread {
    /// Mean, in D (NaN when no snapshot counts).
    pub mean: f64,
    /// Sample standard deviation, in D (NaN with fewer than two snapshots).
    pub sd: f64,
    /// How many snapshots count: those no reflected wave may have reached whose zone
    /// for this threshold ends inside the shocked suspension (not a lower bound).
    pub count: usize,
}

/// The spread of threshold `i`'s relaxation length over `snapshots`.
pub fn zone_spread(snapshots: &[SnapshotResult], i: usize) -> ZoneSpread {
    let lengths: Vec<f64> = snapshots
        .iter()
        .filter(|s| !s.reflected && !s.at_least[i] && s.lengths[i].is_finite())
        .map(|s| s.lengths[i])
        .collect();
    let n = lengths.len();
    // 0 / 0 with no snapshot: NaN, as documented.
    let mean = lengths.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (lengths.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    ZoneSpread { mean, sd, count: n }
}

/// Each threshold's [`zone_spread`] over the findings' snapshots, for the report and the
/// output alike; none where the scene has no inclusions.
fn zone_spreads(f: &Findings, thresholds: usize) -> Vec<ZoneSpread> {
    if !f.inclusions {
        return vec![];
    }
    (0..thresholds)
        .map(|i| zone_spread(&f.snapshots, i))
        .collect()
}

/// Mean aspect ratio of the inclusions wholly behind and wholly ahead of `front` in
/// `state` (NaN where there are none), against their shapes `initial` at t = 0.
fn mean_shapes<const D: usize>(
    membership: &Membership,
    initial: &[Option<DMatrix<f64>>],
    state: &State<D>,
    front: f64,
    d: f64,
) -> (f64, f64) {
    let (mut behind, mut ahead) = ((0.0, 0usize), (0.0, 0usize));
    for (i, s0) in initial.iter().enumerate() {
        let (Some(s0), Some((centroid, cov))) = (s0, membership.moments(state, i)) else {
            continue;
        };
        let a = shape(&cov, s0);
        if centroid[0] < front - 0.5 * d {
            behind = (behind.0 + a, behind.1 + 1);
        } else if centroid[0] > front + 0.5 * d {
            ahead = (ahead.0 + a, ahead.1 + 1);
        }
    }
    let mean = |(s, n): (f64, usize)| if n > 0 { s / n as f64 } else { f64::NAN };
    (mean(behind), mean(ahead))
}

/// The inclusions' integrity behind and ahead of the front (more than D / 2 from it),
/// with neighbours within 1.5 lattice spacings. A particle is isolated with at most two
/// metal neighbours (a filament one particle thick, in 2D and 3D), in 1D with none (a
/// layer one particle thick).
fn integrity_around<const D: usize>(
    state: &State<D>,
    owner: &[u32],
    front: f64,
    d: f64,
    spacing: f64,
    domain: &crate::sph::domain::Domain<D>,
) -> Result<[Integrity; 2], String> {
    // Only the particles there (a window's output has slots for those not in it).
    let p = &state.particles;
    let present: Vec<usize> = (0..p.len()).filter(|&i| p.is_present(i)).collect();
    let x: Vec<Vector<D>> = present.iter().map(|&i| p.x[i]).collect();
    let owner: Vec<u32> = present.iter().map(|&i| owner[i]).collect();
    let side = |keep: &dyn Fn(f64) -> bool| -> Result<Integrity, String> {
        let region: Vec<bool> = x.iter().map(|p| keep(p[0])).collect();
        let few = if D == 1 { 0 } else { 2 };
        integrity::measure(&x, &owner, &region, 1.5 * spacing, few, domain)
    };
    Ok([
        side(&|x| x < front - 0.5 * d)?,
        side(&|x| x > front + 0.5 * d)?,
    ])
}

/// A measured value and its analytic counterpart.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Attribute stem, e.g. "fluid_pressure".
    pub name: &'static str,
    /// What it is, with the unit it is printed in.
    pub label: String,
    /// Scale from SI to the printed unit.
    pub scale: f64,
    /// Simulated (NaN when the run holds no snapshot to measure it in).
    pub simulated: f64,
    /// Analytic.
    pub exact: f64,
}

impl Comparison {
    /// (simulated - exact) / |exact|.
    pub fn relative_difference(&self) -> f64 {
        (self.simulated - self.exact) / self.exact.abs()
    }
}

/// Where `u` (bins at `x`, scanned from the right, NaN bins skipped) first rises above
/// `level`, interpolated between bin centres; None if the first bin already does or
/// none does.
pub fn front_position(x: &[f64], u: &[f64], level: f64) -> Option<f64> {
    let mut ahead: Option<usize> = None;
    for b in (0..x.len()).rev().filter(|&b| u[b].is_finite()) {
        if u[b] > level {
            let a = ahead?;
            let w = (level - u[b]) / (u[a] - u[b]);
            return Some(x[b] + w * (x[a] - x[b]));
        }
        ahead = Some(b);
    }
    None
}

/// A relaxation length and whether it is only a lower bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneLength {
    /// Distance behind the front, in the caller's units.
    pub length: f64,
    /// The slip still exceeds the limit in the last bin looked at: the zone reaches
    /// back to the end of the shocked suspension, so it is at least `length` long and
    /// a longer run (or more suspension) would measure more.
    pub at_least: bool,
}

/// How far behind `front` the slip |u_f - u_M| last exceeds `limit`, looking at bins
/// between `back` and the front: 0 if it never does, NaN if no bin lies there (the
/// front has only just passed `back`: nothing is measured yet). The crossing is interpolated
/// linearly between the last bin above the limit and the finite bin behind it, so the
/// length is not rounded to the bin width (a quarter D is 15 % of the paper scene's
/// L(0.1), three times the 5 % a sensitivity study asks to resolve).
pub fn relaxation_length(
    x: &[f64],
    uf: &[f64],
    um: &[f64],
    front: f64,
    back: f64,
    limit: f64,
) -> ZoneLength {
    let slip = |b: usize| (uf[b] - um[b]).abs();
    let looked: Vec<usize> = (0..x.len())
        .filter(|&b| x[b] > back && x[b] <= front)
        .collect();
    if looked.is_empty() {
        return ZoneLength {
            length: f64::NAN,
            at_least: false,
        };
    }
    let Some(k) = looked.iter().position(|&b| slip(b) > limit) else {
        return ZoneLength {
            length: 0.0,
            at_least: false,
        };
    };
    let above = looked[k];
    // The nearest finite bin behind it is at or below the limit (it was looked at
    // first); with none, the zone reaches back to where the looking began.
    let below = looked[..k].iter().rev().find(|&&b| slip(b).is_finite());
    let crossing = match below {
        Some(&b) => x[b] + (limit - slip(b)) / (slip(above) - slip(b)) * (x[above] - x[b]),
        None => x[above],
    };
    // Where no finite bin lies behind the first one above the limit, the zone reaches
    // back past what the profiles hold (the contact, or a window's piston).
    ZoneLength {
        length: front - crossing,
        at_least: below.is_none(),
    }
}

/// Mean of the finite values of `f` over bins with centres in [lo, hi].
pub(super) fn plateau(x: &[f64], f: &[f64], lo: f64, hi: f64) -> f64 {
    let (sum, n) = x
        .iter()
        .zip(f)
        .filter(|(x, v)| **x >= lo && **x <= hi && v.is_finite())
        .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
    if n > 0 { sum / n as f64 } else { f64::NAN }
}

/// How far the bins of `f` with centres in [lo, hi] stray from their plateau (their
/// mean, [`plateau`]): max |f - plateau| / |plateau|. Behind a shock it measures the
/// post-shock oscillations a scheme leaves (a stability study's criterion); NaN where
/// there is no plateau.
pub fn oscillation(x: &[f64], f: &[f64], lo: f64, hi: f64) -> f64 {
    let level = plateau(x, f, lo, hi);
    let worst = x
        .iter()
        .zip(f)
        .filter(|(x, v)| **x >= lo && **x <= hi && v.is_finite())
        .map(|(_, v)| (v - level).abs())
        .fold(f64::NAN, f64::max);
    worst / level.abs()
}

/// Least-squares slope of x over t; with one point, the slope from `origin` (t, x).
pub(super) fn speed(points: &[(f64, f64)], origin: (f64, f64)) -> f64 {
    match points {
        [] => f64::NAN,
        [(t, x)] => (x - origin.1) / (t - origin.0),
        _ => {
            let n = points.len() as f64;
            let (mt, mx) = points
                .iter()
                .fold((0.0, 0.0), |(a, b), (t, x)| (a + t / n, b + x / n));
            let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (t, x)| {
                (a + (t - mt) * (x - mx), b + (t - mt) * (t - mt))
            });
            num / den
        }
    }
}

/// The units the report prints in: the paper's (ns, um, GPa) for liquids and metals;
/// SI for an ideal-gas fluid, whose classic problems are posed with densities,
/// pressures, lengths and times of order one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Units {
    /// Whether the fluid is an ideal gas.
    pub gas: bool,
}

impl Units {
    /// The units for configuration `c`.
    pub fn of(c: &PipelineConfig) -> Result<Self, String> {
        let fluid = &scene::materials(c)?.0[0];
        Ok(Self {
            gas: matches!(fluid.eos, Eos::IdealGas(_)),
        })
    }

    /// Scale from Pa to the printed pressure unit, and its name.
    pub fn pressure(&self) -> (f64, &'static str) {
        if self.gas { (1.0, "Pa") } else { (1e-9, "GPa") }
    }

    /// A time as printed.
    pub(super) fn time(&self, t: f64) -> String {
        if self.gas {
            format!("{t:.3} s")
        } else {
            format!("{:.3} ns", t * 1e9)
        }
    }

    /// A position as printed.
    pub(super) fn position(&self, x: f64) -> String {
        if self.gas {
            format!("{x:+.4} m")
        } else {
            format!("{:+.3} um", x * 1e6)
        }
    }
}

/// Everything the analysis finds, before it is written.
#[derive(Clone, Debug)]
pub struct Findings {
    /// Per snapshot.
    pub snapshots: Vec<SnapshotResult>,
    /// Measured against analytic.
    pub comparisons: Vec<Comparison>,
    /// The snapshot the headline results come from (None: no snapshot shows them; in
    /// the suspension, the front never entered it).
    pub reference: Option<usize>,
    /// The exact front position at each snapshot, m (NaN where there is none).
    pub front_exact: Vec<f64>,
    /// Times of the exact wave pattern, (attribute name, s), stored as attributes.
    pub events: Vec<(&'static str, f64)>,
    /// The exact wave pattern in words, the report's first line.
    pub summary: String,
    /// Whether the scene has inclusions, so that relaxation lengths and aspect ratios
    /// mean something (a suspension); otherwise they are neither stored nor printed.
    pub inclusions: bool,
    /// L1 errors of the reference snapshot's particles against the exact solution
    /// (columns, slabs and shock tubes).
    pub errors: Option<ProfileErrors>,
    /// Text attributes (the note on the paper's pressure).
    pub notes: Vec<(&'static str, String)>,
    /// How the report prints.
    pub units: Units,
    /// The front at every record of the impact's dense time series, with the exact
    /// one: (t, x, x exact) in s, m (x NaN where none is found; empty for the scenes
    /// that do not trace it).
    pub trajectory: Vec<(f64, f64, f64)>,
    /// Further scalar results, (attribute name, value): the fluid's pressure
    /// oscillation behind the wall shock (`fluid_pressure_oscillation`, [`oscillation`]
    /// over the window the fluid plateau is measured in).
    pub extra: Vec<(&'static str, f64)>,
}

/// The front of the mixture velocity profile `u` at time `t`: where it crosses halfway
/// between the state ahead (-v0) and the one behind (at rest in the fluid, the mixture
/// velocity once the shock is in the suspension).
fn front_at(waves: &Waves, x: &[f64], u: &[f64], t: f64) -> f64 {
    front_position(x, u, 0.5 * (velocity_behind(waves, t) - waves.v0)).unwrap_or(f64::NAN)
}

/// The leading edge of the mixture velocity profile `u` at time `t`: where it first
/// departs from the state ahead (-v0) by 1 % of the jump to the state behind (as in
/// [`front_at`]); the state ahead is uniform to round-off, so 1 % is well clear of it.
fn leading_edge(waves: &Waves, x: &[f64], u: &[f64], t: f64) -> f64 {
    let level = -waves.v0 + 0.01 * (velocity_behind(waves, t) + waves.v0);
    front_position(x, u, level).unwrap_or(f64::NAN)
}

/// The velocity behind the wave at time `t`: at rest in the fluid, the mixture's once
/// the shock is in the suspension.
fn velocity_behind(waves: &Waves, t: f64) -> f64 {
    if t > waves.contact_time {
        waves.mixture_velocity
    } else {
        0.0
    }
}

impl AnalysisStage {
    /// The analysis of profiles `set` and particle snapshots (via `snapshot`), with the
    /// initial lattice `initial`, the inclusion centres and the realised phi.
    fn findings<const D: usize>(
        &self,
        set: &ProfileSet,
        dense: &ProfileSet,
        mut snapshot: impl FnMut(usize) -> Result<State<D>, String>,
        initial: &State<D>,
        centres: &[Vector<D>],
        phi: f64,
    ) -> Result<Findings, String> {
        let c = &self.config;
        let (d, v0) = (c.geometry.diameter, c.impact.v0);
        let slab = c.geometry.is_slab();
        let margin = self.params.margin * d;
        let waves = Waves::of(c, phi)?;
        let x = &set.x;
        let membership = Membership::find(
            initial,
            &CentreIndex::new(centres, d, c.geometry.cross_section),
        );
        let owner = integrity::owners(&membership.members, initial.particles.x.len());
        let spacing = d / c.geometry.particles_per_diameter as f64;
        let domain = scene::domain::<D>(c, -v0);
        let shapes0: Vec<_> = (0..centres.len())
            .map(|k| membership.moments(initial, k).map(|m| m.1))
            .collect();
        // The right wall: the Hugoniots give when the equilibrium shock meets it, but the
        // leading edge of a transmitted wave can run ahead of that (at low phi the water
        // between the spheres carries it faster), so the profiles say too: from the
        // first record whose leading edge has come within the margin of the wall, every
        // result is taken to feel the wall.
        let leading_edge_near_wall = |profiles: &ProfileSet, k: usize| {
            let t = profiles.times[k];
            let u = profiles.field("velocity_x_mixture", k);
            let edge = leading_edge(&waves, &profiles.x, u, t);
            edge >= c.geometry.suspension_length - v0 * t - margin
        };
        // Records are in time order, so each set's first such record is its earliest.
        let first_near_wall = |profiles: &ProfileSet| {
            (0..profiles.times.len())
                .find(|&k| leading_edge_near_wall(profiles, k))
                .map(|k| profiles.times[k])
        };
        let wall_reached_at = [first_near_wall(dense), first_near_wall(set)]
            .into_iter()
            .flatten()
            .fold(waves.right_wall_time, f64::min);
        let reflected = |t: f64, behind: f64| t >= wall_reached_at || waves.reflected(t, behind);
        let mut snapshots = Vec::new();
        for (k, &t) in set.times.iter().enumerate() {
            let in_suspension = t > waves.contact_time;
            let front = front_at(&waves, x, set.field("velocity_x_mixture", k), t);
            let contact = waves.contact_position(t);
            let zones: Vec<ZoneLength> = self
                .params
                .thresholds
                .iter()
                .map(|thr| {
                    if in_suspension && front > contact && !slab {
                        let z = relaxation_length(
                            x,
                            set.field("velocity_x_fluid", k),
                            set.field("velocity_x_metal", k),
                            front,
                            contact + margin,
                            thr * v0,
                        );
                        ZoneLength {
                            length: z.length / d,
                            ..z
                        }
                    } else {
                        ZoneLength {
                            length: f64::NAN,
                            at_least: false,
                        }
                    }
                })
                .collect();
            let state = snapshot(k)?;
            let (shape_behind, shape_ahead) = mean_shapes(&membership, &shapes0, &state, front, d);
            let mut result = SnapshotResult {
                t,
                front,
                lengths: zones.iter().map(|z| z.length).collect(),
                at_least: zones.iter().map(|z| z.at_least).collect(),
                reflected: false,
                shape_behind,
                shape_ahead,
                integrity: integrity_around(&state, &owner, front, d, spacing, &domain)?,
            };
            // Every result of a snapshot is measured between the contact and the front:
            // the zone behind the front, and behind it the plateau (in a slab, the metal
            // with no zone), which is sampled back to the contact. So the whole of it
            // must be clear of reflected waves.
            let reach = if front > contact {
                front - contact
            } else {
                result.zone() * d + margin
            };
            result.reflected = reflected(t, reach);
            snapshots.push(result);
        }
        // The front's trajectory over the dense series; the speeds are fitted to it
        // where it has at least two usable points, else to the snapshots' fronts.
        let trajectory: Vec<(f64, f64, f64)> = (0..dense.times.len())
            .map(|k| {
                let t = dense.times[k];
                let u = dense.field("velocity_x_mixture", k);
                (t, front_at(&waves, &dense.x, u, t), waves.front_position(t))
            })
            .collect();
        let dense_fluid: Vec<(f64, f64)> = trajectory
            .iter()
            .filter(|&&(t, f, _)| {
                t < waves.contact_time && f.is_finite() && f > -c.geometry.fluid_length + margin
            })
            .map(|&(t, f, _)| (t, f))
            .collect();
        let dense_suspension: Vec<(f64, f64)> = trajectory
            .iter()
            .filter(|&&(t, f, _)| {
                t > waves.contact_time
                    && f.is_finite()
                    && f > waves.contact_position(t) + 2.0 * margin
                    && !reflected(t, margin)
            })
            .map(|&(t, f, _)| (t, f))
            .collect();
        // The fluid: the last snapshot before the contact with a plateau to measure.
        let fluid_points: Vec<(usize, f64, f64)> = snapshots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.t < waves.contact_time && s.front.is_finite())
            .map(|(k, s)| (k, s.t, s.front))
            .collect();
        let fluid = fluid_points
            .iter()
            .rev()
            .find(|(_, _, f)| f - margin > -c.geometry.fluid_length + margin);
        // With no such snapshot (snapshots counted from the contact), the last record
        // of the dense series before the contact with a plateau.
        let dense_record = (0..dense.times.len()).rev().find(|&k| {
            let (t, f, _) = trajectory[k];
            t < waves.contact_time
                && f.is_finite()
                && f - margin > -c.geometry.fluid_length + margin
        });
        let fluid_window = |name: &str, measure: fn(&[f64], &[f64], f64, f64) -> f64| {
            let (profiles, k, f) = match (fluid, dense_record) {
                (Some(&(k, _, f)), _) => (set, k, f),
                (None, Some(k)) => (dense, k, trajectory[k].1),
                (None, None) => return f64::NAN,
            };
            measure(
                &profiles.x,
                profiles.field(name, k),
                -c.geometry.fluid_length + margin,
                f - margin,
            )
        };
        let fluid_plateau = |name: &str| fluid_window(name, plateau);
        let fluid_speed = if dense_fluid.len() >= 2 {
            speed(&dense_fluid, (0.0, -c.geometry.fluid_length))
        } else {
            speed(
                &fluid_points.iter().map(|p| (p.1, p.2)).collect::<Vec<_>>(),
                (0.0, -c.geometry.fluid_length),
            )
        };
        // The suspension: the last unflagged snapshot with the front inside it, else the
        // last with the front inside it.
        let inside: Vec<usize> = (0..snapshots.len())
            .filter(|&k| {
                let s = &snapshots[k];
                s.t > waves.contact_time
                    && s.front.is_finite()
                    && s.front > waves.contact_position(s.t) + 2.0 * margin
            })
            .collect();
        let reference = inside
            .iter()
            .rev()
            .find(|&&k| !snapshots[k].reflected)
            .or(inside.last())
            .copied();
        let contact_origin = (
            waves.contact_time,
            waves.contact_position(waves.contact_time),
        );
        let mixture_speed = if dense_suspension.len() >= 2 {
            speed(&dense_suspension, contact_origin)
        } else {
            speed(
                &inside
                    .iter()
                    .filter(|&&k| !snapshots[k].reflected)
                    .map(|&k| (snapshots[k].t, snapshots[k].front))
                    .collect::<Vec<_>>(),
                contact_origin,
            )
        };
        let (zone_behind, zone_ahead) = reference.map_or((None, None), |k| {
            let s = &snapshots[k];
            let zone = s.zone() * d;
            let back = waves.contact_position(s.t) + margin;
            let wall = c.geometry.suspension_length - v0 * s.t;
            (
                Some((k, back, (s.front - zone - margin).max(back))),
                Some((k, s.front + margin, wall - margin)),
            )
        });
        let mixture_plateau = |name: &str, zone: Option<(usize, f64, f64)>| {
            zone.map_or(f64::NAN, |(k, lo, hi)| {
                plateau(x, set.field(name, k), lo, hi)
            })
        };
        // Two checks of the plateau behind the zone against conservation, independent of
        // the particles' own densities: the pressure the momentum jump across the
        // (steady) transmitted wave gives for the measured shock speed and velocities,
        // P_b = P_a + rho_a (U - u_a) (u_b - u_a); and, in a slab, the density of the
        // initial lattice layers the plateau holds (their mass over the volume they
        // span, stages::layers). Not in a suspension: there a layer's water and gold
        // part by a good fraction of the spacing as the water flows round the spheres,
        // so its position, and the span of a plateau a few D long, is uncertain by ten
        // per cent (paper.yaml: 1.62 or 1.56 times compressed, from the particles'
        // mean or their centre of mass, against 1.49 exact).
        let density_from_spacing = match zone_behind {
            Some((k, lo, hi)) if slab && !c.geometry.is_window() => {
                let (spacing, _, ny) = lattice_shape(&c.geometry);
                let area = (ny as f64 * spacing).powi(D as i32 - 1);
                let along_x = |s: &State<D>| s.particles.x.iter().map(|p| p[0]).collect();
                let x0: Vec<f64> = along_x(initial);
                let x: Vec<f64> = along_x(&snapshot(k)?);
                let origin = -c.geometry.fluid_length;
                Layers::new(&x0, &x, &initial.particles.m, origin, spacing, area).density(lo, hi)
            }
            _ => f64::NAN,
        };
        let ahead = |name: &str| mixture_plateau(name, zone_ahead);
        let u_ahead = ahead("velocity_x_mixture");
        let pressure_from_jump = ahead("pressure_mixture")
            + ahead("density_mixture")
                * (mixture_speed - u_ahead)
                * (mixture_plateau("velocity_x_mixture", zone_behind) - u_ahead);
        let units = Units::of(c)?;
        let (p_scale, p_unit) = units.pressure();
        let mut comparisons = column::fluid_comparisons(
            &units,
            [
                fluid_speed,
                fluid_plateau("pressure_mixture"),
                fluid_plateau("density_mixture"),
            ],
            [
                waves.fluid_shock_speed,
                waves.fluid_pressure,
                waves.fluid_density,
            ],
        );
        // In a slab the "mixture" is the metal alone: the transmitted shock, and the
        // contact pressure and velocity of the impedance match behind it.
        let (medium, behind) = if slab {
            ("the slab", "the transmitted shock")
        } else {
            ("the suspension", "the zone")
        };
        comparisons.extend([
            Comparison {
                name: "mixture_shock_speed",
                label: format!("shock speed in {medium}, wall frame (m/s)"),
                scale: 1.0,
                simulated: mixture_speed,
                exact: waves.mixture_shock_speed,
            },
            Comparison {
                name: "mixture_pressure",
                label: format!("pressure behind {behind} in {medium} ({p_unit})"),
                scale: p_scale,
                simulated: mixture_plateau("pressure_mixture", zone_behind),
                exact: waves.mixture_pressure,
            },
            Comparison {
                name: "mixture_velocity",
                label: if slab {
                    "contact velocity, metal behind the shock (m/s)".into()
                } else {
                    "mixture velocity behind the zone (m/s)".into()
                },
                scale: 1.0,
                simulated: mixture_plateau("velocity_x_mixture", zone_behind),
                exact: waves.mixture_velocity,
            },
            Comparison {
                name: "mixture_density",
                label: if slab {
                    "metal density behind the transmitted shock (kg/m3)".into()
                } else {
                    "mixture density behind the zone (kg/m3)".into()
                },
                scale: 1.0,
                simulated: mixture_plateau("density_mixture", zone_behind),
                exact: waves.mixture_density,
            },
            Comparison {
                name: "mixture_pressure_from_jump",
                label: format!("  pressure from the measured shock speed and velocity ({p_unit})"),
                scale: p_scale,
                simulated: pressure_from_jump,
                exact: waves.mixture_pressure,
            },
        ]);
        if slab {
            comparisons.push(Comparison {
                name: "mixture_density_from_spacing",
                label: "  metal density from the lattice layers' spacing (kg/m3)".into(),
                scale: 1.0,
                simulated: density_from_spacing,
                exact: waves.mixture_density,
            });
        } else {
            comparisons.extend([
                // Each phase's own volume-weighted pressure behind the zone: at
                // equilibrium both are the mixture's, and apart they say how far from it
                // the phases still are once their velocities agree.
                Comparison {
                    name: "suspension_fluid_pressure",
                    label: format!(
                        "  {} between the inclusions, behind the zone ({p_unit})",
                        c.geometry.fluid
                    ),
                    scale: p_scale,
                    simulated: mixture_plateau("pressure_fluid", zone_behind),
                    exact: waves.mixture_pressure,
                },
                Comparison {
                    name: "suspension_metal_pressure",
                    label: format!(
                        "  {} inclusions, behind the zone ({p_unit})",
                        c.geometry.metal
                    ),
                    scale: p_scale,
                    simulated: mixture_plateau("pressure_metal", zone_behind),
                    exact: waves.mixture_pressure,
                },
                Comparison {
                    name: "metal_fraction_ahead",
                    label: "metal volume fraction ahead of the front".into(),
                    scale: 1.0,
                    simulated: mixture_plateau("volume_fraction_metal", zone_ahead),
                    exact: waves.metal_fraction_ahead,
                },
                Comparison {
                    name: "metal_fraction_behind",
                    label: "metal volume fraction behind the zone (no compaction)".into(),
                    scale: 1.0,
                    simulated: mixture_plateau("volume_fraction_metal", zone_behind),
                    exact: waves.metal_fraction_behind,
                },
            ]);
        }
        // A slab has an exact whole-box solution (stages::slab) when the wave reflected
        // into the fluid is a shock, until a wave meets a wall or comes back to the
        // contact: the reference snapshot's L1 errors against it, if it is that early.
        let errors = match reference {
            Some(k) if slab => match SlabExact::of(c, &waves)? {
                Some(exact) if snapshots[k].t <= exact.until => {
                    let t = snapshots[k].t;
                    Some(l1_errors(&snapshot(k)?, &scene::materials(c)?, |x| {
                        exact.at(x, t)
                    })?)
                }
                _ => None,
            },
            _ => None,
        };
        let front_exact = snapshots
            .iter()
            .map(|s| waves.front_position(s.t))
            .collect();
        let fluid_oscillation = fluid_window("pressure_mixture", oscillation);
        Ok(Findings {
            snapshots,
            comparisons,
            reference,
            front_exact,
            events: vec![
                ("contact_time", waves.contact_time),
                ("right_wall_time", waves.right_wall_time),
                ("right_wall_reached_time", wall_reached_at),
            ],
            summary: format!(
                "the shock reaches {medium} at {} and the right wall at {} (Hugoniots)",
                units.time(waves.contact_time),
                units.time(waves.right_wall_time)
            ),
            inclusions: !slab,
            errors,
            notes: paper_note(c, waves.fluid_pressure),
            units,
            trajectory,
            extra: vec![("fluid_pressure_oscillation", fluid_oscillation)],
        })
    }

    fn run_dim<const D: usize>(&self, ctx: &StageContext) -> Result<(), String> {
        let [average, impact, geometry] = &ctx.inputs[..] else {
            return Err("analysis reads average, impact and geometry".into());
        };
        let set = read_profiles(average)?;
        let dense = read_series(average)?;
        let c = &self.config;
        // A window's particle axis holds every particle that was ever in it: the
        // lattice layers from its first to the last that entered.
        let initial: State<D> = if c.geometry.is_window() {
            let [n] = dimension_lengths(impact, ["particle"])?;
            let materials = scene::materials(c)?;
            State::new(window::everyone(
                &c.geometry,
                [&materials.0[0], &materials.0[1]],
                n,
            )?)
        } else {
            read_state(geometry)?
        };
        let centres: Vec<Vector<D>> = read_column(geometry, schema::INCLUSION_CENTRES.name)?
            .chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect();
        let phi = read_number(geometry, "phi_realised")?;
        let snapshot = |k| read_snapshot::<D>(impact, k);
        let f = match SceneKind::of(c) {
            SceneKind::Suspension | SceneKind::Slab => {
                self.findings(&set, &dense, snapshot, &initial, &centres, phi)?
            }
            SceneKind::Column => column::findings(c, &self.params, &set, snapshot)?,
            SceneKind::ShockTube => tube::findings(c, &self.params, &set, snapshot)?,
        };
        let spreads = zone_spreads(&f, self.params.thresholds.len());
        report(&f, &self.params.thresholds, &spreads);
        self.write(ctx, &f, &spreads)
    }

    fn write(
        &self,
        ctx: &StageContext,
        f: &Findings,
        spreads: &[ZoneSpread],
    ) -> Result<(), String> {
        let thresholds = &self.params.thresholds;
        let (n, m) = (f.snapshots.len(), thresholds.len());
        let mut numbers: Vec<(String, f64)> = vec![];
        for c in &f.comparisons {
            numbers.push((format!("{}_simulated", c.name), c.simulated));
            numbers.push((format!("{}_exact", c.name), c.exact));
            numbers.push((
                format!("{}_relative_difference", c.name),
                c.relative_difference(),
            ));
        }
        for (name, t) in f.events.iter().chain(&f.extra) {
            numbers.push((name.to_string(), *t));
        }
        if let Some(k) = f.reference {
            let s = &f.snapshots[k];
            numbers.push(("reference_time".into(), s.t));
            numbers.push((
                "reference_after_reflection".into(),
                s.reflected as u8 as f64,
            ));
            if f.inclusions {
                for ((thr, l), at_least) in thresholds.iter().zip(&s.lengths).zip(&s.at_least) {
                    numbers.push((format!("relaxation_length_D_{thr}"), *l));
                    numbers.push((
                        format!("relaxation_length_D_{thr}_is_lower_bound"),
                        *at_least as u8 as f64,
                    ));
                }
                numbers.push(("aspect_ratio_behind".into(), s.shape_behind));
                numbers.push(("aspect_ratio_ahead".into(), s.shape_ahead));
            }
        }
        for (thr, z) in thresholds.iter().zip(spreads) {
            numbers.push((format!("relaxation_length_D_{thr}_mean"), z.mean));
            numbers.push((format!("relaxation_length_D_{thr}_sd"), z.sd));
            numbers.push((
                format!("relaxation_length_D_{thr}_snapshots"),
                z.count as f64,
            ));
        }
        if let Some(e) = &f.errors {
            numbers.push(("l1_error_density".into(), e.density));
            numbers.push(("l1_error_velocity".into(), e.velocity));
            numbers.push(("l1_error_pressure".into(), e.pressure));
        }
        let attrs = output_attributes(self.name(), ctx.key, &self.params, &f.notes)?;
        let per = |get: &dyn Fn(&SnapshotResult) -> f64| {
            f.snapshots.iter().map(get).collect::<Vec<f64>>()
        };
        let times = per(&|s| s.t);
        let front = per(&|s| s.front);
        let exact = &f.front_exact;
        let flag = per(&|s| s.reflected as u8 as f64);
        let behind = per(&|s| s.shape_behind);
        let ahead = per(&|s| s.shape_ahead);
        let measure = |side: usize, get: fn(&Integrity) -> f64| {
            f.snapshots
                .iter()
                .map(|s| get(&s.integrity[side]))
                .collect::<Vec<f64>>()
        };
        let integrity = [
            (schema::METAL_SHARE_BEHIND, measure(0, |i| i.metal_share)),
            (schema::METAL_SHARE_AHEAD, measure(1, |i| i.metal_share)),
            (schema::ISOLATED_METAL_BEHIND, measure(0, |i| i.isolated)),
            (schema::ISOLATED_METAL_AHEAD, measure(1, |i| i.isolated)),
            (schema::FRAGMENTS_BEHIND, measure(0, |i| i.fragments)),
            (schema::FRAGMENTS_AHEAD, measure(1, |i| i.fragments)),
        ];
        let lengths: Vec<f64> = f.snapshots.iter().flat_map(|s| s.lengths.clone()).collect();
        let at_least: Vec<f64> = f
            .snapshots
            .iter()
            .flat_map(|s| s.at_least.iter().map(|&b| b as u8 as f64))
            .collect();
        let series_times: Vec<f64> = f.trajectory.iter().map(|p| p.0).collect();
        let series_front: Vec<f64> = f.trajectory.iter().map(|p| p.1).collect();
        let series_exact: Vec<f64> = f.trajectory.iter().map(|p| p.2).collect();
        let one = ["snapshot"];
        let two = ["snapshot", "threshold"];
        write_results(
            &ctx.output_path(self),
            &[
                ("snapshot", n),
                ("threshold", m),
                ("series", series_times.len()),
            ],
            &as_pairs(&attrs),
            &numbers,
            &[
                Column {
                    spec: schema::SNAPSHOT_TIME,
                    dims: &one,
                    data: &times,
                },
                Column {
                    spec: schema::THRESHOLD,
                    dims: &["threshold"],
                    data: thresholds,
                },
                Column {
                    spec: schema::FRONT_POSITION,
                    dims: &one,
                    data: &front,
                },
                Column {
                    spec: schema::FRONT_POSITION_EXACT,
                    dims: &one,
                    data: exact,
                },
                Column {
                    spec: schema::RELAXATION_LENGTH,
                    dims: &two,
                    data: &lengths,
                },
                Column {
                    spec: schema::RELAXATION_LENGTH_AT_LEAST,
                    dims: &two,
                    data: &at_least,
                },
                Column {
                    spec: schema::SERIES_TIME,
                    dims: &["series"],
                    data: &series_times,
                },
                Column {
                    spec: schema::SERIES_FRONT,
                    dims: &["series"],
                    data: &series_front,
                },
                Column {
                    spec: schema::SERIES_FRONT_EXACT,
                    dims: &["series"],
                    data: &series_exact,
                },
                Column {
                    spec: schema::AFTER_REFLECTION,
                    dims: &one,
                    data: &flag,
                },
                Column {
                    spec: schema::ASPECT_RATIO_BEHIND,
                    dims: &one,
                    data: &behind,
                },
                Column {
                    spec: schema::ASPECT_RATIO_AHEAD,
                    dims: &one,
                    data: &ahead,
                },
            ]
            .into_iter()
            .chain(integrity.iter().map(|(spec, data)| Column {
                spec: *spec,
                dims: &one,
                data,
            }))
            .collect::<Vec<_>>(),
        )
    }
}

/// The note on the paper's pressure, for a water scene: the paper's 7.5 GPa against
/// what its own Table 1 EOS gives (`fluid_pressure`, Pa).
pub(super) fn paper_note(c: &PipelineConfig, fluid_pressure: f64) -> Vec<(&'static str, String)> {
    if c.geometry.fluid != "water" {
        return vec![];
    }
    vec![(
        "paper_note",
        format!(
            "The paper states 7.5 GPa behind the shock in water; its Table 1 EOS gives {:.3} GPa for water hit at {} m/s (the analytic value above). The simulated value is compared with the EOS, not with the paper.",
            fluid_pressure * 1e-9,
            c.impact.v0
        ),
    )]
}

/// Print the findings: each measured value beside its analytic one, and each
/// threshold's length over the snapshots (`spreads`, from [`zone_spreads`]).
pub fn report(f: &Findings, thresholds: &[f64], spreads: &[ZoneSpread]) {
    note!("analysis: {}", f.summary);
    note!(
        "  {:<56} {:>12} {:>12} {:>9}",
        "quantity",
        "simulated",
        "exact",
        "diff"
    );
    for c in &f.comparisons {
        note!(
            "  {:<56} {:>12.4} {:>12.4} {:>+8.2}%",
            c.label,
            c.simulated * c.scale,
            c.exact * c.scale,
            100.0 * c.relative_difference()
        );
    }
    if let (Some(e), Some(k)) = (&f.errors, f.reference) {
        note!(
            "  L1 error against the exact solution at t = {}: density {:.4e} kg/m3, velocity {:.4e} m/s, pressure {:.4e} Pa",
            f.units.time(f.snapshots[k].t),
            e.density,
            e.velocity,
            e.pressure
        );
    }
    for s in &f.snapshots {
        let mut line = format!(
            "  t = {}: front {}",
            f.units.time(s.t),
            f.units.position(s.front)
        );
        if f.inclusions {
            let lengths: Vec<String> = thresholds
                .iter()
                .zip(s.lengths.iter().zip(&s.at_least))
                .map(|(t, (l, at_least))| {
                    let relation = if *at_least { ">=" } else { "=" };
                    format!("L({t}) {relation} {l:.2} D")
                })
                .collect();
            let [b, a] = &s.integrity;
            line += &format!(
                ", {}, aspect behind {:.3} ahead {:.3}, metal share of metal neighbours \
                 behind {:.2} ahead {:.2}, isolated {:.2} / {:.2}, fragments an inclusion \
                 {:.2} / {:.2}",
                lengths.join(", "),
                s.shape_behind,
                s.shape_ahead,
                b.metal_share,
                a.metal_share,
                b.isolated,
                a.isolated,
                b.fragments,
                a.fragments
            );
        }
        if s.reflected {
            line += " [after reflection]";
        }
        note!("{line}");
    }
    if !spreads.is_empty() {
        let spreads: Vec<String> = thresholds
            .iter()
            .zip(spreads)
            .map(|(t, z)| format!("L({t}) = {:.2} +- {:.2} D over {}", z.mean, z.sd, z.count))
            .collect();
        note!(
            "  mean and sd over the clean snapshots that see the whole zone: {}",
            spreads.join(", ")
        );
    }
}

impl Stage for AnalysisStage {
    fn name(&self) -> &str {
        "analysis"
    }
    fn version(&self) -> u32 {
        // 2: the fluid plateau falls back on the dense time series.
        // 3: a snapshot is flagged when a reflected wave may have reached any point
        //    between the contact and the front (the plateau is sampled back to the
        //    contact), not only the zone.
        // 4: a slab writes the L1 errors of its reference snapshot against its exact
        //    whole-box solution (stages::slab).
        // 5: the fluid's pressure oscillation behind the wall shock
        //    (fluid_pressure_oscillation) in suspensions, slabs and columns; the
        //    reflection bound leaves out a phase at the other phase's shock pressure
        //    where that is beyond its EOS (it used to fail the analysis).
        // 6: the plateau behind the zone checked against conservation: its pressure from
        //    the measured jump, in a slab its density from the layers' spacing; each
        //    phase's pressure behind the zone in a suspension; results
        //    are flagged from the first record whose wave's leading edge reaches the
        //    right wall (right_wall_reached_time), not only from the Hugoniots' time.
        // 7: the relaxation length's threshold crossing is interpolated between bins
        //    (it was the last bin above the threshold, rounded to the bin width); its
        //    mean and sd over the clean snapshots that see the whole zone; a snapshot
        //    whose front has not yet passed contact + margin measures no length (NaN,
        //    it was 0).
        // 8: the inclusions' integrity behind and ahead of the front at every
        //    snapshot (metal share of metal neighbours, isolated metal, fragments).
        // 9: a relaxation length is a lower bound when no bin with both phases lies
        //    behind its first bin above the threshold (it was: when that bin was the
        //    first looked at), and a window scene's particles not in the window at a
        //    snapshot are left out of every measure.
        9
    }
    fn params(&self) -> serde_yaml::Value {
        let mut v = serde_yaml::to_value(&self.params).expect("parameters serialise");
        // The exact scenes are analysed differently from a suspension: name the scene
        // in their key (a phi = 0 run cached before the column analysis existed is
        // then recomputed), and leave a suspension's key as it was.
        let scene = match SceneKind::of(&self.config) {
            SceneKind::Suspension => None,
            SceneKind::Column => Some("column"),
            SceneKind::Slab => Some("slab"),
            SceneKind::ShockTube => Some("shock_tube"),
        };
        if let (Some(scene), serde_yaml::Value::Mapping(m)) = (scene, &mut v) {
            m.insert("scene".into(), scene.into());
        }
        v
    }
    fn inputs(&self) -> Vec<String> {
        vec!["average".into(), "impact".into(), "geometry".into()]
    }
    fn run(&self, ctx: &StageContext) -> Result<(), String> {
        in_dimension!(self.config.geometry.dims, self, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_is_interpolated_where_the_velocity_crosses_the_level() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let u = [0.0, 0.0, -500.0, -2000.0, f64::NAN];
        // Halfway level -1000 lies between x = 2 (-500) and x = 3 (-2000): at 2 + 1/3.
        let f = front_position(&x, &u, -1000.0).unwrap();
        assert!((f - (2.0 + 1.0 / 3.0)).abs() < 1e-12, "{f}");
        assert_eq!(front_position(&x, &[0.0; 5], -1000.0), None);
        assert_eq!(front_position(&x, &[-2000.0; 5], -1000.0), None);
    }

    #[test]
    fn relaxation_length_is_the_last_exceedance_behind_the_front() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let uf = [0.0, 0.0, 0.0, 0.0, 0.0, -2000.0];
        let um = [0.0, 5.0, 30.0, 100.0, 800.0, -2000.0];
        let front = 4.5;
        let zone = |back, limit| {
            let z = relaxation_length(&x, &uf, &um, front, back, limit);
            (z.length, z.at_least)
        };
        let close = |(a, a_least): (f64, bool), (b, b_least): (f64, bool)| {
            assert!((a - b).abs() < 1e-12 && a_least == b_least, "{a} {b}");
        };
        // 50 is crossed between x = 2 (slip 30) and x = 3 (100): at 2 + 20 / 70.
        close(zone(-1.0, 50.0), (4.5 - (2.0 + 20.0 / 70.0), false));
        // 20 between x = 1 (5) and x = 2 (30): at 1 + 15 / 25.
        close(zone(-1.0, 20.0), (4.5 - 1.6, false));
        // Every bin looked at (x = 3, 4) exceeds the limit: only a lower bound, from
        // the first bin looked at.
        close(zone(2.5, 1.0), (1.5, true));
        assert_eq!(zone(-1.0, 1000.0), (0.0, false));
        // The slip exceeds 4 from x = 1 on: the zone starts in the first bin looked at.
        close(zone(0.5, 4.0), (3.5, true));
        // Looking from x = 0 (slip 0), the crossing of 4 is at x = 0.8.
        close(zone(-1.0, 4.0), (3.7, false));
        // No bin between back and front: no measurement, not a zone of length 0.
        let none = relaxation_length(&x, &uf, &um, front, 4.2, 1.0);
        assert!(none.length.is_nan() && !none.at_least);
    }

    #[test]
    fn relaxation_length_of_an_exponential_slip_is_exact_at_any_bin_width() {
        // Slip 0.3 v0 exp(-(front - x) / 1.5): it falls to 0.1 v0 at 1.5 ln 3 behind
        // the front. Rounded to the bin, half a D would give 1.25 (-24 %); the linear
        // interpolation between bin centres errs by a small part of a bin.
        let (v0, decay, front) = (2000.0, 1.5, 10.0);
        let exact = decay * 3.0_f64.ln();
        for width in [0.05, 0.25, 0.5] {
            let x: Vec<f64> = (0..(front / width) as usize)
                .map(|b| (b as f64 + 0.5) * width)
                .collect();
            let uf: Vec<f64> = x
                .iter()
                .map(|x| -v0 + 0.3 * v0 * (-(front - x) / decay).exp())
                .collect();
            let um = vec![-v0; x.len()];
            let z = relaxation_length(&x, &uf, &um, front, 0.0, 0.1 * v0);
            assert!(!z.at_least);
            assert!(
                (z.length - exact).abs() < 0.01 * exact,
                "bin {width}: {} against {exact}",
                z.length
            );
        }
    }

    #[test]
    fn zone_spread_counts_only_clean_snapshots_that_see_the_whole_zone() {
        let snap = |l: f64, at_least: bool, reflected: bool| SnapshotResult {
            lengths: vec![l],
            at_least: vec![at_least],
            reflected,
            ..SnapshotResult::without_zone(0.0, 0.0, false, 1)
        };
        let snapshots = [
            snap(f64::NAN, false, false), // before the contact
            snap(1.0, true, false),       // the zone fills the shocked suspension
            snap(2.0, false, false),
            snap(3.0, false, false),
            snap(4.0, false, false),
            snap(9.0, false, true), // after a reflection
        ];
        let z = zone_spread(&snapshots, 0);
        assert_eq!((z.mean, z.count), (3.0, 3));
        assert!((z.sd - 1.0).abs() < 1e-12, "{}", z.sd);
        let one = zone_spread(&snapshots[..3], 0);
        assert_eq!((one.mean, one.count), (2.0, 1));
        assert!(one.sd.is_nan());
        let none = zone_spread(&snapshots[..2], 0);
        assert!(none.mean.is_nan() && none.count == 0);
    }

    #[test]
    fn oscillation_is_the_largest_departure_from_the_plateau() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        // A plateau of 10 with a ringing of +-1 (and a NaN bin), then the front.
        let p = [10.0, 11.0, 9.0, f64::NAN, 10.0, 0.0];
        let a = oscillation(&x, &p, 0.0, 4.0);
        assert!((a - 0.1).abs() < 1e-12, "{a}");
        assert_eq!(oscillation(&x, &[10.0; 6], 0.0, 4.0), 0.0);
        assert!(oscillation(&x, &p, 6.0, 7.0).is_nan());
        // The front inside the window would count: the window must end before it.
        assert!(oscillation(&x, &p, 0.0, 5.0) > 0.9);
    }

    #[test]
    fn speed_fits_a_line_or_uses_the_origin() {
        let pts = [(1.0, 3.0), (2.0, 5.0), (3.0, 7.0)];
        assert!((speed(&pts, (0.0, 0.0)) - 2.0).abs() < 1e-12);
        assert!((speed(&pts[..1], (0.0, -1.0)) - 4.0).abs() < 1e-12);
        assert!(speed(&[], (0.0, 0.0)).is_nan());
    }
}
