//! L1 errors of a particle snapshot against an exact 1D solution (density, x velocity
//! and pressure as functions of x), for the validation scenes whose whole profile is
//! known: a column onto the wall (one Hugoniot jump; planar Noh for a cold ideal gas),
//! a slab (the wall shock, then the impedance match's two shocks: stages::slab) and a
//! shock tube (the Riemann solution). Each error is the volume-weighted mean of
//! |simulated - exact| over every particle (weights m / rho), as tests/sod_noh.rs
//! measures it, so it is a mean over the box and comparable between resolutions.

use crate::physics::exact_riemann::{GasState, l1_error};
use crate::sph::particles::{Materials, State};

/// L1 errors of one snapshot, in SI units (kg/m3, m/s, Pa).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileErrors {
    /// Density.
    pub density: f64,
    /// x velocity.
    pub velocity: f64,
    /// Pressure.
    pub pressure: f64,
}

/// The L1 errors of `state` against `exact(x)`; an error if a particle has no EOS state
/// or a value is not finite.
pub fn l1_errors<const D: usize>(
    state: &State<D>,
    materials: &Materials,
    exact: impl Fn(f64) -> GasState,
) -> Result<ProfileErrors, String> {
    let p = &state.particles;
    let n = p.len();
    let mut weights = Vec::with_capacity(n);
    let mut simulated: [Vec<f64>; 3] = Default::default();
    let mut expected: [Vec<f64>; 3] = Default::default();
    for i in (0..n).filter(|&i| p.is_present(i)) {
        let m = materials.get(p.material[i]);
        let pressure = m
            .eos
            .state(p.rho[i], p.internal_energy(i))
            .map_err(|e| format!("particle {i} ({}) at t = {:e} s: {e}", m.name, state.t))?
            .p;
        let ex = exact(p.x[i][0]);
        weights.push(p.m[i] / p.rho[i]);
        for (k, (sim, exa)) in [(p.rho[i], ex.rho), (p.v[i][0], ex.u), (pressure, ex.p)]
            .into_iter()
            .enumerate()
        {
            simulated[k].push(sim);
            expected[k].push(exa);
        }
    }
    let error = |k: usize| l1_error(&weights, &simulated[k], &expected[k]);
    Ok(ProfileErrors {
        density: error(0)?,
        velocity: error(1)?,
        pressure: error(2)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;
    use crate::sph::Vector;
    use crate::sph::lattice::{Initial, Lattice};

    /// Four equal-volume particles, one of them off the exact profile by known amounts:
    /// each error is a quarter of that particle's difference.
    #[test]
    fn errors_are_volume_weighted_means_by_hand() {
        let gas = Material::ideal_gas("gas", 1.4);
        let materials = Materials(vec![gas]);
        let lattice = Lattice::<1> {
            spacing: 0.25,
            lo: Vector::<1>::new(0.0),
            counts: [4],
        };
        let parts = lattice
            .fill(&materials, |x| Initial {
                material: 0,
                rho: if x[0] < 0.25 { 2.0 } else { 1.0 },
                p: if x[0] < 0.25 { 3.0 } else { 1.0 },
                v: Vector::<1>::new(if x[0] < 0.25 { 0.5 } else { 0.0 }),
            })
            .unwrap();
        let state = State::new(parts);
        let e = l1_errors(&state, &materials, |_| GasState {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        })
        .unwrap();
        // The lattice gives every particle the same volume, so the weights are equal.
        assert!((e.density - 0.25).abs() < 1e-15, "{e:?}");
        assert!((e.velocity - 0.125).abs() < 1e-15, "{e:?}");
        assert!((e.pressure - 0.5).abs() < 1e-15, "{e:?}");
    }
}
