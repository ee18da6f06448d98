//! The findings of a suspension (and of a slab, its phi = 1 case): the front and its
//! zone at every snapshot, the fluid's wall shock before the contact, the transmitted
//! wave's speed and the plateaus either side of it, each against the equilibrium
//! Hugoniots ([`Waves`]), and in a slab the L1 errors against its exact solution.

use super::column;
use super::findings::{Comparison, Findings, SnapshotResult, Units, paper_note};
use super::fronts::{front_at, leading_edge};
use super::integrity;
use super::layers::Layers;
use super::plateaus::{oscillation, plateau};
use super::profile_error::{ProfileErrors, l1_errors};
use super::shapes::{integrity_around, mean_shapes};
use super::speeds::speed;
use super::zones::{ZoneLength, relaxation_length};
use crate::config::{AnalysisParams, PipelineConfig};
use crate::io::profiles::ProfileSet;
use crate::sph::Vector;
use crate::sph::particles::State;
use crate::stages::exact::slab::SlabExact;
use crate::stages::exact::waves::Waves;
use crate::stages::geometry::lattice_shape;
use crate::stages::inclusions::{CentreIndex, Membership};
use crate::stages::scene;

/// The particles of a run as the analysis needs them: each snapshot by index, the
/// initial lattice (for the inclusions' membership and shapes), the inclusion centres.
pub struct Particles<'a, const D: usize, S> {
    /// Snapshot `k`'s state.
    pub snapshot: S,
    /// The initial lattice (a window's: every particle that was ever in it).
    pub initial: &'a State<D>,
    /// The inclusions' centres.
    pub centres: &'a [Vector<D>],
}

/// The analysis of profiles `set` (at the snapshots) and `dense` (the dense time
/// series), and of `particles`, for a scene of realised volume fraction `phi`;
/// `outflows` are a window's ([`crate::stages::window::outflows`]; none in a full box).
pub fn findings<const D: usize, S>(
    c: &PipelineConfig,
    params: &AnalysisParams,
    set: &ProfileSet,
    dense: &ProfileSet,
    mut particles: Particles<'_, D, S>,
    phi: f64,
    outflows: &[(f64, f64)],
) -> Result<Findings, String>
where
    S: FnMut(usize) -> Result<State<D>, String>,
{
    let mut scene = Scene::new(c, params, Waves::of(c, phi)?, set, dense);
    scene.outflows = outflows;
    let snapshots = scene.snapshot_results(&mut particles)?;
    let trajectory = scene.trajectory();
    let fluid = scene.fluid(&snapshots, &trajectory);
    let transmitted = scene.transmitted(&snapshots, &trajectory);
    // The reference snapshot serves a slab's checks against exact results (the layers'
    // density, the L1 errors) and a suspension's material behind the zone: read once.
    let reference = match transmitted.reference {
        Some(k) => Some((k, (particles.snapshot)(k)?)),
        None => None,
    };
    let reference = reference.as_ref().map(|(k, state)| (*k, state));
    let density_from_spacing =
        scene.density_from_spacing(&transmitted, particles.initial, reference);
    // The exact values for the material itself (a window's or a narrow box's realised
    // phi varies along x by several per cent, so the box's mean is not that
    // material's), each from the equilibrium waves at that material's metal fraction
    // before the shock: no compaction of what the plateau behind the zone holds, and
    // the shock speed of the suspension the front swept while its speed was fitted.
    let at_phi = |phi: f64, what: fn(&Waves) -> f64| -> Result<f64, String> {
        Ok(if phi.is_finite() && !scene.slab {
            what(&Waves::of(c, phi)?)
        } else {
            f64::NAN
        })
    };
    let uncompacted = match (transmitted.behind, reference) {
        (Some((_, lo, hi)), Some((_, state))) => at_phi(
            initial_metal_fraction(particles.initial, state, lo, hi),
            |w| w.metal_fraction_behind,
        )?,
        _ => f64::NAN,
    };
    let crossed_speed = match scene.swept_span(&transmitted.fitted) {
        Some((from, to)) if to > from => at_phi(
            initial_metal_fraction(particles.initial, particles.initial, from, to),
            |w| w.mixture_shock_speed,
        )?,
        _ => f64::NAN,
    };
    let units = Units::of(c)?;
    let comparisons = scene.comparisons(
        &units,
        &fluid,
        &transmitted,
        density_from_spacing,
        [uncompacted, crossed_speed],
    );
    // Reasons only for what has no value.
    let mut unmeasured = scene.unmeasured(&units, &snapshots, &transmitted);
    unmeasured.retain(|(name, _)| {
        comparisons
            .iter()
            .any(|c| c.name == *name && !c.simulated.is_finite())
    });
    let errors = scene.slab_errors(&snapshots, reference)?;
    let waves = &scene.waves;
    let front_exact = snapshots
        .iter()
        .map(|s| waves.front_position(s.t))
        .collect();
    let medium = scene.medium();
    Ok(Findings {
        comparisons,
        reference: transmitted.reference,
        front_exact,
        events: vec![
            ("contact_time", waves.contact_time),
            ("right_wall_time", waves.right_wall_time),
            ("right_wall_reached_time", scene.wall_reached_at),
        ],
        summary: format!(
            "the shock reaches {medium} at {} and the right wall at {} (Hugoniots)",
            units.time(waves.contact_time),
            units.time(waves.right_wall_time)
        ),
        inclusions: !scene.slab,
        errors,
        notes: paper_note(c, waves.fluid_pressure),
        units,
        trajectory,
        extra: vec![("fluid_pressure_oscillation", fluid.oscillation)],
        unmeasured,
        snapshots,
    })
}

