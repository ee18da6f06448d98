//! The pipeline engine: stages known only through the [`stage::Stage`] trait, each
//! stage's output cached under a key that hashes what the output depends on, published
//! atomically, checked on every read, and computed by one process at a time. The engine
//! never imports the physics: it hashes parameters and runs `dyn Stage`, so it is tested
//! with toy stages.

pub mod atomic;
pub mod canon;
pub mod gc;
pub mod key;
pub mod lock;
pub mod runner;
pub mod stage;
pub mod store;
pub mod work;
