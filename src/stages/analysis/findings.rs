//! What an analysis finds, shared by every scene's findings (suspension, slab, column,
//! shock tube): per-snapshot results, comparisons with the analytic values, the units
//! the report prints in.

use super::integrity::Integrity;
use super::profile_error::ProfileErrors;
use crate::config::PipelineConfig;
use crate::physics::eos::Eos;
use crate::stages::scene;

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
    /// Why a snapshot of a suspension measures no zone, in words for the report.
    pub no_zone: Option<&'static str>,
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
            no_zone: None,
        }
    }

    /// Whether its relaxation lengths are resolution-limited: the gold behind the front
    /// behind the front has less than [`super::integrity::RESOLVED_INTERIOR`] of its
    /// particles away from the fluid (at most two particles thick).
    pub fn resolution_limited(&self) -> bool {
        self.integrity[0].interior < super::integrity::RESOLVED_INTERIOR
    }

    /// The longest relaxation length, in D (0 before the front is in the suspension).
    pub fn zone(&self) -> f64 {
        self.lengths.iter().copied().fold(0.0, f64::max)
    }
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
    /// The CF units of its SI values, from what its name says it is.
    pub fn units(&self) -> &'static str {
        let n = self.name;
        if n.contains("fraction") {
            "1"
        } else if n.contains("pressure") {
            "Pa"
        } else if n.contains("density") {
            "kg m-3"
        } else if n.contains("speed") || n.contains("velocity") {
            "m s-1"
        } else if n.contains("position") {
            "m"
        } else {
            "1"
        }
    }

    /// What it is in words, for a long_name: the label without its printed unit, or
    /// the name where the label only continues the row above it.
    pub fn description(&self) -> String {
        let label = self.label.trim();
        let label = match label.rfind(" (") {
            Some(k) if label.ends_with(')') => &label[..k],
            _ => label,
        };
        if self.label.starts_with(' ') {
            format!("{} ({label})", self.name.replace('_', " "))
        } else {
            label.to_string()
        }
    }

    /// (simulated - exact) / |exact|.
    pub fn relative_difference(&self) -> f64 {
        (self.simulated - self.exact) / self.exact.abs()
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
    /// Why a comparison has no simulated value, by its name: the report prints the
    /// reason in its row, the output as the `comment` of its `<name>_simulated` variable.
    pub unmeasured: Vec<(&'static str, String)>,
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
