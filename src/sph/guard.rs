//! Guards: the ways a run can go unphysical, and the error that stops it. Every error
//! names the step, the simulated time, the particle, its material and the offending
//! values, so a diverging run ends with a diagnosis instead of NaN output.

use std::fmt;

use crate::physics::eos::EosLimit;

/// What went wrong at one particle (or with the time step).
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// A state variable is NaN or infinite.
    NotFinite {
        /// Which variable ("position", "velocity", "energy").
        field: &'static str,
        /// Its value, printed.
        value: String,
    },
    /// Density dropped to zero or below, kg/m^D.
    NonPositiveDensity {
        /// The density.
        rho: f64,
    },
    /// The equation of state refused the state.
    Eos {
        /// Which limit.
        limit: EosLimit,
        /// Density, kg/m^D.
        rho: f64,
        /// Specific internal energy, J/kg.
        e: f64,
    },
    /// A particle crossed a rigid wall.
    ThroughWall {
        /// Particle coordinate on the wall axis, m.
        x: f64,
        /// Wall position, m.
        wall: f64,
        /// "low" or "high".
        side: &'static str,
    },
    /// The time step fell below the floor.
    TimeStepCollapse {
        /// The step the rules allow, s.
        dt: f64,
        /// The floor, s.
        floor: f64,
        /// Which rule limited it.
        limiter: &'static str,
    },
    /// The neighbour search could not be set up (e.g. a periodic axis shorter than two supports).
    Neighbours(String),
    /// The boundaries a caller moves inside a step ([`super::solver::StepEnd`])
    /// could not be set for where the step ends.
    Boundary(String),
}

impl Failure {
    /// A short name of the kind of failure, for tables and charts that sort runs by
    /// how they ended.
    pub fn kind(&self) -> &'static str {
        match self {
            Failure::NotFinite { .. } => "not_finite",
            Failure::NonPositiveDensity { .. } => "negative_density",
            Failure::Eos { .. } => "eos_limit",
            Failure::ThroughWall { .. } => "through_wall",
            Failure::TimeStepCollapse { .. } => "time_step_collapse",
            Failure::Neighbours(_) => "neighbours",
            Failure::Boundary(_) => "boundary",
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::NotFinite { field, value } => write!(f, "{field} is not finite ({value})"),
            Failure::NonPositiveDensity { rho } => {
                write!(f, "density is not positive (rho = {rho:.6e})")
            }
            Failure::Eos { limit, rho, e } => {
                write!(f, "{limit} at rho = {rho:.6e} kg/m3, e = {e:.6e} J/kg")
            }
            Failure::ThroughWall { x, wall, side } => {
                write!(
                    f,
                    "passed through the {side} wall (x = {x:.6e} m, wall at {wall:.6e} m)"
                )
            }
            Failure::TimeStepCollapse { dt, floor, limiter } => write!(
                f,
                "time step collapsed to {dt:.3e} s, below the floor {floor:.3e} s (limited by {limiter})"
            ),
            Failure::Neighbours(msg) => write!(f, "neighbour search: {msg}"),
            Failure::Boundary(msg) => write!(f, "boundary: {msg}"),
        }
    }
}

/// A failure located in the run.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsError {
    /// The step being taken (1 for the first step).
    pub step: u64,
    /// Simulated time at the start of that step, s.
    pub time: f64,
    /// Particle index, where one is to blame.
    pub particle: Option<usize>,
    /// That particle's material name.
    pub material: Option<String>,
    /// What went wrong.
    pub failure: Failure,
}

impl fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "step {}, t = {:.6e} s", self.step, self.time)?;
        if let Some(p) = self.particle {
            write!(f, ", particle {p}")?;
        }
        if let Some(m) = &self.material {
            write!(f, " ({m})")?;
        }
        write!(f, ": {}", self.failure)
    }
}

impl std::error::Error for PhysicsError {}

/// A failure at a particle, before the solver adds step and time.
pub type ParticleFailure = (usize, Failure);

/// Keep the failure with the lowest particle index: the same one whatever the thread count.
pub fn first_failure(
    a: Option<ParticleFailure>,
    b: Option<ParticleFailure>,
) -> Option<ParticleFailure> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.0 < x.0 { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}
