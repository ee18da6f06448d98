//! File formats only: what the stages read and write. [`schema`] is the one table of
//! NetCDF names, units and long names; [`nc`] what every file shares (header, variables
//! with units, readers by name); [`netcdf`] particle states, [`profiles`] the
//! section-averaged profiles and [`results`] small result tables; [`vtk`] particle sets
//! as VTK files for ParaView; every one is written whole or not at all
//! ([`crate::engine::atomic`]). No wall-clock time or host name ever goes into a data
//! file, so equal inputs give byte-equal files (the manifest holds those).

pub mod nc;
pub mod netcdf;
pub mod profiles;
pub mod results;
pub mod schema;
pub mod vtk;
