//! The particle machinery, generic over the dimension D (1, 2, 3) through const
//! generics: structure-of-arrays storage, lattice scenes, walls and periodic axes,
//! neighbour search, the schemes that turn a state into rates, time integration, the
//! time-step rule and the guards that stop an unphysical run.
//!
//! One right-hand-side evaluation runs: [`neighbourhood`] (derived P, c, d and the wall
//! ghosts, then the cell grid), optional gradients, the [`scheme`]'s pair loop, and the
//! [`timestep`] limits; [`solver`] strings evaluations into SSP-RK2 or Euler steps.

pub mod boundary;
pub mod cell_grid;
pub mod consistency;
pub mod domain;
pub mod forward_lists;
pub mod guard;
pub mod lattice;
pub mod neighbourhood;
pub mod pair_batch;
pub mod particles;
pub mod scheme;
pub mod solver;
pub mod timestep;
pub mod wide;

/// A D-dimensional vector of f64 (positions in m, velocities in m/s).
pub type Vector<const D: usize> = nalgebra::SVector<f64, D>;
/// A D x D matrix (velocity gradients, 1/s).
pub type Matrix<const D: usize> = nalgebra::SMatrix<f64, D, D>;

/// Particles per chunk in every parallel loop over particles: fixed, so the partition
/// (and any per-chunk partial sums combined in chunk order) is the same for every
/// thread count. Pair loops use larger chunks, [`neighbourhood::pair_chunk`], a
/// function of the particle count alone.
pub const CHUNK: usize = 4096;
