//! The parameter structs of pipeline.yaml, with their defaults. Units are SI
//! throughout. Fields that never change a stage's output (checkpoint interval) are
//! skipped when a section is serialised for its cache key.

use crate::physics::eos::GruneisenForm;
use crate::physics::material::Material;
use serde::{Deserialize, Serialize};

/// The whole pipeline file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineConfig {
    /// Materials beyond the presets (water, gold).
    #[serde(default)]
    pub materials: Vec<MaterialSpec>,
    /// Geometry stage.
    pub geometry: GeometryParams,
    /// Relaxation stage.
    #[serde(default)]
    pub relax: RelaxParams,
    /// Impact stage.
    pub impact: ImpactParams,
    /// Cross-section averaging.
    #[serde(default)]
    pub average: AverageParams,
    /// Analysis.
    #[serde(default)]
    pub analysis: AnalysisParams,
}

/// A material given by its parameters: Mie-Grueneisen (the default kind, for liquids
/// and metals) or an ideal gas (for the classic gas tests, Sod and Noh). One struct
/// with a `kind` rather than a tagged enum, so that files written before ideal gases
/// existed (no `kind`) still read, and serialise, as they did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name used by geometry.fluid / geometry.metal.
    pub name: String,
    /// Which equation of state.
    #[serde(default, skip_serializing_if = "MaterialKind::is_default")]
    pub kind: MaterialKind,
    /// Reference density, kg/m3: Mie-Grueneisen's zero-pressure density, or the density
    /// an ideal gas is filled at (P = 0) before the impact.
    pub rho0: f64,
    /// Hugoniot intercept, m/s (Mie-Grueneisen only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
    /// Hugoniot slope (Mie-Grueneisen only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub s: Option<f64>,
    /// Grueneisen coefficient (Mie-Grueneisen), or ratio of specific heats (ideal gas).
    pub gamma: f64,
    /// Grueneisen form (Mie-Grueneisen only): gamma_rho (the seed's, the default) or
    /// gamma_rho0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub form: Option<GruneisenFormName>,
}

/// The kind of equation of state of a [`MaterialSpec`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialKind {
    /// Mie-Grueneisen with a linear Us-Up Hugoniot: rho0, c, s, gamma, form.
    #[default]
    MieGruneisen,
    /// Ideal gas: gamma (ratio of specific heats) and rho0.
    IdealGas,
}

impl MaterialKind {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

impl MaterialSpec {
    /// The material these parameters describe (checked by validation first: a missing
    /// Hugoniot parameter of a Mie-Grueneisen material reads as NaN here).
    pub fn material(&self) -> Material {
        match self.kind {
            MaterialKind::MieGruneisen => {
                let form = match self.form.unwrap_or_default() {
                    GruneisenFormName::GammaRho => GruneisenForm::GammaRho,
                    GruneisenFormName::GammaRho0 => GruneisenForm::GammaRho0,
                };
                Material::mie_gruneisen(
                    &self.name,
                    self.rho0,
                    self.c.unwrap_or(f64::NAN),
                    self.s.unwrap_or(f64::NAN),
                    self.gamma,
                    form,
                )
            }
            MaterialKind::IdealGas => Material::ideal_gas_at(&self.name, self.gamma, self.rho0),
        }
    }
}

/// Resolve a material name against the presets, then the file's own definitions.
pub fn resolve(name: &str, custom: &[MaterialSpec]) -> Option<Material> {
    Material::preset(name).or_else(|| {
        custom
            .iter()
            .find(|m| m.name == name)
            .map(MaterialSpec::material)
    })
}

/// The Grueneisen form by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GruneisenFormName {
    /// gamma rho (e - e_H).
    #[default]
    GammaRho,
    /// gamma0 rho0 (e - e_H).
    GammaRho0,
}

