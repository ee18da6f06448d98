//! Section-averaged profiles in NetCDF: every field of [`schema::PROFILE_VARS`] on
//! (time, x), the impact's dense series of them on (series_time, series_x), the snapshot times and the bin centres, with the caller's global
//! attributes. float64, no time stamps, so equal inputs give byte-equal files.

use super::netcdf_file::{open, values};
use super::results::{Column, Scalar, write_results};
use super::schema;
use std::path::Path;

/// Profiles at a set of times on one set of bins.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileSet {
    /// Snapshot times, s.
    pub times: Vec<f64>,
    /// Bin centres along x, m.
    pub x: Vec<f64>,
    /// One array per entry of [`schema::PROFILE_VARS`], row-major [snapshot][bin].
    pub fields: Vec<Vec<f64>>,
}

impl ProfileSet {
    /// Field `name` of snapshot `k`, one value per bin.
    pub fn field(&self, name: &str, k: usize) -> &[f64] {
        let f = schema::PROFILE_VARS
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("no profile field '{name}'"));
        let n = self.x.len();
        &self.fields[f][k * n..(k + 1) * n]
    }
}

/// Write `set` (the snapshots' profiles) and `series` (the impact's dense time series,
/// on dimensions series and series_x) to `path` with the global attributes `globals`.
pub fn write_profiles(
    path: &Path,
    set: &ProfileSet,
    series: &ProfileSet,
    globals: &[(&str, &str)],
    scalars: &[Scalar],
) -> Result<(), String> {
    let mut columns = vec![
        Column {
            spec: schema::SNAPSHOT_TIME,
            dims: &[schema::SNAPSHOT_DIM],
            data: &set.times,
        },
        Column {
            spec: schema::BIN_CENTRE,
            dims: &["x"],
            data: &set.x,
        },
    ];
    for (spec, data) in schema::PROFILE_VARS.iter().zip(&set.fields) {
        columns.push(Column {
            spec: *spec,
            dims: &[schema::SNAPSHOT_DIM, "x"],
            data,
        });
    }
    columns.push(Column {
        spec: schema::SERIES_TIME,
        dims: &[schema::SERIES_DIM],
        data: &series.times,
    });
    columns.push(Column {
        spec: schema::SERIES_X,
        dims: &["series_x"],
        data: &series.x,
    });
    for (spec, data) in schema::SERIES_VARS.iter().zip(&series.fields) {
        columns.push(Column {
            spec: *spec,
            dims: &[schema::SERIES_DIM, schema::SERIES_X.name],
            data,
        });
    }
    write_results(
        path,
        &[
            (schema::SNAPSHOT_DIM, set.times.len()),
            ("x", set.x.len()),
            (schema::SERIES_DIM, series.times.len()),
            (schema::SERIES_X.name, series.x.len()),
        ],
        globals,
        scalars,
        &columns,
        &[("x", "axis", "X"), (schema::SERIES_X.name, "axis", "X")],
    )
}

/// Read the time series that [`write_profiles`] wrote, or the impact's (the same
/// variables).
pub fn read_series(path: &Path) -> Result<ProfileSet, String> {
    let f = open(path)?;
    Ok(ProfileSet {
        times: values(&f, path, schema::SERIES_TIME.name)?,
        x: values(&f, path, schema::SERIES_X.name)?,
        fields: schema::SERIES_VARS
            .iter()
            .map(|spec| values(&f, path, spec.name))
            .collect::<Result<_, _>>()?,
    })
}

/// Read the snapshots' profiles that [`write_profiles`] wrote.
pub fn read_profiles(path: &Path) -> Result<ProfileSet, String> {
    let f = open(path)?;
    Ok(ProfileSet {
        times: values(&f, path, schema::SNAPSHOT_TIME.name)?,
        x: values(&f, path, schema::BIN_CENTRE.name)?,
        fields: schema::PROFILE_VARS
            .iter()
            .map(|spec| values(&f, path, spec.name))
            .collect::<Result<_, _>>()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_round_trip_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.nc");
        let set = ProfileSet {
            times: vec![1e-9, 2e-9],
            x: vec![0.0, 1.0, 2.0],
            fields: (0..schema::PROFILE_VARS.len())
                .map(|f| (0..6).map(|i| (f * 10 + i) as f64 + 0.1).collect())
                .collect(),
        };
        let mut with_gap = set.clone();
        with_gap.fields[1][2] = f64::NAN;
        let mut series = set.clone();
        series.times = vec![0.0, 0.5e-9, 1e-9];
        series.x = vec![0.5, 1.5];
        write_profiles(&path, &set, &series, &[("stage", "average")], &[]).unwrap();
        assert_eq!(read_profiles(&path).unwrap(), set);
        assert_eq!(read_series(&path).unwrap(), series);
        assert_eq!(set.field("pressure_metal", 1), &[13.1, 14.1, 15.1]);
        let empty = ProfileSet {
            times: vec![],
            x: vec![0.5],
            fields: vec![vec![]; schema::PROFILE_VARS.len()],
        };
        write_profiles(&path, &with_gap, &empty, &[], &[]).unwrap();
        assert_eq!(read_series(&path).unwrap(), empty);
        assert!(read_profiles(&path).unwrap().fields[1][2].is_nan());
    }
}
