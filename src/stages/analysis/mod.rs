//! Analysis: what the run says about the physics, each number beside its analytic
//! value. From the section-averaged profiles: the shock front at every snapshot (where
//! the mixture velocity crosses halfway between the states ahead and behind) and its
//! speed in the fluid and in the suspension; the post-shock plateau in the fluid
//! against its Hugoniot and in the suspension against the equilibrium-mixture
//! Hugoniot; the relaxation length (how far behind the front |u_f - u_M| still exceeds
//! each threshold times v0, in D); the metal volume fraction ahead of and behind the
//! front (unchanged but for each phase's own compression means no compaction). From
//! the particles: the aspect ratio and integrity of the inclusions behind and ahead of
//! the front. Every snapshot that waves reflected from a wall may already have reached
//! is flagged ([`crate::stages::exact::waves`]), and the headline results come from the
//! last unflagged one.
//!
//! The exact validation scenes (experiments/validation/) reuse the same comparison
//! table: a solid slab (phi = 1) is the suspension case with the metal alone, and has
//! no relaxation zone or inclusions; it, a fluid column (phi = 0, [`column`]) and a
//! shock tube ([`tube`]) have exact whole-box solutions ([`crate::stages::exact`]),
//! against which the particles' L1 errors are reported too ([`profile_error`]).
//!
//! The rooms: [`findings`] holds the types every scene's findings share; [`fronts`],
//! [`zones`], [`plateaus`], [`speeds`] and [`shapes`] measure; [`suspension`],
//! [`column`] and [`tube`] are the scenes' findings; [`output`] writes and prints them.

pub mod column;
pub mod findings;
pub mod fronts;
pub mod integrity;
pub mod layers;
pub mod output;
pub mod plateaus;
pub mod profile_error;
pub mod shapes;
pub mod speeds;
pub mod suspension;
pub mod tube;
pub mod zones;

pub use findings::{Comparison, Findings, SnapshotResult, Units};
pub use fronts::front_position;
pub use plateaus::oscillation;
pub use zones::{ZoneLength, ZoneSpread, relaxation_length, zone_spread};

use super::scene::{self, SceneKind};
use super::window;
use crate::config::{AnalysisParams, PipelineConfig};
use crate::engine::stage::{Stage, StageContext};
use crate::io::netcdf_file::{dimension_lengths, read_column, read_number};
use crate::io::particle_states::{read_snapshot, read_state};
use crate::io::profiles::{read_profiles, read_series};
use crate::io::schema;
use crate::sph::Vector;
use crate::sph::particles::State;

/// The analysis stage.
pub struct AnalysisStage {
    /// Its parameters.
    pub params: AnalysisParams,
    /// The whole configuration (scene, materials, v0 for the analytic values).
    pub config: PipelineConfig,
}

impl AnalysisStage {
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
                let particles = suspension::Particles {
                    snapshot,
                    initial: &initial,
                    centres: &centres,
                };
                // The window's outflows, each a wave sent in from behind.
                let outflows = if c.geometry.is_window() {
                    window::outflows(&window::read_rows(impact)?)
                } else {
                    vec![]
                };
                suspension::findings(c, &self.params, &set, &dense, particles, phi, &outflows)?
            }
            SceneKind::Column => column::findings(c, &self.params, &set, snapshot)?,
            SceneKind::ShockTube => tube::findings(c, &self.params, &set, snapshot)?,
        };
        let spreads = zones::zone_spreads(&f, self.params.thresholds.len());
        output::report(&f, &self.params.thresholds, &spreads);
        self.write(ctx, &f, &spreads)
    }
}

impl Stage for AnalysisStage {
    fn name(&self) -> &str {
        "analysis"
    }
    fn version(&self) -> u32 {
        // One line per bump; the whole history is in CHANGELOG.md.
        // 2: the fluid plateau falls back on the dense time series.
        // 3: reflection flag over everything between the contact and the front.
        // 4: a slab's L1 errors against its exact solution.
        // 5: the fluid's pressure oscillation; the reflection bound past an EOS limit.
        // 6: the plateau checked against the momentum jump and the layers' spacing.
        // 7: interpolated threshold crossings; snapshot means and sds of the lengths.
        // 8: the inclusions' integrity either side of the front.
        // 9: lower bounds where no two-phase bin lies behind; window membership.
        // 10: interior gold share and the resolution-limited flag.
        // 11: a window's zones and plateaus end where its outflows' waves can be.
        // 12: a shock speed only over 3 D of suspension; why a value is not measured.
        // 13: CF layout: results as variables, a time coordinate.
        // 14: a window has no left wall to flag reflections from.
        14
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

/// States the analysis' unit tests build by hand.
#[cfg(test)]
pub(crate) mod test_states {
    use crate::sph::Vector;
    use crate::sph::particles::{Particles, State};

    /// A 1D state at rest: particle i at `x[i]` of mass `m[i]`, density `m[i]` (unit
    /// volume) and `material[i]`.
    pub fn at_rest(x: &[f64], m: &[f64], material: &[u8]) -> State<1> {
        let mut p = Particles::default();
        for ((&x, &m), &material) in x.iter().zip(m).zip(material) {
            p.push(
                Vector::<1>::new(x),
                Vector::<1>::zeros(),
                m,
                m,
                0.0,
                material,
            );
        }
        State::new(p)
    }
}
