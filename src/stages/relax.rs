//! Relax: bring the lattice to equilibrium at P0 and check it. Each particle gets the
//! density its material's EOS gives at P0 (e = 0), then damped evolution runs until the
//! specific kinetic energy falls below the tolerance. At P0 = 0 on a lattice the state
//! is already the equilibrium (rho0, e = 0, P = 0 exactly): it ends at once with a
//! residual of zero and says so. An ideal gas has zero pressure at zero energy at any
//! density: it keeps its reference density and gets the energy that gives P0. A shock
//! tube (geometry.initial) is not relaxed: its two states are the initial condition.
//!
//! Relaxation always runs contact SPH, whatever impact.scheme names: the relaxed state
//! is the initial condition every scheme starts from (the same particles for a fair
//! comparison), and relax's key holds its own parameters only, which a scheme chosen
//! from impact's would then bypass.

use super::progress::Progress;
use super::{as_pairs, output_attributes, scene};
use crate::config::{PipelineConfig, RelaxParams};
use crate::engine::stage::{Stage, StageContext};
use crate::io::particle_states::{read_state, write_state_with};
use crate::io::schema;
use crate::physics::eos::Eos;
use crate::physics::roots::bisect;
use crate::sph::particles::{Materials, State};
use crate::sph::scheme::{ContactConfig, ContactSph};
use crate::sph::solver::{Integrator, Solver};
use crate::sph::timestep::TimeStepRule;

/// The relax stage.
pub struct RelaxStage {
    /// Its parameters.
    pub params: RelaxParams,
    /// The whole configuration (for materials and the box; they enter the key through
    /// the geometry input).
    pub config: PipelineConfig,
}

/// The state (density, specific internal energy) of material `id` at rest at pressure
/// `p`: for Mie-Grueneisen the density where it gives `p` at e = 0, by bisection on
/// [rho0 / 2, 2 rho0]; for an ideal gas its reference density and the energy that gives
/// `p` there.
fn state_at(materials: &Materials, id: u8, p: f64) -> Result<(f64, f64), String> {
    let m = materials.get(id);
    let rho0 = m
        .eos
        .reference_density()
        .ok_or_else(|| format!("relax: '{}' has no reference density", m.name))?;
    if let Eos::IdealGas(_) = m.eos {
        let e = m
            .eos
            .energy_at(rho0, p)
            .map_err(|e| format!("{}: no state at P0 = {p} Pa: {e}", m.name))?;
        return Ok((rho0, e));
    }
    let pressure = |rho: f64| m.eos.state(rho, 0.0).map(|s| s.p);
    let (lo, hi) = bisect(0.5 * rho0, 2.0 * rho0, |rho| match pressure(rho) {
        Ok(q) => Ok(q < p),
        Err(e) => Err(format!("{}: no state at P0 = {p} Pa: {e}", m.name)),
    })?;
    Ok((0.5 * (lo + hi), 0.0))
}

