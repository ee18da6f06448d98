//! Particles on a Cartesian lattice (docs/method.md, "The scene"): one particle per node,
//! nodes at half a spacing from the box faces, so the first layer sits half a spacing
//! from a wall. Every particle has the same volume (spacing^D), so masses follow the
//! density: the 19.3 : 1 gold/water jump is carried by mass, not by particle count.
//! Nodes are numbered with x slowest, the order the neighbour search likes.

use super::Vector;
use super::particles::{Materials, Particles};

/// A box of lattice nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice<const D: usize> {
    /// Node spacing, m.
    pub spacing: f64,
    /// Lower corner of the box, m.
    pub lo: Vector<D>,
    /// Nodes along each axis.
    pub counts: [usize; D],
}

/// The initial state of one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Initial<const D: usize> {
    /// Material id.
    pub material: u8,
    /// Density, kg/m^D.
    pub rho: f64,
    /// Pressure, Pa (the energy follows from the EOS).
    pub p: f64,
    /// Velocity, m/s.
    pub v: Vector<D>,
}

impl<const D: usize> Lattice<D> {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.counts.iter().product()
    }

    /// True when the lattice has no nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Upper corner of the box, m.
    pub fn hi(&self) -> Vector<D> {
        Vector::from_fn(|k, _| self.lo[k] + self.counts[k] as f64 * self.spacing)
    }

    /// Position of node number `i` (x slowest).
    pub fn node(&self, mut i: usize) -> Vector<D> {
        let mut x = Vector::zeros();
        for k in (0..D).rev() {
            let ik = i % self.counts[k];
            i /= self.counts[k];
            x[k] = self.lo[k] + (ik as f64 + 0.5) * self.spacing;
        }
        x
    }

    /// Particles at every node, with the state `init(x)` gives; the energy comes from
    /// each material's EOS at (rho, p).
    pub fn fill(
        &self,
        materials: &Materials,
        init: impl Fn(&Vector<D>) -> Initial<D>,
    ) -> Result<Particles<D>, String> {
        self.fill_layers(0..self.counts[0], materials, init)
    }

    /// Particles at the nodes of the x-layers `layers` only (layer k holds the nodes
    /// whose x index is k), each at the position [`Self::fill`] gives it: a window of
    /// the lattice, or a layer that enters one, sits exactly where the whole lattice
    /// has its node.
    pub fn fill_layers(
        &self,
        layers: std::ops::Range<usize>,
        materials: &Materials,
        init: impl Fn(&Vector<D>) -> Initial<D>,
    ) -> Result<Particles<D>, String> {
        let vol = self.spacing.powi(D as i32);
        let per_layer: usize = self.counts[1..].iter().product();
        let end = layers.end.min(self.counts[0]);
        let mut parts = Particles::default();
        for i in layers.start * per_layer..end.max(layers.start) * per_layer {
            let x = self.node(i);
            let s = init(&x);
            let material = materials.0.get(s.material as usize).ok_or_else(|| {
                format!("material id {} is not in the material table", s.material)
            })?;
            let e = material.eos.energy_at(s.rho, s.p).map_err(|limit| {
                format!(
                    "no state of '{}' at rho = {} kg/m3, P = {} Pa: {limit}",
                    material.name, s.rho, s.p
                )
            })?;
            parts.push(x, s.v, s.rho * vol, s.rho, e, s.material);
        }
        Ok(parts)
    }
}
