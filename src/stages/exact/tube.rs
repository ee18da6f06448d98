//! The exact solution of a shock tube (geometry.initial): the ideal gas's Riemann
//! problem between the two regions' states, both at rest.

use crate::config::PipelineConfig;
use crate::physics::eos::Eos;
use crate::physics::exact_riemann::{GasState, IdealGasRiemann};
use crate::stages::scene;

/// The exact Riemann problem of configuration `c`'s shock tube.
pub fn exact(c: &PipelineConfig) -> Result<IdealGasRiemann, String> {
    let fluid = &scene::materials(c)?.0[0];
    let Eos::IdealGas(gas) = fluid.eos else {
        return Err(format!(
            "a shock tube needs an ideal-gas fluid; '{}' is not one",
            fluid.name
        ));
    };
    let initial = c
        .geometry
        .initial
        .as_ref()
        .ok_or("a shock tube needs geometry.initial")?;
    let at_rest = |rho, p| GasState { rho, u: 0.0, p };
    IdealGasRiemann::solve(
        gas.gamma,
        at_rest(initial.fluid.rho, initial.fluid.p),
        at_rest(initial.suspension.rho, initial.suspension.p),
    )
}