/// Geometry: the lattice and the spheres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    /// 1 (layers), 2 (cylinders) or 3 (spheres).
    #[serde(default = "three")]
    pub dims: u8,
    /// Inclusion diameter D, m.
    pub diameter: f64,
    /// Lattice nodes per D.
    pub particles_per_diameter: u32,
    /// Length of pure fluid in front of the suspension (L_f), m.
    pub fluid_length: f64,
    /// Length of the suspension (L_fM), m.
    pub suspension_length: f64,
    /// Cross-section side (L_y = L_z), m.
    pub cross_section: f64,
    /// Requested volume fraction of metal in the suspension.
    pub phi: f64,
    /// Seed of the random sequential addition.
    #[serde(default)]
    pub seed: u64,
    /// Carrier liquid.
    #[serde(default = "water")]
    pub fluid: String,
    /// Inclusion material.
    #[serde(default = "gold")]
    pub metal: String,
    /// The states of the two regions at rest, for a shock tube: the fluid region
    /// (x < 0) and the suspension region (x > 0, fluid too: phi = 0) each get their own
    /// density and pressure instead of the reference state, and nothing is hit
    /// (impact.v0 = 0). Absent (the default) for an impact scene; left out of the
    /// serialised form then, so the keys of files without it are what they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialStates>,
    /// Simulate only a window that follows the transmitted shock (absent: the whole
    /// box). The box the other fields describe is then virtual: its inclusions are
    /// placed over the whole suspension as for the full box, and its times and
    /// positions are the full box's, but only the window holds particles. Left out of
    /// the serialised form when absent, so the keys of files without it are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<WindowParams>,
}

/// The window that follows the transmitted shock through the suspension. It starts at
/// the moment the wall shock reaches the suspension, with the last `fluid` metres of
/// the water column already in its wall-shock state (at rest, compressed along x) and
/// `ahead` metres of unshocked suspension. Behind, a piston that moves as the medium
/// beyond it would under the pressure of the layer next to it lets waves out; it
/// advances as the material more than `behind` metres behind the front is removed
/// (docs/window.md). Ahead, undisturbed
/// suspension enters, layer by layer of the virtual lattice, so that `ahead` metres of
/// it always lie in front of the shock.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowParams {
    /// Length of the water column at the start, m (uncompressed: lattice layers of the
    /// column next to the suspension).
    pub fluid: f64,
    /// Unshocked suspension kept ahead of the shock front, m.
    pub ahead: f64,
    /// Material kept behind the shock front, m; what lies farther behind leaves.
    pub behind: f64,
    /// How the window's low end stands in for the material cut away behind it. Always
    /// written into the key: the buffer changed what a window run that cuts computes.
    #[serde(default)]
    pub outflow: Outflow,
}

/// What stands behind a window once material has been cut away.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outflow {
    /// The cut material itself, two kernel supports deep, held on the outgoing wave's
    /// line with a delay that carries the wave on into it: the kept particles see real
    /// neighbours where the removed ones were.
    #[default]
    Buffer,
    /// A mirror-ghost piston at the cut: exact for an ordered lattice (1D), but in a
    /// disordered 3D layer the images do not stand where the removed material was,
    /// and each cut sends a rarefaction into the window (docs/window.md).
    Mirror,
}

impl GeometryParams {
    /// phi = 1: the suspension region is a solid slab of metal (every node in
    /// 0 < x < L_fM), with no random addition; the transmitted shock is then the impact
    /// of the wall-shocked fluid on the bare metal.
    pub fn is_slab(&self) -> bool {
        self.phi == 1.0
    }

    /// Whether inclusions are placed by random sequential addition (0 < phi < 1);
    /// phi = 0 is fluid alone, phi = 1 a slab.
    pub fn has_inclusions(&self) -> bool {
        self.phi > 0.0 && !self.is_slab()
    }

    /// Whether only a window of the box is simulated.
    pub fn is_window(&self) -> bool {
        self.window.is_some()
    }
}

