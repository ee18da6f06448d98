//! Structure-of-arrays particle storage. Only the integrated state lives here (position,
//! velocity, mass, density, total specific energy, material); pressure, sound speed and
//! size are derived each evaluation, so this struct is exactly what a checkpoint holds.

use super::Vector;
use crate::physics::material::Material;

/// The integrated state of every particle.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Particles<const D: usize> {
    /// Positions, m.
    pub x: Vec<Vector<D>>,
    /// Velocities, m/s.
    pub v: Vec<Vector<D>>,
    /// Masses, kg (per unit area in 1D, per unit length in 2D); constant.
    pub m: Vec<f64>,
    /// Densities, kg/m^D, integrated by the continuity equation.
    pub rho: Vec<f64>,
    /// Total specific energy e + |v|^2/2, J/kg, integrated so pair sums conserve energy.
    pub e_tot: Vec<f64>,
    /// Index into the material table.
    pub material: Vec<u8>,
}

impl<const D: usize> Particles<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Append one particle at rest-frame state (rho, e internal) moving at v.
    pub fn push(&mut self, x: Vector<D>, v: Vector<D>, m: f64, rho: f64, e: f64, material: u8) {
        self.x.push(x);
        self.v.push(v);
        self.m.push(m);
        self.rho.push(rho);
        self.e_tot.push(e + 0.5 * v.norm_squared());
        self.material.push(material);
    }

    /// Whether particle i is there: a window scene's output has a slot for every
    /// particle that was ever in the window, with a NaN position while it is not.
    #[inline]
    pub fn is_present(&self, i: usize) -> bool {
        self.x[i][0].is_finite()
    }

    /// Specific internal energy of particle i, J/kg. E - |v|^2/2 carries the rounding
    /// of every step's E and v updates, a random walk of about sqrt(steps) units of
    /// |v|^2/2; a negative result within 1024 units (a million steps) is cold matter
    /// (e = 0), not an unphysical state. It happens in the cold inflow of Noh's problem.
    #[inline]
    pub fn internal_energy(&self, i: usize) -> f64 {
        let kinetic = 0.5 * self.v[i].norm_squared();
        let e = self.e_tot[i] - kinetic;
        if e < 0.0 && -e <= 1024.0 * f64::EPSILON * kinetic {
            0.0
        } else {
            e
        }
    }

    /// Totals of the conserved quantities, summed in index order (deterministic).
    pub fn totals(&self) -> Totals<D> {
        let mut t = Totals {
            mass: 0.0,
            momentum: Vector::zeros(),
            energy: 0.0,
        };
        for i in 0..self.len() {
            t.mass += self.m[i];
            t.momentum += self.m[i] * self.v[i];
            t.energy += self.m[i] * self.e_tot[i];
        }
        t
    }

    /// Add `dv` to every velocity, keeping internal energies (a Galilean boost).
    pub fn boost(&mut self, dv: Vector<D>) {
        for i in 0..self.len() {
            let e = self.internal_energy(i);
            self.v[i] += dv;
            self.e_tot[i] = e + 0.5 * self.v[i].norm_squared();
        }
    }
}

/// Totals of mass (kg), momentum (kg m/s) and total energy (J).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Totals<const D: usize> {
    /// Total mass, kg.
    pub mass: f64,
    /// Total momentum, kg m/s.
    pub momentum: Vector<D>,
    /// Total energy (internal plus kinetic), J.
    pub energy: f64,
}

/// The full simulation state: particles plus the clock. This is the checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct State<const D: usize> {
    /// Particle data.
    pub particles: Particles<D>,
    /// Simulated time, s.
    pub t: f64,
    /// Steps taken.
    pub step: u64,
}

impl<const D: usize> State<D> {
    /// A state at t = 0, step 0.
    pub fn new(particles: Particles<D>) -> Self {
        Self {
            particles,
            t: 0.0,
            step: 0,
        }
    }
}

/// The material table: particle material ids index into it.
#[derive(Clone, Debug, PartialEq)]
pub struct Materials(pub Vec<Material>);

impl Materials {
    /// The material of id `k`.
    #[inline]
    pub fn get(&self, k: u8) -> &Material {
        &self.0[k as usize]
    }
}
