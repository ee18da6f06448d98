//! Studies: what a command runs once its arguments are parsed. One pipeline through
//! the cache ([`pipelines`]), an experiment's sweep with its summary ([`run`],
//! [`sweep`]), its runs at once ([`jobs`]) or on a cluster ([`slurm`]), its convergence tables ([`convergence`]) and stability maps
//! ([`stability`], [`stability_run`]), the figures redrawn from the cache, and what
//! the cache holds ([`cache_view`]: status, show, gc; [`stage_state`]: one stage's state). The
//! command line only parses, calls these and maps a [`Failure`] to its exit code.

pub mod cache_view;
pub mod convergence;
pub mod jobs;
pub mod pipelines;
pub mod report;
pub mod run;
pub mod slurm;
pub mod stability;
pub mod stability_run;
pub mod stage_state;
pub mod sweep;
pub mod vtk_export;

pub use pipelines::Failure;
