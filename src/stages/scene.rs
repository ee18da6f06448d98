//! What the stages after geometry share: the material table (fluid id 0, metal id 1)
//! and the box (walls on x, periodic cross-section) of a configuration.

use crate::config::{PipelineConfig, resolve};
use crate::sph::domain::{Axis, Domain, Wall};
use crate::sph::particles::Materials;

/// Fluid and metal of `c`, in id order.
pub fn materials(c: &PipelineConfig) -> Result<Materials, String> {
    let get = |n: &str| resolve(n, &c.materials).ok_or_else(|| format!("unknown material '{n}'"));
    Ok(Materials(vec![
        get(&c.geometry.fluid)?,
        get(&c.geometry.metal)?,
    ]))
}

/// The box: a fixed wall at x = -L_f, a wall at x = L_fM moving at `right_wall_velocity`
/// (the impact's -v0, so no rarefaction starts there), y and z periodic.
pub fn domain<const D: usize>(c: &PipelineConfig, right_wall_velocity: f64) -> Domain<D> {
    let g = &c.geometry;
    let mut axes = [Axis::Periodic {
        lo: 0.0,
        length: g.cross_section,
    }; D];
    axes[0] = Axis::Walls {
        lo: Some(Wall::fixed(-g.fluid_length)),
        hi: Some(Wall {
            x0: g.suspension_length,
            velocity: right_wall_velocity,
        }),
    };
    Domain { axes }
}