/// The initial states of a shock tube (geometry.initial): one state per region, at rest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialStates {
    /// The fluid region, -L_f < x < 0 (the left state).
    pub fluid: RegionState,
    /// The suspension region, 0 < x < L_fM (the right state).
    pub suspension: RegionState,
}

/// Density and pressure of one region at rest; the energy follows from the EOS.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionState {
    /// Density, kg/m3.
    pub rho: f64,
    /// Pressure, Pa.
    pub p: f64,
}

/// Relaxation to equilibrium at P0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelaxParams {
    /// Equilibrium pressure, Pa.
    #[serde(default)]
    pub p0: f64,
    /// Kinetic-energy tolerance per unit mass, J/kg.
    #[serde(default = "relax_tolerance")]
    pub tolerance: f64,
    /// Step limit.
    #[serde(default = "relax_steps")]
    pub max_steps: u64,
    /// Velocity damping per step, in [0, 1).
    #[serde(default = "relax_damping")]
    pub damping: f64,
}

impl Default for RelaxParams {
    fn default() -> Self {
        Self {
            p0: 0.0,
            tolerance: relax_tolerance(),
            max_steps: relax_steps(),
            damping: relax_damping(),
        }
    }
}

/// Spatial order by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OrderName {
    /// First order.
    #[default]
    First,
    /// Second order.
    Second,
}

/// Limiter by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimiterName {
    /// minmod.
    #[default]
    Minmod,
    /// van Leer.
    VanLeer,
}

/// Which scheme computes the rates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SchemeKind {
    /// Contact SPH (the method).
    #[default]
    Contact,
    /// Standard SPH with Monaghan artificial viscosity (the baseline).
    Monaghan,
}

impl SchemeKind {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The weighting of the Monaghan baseline's pair terms by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MonaghanFormName {
    /// By volume (consistent across density jumps of equal-volume particles).
    #[default]
    Volume,
    /// By mass (the textbook single-phase form).
    Standard,
}

