//! Section-averaged profiles in NetCDF: every field of [`schema::PROFILE_VARS`] on
//! (snapshot, x), the snapshot times and the bin centres, with the caller's global
//! attributes. float64, no time stamps, so equal inputs give byte-equal files.

use super::schema::{self, VarSpec};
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

fn nc(path: &Path, what: &str, e: netcdf::Error) -> String {
    format!("{}: {what}: {e}", path.display())
}

fn put(
    f: &mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
    data: &[f64],
) -> Result<(), String> {
    let mut v = f
        .add_variable::<f64>(spec.name, dims)
        .map_err(|e| nc(path, spec.name, e))?;
    v.put_attribute("units", spec.units)
        .map_err(|e| nc(path, spec.name, e))?;
    v.put_attribute("long_name", spec.long_name)
        .map_err(|e| nc(path, spec.name, e))?;
    v.put_values(data, ..).map_err(|e| nc(path, spec.name, e))
}

/// Write `set` to `path` with the global attributes `globals`.
pub fn write_profiles(
    path: &Path,
    set: &ProfileSet,
    globals: &[(&str, &str)],
) -> Result<(), String> {
    let mut f = netcdf::create(path).map_err(|e| nc(path, "create", e))?;
    f.add_attribute("Conventions", "CF-1.8")
        .map_err(|e| nc(path, "Conventions", e))?;
    for (k, v) in globals {
        f.add_attribute(k, *v).map_err(|e| nc(path, k, e))?;
    }
    f.add_dimension("snapshot", set.times.len())
        .map_err(|e| nc(path, "snapshot", e))?;
    f.add_dimension("x", set.x.len())
        .map_err(|e| nc(path, "x", e))?;
    put(
        &mut f,
        path,
        &schema::SNAPSHOT_TIME,
        &["snapshot"],
        &set.times,
    )?;
    put(&mut f, path, &schema::BIN_CENTRE, &["x"], &set.x)?;
    for (spec, data) in schema::PROFILE_VARS.iter().zip(&set.fields) {
        put(&mut f, path, spec, &["snapshot", "x"], data)?;
    }
    Ok(())
}

/// Read what [`write_profiles`] wrote.
pub fn read_profiles(path: &Path) -> Result<ProfileSet, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    let get = |spec: &VarSpec| -> Result<Vec<f64>, String> {
        f.variable(spec.name)
            .ok_or_else(|| format!("{}: no variable '{}'", path.display(), spec.name))?
            .get_values::<f64, _>(..)
            .map_err(|e| nc(path, spec.name, e))
    };
    Ok(ProfileSet {
        times: get(&schema::SNAPSHOT_TIME)?,
        x: get(&schema::BIN_CENTRE)?,
        fields: schema::PROFILE_VARS
            .iter()
            .map(get)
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
