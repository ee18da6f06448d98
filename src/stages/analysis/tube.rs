//! Analysis of a shock tube (geometry.initial): one ideal gas, the fluid region's state
//! on the left of x = 0 and the suspension region's on the right, both at rest between
//! fixed walls. Its exact solution is the Riemann problem
//! ([`IdealGasRiemann`], Toro ch. 4): a left wave, the contact, a right wave, all
//! self-similar from x = 0 until the first of them reaches a wall. Sod's tube has a
//! rarefaction on the left and a shock on the right.
//!
//! Reported at the last snapshot before a wave reaches a wall: the star-region
//! pressure and velocity (sampled between the inner edges of the two waves), the
//! densities either side of the contact, the position of the right shock (where the
//! velocity crosses half of u*), and the particles' L1 errors of density, velocity
//! and pressure against the exact solution. Each plateau stays `analysis.margin` D
//! clear of the wave edges and the contact, which a particle method smears over a few
//! particles.

use super::findings::{Comparison, Findings, SnapshotResult, Units};
use super::fronts::front_position;
use super::plateaus::plateau;
use super::profile_error::l1_errors;
use crate::config::{AnalysisParams, PipelineConfig};
use crate::io::profiles::ProfileSet;
use crate::sph::particles::State;
use crate::stages::exact::tube::exact;
use crate::stages::scene;

/// The analysis of a shock tube: profiles `set`, particle snapshots via `snapshot`.
pub fn findings<const D: usize>(
    c: &PipelineConfig,
    params: &AnalysisParams,
    set: &ProfileSet,
    mut snapshot: impl FnMut(usize) -> Result<State<D>, String>,
) -> Result<Findings, String> {
    let g = &c.geometry;
    let margin = params.margin * g.diameter;
    let riemann = exact(c)?;
    let (left_outer, left_inner) = riemann.left_wave();
    let (right_outer, right_inner) = riemann.right_wave();
    let u_star = riemann.u_star;
    // Only a right-going shock has a front to measure.
    let right_shock = riemann.p_star > riemann.right.p;
    // The first wave edge to reach a wall (the tube is at rest: the left wave runs left,
    // the right wave right).
    let wall_time = (g.fluid_length / -left_outer).min(g.suspension_length / right_outer);
    let x = &set.x;
    let snapshots: Vec<SnapshotResult> = set
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let front = if right_shock && t > 0.0 {
                front_position(x, set.field("velocity_x_mixture", k), 0.5 * u_star)
                    .unwrap_or(f64::NAN)
            } else {
                f64::NAN
            };
            SnapshotResult::without_zone(t, front, t >= wall_time, params.thresholds.len())
        })
        .collect();
    let reference = (0..snapshots.len())
        .rev()
        .find(|&k| snapshots[k].t > 0.0 && !snapshots[k].reflected);
    // The mean of profile `name` at the reference snapshot between similarity
    // coordinates a and b, `margin` inside each.
    let between = |name: &str, a: f64, b: f64| {
        reference.map_or(f64::NAN, |k| {
            let t = snapshots[k].t;
            plateau(x, set.field(name, k), a * t + margin, b * t - margin)
        })
    };
    let units = Units::of(c)?;
    let (p_scale, p_unit) = units.pressure();
    let left_star = riemann.sample(0.5 * (left_inner + u_star));
    let right_star = riemann.sample(0.5 * (u_star + right_inner));
    let mut comparisons = vec![
        Comparison {
            name: "star_pressure",
            label: format!("star-region pressure ({p_unit})"),
            scale: p_scale,
            simulated: between("pressure_mixture", left_inner, right_inner),
            exact: riemann.p_star,
        },
        Comparison {
            name: "star_velocity",
            label: "star-region velocity (m/s)".into(),
            scale: 1.0,
            simulated: between("velocity_x_mixture", left_inner, right_inner),
            exact: u_star,
        },
        Comparison {
            name: "star_density_left",
            label: "density left of the contact (kg/m3)".into(),
            scale: 1.0,
            simulated: between("density_mixture", left_inner, u_star),
            exact: left_star.rho,
        },
        Comparison {
            name: "star_density_right",
            label: "density right of the contact (kg/m3)".into(),
            scale: 1.0,
            simulated: between("density_mixture", u_star, right_inner),
            exact: right_star.rho,
        },
    ];
    if right_shock {
        comparisons.push(Comparison {
            name: "shock_position",
            label: "position of the right shock (m)".into(),
            scale: 1.0,
            simulated: reference.map_or(f64::NAN, |k| snapshots[k].front),
            exact: reference.map_or(f64::NAN, |k| right_outer * snapshots[k].t),
        });
    }
    let errors = match reference {
        Some(k) => {
            let t = snapshots[k].t;
            Some(l1_errors(&snapshot(k)?, &scene::materials(c)?, |x| {
                riemann.at(x, t, 0.0)
            })?)
        }
        None => None,
    };
    let front_exact = snapshots
        .iter()
        .map(|s| {
            if right_shock {
                right_outer * s.t
            } else {
                f64::NAN
            }
        })
        .collect();
    Ok(Findings {
        summary: format!(
            "a shock tube: star pressure {:.5} {p_unit} and velocity {u_star:.5} m/s; the first wave reaches a wall at {} (exact Riemann solution)",
            riemann.p_star * p_scale,
            units.time(wall_time)
        ),
        snapshots,
        comparisons,
        reference,
        front_exact,
        events: vec![("wall_time", wall_time)],
        inclusions: false,
        errors,
        notes: vec![],
        units,
        trajectory: vec![],
        extra: vec![],
        unmeasured: vec![],
    })
}
