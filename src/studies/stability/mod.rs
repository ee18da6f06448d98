//! Stability maps: where each scheme fails. Every run of a study with a `stability`
//! section is a result: a completed run is `stable` or `oscillating` (the fluid's
//! pressure behind the wall shock strays from its plateau by more than the stated
//! limit), a failed one is the kind of breakdown the solver's guards (or the 1D
//! crossing check) named, with its step, time, particle and place. A run that
//! completes where the exact wave pattern does not exist (past an EOS's limit) has no
//! analysis: it is `unanalysed`. The table, the
//! charts (outcome over v0 and CFL, one chart per scheme, one panel per case) and the
//! CFL limit of each scheme are built from these entries alone, and the entries come
//! from the cache (analysis outputs and failure records), so `figures` redraws them
//! computing nothing. The table and the CFL limits are written by [`table`], the
//! charts drawn by [`chart`].

use crate::config::PipelineConfig;
use crate::config::experiment::{Experiment, Stability, plain};
use crate::engine::stage::Breakdown;
use crate::io::netcdf_file::read_number;
use crate::stages::exact::{slab::SlabExact, waves::Waves};
use crate::stages::scene;
use std::path::{Path, PathBuf};

mod chart;
mod table;

pub use chart::figures;
pub use table::{csv, limits_table, write};

/// Every outcome kind, in legend order: (kind, legend label, colour). The completed
/// kinds first, then the physical limit, then the numerical breakdowns.
pub const KINDS: [(&str, &str, (u8, u8, u8)); 11] = [
    ("stable", "stable", (76, 175, 80)),
    ("oscillating", "oscillating", (255, 213, 79)),
    ("unanalysed", "ran; exact state past EOS", (189, 189, 189)),
    ("eos_limit", "EOS limit hit", (126, 87, 194)),
    ("negative_density", "negative density", (229, 57, 53)),
    ("not_finite", "NaN / infinite", (33, 33, 33)),
    ("crossing", "particles crossed", (255, 138, 101)),
    ("through_wall", "through a wall", (141, 110, 99)),
    ("time_step_collapse", "time step collapse", (30, 136, 229)),
    ("boundary", "window boundary", (0, 150, 136)),
    ("neighbours", "neighbour search", (240, 98, 146)),
];

/// The kind of a run that completed but whose analysis failed (no exact state).
pub const UNANALYSED: &str = "unanalysed";

/// The record of a run whose impact completed but whose analysis failed with
/// `message`: kept like a breakdown so that `figures` reads it back.
pub fn unanalysed(message: &str) -> Breakdown {
    Breakdown {
        kind: UNANALYSED.into(),
        step: 0,
        time: 0.0,
        particle: None,
        material: None,
        x: None,
        message: message.into(),
    }
}

/// Index of `kind` in [`KINDS`]; unknown kinds count as the last (never expected).
pub fn kind_index(kind: &str) -> usize {
    KINDS
        .iter()
        .position(|(k, _, _)| *k == kind)
        .unwrap_or(KINDS.len() - 1)
}

/// How one run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// One of [`KINDS`].
    pub kind: String,
    /// The stage that failed ("" for a completed run).
    pub stage: String,
    /// The failed step (None for a completed run).
    pub step: Option<u64>,
    /// Time at the start of the failed step, s (NaN for a completed run).
    pub time: f64,
    /// The particle to blame, if any.
    pub particle: Option<usize>,
    /// Its material ("" if none).
    pub material: String,
    /// Its x at the start of the failed step, m (NaN if none).
    pub x: f64,
    /// The fluid's pressure oscillation behind the wall shock (NaN for a failed run
    /// or where the analysis found no plateau).
    pub oscillation: f64,
    /// The diagnosis of a failed run; "" for a completed one.
    pub message: String,
}

impl Outcome {
    /// A completed run: oscillating above `limit`, else stable (also where no plateau
    /// was measured: then `oscillation` is NaN).
    pub fn completed(oscillation: f64, limit: f64) -> Self {
        Self {
            kind: if oscillation > limit {
                "oscillating"
            } else {
                "stable"
            }
            .into(),
            stage: String::new(),
            step: None,
            time: f64::NAN,
            particle: None,
            material: String::new(),
            x: f64::NAN,
            oscillation,
            message: String::new(),
        }
    }

    /// A run whose stage `stage` broke down (or, kind `unanalysed`, could not be
    /// analysed: no step or time then).
    pub fn failed(stage: &str, b: &Breakdown) -> Self {
        let located = b.kind != UNANALYSED;
        Self {
            kind: b.kind.clone(),
            stage: stage.into(),
            step: located.then_some(b.step),
            time: if located { b.time } else { f64::NAN },
            particle: b.particle,
            material: b.material.clone().unwrap_or_default(),
            x: b.x.unwrap_or(f64::NAN),
            oscillation: f64::NAN,
            message: b.message.clone(),
        }
    }

