//! Analysis of a fluid column onto the wall (phi = 0: the fluid alone fills the box).
//! The wall shock leaves the fixed wall at x = -L_f at t = 0 and runs through the whole
//! column at Us - v0 in the wall frame; behind it the fluid is at rest on its Hugoniot
//! ([`wall_reflection`]), ahead it still moves at -v0 at its reference state. That one
//! jump is the exact solution of the whole box until the shock meets the right wall
//! (which moves with the fluid, so nothing else happens before): water or gold at
//! 2000 m/s (12.32 GPa, 1480.8 kg/m3, 4160 m/s for water), and for a cold ideal gas
//! the planar Noh problem (density (gamma + 1)/(gamma - 1), pressure
//! rho0 v0^2 (gamma + 1)/2, shock speed (gamma - 1) v0 / 2).
//!
//! Reported: the shock speed fitted over the snapshots, the plateau behind the front at
//! the last snapshot before the shock reaches the right wall, and the particles' L1
//! errors against the exact step there. The suspension results do not exist here.

use super::findings::{Comparison, Findings, SnapshotResult, Units, paper_note};
use super::fronts::front_position;
use super::plateaus::{oscillation, plateau};
use super::profile_error::l1_errors;
use super::speeds::speed;
use crate::config::{AnalysisParams, PipelineConfig};
use crate::io::profiles::ProfileSet;
use crate::sph::particles::State;
use crate::stages::exact::column::ColumnExact;
use crate::stages::scene;

/// The fluid's three comparisons (shock speed, pressure and density behind the
/// shock), `simulated` and `exact` in that order, labelled in `units`.
pub fn fluid_comparisons(units: &Units, simulated: [f64; 3], exact: [f64; 3]) -> Vec<Comparison> {
    let (p_scale, p_unit) = units.pressure();
    let what: [(&'static str, String, f64); 3] = [
        (
            "fluid_shock_speed",
            "shock speed in the fluid, wall frame (m/s)".into(),
            1.0,
        ),
        (
            "fluid_pressure",
            format!("pressure behind the shock in the fluid ({p_unit})"),
            p_scale,
        ),
        (
            "fluid_density",
            "density behind the shock in the fluid (kg/m3)".into(),
            1.0,
        ),
    ];
    what.into_iter()
        .zip(simulated.into_iter().zip(exact))
        .map(|((name, label, scale), (simulated, exact))| Comparison {
            name,
            label,
            scale,
            simulated,
            exact,
        })
        .collect()
}

/// The analysis of a column: profiles `set`, particle snapshots via `snapshot`.
pub fn findings<const D: usize>(
    c: &PipelineConfig,
    params: &AnalysisParams,
    set: &ProfileSet,
    mut snapshot: impl FnMut(usize) -> Result<State<D>, String>,
) -> Result<Findings, String> {
    let g = &c.geometry;
    let v0 = c.impact.v0;
    let margin = params.margin * g.diameter;
    let exact = ColumnExact::of(c)?;
    // The front (from -L_f at Us - v0) meets the right wall (L_fM - v0 t) at:
    let right_wall_time = (g.fluid_length + g.suspension_length) / exact.shocked.us;
    let x = &set.x;
    let snapshots: Vec<SnapshotResult> = set
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            SnapshotResult::without_zone(
                t,
                front_position(x, set.field("velocity_x_mixture", k), -0.5 * v0)
                    .unwrap_or(f64::NAN),
                t >= right_wall_time,
                params.thresholds.len(),
            )
        })
        .collect();
    let before: Vec<usize> = (0..snapshots.len())
        .filter(|&k| !snapshots[k].reflected && snapshots[k].front.is_finite())
        .collect();
    let reference = before
        .iter()
        .rev()
        .find(|&&k| snapshots[k].front - margin > exact.wall + margin)
        .copied();
    let window = |name: &str, measure: fn(&[f64], &[f64], f64, f64) -> f64| {
        reference.map_or(f64::NAN, |k| {
            measure(
                x,
                set.field(name, k),
                exact.wall + margin,
                snapshots[k].front - margin,
            )
        })
    };
    let measured = |name: &str| window(name, plateau);
    let fitted = speed(
        &before
            .iter()
            .map(|&k| (snapshots[k].t, snapshots[k].front))
            .collect::<Vec<_>>(),
        (0.0, exact.wall),
    );
    let units = Units::of(c)?;
    let comparisons = fluid_comparisons(
        &units,
        [
            fitted,
            measured("pressure_mixture"),
            measured("density_mixture"),
        ],
        [exact.speed, exact.shocked.p, exact.shocked.rho],
    );
    let errors = match reference {
        Some(k) => {
            let t = snapshots[k].t;
            Some(l1_errors(&snapshot(k)?, &scene::materials(c)?, |x| {
                exact.at(x, t)
            })?)
        }
        None => None,
    };
    let front_exact = snapshots
        .iter()
        .map(|s| {
            if s.t <= right_wall_time {
                exact.front(s.t)
            } else {
                f64::NAN
            }
        })
        .collect();
    let fluid_oscillation = window("pressure_mixture", oscillation);
    Ok(Findings {
        summary: format!(
            "a column of fluid alone (phi = 0): the wall shock runs through the whole box and reaches the right wall at {} (Hugoniot)",
            units.time(right_wall_time)
        ),
        snapshots,
        comparisons,
        reference,
        front_exact,
        events: vec![("right_wall_time", right_wall_time)],
        inclusions: false,
        errors,
        notes: paper_note(c, exact.shocked.p),
        units,
        trajectory: vec![],
        extra: vec![("fluid_pressure_oscillation", fluid_oscillation)],
        unmeasured: vec![],
    })
}
