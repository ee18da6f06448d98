//! File formats only: what the stages read and write. [`schema`] is the one table of
//! NetCDF names, units and long names; [`netcdf_file`] what every file shares (header, variables
//! with units, readers by name); [`particle_states`] particle states, [`profiles`] the
//! section-averaged profiles and [`results`] small result tables; [`vtk_xml`] particle sets
//! as VTK files for ParaView; [`csv_table`] the studies' CSV tables. Every one is written
//! whole or not at all ([`crate::engine::atomic`]). No wall-clock time or host name ever goes into a data
//! file, so equal inputs give byte-equal files (the manifest holds those).

pub mod csv_table;
pub mod netcdf_file;
pub mod particle_states;
pub mod profiles;
pub mod results;
pub mod schema;
pub mod vtk_xml;