    /// The completed outcome of a run from its analysis output.
    pub fn from_analysis(analysis: &Path, limit: f64) -> Result<Self, String> {
        let oscillation = read_number(analysis, "fluid_pressure_oscillation").unwrap_or(f64::NAN);
        Ok(Self::completed(oscillation, limit))
    }
}

/// One run of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Its case (the panel).
    pub case: String,
    /// Its scheme (the chart).
    pub scheme: String,
    /// Impact velocity, m/s.
    pub v0: f64,
    /// CFL number.
    pub cfl: f64,
    /// Whether the exact solution of the scene at this v0 is already beyond an EOS's
    /// limit (see [`past_eos_limit`]): such runs do not bound the CFL limit.
    pub past_eos_limit: bool,
    /// How it ended.
    pub outcome: Outcome,
    /// The artifact or record the outcome was read from.
    pub source: PathBuf,
}

/// The chart label of run `r`: its swept impact.scheme.* values, named by
/// `st.labels` in the order the combinations first appear, else joined.
pub fn scheme_labels(exp: &Experiment, st: &Stability) -> Vec<String> {
    let (of_run, groups) = exp.combinations(|n| n.starts_with("impact.scheme."));
    of_run
        .into_iter()
        .map(|k| {
            st.labels.get(k).cloned().unwrap_or_else(|| {
                if groups[k].is_empty() {
                    "default scheme".into()
                } else {
                    groups[k]
                        .iter()
                        .map(|(n, v)| format!("{}={}", &n["impact.scheme.".len()..], plain(v)))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            })
        })
        .collect()
}

/// Whether the exact solution of `c` up to its t_end leaves the material model: the
/// fluid behind the wall shock, or the transmitted state in the metal (the
/// equilibrium mixture in a suspension), is refused by its equation of state (gold in
/// the seed's form: an imaginary sound speed from rho/rho0 = 1.842 on the isentrope;
/// water: the Hugoniot singularity at rho/rho0 = s / (s - 1) = 2.25), or the Hugoniots
/// have no solution; in a slab also the fluid shocked twice (by the shock reflected
/// from the metal) and, once that shock has reached the wall before t_end, three times
/// (the wall stopping it). A run there meets a limit of the material model, not of a
/// scheme. (Reshocks in a suspension are not followed: there it looks at the first
/// states only.)
pub fn past_eos_limit(c: &PipelineConfig) -> bool {
    exact_limit(c).is_some()
}

/// What of the exact solution of `c` up to t_end its EOS refuses ([`past_eos_limit`]),
/// in words; None when every state is accepted.
pub fn exact_limit(c: &PipelineConfig) -> Option<String> {
    let materials = match scene::materials(c) {
        Ok(m) => m,
        Err(e) => return Some(e),
    };
    let w = match Waves::of(c, c.geometry.phi) {
        Ok(w) => w,
        Err(e) => return Some(format!("no exact wave pattern: {e}")),
    };
    let refuses = |m: &crate::physics::material::Material, rho: f64, e: f64| {
        let ok = m
            .eos
            .state(rho, e)
            .is_ok_and(|s| s.c.is_finite() && s.c > 0.0);
        (!ok).then(|| {
            format!(
                "{} at rho/rho0 = {:.3}",
                m.name,
                rho / m.eos.reference_density().unwrap_or(f64::NAN)
            )
        })
    };
    let at_p = |m: &crate::physics::material::Material, rho: f64, p: f64| {
        m.eos
            .energy_at(rho, p)
            .map_err(|e| format!("{}: {e:?}", m.name))
            .map_or_else(Some, |e| refuses(m, rho, e))
    };
    let (fluid, metal) = (&materials.0[0], &materials.0[1]);
    if let Some(why) = at_p(fluid, w.fluid_density, w.fluid_pressure) {
        return Some(format!("wall shock: {why}"));
    }
    if c.geometry.phi < 1.0 {
        return None;
    }
    if let Some(why) = at_p(metal, w.mixture_density, w.mixture_pressure) {
        return Some(format!("transmitted shock: {why}"));
    }
    match SlabExact::of(c, &w) {
        Err(e) => Some(format!("reflected shocks: {e}")),
        Ok(None) => None,
        Ok(Some(s)) => {
            if let Some(why) = refuses(fluid, s.reflected.rho, s.reflected.e) {
                return Some(format!("shock reflected from the metal: {why}"));
            }
            let third = &s.wall_reshock;
            (c.impact.t_end > s.left_wall_time)
                .then(|| refuses(fluid, third.rho, third.e))
                .flatten()
                .map(|why| {
                    format!(
                        "third shock, from the wall at {:.3e} s: {why}",
                        s.left_wall_time
                    )
                })
        }
    }
}

/// The CFL limit of each scheme, in first-appearance order: the largest swept CFL
/// such that every run of the scheme at that CFL or below is stable, leaving out the
/// runs past the EOS limit ([`Entry::past_eos_limit`]) and the points (case, v0) where
/// the scheme meets an EOS limit at every CFL: a failure the time step does not cause
/// (the scheme's own overshoot onto a limit close to the exact state), listed beside
/// the limit as [`Limit::eos_everywhere`]. NaN where even the smallest CFL has a run
/// that counts and is not stable.
pub fn cfl_limits(entries: &[Entry]) -> Vec<Limit> {
    let mut schemes: Vec<&str> = vec![];
    for e in entries {
        if !schemes.contains(&e.scheme.as_str()) {
            schemes.push(&e.scheme);
        }
    }
    schemes
        .into_iter()
        .map(|s| {
            let all: Vec<&Entry> = entries.iter().filter(|e| e.scheme == s).collect();
            let point = |e: &Entry| (e.case.clone(), e.v0);
            let mut eos_everywhere: Vec<(String, f64)> = vec![];
            for e in &all {
                let p = point(e);
                if !e.past_eos_limit
                    && !eos_everywhere.contains(&p)
                    && all
                        .iter()
                        .filter(|o| point(o) == p)
                        .all(|o| o.outcome.kind == "eos_limit")
                {
                    eos_everywhere.push(p);
                }
            }
            let counted: Vec<&Entry> = all
                .iter()
                .filter(|e| !e.past_eos_limit && !eos_everywhere.contains(&point(e)))
                .copied()
                .collect();
            let mut cfls: Vec<f64> = counted.iter().map(|e| e.cfl).collect();
            cfls.sort_by(f64::total_cmp);
            cfls.dedup();
            let mut cfl = f64::NAN;
            for c in cfls {
                if counted
                    .iter()
                    .filter(|e| e.cfl == c)
                    .all(|e| e.outcome.kind == "stable")
                {
                    cfl = c;
                } else {
                    break;
                }
            }
            Limit {
                scheme: s.to_string(),
                cfl,
                eos_everywhere,
            }
        })
        .collect()
}

/// The CFL limit of one scheme ([`cfl_limits`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The scheme's label.
    pub scheme: String,
    /// The largest CFL at which (and below which) every counted run is stable; NaN if
    /// none.
    pub cfl: f64,
    /// (case, v0) where the scheme fails with an EOS limit at every CFL, though the
    /// exact state is within the EOS: not counted.
    pub eos_everywhere: Vec<(String, f64)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_way_a_step_can_fail_has_its_own_colour() {
        use crate::physics::eos::EosLimit;
        use crate::sph::guard::Failure;
        let every = [
            Failure::NotFinite {
                field: "rho",
                value: "NaN".into(),
            },
            Failure::NonPositiveDensity { rho: -1.0 },
            Failure::Eos {
                limit: EosLimit::BadDensity,
                rho: 0.0,
                e: 0.0,
            },
            Failure::ThroughWall {
                x: 0.0,
                wall: 0.0,
                side: "low",
            },
            Failure::TimeStepCollapse {
                dt: 0.0,
                floor: 1.0,
                limiter: "cfl",
            },
            Failure::Neighbours(String::new()),
            Failure::Boundary(String::new()),
        ];
        for f in every {
            let k = f.kind();
            assert_eq!(KINDS[kind_index(k)].0, k, "{k} has no entry of its own");
        }
    }

    fn entry(scheme: &str, cfl: f64, v0: f64, kind: &str, past: bool) -> Entry {
        let mut outcome = Outcome::completed(0.0, 0.1);
        outcome.kind = kind.into();
        Entry {
            case: "c".into(),
            scheme: scheme.into(),
            v0,
            cfl,
            past_eos_limit: past,
            outcome,
            source: PathBuf::new(),
        }
    }

    #[test]
    fn the_limit_is_the_largest_cfl_stable_everywhere_below_it() {
        let e = [
            entry("a", 0.1, 1.0, "stable", false),
            entry("a", 0.3, 1.0, "stable", false),
            entry("a", 0.3, 9.0, "eos_limit", true),
            entry("a", 0.5, 1.0, "oscillating", false),
            entry("a", 1.0, 1.0, "stable", false),
            entry("b", 0.1, 1.0, "negative_density", false),
        ];
        let l = cfl_limits(&e);
        assert_eq!((l[0].scheme.as_str(), l[0].cfl), ("a", 0.3));
        assert!(l[0].eos_everywhere.is_empty());
        assert!(l[1].cfl.is_nan());
        // A point that fails with an EOS limit at every CFL does not bound it.
        let e = [
            entry("a", 0.1, 1.0, "stable", false),
            entry("a", 1.0, 1.0, "stable", false),
            entry("a", 0.1, 2.0, "eos_limit", false),
            entry("a", 1.0, 2.0, "eos_limit", false),
        ];
        let l = cfl_limits(&e);
        assert_eq!(l[0].cfl, 1.0);
        assert_eq!(l[0].eos_everywhere, [("c".to_string(), 2.0)]);
        assert_eq!(Outcome::completed(0.2, 0.1).kind, "oscillating");
        assert_eq!(Outcome::completed(f64::NAN, 0.1).kind, "stable");
    }
}
