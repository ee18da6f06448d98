//! Section-averaged profiles in NetCDF: every field of [`schema::PROFILE_VARS`] on
//! (snapshot, x), the snapshot times and the bin centres, with the caller's global
//! attributes. float64, no time stamps, so equal inputs give byte-equal files.

use super::nc::{open, values};
use super::results::{Column, write_results};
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

/// Write `set` to `path` with the global attributes `globals`.
pub fn write_profiles(
    path: &Path,
    set: &ProfileSet,
    globals: &[(&str, &str)],
) -> Result<(), String> {
    let mut columns = vec![
        Column {
            spec: schema::SNAPSHOT_TIME,
            dims: &["snapshot"],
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
            dims: &["snapshot", "x"],
            data,
        });
    }
    write_results(
        path,
        &[("snapshot", set.times.len()), ("x", set.x.len())],
        globals,
        &[],
        &columns,
    )
}

/// Read what [`write_profiles`] wrote.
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
        write_profiles(&path, &set, &[("stage", "average")]).unwrap();
        assert_eq!(read_profiles(&path).unwrap(), set);
        assert_eq!(set.field("pressure_metal", 1), &[13.1, 14.1, 15.1]);
        write_profiles(&path, &with_gap, &[]).unwrap();
        assert!(read_profiles(&path).unwrap().fields[1][2].is_nan());
    }
}
