//! The exact solution of a fluid column onto the wall (phi = 0): one wall shock, at
//! rest behind it on the fluid's Hugoniot, the initial state ahead. For a cold ideal
//! gas it is the planar Noh problem.

use crate::config::PipelineConfig;
use crate::physics::exact_riemann::GasState;
use crate::physics::hugoniot::{ShockState, wall_reflection};
use crate::stages::scene;

/// The exact solution of a column of fluid (reference density `rho0`) moving at -`v0`
/// onto the fixed wall at `wall`: the shocked state `shocked` at rest between the wall
/// and the front, which moves at `speed` (wall frame); the initial state ahead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColumnExact {
    /// Position of the fixed wall, m.
    pub wall: f64,
    /// Impact velocity, m/s.
    pub v0: f64,
    /// Density of the unshocked fluid, kg/m3.
    pub rho0: f64,
    /// The state behind the wall shock.
    pub shocked: ShockState,
    /// Wall-frame shock speed, m/s.
    pub speed: f64,
}

impl ColumnExact {
    /// The exact column of configuration `c` (its fluid at the reference state).
    pub fn of(c: &PipelineConfig) -> Result<Self, String> {
        let fluid = &scene::materials(c)?.0[0];
        let (shocked, speed) = wall_reflection(fluid, c.impact.v0)?;
        let rho0 = fluid
            .eos
            .reference_density()
            .ok_or_else(|| format!("'{}' has no reference density", fluid.name))?;
        Ok(Self {
            wall: -c.geometry.fluid_length,
            v0: c.impact.v0,
            rho0,
            shocked,
            speed,
        })
    }

    /// Where the front is at time `t`.
    pub fn front(&self, t: f64) -> f64 {
        self.wall + self.speed * t
    }

    /// The state at `x` and time `t`: shocked up to the front (inclusive), initial beyond.
    pub fn at(&self, x: f64, t: f64) -> GasState {
        if x <= self.front(t) {
            GasState {
                rho: self.shocked.rho,
                u: 0.0,
                p: self.shocked.p,
            }
        } else {
            GasState {
                rho: self.rho0,
                u: -self.v0,
                p: 0.0,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::exact_riemann::PlanarNoh;
    use crate::physics::material::Material;

    /// For a cold ideal gas the column is the planar Noh problem, point for point.
    #[test]
    fn cold_gas_column_is_planar_noh() {
        let gas = Material::ideal_gas_at("gas", 5.0 / 3.0, 1.0);
        let (shocked, speed) = wall_reflection(&gas, 1.0).unwrap();
        let column = ColumnExact {
            wall: -0.5,
            v0: 1.0,
            rho0: 1.0,
            shocked,
            speed,
        };
        let noh = PlanarNoh {
            gamma: 5.0 / 3.0,
            rho0: 1.0,
            v0: 1.0,
            x_wall: -0.5,
        };
        for k in 0..200 {
            let x = -0.5 + k as f64 * 0.005 + 0.0012;
            let (a, b) = (column.at(x, 0.6), noh.at(x, 0.6));
            assert!((a.rho - b.rho).abs() < 1e-12, "x {x}: {a:?} {b:?}");
            assert!((a.u - b.u).abs() < 1e-12, "x {x}: {a:?} {b:?}");
            assert!((a.p - b.p).abs() < 1e-12, "x {x}: {a:?} {b:?}");
        }
        assert!((column.front(0.6) - noh.shock_position(0.6)).abs() < 1e-12);
    }
}
