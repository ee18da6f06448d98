//! Pair Riemann solvers: the one-dimensional problem between two particles along the
//! line of their centres, giving the contact velocity u* and pressure P* that contact
//! SPH exchanges between them. Left is particle i, right is particle j, velocities
//! are components along the unit vector from i to j.

mod acoustic;
mod dukowicz;
pub mod lanes;

pub use acoustic::Acoustic;
pub use dukowicz::{Dukowicz, Vertex, solve_with_vertices};

/// One side of a pair Riemann problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiemannSide {
    /// Density, kg/m3.
    pub rho: f64,
    /// Normal velocity (along the pair axis), m/s.
    pub u: f64,
    /// Pressure, Pa.
    pub p: f64,
    /// Dukowicz A: the local sound speed, m/s.
    pub a: f64,
    /// Dukowicz B: the Hugoniot slope (dimensionless); 0 selects the acoustic solution.
    pub b: f64,
}

/// The solution at the contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact (interface) velocity along the pair axis, m/s.
    pub u_star: f64,
    /// Contact pressure, Pa.
    pub p_star: f64,
}

/// A pair Riemann solver: (left, right) -> contact state.
pub trait PairSolver {
    /// Solve the problem with `left` at the lower coordinate.
    fn solve(&self, left: &RiemannSide, right: &RiemannSide) -> Contact;
}