impl MonaghanFormName {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The energy equation's share of a pair's work by name (contact SPH).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnergySplitName {
    /// At the contact velocity u* (the seed's equation).
    #[default]
    Star,
    /// At the centred pair velocity, as the density rate: each particle's energy follows
    /// its own volume change.
    Centred,
}

impl EnergySplitName {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The time integrator by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorName {
    /// SSP-RK2 (Heun): two rate evaluations a step.
    #[default]
    Rk2,
    /// The kick-drift-kick leapfrog: one rate evaluation a step, its end-of-step rates
    /// starting the next.
    Leapfrog,
}

impl IntegratorName {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Scheme options. The scheme kind and the Monaghan options are left out of the
/// serialised form while they hold their defaults, so the keys of files written before
/// the baseline existed are what they were (and `alpha: 1` keys as no alpha at all).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeParams {
    /// Contact SPH or the Monaghan baseline.
    #[serde(default, skip_serializing_if = "SchemeKind::is_default")]
    pub kind: SchemeKind,
    /// Spatial order (contact SPH).
    #[serde(default)]
    pub order: OrderName,
    /// Limiter (contact SPH, second order).
    #[serde(default)]
    pub limiter: LimiterName,
    /// Shock switch (contact SPH, second order).
    #[serde(default = "yes")]
    pub shock_switch: bool,
    /// The energy equation's share of each pair's work (contact SPH); left out of the
    /// serialised form at its default, so older files keep their keys.
    #[serde(default, skip_serializing_if = "EnergySplitName::is_default")]
    pub energy: EnergySplitName,
    /// Linear artificial-viscosity coefficient (Monaghan only), >= 0.
    #[serde(default = "alpha", skip_serializing_if = "is_alpha")]
    pub alpha: f64,
    /// Quadratic artificial-viscosity coefficient (Monaghan only), >= 0.
    #[serde(default = "beta", skip_serializing_if = "is_beta")]
    pub beta: f64,
    /// Volume or mass weighting of the pair terms (Monaghan only).
    #[serde(default, skip_serializing_if = "MonaghanFormName::is_default")]
    pub form: MonaghanFormName,
    /// The time integrator (either scheme); left out of the serialised form at its
    /// default, so older files keep their keys.
    #[serde(default, skip_serializing_if = "IntegratorName::is_default")]
    pub integrator: IntegratorName,
}

impl Default for SchemeParams {
    fn default() -> Self {
        Self {
            kind: SchemeKind::Contact,
            order: OrderName::First,
            limiter: LimiterName::Minmod,
            shock_switch: true,
            energy: EnergySplitName::Star,
            alpha: alpha(),
            beta: beta(),
            form: MonaghanFormName::Volume,
            integrator: IntegratorName::Rk2,
        }
    }
}

/// Impact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpactParams {
    /// Impact velocity, m/s (> 0; 0 for a shock tube, geometry.initial).
    pub v0: f64,
    /// End time, s.
    pub t_end: f64,
    /// Snapshot times, s.
    #[serde(default)]
    pub snapshots: Vec<f64>,
    /// Whether snapshot times count from the moment the shock reaches the suspension.
    #[serde(default)]
    pub snapshots_from_contact: bool,
    /// CFL number, (0, 1].
    #[serde(default = "cfl")]
    pub cfl: f64,
    /// Smoothing length over particle size, [1, 2] (1: the seed's h = d). Left out of
    /// the serialised form at 1, so older files keep their keys.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub smoothing: f64,
    /// Scheme options.
    #[serde(default)]
    pub scheme: SchemeParams,
    /// Section-averaged profiles recorded while the impact runs, evenly spaced over
    /// t_end: the dense time series of the x-t diagram and the front's trajectory,
    /// which a handful of particle snapshots cannot give. 0 records none.
    #[serde(default = "series_count")]
    pub series_count: u32,
    /// Bin width of those profiles along x, in D.
    #[serde(default = "quarter")]
    pub series_bin_width: f64,
    /// Checkpoint interval in simulated time, s (never part of the cache key).
    #[serde(default, skip_serializing)]
    pub checkpoint_interval: Option<f64>,
}

/// Averaging over y and z.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AverageParams {
    /// Bin width along x, in diameters.
    #[serde(default = "quarter")]
    pub bin_width: f64,
}

impl Default for AverageParams {
    fn default() -> Self {
        Self {
            bin_width: quarter(),
        }
    }
}

/// Analysis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisParams {
    /// Relaxation thresholds, fractions of v0.
    #[serde(default = "thresholds")]
    pub thresholds: Vec<f64>,
    /// How far from a front, contact or wall a plateau is sampled, in D.
    #[serde(default = "half")]
    pub margin: f64,
}

impl Default for AnalysisParams {
    fn default() -> Self {
        Self {
            thresholds: thresholds(),
            margin: half(),
        }
    }
}

fn three() -> u8 {
    3
}
fn water() -> String {
    "water".into()
}
fn gold() -> String {
    "gold".into()
}
fn relax_tolerance() -> f64 {
    1e-6
}
fn relax_steps() -> u64 {
    10_000
}
fn relax_damping() -> f64 {
    0.05
}
fn yes() -> bool {
    true
}
/// The seed's smoothing length, h = d.
fn one() -> f64 {
    1.0
}
fn is_one(v: &f64) -> bool {
    *v == 1.0
}
/// Monaghan's usual linear coefficient.
fn alpha() -> f64 {
    1.0
}
/// Monaghan's usual quadratic coefficient.
fn beta() -> f64 {
    2.0
}
fn is_alpha(v: &f64) -> bool {
    *v == alpha()
}
fn is_beta(v: &f64) -> bool {
    *v == beta()
}
fn cfl() -> f64 {
    0.3
}
fn half() -> f64 {
    0.5
}
fn quarter() -> f64 {
    0.25
}
fn series_count() -> u32 {
    200
}
fn thresholds() -> Vec<f64> {
    vec![0.1, 0.05, 0.02]
}