/// The scene's configuration, exact waves and profiles, with the lengths every
/// measure uses.
struct Scene<'a> {
    c: &'a PipelineConfig,
    params: &'a AnalysisParams,
    waves: Waves,
    set: &'a ProfileSet,
    dense: &'a ProfileSet,
    /// Inclusion diameter, m.
    d: f64,
    v0: f64,
    /// How far a measure keeps from a front, a contact or a wall, m.
    margin: f64,
    /// phi = 1: the "mixture" is the metal alone, with no zone and no inclusions.
    slab: bool,
    /// From when on every result may feel the right wall, s.
    wall_reached_at: f64,
    /// A window's outflows: when and where material left through its piston (t in s,
    /// x in m), each the source of a wave into the window from behind.
    outflows: &'a [(f64, f64)],
}

/// The fluid's wall shock, measured before the contact.
struct Fluid {
    speed: f64,
    pressure: f64,
    density: f64,
    /// The pressure's largest departure from its plateau ([`oscillation`]).
    oscillation: f64,
}

/// The wave transmitted into the suspension, at the reference snapshot.
struct Transmitted {
    /// The snapshot the headline results come from.
    reference: Option<usize>,
    /// Wall-frame shock speed, m/s (NaN where the front sweeps too little suspension
    /// to say: [`MIN_SWEPT`]).
    speed: f64,
    /// The (t, front) points it is fitted to.
    fitted: Vec<(f64, f64)>,
    /// Behind the zone and ahead of the front: (snapshot, from, to) in m.
    behind: Option<(usize, f64, f64)>,
    ahead: Option<(usize, f64, f64)>,
}

impl<'a> Scene<'a> {
    fn new(
        c: &'a PipelineConfig,
        params: &'a AnalysisParams,
        waves: Waves,
        set: &'a ProfileSet,
        dense: &'a ProfileSet,
    ) -> Self {
        let (d, v0) = (c.geometry.diameter, c.impact.v0);
        let mut scene = Self {
            c,
            params,
            waves,
            set,
            dense,
            d,
            v0,
            margin: params.margin * d,
            slab: c.geometry.is_slab(),
            wall_reached_at: f64::INFINITY,
            outflows: &[],
        };
        scene.wall_reached_at = [scene.first_near_wall(dense), scene.first_near_wall(set)]
            .into_iter()
            .flatten()
            .fold(scene.waves.right_wall_time, f64::min);
        scene
    }

