//! File formats only: what the stages read and write. [`schema`] is the one table of
//! NetCDF names, units and long names; [`netcdf`] writes and reads particle states with
//! it; [`profiles`] the section-averaged profiles; [`results`] small result tables. No wall-clock time or host name ever goes into a data file, so equal inputs give
//! byte-equal files (the manifest holds those).

pub mod netcdf;
pub mod profiles;
pub mod results;
pub mod schema;
