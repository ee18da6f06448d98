//! mesoshock: mesoscale contact-SPH simulation of shock waves in suspensions of dense
//! liquid-metal spheres in a lighter liquid.
//!
//! Code map (arrows point one way: physics <- sph):
//! - [`physics`]: pure scalar formulas (EOS, pair Riemann solver, kernel, exact states).
//! - [`sph`]: the particle machinery generic over the dimension: storage, neighbour
//!   search, walls, the contact scheme (and the Monaghan baseline), time integration,
//!   guards.
//!
//! Invariants kept by every part:
//! - same inputs give the same bits for any thread count (sums run in a fixed order);
//! - mass is constant per particle; momentum and total energy are exchanged pairwise, so
//!   they change only by what the walls do;
//! - an unphysical state stops the run with an error naming step, time, particle,
//!   material and values, never NaN output.

#[macro_use]
pub mod console;
pub mod cli;
pub mod config;
pub mod engine;
pub mod estimate;
pub mod figures;
pub mod io;
pub mod physics;
pub mod resources;
pub mod sph;
pub mod stages;
pub mod studies;
#[cfg(test)]
mod test_random;