    /// "the suspension", or "the slab".
    fn medium(&self) -> &'static str {
        if self.slab {
            "the slab"
        } else {
            "the suspension"
        }
    }

    /// The right wall: the Hugoniots give when the equilibrium shock meets it, but the
    /// leading edge of a transmitted wave can run ahead of that (at low phi the water
    /// between the spheres carries it faster), so the profiles say too: the first
    /// record of `profiles` (in time order) whose leading edge has come within the
    /// margin of the wall, from which every result is taken to feel the wall.
    fn first_near_wall(&self, profiles: &ProfileSet) -> Option<f64> {
        (0..profiles.times.len())
            .find(|&k| {
                let t = profiles.times[k];
                let u = profiles.field("velocity_x_mixture", k);
                let edge = leading_edge(&self.waves, &profiles.x, u, t);
                edge >= self.c.geometry.suspension_length - self.v0 * t - self.margin
            })
            .map(|k| profiles.times[k])
    }

    /// How far the waves a window's outflows send in from behind can have come by time
    /// `t`, m: the farthest, each moving forward from the piston where material left at
    /// the bound [`Waves::signal_speed`]; -inf before anything has left (and in a full
    /// box). A cut through the disordered material far behind the zone disturbs what
    /// lies next to the piston (docs/window.md), so nothing is measured behind this.
    fn rear_disturbance(&self, t: f64) -> f64 {
        rear_disturbance(self.outflows, self.waves.signal_speed, t)
    }

    /// The back of what a snapshot at time `t` measures: the contact, or in a window
    /// whose piston has let material out, the rear disturbance where it lies ahead.
    fn back(&self, t: f64) -> f64 {
        self.waves.contact_position(t).max(self.rear_disturbance(t))
    }

    /// Whether the snapshot's stretch behind its zone, where the plateaus are measured,
    /// is clear of a window's rear disturbance (always, in a full box).
    fn clear_behind(&self, s: &SnapshotResult) -> bool {
        self.rear_disturbance(s.t) + self.margin < s.front - s.zone() * self.d - self.margin
    }

    /// Where the unshocked suspension the front sweeps between the first and the last
    /// of `fronts` ((t, x) each) started, m: unshocked material at x at time t moves at
    /// -v0, so it started at x + v0 t.
    fn swept_span(&self, fronts: &[(f64, f64)]) -> Option<(f64, f64)> {
        let start = |&(t, x): &(f64, f64)| x + self.v0 * t;
        Some((start(fronts.first()?), start(fronts.last()?)))
    }

    /// The length of [`Self::swept_span`], m (0 with no fronts).
    fn swept(&self, fronts: &[(f64, f64)]) -> f64 {
        self.swept_span(fronts).map_or(0.0, |(from, to)| to - from)
    }

    /// Why each comparison that has no simulated value has none, by name.
    fn unmeasured(
        &self,
        units: &Units,
        snapshots: &[SnapshotResult],
        transmitted: &Transmitted,
    ) -> Vec<(&'static str, String)> {
        let window = self.c.geometry.is_window();
        let fluid = if window {
            "the window starts at the contact, with the fluid's shock put in exact".to_string()
        } else {
            "no snapshot or record before the contact shows the fluid's plateau".to_string()
        };
        let speed = format!(
            "the front sweeps {:.1} D of suspension before a reflected wave may reach it \
             (a speed needs {MIN_SWEPT} D)",
            self.swept(&transmitted.fitted) / self.d
        );
        let (behind, ahead) = match transmitted.reference {
            None => {
                let never = "the front never gets into the suspension".to_string();
                (never.clone(), never)
            }
            Some(k) => {
                let s = &snapshots[k];
                let at = format!("at the reference snapshot ({})", units.time(s.t));
                let back = if self.rear_disturbance(s.t).is_finite() {
                    "where the window's cuts' waves can be"
                } else {
                    "the contact"
                };
                (
                    format!("{at} the zone reaches back to {back}: no plateau behind it"),
                    format!("{at} no suspension lies ahead of the front"),
                )
            }
        };
        let jump = "needs the shock speed and both plateaus".to_string();
        [
            ("fluid_shock_speed", fluid.clone()),
            ("fluid_pressure", fluid.clone()),
            ("fluid_density", fluid),
            ("mixture_shock_speed", speed.clone()),
            ("mixture_shock_speed_same_material", speed),
            ("mixture_pressure_from_jump", jump),
            ("metal_fraction_ahead", ahead),
            ("mixture_pressure", behind.clone()),
            ("mixture_velocity", behind.clone()),
            ("mixture_density", behind.clone()),
            ("mixture_density_from_spacing", behind.clone()),
            ("suspension_fluid_pressure", behind.clone()),
            ("suspension_metal_pressure", behind.clone()),
            ("metal_fraction_behind", behind.clone()),
            ("metal_fraction_behind_same_material", behind),
        ]
        .into_iter()
        .collect()
    }

    /// Whether a wave reflected from a wall may have reached anything within `behind`
    /// of the front at time `t` (a window has no left wall: [`Waves::left_wall`]).
    fn reflected(&self, t: f64, behind: f64) -> bool {
        t >= self.wall_reached_at || self.waves.reflected(t, behind)
    }

    /// Each snapshot's front, zone, inclusion shapes and integrity, and its flag.
    fn snapshot_results<const D: usize, S>(
        &self,
        particles: &mut Particles<'_, D, S>,
    ) -> Result<Vec<SnapshotResult>, String>
    where
        S: FnMut(usize) -> Result<State<D>, String>,
    {
        let (c, d, waves, set) = (self.c, self.d, &self.waves, self.set);
        let initial = particles.initial;
        let membership = Membership::find(
            initial,
            &CentreIndex::new(particles.centres, d, c.geometry.cross_section),
        );
        let owner = integrity::owners(&membership.members, initial.particles.x.len());
        let spacing = d / c.geometry.particles_per_diameter as f64;
        let domain = scene::domain::<D>(c, -self.v0);
        // The shape each inclusion started with; none for one the initial particles do
        // not hold whole (a window's last layers to enter cut through a sphere).
        let (x_lo, x_hi) = initial
            .particles
            .x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x[0]), hi.max(x[0]))
            });
        let whole = |k: usize| {
            let c = particles.centres[k][0];
            c - 0.5 * d >= x_lo - 0.5 * spacing && c + 0.5 * d <= x_hi + 0.5 * spacing
        };
        let shapes0: Vec<_> = (0..particles.centres.len())
            .map(|k| {
                whole(k)
                    .then(|| membership.moments(initial, k).map(|m| m.1))
                    .flatten()
            })
            .collect();
        let mut snapshots = Vec::new();
        for (k, &t) in set.times.iter().enumerate() {
            let front = front_at(waves, &set.x, set.field("velocity_x_mixture", k), t);
            let back = self.back(t);
            let zones = self.zones(k, t, front, back);
            let state = (particles.snapshot)(k)?;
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
                no_zone: (!self.slab && zones.iter().all(|z| z.length.is_nan()))
                    .then(|| self.no_zone(t, front)),
            };
            // Every result of a snapshot is measured between the contact (or a window's
            // rear disturbance) and the front: the zone behind the front, and behind it
            // the plateau (in a slab, the metal with no zone), which is sampled back to
            // there. So the whole of it must be clear of reflected waves.
            let reach = if front > back {
                front - back
            } else {
                result.zone() * d + self.margin
            };
            result.reflected = self.reflected(t, reach);
            snapshots.push(result);
        }
        Ok(snapshots)
    }

    /// Why a snapshot at time `t` with its front at `front` measures no zone, where
    /// [`Self::zones`] finds none.
    fn no_zone(&self, t: f64, front: f64) -> &'static str {
        if t <= self.waves.contact_time {
            "the front is not in the suspension"
        } else if !front.is_finite() {
            "no front found"
        } else if self.rear_disturbance(t) + self.margin >= front {
            "the waves of the window's outflows have reached the front"
        } else {
            "no averaging bin lies yet between the contact and the front"
        }
    }

    /// Snapshot `k`'s relaxation length for each threshold, in D, looking behind the
    /// front back to `back` ([`Self::back`]; NaN before the front has passed the
    /// contact, and in a slab).
    fn zones(&self, k: usize, t: f64, front: f64, back: f64) -> Vec<ZoneLength> {
        let set = self.set;
        let in_suspension = t > self.waves.contact_time;
        self.params
            .thresholds
            .iter()
            .map(|thr| {
                if in_suspension && front > back && !self.slab {
                    let z = relaxation_length(
                        &set.x,
                        set.field("velocity_x_fluid", k),
                        set.field("velocity_x_metal", k),
                        front,
                        back + self.margin,
                        thr * self.v0,
                    );
                    ZoneLength {
                        length: z.length / self.d,
                        ..z
                    }
                } else {
                    ZoneLength {
                        length: f64::NAN,
                        at_least: false,
                    }
                }
            })
            .collect()
    }

    /// The front's trajectory over the dense series, with the exact one: (t, x, x
    /// exact).
    fn trajectory(&self) -> Vec<(f64, f64, f64)> {
        let dense = self.dense;
        (0..dense.times.len())
            .map(|k| {
                let t = dense.times[k];
                let u = dense.field("velocity_x_mixture", k);
                (
                    t,
                    front_at(&self.waves, &dense.x, u, t),
                    self.waves.front_position(t),
                )
            })
            .collect()
    }

    /// The wall shock in the fluid: its speed fitted to the dense series where it has
    /// at least two usable points, else to the snapshots' fronts; its plateau at the
    /// last snapshot before the contact with one to measure, else at the last such
    /// record of the dense series.
    fn fluid(&self, snapshots: &[SnapshotResult], trajectory: &[(f64, f64, f64)]) -> Fluid {
        let (g, margin, waves) = (&self.c.geometry, self.margin, &self.waves);
        let dense_fluid: Vec<(f64, f64)> = trajectory
            .iter()
            .filter(|&&(t, f, _)| {
                t < waves.contact_time && f.is_finite() && f > -g.fluid_length + margin
            })
            .map(|&(t, f, _)| (t, f))
            .collect();
        let fluid_points: Vec<(usize, f64, f64)> = snapshots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.t < waves.contact_time && s.front.is_finite())
            .map(|(k, s)| (k, s.t, s.front))
            .collect();
        let fluid = fluid_points
            .iter()
            .rev()
            .find(|(_, _, f)| f - margin > -g.fluid_length + margin);
        let dense_record = (0..self.dense.times.len()).rev().find(|&k| {
            let (t, f, _) = trajectory[k];
            t < waves.contact_time && f.is_finite() && f - margin > -g.fluid_length + margin
        });
        let window = |name: &str, measure: fn(&[f64], &[f64], f64, f64) -> f64| {
            let (profiles, k, f) = match (fluid, dense_record) {
                (Some(&(k, _, f)), _) => (self.set, k, f),
                (None, Some(k)) => (self.dense, k, trajectory[k].1),
                (None, None) => return f64::NAN,
            };
            measure(
                &profiles.x,
                profiles.field(name, k),
                -g.fluid_length + margin,
                f - margin,
            )
        };
        let speed = if dense_fluid.len() >= 2 {
            speed(&dense_fluid, (0.0, -g.fluid_length))
        } else {
            speed(
                &fluid_points.iter().map(|p| (p.1, p.2)).collect::<Vec<_>>(),
                (0.0, -g.fluid_length),
            )
        };
        Fluid {
            speed,
            pressure: window("pressure_mixture", plateau),
            density: window("density_mixture", plateau),
            oscillation: window("pressure_mixture", oscillation),
        }
    }

    /// The transmitted wave: the reference snapshot (the last unflagged one with the
    /// front inside the suspension and, in a window, room behind its zone clear of the
    /// rear disturbance; else the last unflagged one; else the last with the front
    /// inside the suspension), the
    /// shock speed (fitted to the dense series where it has two usable points, else
    /// to the unflagged snapshots' fronts), and the stretches behind the zone and
    /// ahead of the front its plateaus are measured over.
    fn transmitted(
        &self,
        snapshots: &[SnapshotResult],
        trajectory: &[(f64, f64, f64)],
    ) -> Transmitted {
        let (margin, waves) = (self.margin, &self.waves);
        let dense_suspension: Vec<(f64, f64)> = trajectory
            .iter()
            .filter(|&&(t, f, _)| {
                t > waves.contact_time
                    && f.is_finite()
                    && f > waves.contact_position(t) + 2.0 * margin
                    && !self.reflected(t, margin)
            })
            .map(|&(t, f, _)| (t, f))
            .collect();
        let inside: Vec<usize> = (0..snapshots.len())
            .filter(|&k| {
                let s = &snapshots[k];
                s.t > waves.contact_time
                    && s.front.is_finite()
                    && s.front > waves.contact_position(s.t) + 2.0 * margin
            })
            .collect();
        let unflagged = || inside.iter().rev().filter(|&&k| !snapshots[k].reflected);
        let reference = unflagged()
            .find(|&&k| self.clear_behind(&snapshots[k]))
            .or_else(|| unflagged().next())
            .or(inside.last())
            .copied();
        let contact_origin = (
            waves.contact_time,
            waves.contact_position(waves.contact_time),
        );
        let fitted = if dense_suspension.len() >= 2 {
            dense_suspension
        } else {
            inside
                .iter()
                .filter(|&&k| !snapshots[k].reflected)
                .map(|&k| (snapshots[k].t, snapshots[k].front))
                .collect()
        };
        let speed = if self.swept(&fitted) >= MIN_SWEPT * self.d {
            speed(&fitted, contact_origin)
        } else {
            f64::NAN
        };
        let (behind, ahead) = reference.map_or((None, None), |k| {
            let s = &snapshots[k];
            let zone = s.zone() * self.d;
            let back = self.back(s.t) + margin;
            let wall = self.c.geometry.suspension_length - self.v0 * s.t;
            (
                Some((k, back, (s.front - zone - margin).max(back))),
                Some((k, s.front + margin, wall - margin)),
            )
        });
        Transmitted {
            reference,
            speed,
            fitted,
            behind,
            ahead,
        }
    }

    /// The mean of profile `name` over `zone` (NaN with none).
    fn plateau(&self, name: &str, zone: Option<(usize, f64, f64)>) -> f64 {
        zone.map_or(f64::NAN, |(k, lo, hi)| {
            plateau(&self.set.x, self.set.field(name, k), lo, hi)
        })
    }

    /// In a slab (not a window), the density of the initial lattice layers the plateau
    /// behind the transmitted shock holds: their mass over the volume they span
    /// ([`Layers`]), a check against conservation independent of the particles' own
    /// densities. Not in a suspension: there a layer's water and gold part by a good
    /// fraction of the spacing as the water flows round the spheres, so its position,
    /// and the span of a plateau a few D long, is uncertain by ten per cent. NaN where
    /// it does not apply.
    /// `initial` is the initial lattice, `reference` the reference snapshot (its index
    /// and state), whose plateau behind the shock `transmitted` gives.
    fn density_from_spacing<const D: usize>(
        &self,
        transmitted: &Transmitted,
        initial: &State<D>,
        reference: Option<(usize, &State<D>)>,
    ) -> f64 {
        let c = self.c;
        match (transmitted.behind, reference) {
            (Some((_, lo, hi)), Some((_, state))) if self.slab && !c.geometry.is_window() => {
                let (spacing, _, ny) = lattice_shape(&c.geometry);
                let area = (ny as f64 * spacing).powi(D as i32 - 1);
                let along_x = |s: &State<D>| s.particles.x.iter().map(|p| p[0]).collect();
                let x0: Vec<f64> = along_x(initial);
                let x: Vec<f64> = along_x(state);
                let origin = -c.geometry.fluid_length;
                Layers::new(&x0, &x, &initial.particles.m, origin, spacing, area).density(lo, hi)
            }
            _ => f64::NAN,
        }
    }

    /// Every measured value beside its analytic one: the fluid's wall shock, the
    /// transmitted wave and the plateau behind it (with its pressure from the
    /// momentum jump across the steady wave, P_b = P_a + rho_a (U - u_a) (u_b - u_a),
    /// for the measured shock speed and velocities), each phase's pressure and the
    /// metal fraction either side in a suspension, the layers' density in a slab. In a
    /// suspension, `same_material` holds the exact values for the material itself (the
    /// box's realised phi varies along x): the metal fraction behind the zone with no
    /// compaction of the material there, and the equilibrium shock speed of the
    /// suspension the front crossed.
    fn comparisons(
        &self,
        units: &Units,
        fluid: &Fluid,
        transmitted: &Transmitted,
        density_from_spacing: f64,
        same_material: [f64; 2],
    ) -> Vec<Comparison> {
        let [uncompacted, crossed_speed] = same_material;
        let (waves, slab) = (&self.waves, self.slab);
        let (behind_zone, ahead_zone) = (transmitted.behind, transmitted.ahead);
        let behind = |name: &str| self.plateau(name, behind_zone);
        let ahead = |name: &str| self.plateau(name, ahead_zone);
        let u_ahead = ahead("velocity_x_mixture");
        let pressure_from_jump = ahead("pressure_mixture")
            + ahead("density_mixture")
                * (transmitted.speed - u_ahead)
                * (behind("velocity_x_mixture") - u_ahead);
        let (p_scale, p_unit) = units.pressure();
        let mut comparisons = column::fluid_comparisons(
            units,
            [fluid.speed, fluid.pressure, fluid.density],
            [
                waves.fluid_shock_speed,
                waves.fluid_pressure,
                waves.fluid_density,
            ],
        );
        // In a slab the "mixture" is the metal alone: the transmitted shock, and the
        // contact pressure and velocity of the impedance match behind it.
        let medium = self.medium();
        let what_behind = if slab {
            "the transmitted shock"
        } else {
            "the zone"
        };
        comparisons.push(Comparison {
            name: "mixture_shock_speed",
            label: format!("shock speed in {medium}, wall frame (m/s)"),
            scale: 1.0,
            simulated: transmitted.speed,
            exact: waves.mixture_shock_speed,
        });
        if !slab {
            comparisons.push(Comparison {
                name: "mixture_shock_speed_same_material",
                label: "  against the Hugoniot of the suspension it crossed".into(),
                scale: 1.0,
                simulated: transmitted.speed,
                exact: crossed_speed,
            });
        }
        comparisons.extend([
            Comparison {
                name: "mixture_pressure",
                label: format!("pressure behind {what_behind} in {medium} ({p_unit})"),
                scale: p_scale,
                simulated: behind("pressure_mixture"),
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
                simulated: behind("velocity_x_mixture"),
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
                simulated: behind("density_mixture"),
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
            return comparisons;
        }
        let g = &self.c.geometry;
        comparisons.extend([
            // Each phase's own volume-weighted pressure behind the zone: at equilibrium
            // both are the mixture's, and apart they say how far from it the phases
            // still are once their velocities agree.
            Comparison {
                name: "suspension_fluid_pressure",
                label: format!(
                    "  {} between the inclusions, behind the zone ({p_unit})",
                    g.fluid
                ),
                scale: p_scale,
                simulated: behind("pressure_fluid"),
                exact: waves.mixture_pressure,
            },
            Comparison {
                name: "suspension_metal_pressure",
                label: format!("  {} inclusions, behind the zone ({p_unit})", g.metal),
                scale: p_scale,
                simulated: behind("pressure_metal"),
                exact: waves.mixture_pressure,
            },
            Comparison {
                name: "metal_fraction_ahead",
                label: "metal volume fraction ahead of the front".into(),
                scale: 1.0,
                simulated: ahead("volume_fraction_metal"),
                exact: waves.metal_fraction_ahead,
            },
            Comparison {
                name: "metal_fraction_behind",
                label: "metal volume fraction behind the zone (no compaction)".into(),
                scale: 1.0,
                simulated: behind("volume_fraction_metal"),
                exact: waves.metal_fraction_behind,
            },
            Comparison {
                name: "metal_fraction_behind_same_material",
                label: "  against no compaction of the material there".into(),
                scale: 1.0,
                simulated: behind("volume_fraction_metal"),
                exact: uncompacted,
            },
        ]);
        comparisons
    }

    /// A slab has an exact whole-box solution ([`SlabExact`]) when the wave reflected
    /// into the fluid is a shock, until a wave meets a wall or comes back to the
    /// contact: the reference snapshot's L1 errors against it (`reference`: its index
    /// and state), if it is that early; none in a suspension.
    fn slab_errors<const D: usize>(
        &self,
        snapshots: &[SnapshotResult],
        reference: Option<(usize, &State<D>)>,
    ) -> Result<Option<ProfileErrors>, String> {
        let c = self.c;
        let Some((k, state)) = reference.filter(|_| self.slab) else {
            return Ok(None);
        };
        Ok(match SlabExact::of(c, &self.waves)? {
            Some(exact) if snapshots[k].t <= exact.until => {
                let t = snapshots[k].t;
                Some(l1_errors(state, &scene::materials(c)?, |x| exact.at(x, t))?)
            }
            _ => None,
        })
    }
}

/// The suspension, in D, the front must sweep between the first and the last front a
/// speed is fitted to: over less, the wave is still forming (the water between the
/// first spheres carries it ahead) and a fit reads a speed twice the equilibrium one.
const MIN_SWEPT: f64 = 3.0;

/// The metal share of the initial volume (mass over initial density) of the particles
/// that lie between `lo` and `hi` in `state` (the same particle axis as `initial`; a
/// window's absent particles have NaN positions); NaN where none does.
fn initial_metal_fraction<const D: usize>(
    initial: &State<D>,
    state: &State<D>,
    lo: f64,
    hi: f64,
) -> f64 {
    let (p0, p) = (&initial.particles, &state.particles);
    let (mut metal, mut all) = (0.0, 0.0);
    for i in 0..p.len().min(p0.len()) {
        let x = p.x[i][0];
        if x >= lo && x <= hi {
            let v = p0.m[i] / p0.rho[i];
            all += v;
            if p0.material[i] == 1 {
                metal += v;
            }
        }
    }
    metal / all
}

/// How far the waves from `outflows` ((t, x) of each) moving forward at `signal_speed`
/// can have come by time `t`: -inf before the first.
fn rear_disturbance(outflows: &[(f64, f64)], signal_speed: f64, t: f64) -> f64 {
    outflows
        .iter()
        .filter(|o| o.0 < t)
        .map(|&(t0, x0)| x0 + signal_speed * (t - t0))
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::{initial_metal_fraction, rear_disturbance};
    use crate::sph::Vector;
    use crate::stages::analysis::test_states::at_rest;

    #[test]
    fn the_initial_metal_fraction_is_of_the_particles_there_now() {
        // Four particles of equal volume 1 (m = rho), two of them metal; the second
        // metal one has moved out of [0, 1], and the fourth is absent (NaN).
        let at = |x: f64| Vector::<1>::new(x);
        let initial = at_rest(
            &[0.1, 0.2, 0.3, 0.4],
            &[1000.0, 19300.0, 19300.0, 1000.0],
            &[0, 1, 1, 0],
        );
        let mut now = initial.clone();
        now.particles.x = vec![at(0.5), at(0.6), at(1.5), at(f64::NAN)];
        assert_eq!(initial_metal_fraction(&initial, &now, 0.0, 1.0), 0.5);
        assert_eq!(initial_metal_fraction(&initial, &now, 0.0, 2.0), 2.0 / 3.0);
        assert!(initial_metal_fraction(&initial, &now, 5.0, 6.0).is_nan());
    }

    #[test]
    fn the_rear_disturbance_is_the_farthest_outflow_wave() {
        // Two cuts: at 1 ns at x = 0 and at 2 ns at 1 um, waves at 5000 m/s.
        let outflows = [(1e-9, 0.0), (2e-9, 1e-6)];
        assert_eq!(
            rear_disturbance(&outflows, 5000.0, 0.5e-9),
            f64::NEG_INFINITY
        );
        assert_eq!(rear_disturbance(&outflows, 5000.0, 1e-9), f64::NEG_INFINITY);
        // 1.5 ns: only the first, 0.5 ns on: 2.5 um.
        assert!((rear_disturbance(&outflows, 5000.0, 1.5e-9) - 2.5e-6).abs() < 1e-18);
        // 3 ns: the first has come 10 um, the second 1 + 5 um.
        assert!((rear_disturbance(&outflows, 5000.0, 3e-9) - 10e-6).abs() < 1e-18);
        // A later cut far enough ahead leads.
        let ahead = [(1e-9, 0.0), (2e-9, 8e-6)];
        assert!((rear_disturbance(&ahead, 5000.0, 3e-9) - 13e-6).abs() < 1e-18);
        assert_eq!(rear_disturbance(&[], 5000.0, 3e-9), f64::NEG_INFINITY);
    }
}