impl RelaxStage {
    fn run_dim<const D: usize>(&self, ctx: &StageContext) -> Result<(), String> {
        let mut state: State<D> = read_state(&ctx.inputs[0])?;
        let materials = scene::materials(&self.config)?;
        let p0 = self.params.p0;
        let tube = self.config.geometry.initial.is_some();
        let (steps, residual) = if p0 == 0.0 || tube {
            (0u64, 0.0f64)
        } else {
            let rest = [state_at(&materials, 0, p0)?, state_at(&materials, 1, p0)?];
            let parts = &mut state.particles;
            for i in 0..parts.len() {
                let (rho, e) = rest[parts.material[i] as usize];
                let vol = parts.m[i] / parts.rho[i];
                parts.rho[i] = rho;
                parts.m[i] = rho * vol;
                parts.e_tot[i] = e + 0.5 * parts.v[i].norm_squared();
            }
            let mut solver = Solver::new(
                materials.clone(),
                scene::domain::<D>(&self.config, 0.0),
                Box::new(ContactSph::new(ContactConfig::default())),
                Integrator::SspRk2,
                TimeStepRule::default(),
            )?;
            let keep = 1.0 - self.params.damping;
            let mut k = 0;
            // Done: how far the residual has fallen from its first value to the
            // tolerance, on a log scale.
            let mut progress = Progress::new("relax", 0.0);
            let mut first: Option<f64> = None;
            loop {
                let total = state.particles.totals();
                let kinetic: f64 = (0..state.particles.len())
                    .map(|i| 0.5 * state.particles.m[i] * state.particles.v[i].norm_squared())
                    .sum();
                let residual = kinetic / total.mass;
                let start = *first.get_or_insert(residual);
                if start > self.params.tolerance && residual > 0.0 {
                    let done = (start / residual).ln() / (start / self.params.tolerance).ln();
                    progress.update(done, || {
                        format!(
                            "step {k}, residual {residual:.3e} J/kg, tolerance {:.3e}",
                            self.params.tolerance
                        )
                    });
                }
                if residual < self.params.tolerance || k >= self.params.max_steps {
                    if residual >= self.params.tolerance {
                        return Err(format!(
                            "no equilibrium after {k} steps: specific kinetic energy {residual:.3e} J/kg above the tolerance {:.3e}",
                            self.params.tolerance
                        ));
                    }
                    progress.finish();
                    break (k, residual);
                }
                solver
                    .step(&mut state, f64::INFINITY)
                    .map_err(|e| e.to_string())?;
                for i in 0..state.particles.len() {
                    let e = state.particles.internal_energy(i);
                    state.particles.v[i] *= keep;
                    state.particles.e_tot[i] = e + 0.5 * state.particles.v[i].norm_squared();
                }
                k += 1;
            }
        };
        // Relaxation time is not physical time: the impact starts its clock at zero.
        state.t = 0.0;
        state.step = 0;
        let note = if tube {
            "shock tube: its two states (geometry.initial) are the initial condition, not relaxed"
        } else if p0 == 0.0 {
            "P0 = 0 on the lattice: equilibrium from the start, residual zero"
        } else if steps == 0 {
            "uniform P0 at rest: equilibrium from the start, residual zero"
        } else {
            "damped to the tolerance"
        };
        note!("relax: {note} ({steps} steps, residual {residual:e} J/kg)");
        let attrs = output_attributes(
            self.name(),
            ctx.key,
            &self.params,
            &[("relax_note", note.to_string())],
        )?;
        let numbers = [
            (schema::RELAX_STEPS, steps as f64),
            (schema::RELAX_RESIDUAL, residual),
        ];
        write_state_with(
            &ctx.output_path(self),
            &state,
            &[&materials.0[0].name, &materials.0[1].name],
            &as_pairs(&attrs),
            &[],
            &numbers,
        )
    }
}

impl Stage for RelaxStage {
    fn name(&self) -> &str {
        "relax"
    }
    fn version(&self) -> u32 {
        // 2: pairs visited once, from sorted forward lists: other last bits
        //    (CHANGELOG.md).
        // 3: CF layout: mass units by dimension, material flags.
        // 4: the step count and residual as numbers (0-d variables), not text.
        4
    }
    fn params(&self) -> serde_yaml::Value {
        serde_yaml::to_value(&self.params).expect("parameters serialise")
    }
    fn inputs(&self) -> Vec<String> {
        vec!["geometry".into()]
    }
    fn run(&self, ctx: &StageContext) -> Result<(), String> {
        in_dimension!(self.config.geometry.dims, self, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;

    /// Mie-Grueneisen water is compressed to P0 at zero energy; an ideal gas keeps its
    /// reference density and is heated to P0 (and at P0 = 0 stays at rho0, e = 0).
    #[test]
    fn rest_states_at_p0() {
        let materials = Materials(vec![
            Material::water(),
            Material::ideal_gas_at("gas", 1.4, 2.0),
        ]);
        let (rho, e) = state_at(&materials, 0, 1e8).unwrap();
        assert!(rho > 1000.0 && e == 0.0);
        let p = materials.get(0).eos.state(rho, e).unwrap().p;
        assert!((p - 1e8).abs() < 1e-3, "P {p}");
        assert_eq!(state_at(&materials, 1, 0.0).unwrap(), (2.0, 0.0));
        let (rho, e) = state_at(&materials, 1, 0.8).unwrap();
        assert_eq!(rho, 2.0);
        assert!((e - 1.0).abs() < 1e-15, "e {e}");
    }
}
