//! The exact solutions the analysis measures against: the wave pattern of a scene's
//! equilibrium Hugoniots ([`waves`]), and the whole-box solutions of the validation
//! scenes (a fluid column onto the wall, a solid slab, a shock tube). They depend on
//! the configuration and the physics only, never on a run's output.

pub mod column;
pub mod slab;
pub mod tube;
pub mod waves;
