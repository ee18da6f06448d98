//! Pure scalar physics: equations of state, the pair Riemann solver, the smoothing
//! kernel and analytic shock states. Nothing here knows about particles, files or
//! threads, so every formula can be tested against its exact value on its own.

pub mod eos;
pub mod exact_riemann;
pub mod hugoniot;
pub mod kernel;
pub mod material;
pub mod mixture;
pub mod riemann;
pub mod roots;
