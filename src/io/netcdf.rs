//! Particle states in NetCDF-4 (CF-style: every variable has units and long_name):
//! dimensions `particle` and `dim`, one variable per state field of
//! [`crate::sph::particles::Particles`], the simulated time and step as scalars, and the
//! caller's global attributes (program version, stage, key, parameters as YAML).
//! float64 throughout, so a state read back is the state written, bit for bit.

use super::schema::{self, VarSpec};
use crate::sph::Vector;
use crate::sph::particles::{Particles, State};
use std::path::Path;

fn nc(path: &Path, what: &str, e: netcdf::Error) -> String {
    format!("{}: {what}: {e}", path.display())
}

fn add_var<'f, T: netcdf::NcTypeDescriptor>(
    f: &'f mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
) -> Result<netcdf::VariableMut<'f>, String> {
    let mut v = f
        .add_variable::<T>(spec.name, dims)
        .map_err(|e| nc(path, spec.name, e))?;
    v.put_attribute("units", spec.units)
        .map_err(|e| nc(path, spec.name, e))?;
    v.put_attribute("long_name", spec.long_name)
        .map_err(|e| nc(path, spec.name, e))?;
    Ok(v)
}

fn write_tables(f: &mut netcdf::FileMut, path: &Path, tables: &[Table]) -> Result<(), String> {
    for t in tables {
        let (col_dim, cols) = t.col_dim;
        if f.dimension(col_dim).is_none() {
            f.add_dimension(col_dim, cols)
                .map_err(|e| nc(path, col_dim, e))?;
        }
        f.add_dimension(t.row_dim, t.data.len() / cols.max(1))
            .map_err(|e| nc(path, t.row_dim, e))?;
        put(f, path, &t.spec, &[t.row_dim, col_dim], t.data)?;
    }
    Ok(())
}

/// A table written beside the particles: rows x cols f64, row-major.
#[derive(Clone, Debug)]
pub struct Table<'a> {
    /// Name, units, long name.
    pub spec: VarSpec,
    /// Row dimension name (e.g. "inclusion").
    pub row_dim: &'a str,
    /// Column dimension name ("dim" for D-vectors) and its length.
    pub col_dim: (&'a str, usize),
    /// The data.
    pub data: &'a [f64],
}

/// Write `state` to `path` (replacing it), with `materials` (names, in id order) and
/// the global attributes `globals` (name, value).
pub fn write_state<const D: usize>(
    path: &Path,
    state: &State<D>,
    materials: &[&str],
    globals: &[(&str, &str)],
) -> Result<(), String> {
    write_state_with(path, state, materials, globals, &[])
}

/// A new file with the global attributes every particle file carries and the
/// `particle` and `dim` dimensions.
fn create_particle_file(
    path: &Path,
    materials: &[&str],
    globals: &[(&str, &str)],
    n: usize,
    dim: usize,
) -> Result<netcdf::FileMut, String> {
    let mut f = netcdf::create(path).map_err(|e| nc(path, "create", e))?;
    f.add_attribute("Conventions", "CF-1.8")
        .map_err(|e| nc(path, "Conventions", e))?;
    f.add_attribute("materials", materials.join(","))
        .map_err(|e| nc(path, "materials", e))?;
    for (k, v) in globals {
        f.add_attribute(k, *v).map_err(|e| nc(path, k, e))?;
    }
    f.add_dimension("particle", n)
        .map_err(|e| nc(path, "particle", e))?;
    f.add_dimension("dim", dim)
        .map_err(|e| nc(path, "dim", e))?;
    Ok(f)
}

/// Add variable `spec` on `dims` and fill it with `data`.
fn put<T: netcdf::NcTypeDescriptor>(
    f: &mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
    data: &[T],
) -> Result<(), String> {
    add_var::<T>(f, path, spec, dims)?
        .put_values(data, ..)
        .map_err(|e| nc(path, spec.name, e))
}

/// D-vectors as one row-major run of f64.
fn flat<const D: usize>(a: &[Vector<D>]) -> impl Iterator<Item = f64> + '_ {
    a.iter().flat_map(|v| v.iter().copied())
}

/// [`write_state`] plus tables of D-vectors (sphere centres and the like).
pub fn write_state_with<const D: usize>(
    path: &Path,
    state: &State<D>,
    materials: &[&str],
    globals: &[(&str, &str)],
    tables: &[Table],
) -> Result<(), String> {
    let p = &state.particles;
    let mut f = create_particle_file(path, materials, globals, p.len(), D)?;
    f.add_attribute("step", state.step as i64)
        .map_err(|e| nc(path, "step", e))?;
    let vector_dims = ["particle", "dim"];
    put(&mut f, path, &schema::TIME, &[], &[state.t])?;
    put(
        &mut f,
        path,
        &schema::POSITION,
        &vector_dims,
        &flat(&p.x).collect::<Vec<_>>(),
    )?;
    put(
        &mut f,
        path,
        &schema::VELOCITY,
        &vector_dims,
        &flat(&p.v).collect::<Vec<_>>(),
    )?;
    put(&mut f, path, &schema::MASS, &["particle"], &p.m)?;
    put(&mut f, path, &schema::DENSITY, &["particle"], &p.rho)?;
    put(&mut f, path, &schema::TOTAL_ENERGY, &["particle"], &p.e_tot)?;
    put(&mut f, path, &schema::MATERIAL, &["particle"], &p.material)?;
    write_tables(&mut f, path, tables)
}

/// Write snapshots of one particle set (same particles, same materials) on a
/// `snapshot` dimension, plus tables, with global attributes.
pub fn write_snapshots<const D: usize>(
    path: &Path,
    snapshots: &[State<D>],
    materials: &[&str],
    globals: &[(&str, &str)],
    tables: &[Table],
) -> Result<(), String> {
    let first = snapshots
        .first()
        .ok_or_else(|| format!("{}: no snapshot to write", path.display()))?;
    let mut f = create_particle_file(path, materials, globals, first.particles.len(), D)?;
    f.add_dimension("snapshot", snapshots.len())
        .map_err(|e| nc(path, "snapshot", e))?;
    let times: Vec<f64> = snapshots.iter().map(|s| s.t).collect();
    put(&mut f, path, &schema::SNAPSHOT_TIME, &["snapshot"], &times)?;
    let vectors = |get: fn(&Particles<D>) -> &Vec<Vector<D>>| -> Vec<f64> {
        snapshots
            .iter()
            .flat_map(|s| flat(get(&s.particles)))
            .collect()
    };
    let scalars = |get: fn(&Particles<D>) -> &Vec<f64>| -> Vec<f64> {
        snapshots
            .iter()
            .flat_map(|s| get(&s.particles).iter().copied())
            .collect()
    };
    let (vector_dims, scalar_dims) = (["snapshot", "particle", "dim"], ["snapshot", "particle"]);
    put(
        &mut f,
        path,
        &schema::POSITION,
        &vector_dims,
        &vectors(|p| &p.x),
    )?;
    put(
        &mut f,
        path,
        &schema::VELOCITY,
        &vector_dims,
        &vectors(|p| &p.v),
    )?;
    put(
        &mut f,
        path,
        &schema::DENSITY,
        &scalar_dims,
        &scalars(|p| &p.rho),
    )?;
    put(
        &mut f,
        path,
        &schema::TOTAL_ENERGY,
        &scalar_dims,
        &scalars(|p| &p.e_tot),
    )?;
    put(
        &mut f,
        path,
        &schema::MASS,
        &["particle"],
        &first.particles.m,
    )?;
    put(
        &mut f,
        path,
        &schema::MATERIAL,
        &["particle"],
        &first.particles.material,
    )?;
    write_tables(&mut f, path, tables)
}

/// The global attributes of a file as (name, text) pairs, numbers printed.
pub fn global_attributes(path: &Path) -> Result<Vec<(String, String)>, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    let mut out = vec![];
    for a in f.attributes() {
        let text = match a.value().map_err(|e| nc(path, a.name(), e))? {
            netcdf::AttributeValue::Str(s) => s,
            netcdf::AttributeValue::Longlong(v) => v.to_string(),
            netcdf::AttributeValue::Int(v) => v.to_string(),
            netcdf::AttributeValue::Double(v) => v.to_string(),
            other => format!("{other:?}"),
        };
        out.push((a.name().to_string(), text));
    }
    Ok(out)
}

/// Read a table written by [`write_state_with`], row-major.
pub fn read_table(path: &Path, spec: &VarSpec) -> Result<Vec<f64>, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    f.variable(spec.name)
        .ok_or_else(|| format!("{}: no variable '{}'", path.display(), spec.name))?
        .get_values::<f64, _>(..)
        .map_err(|e| nc(path, spec.name, e))
}

/// Read a state written by [`write_state`]; the file's `dim` must equal D.
pub fn read_state<const D: usize>(path: &Path) -> Result<State<D>, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    let dim = f
        .dimension("dim")
        .ok_or_else(|| format!("{}: no dimension 'dim'", path.display()))?
        .len();
    if dim != D {
        return Err(format!("{}: a {dim}D state, expected {D}D", path.display()));
    }
    let get = |spec: &VarSpec| -> Result<Vec<f64>, String> {
        f.variable(spec.name)
            .ok_or_else(|| format!("{}: no variable '{}'", path.display(), spec.name))?
            .get_values::<f64, _>(..)
            .map_err(|e| nc(path, spec.name, e))
    };
    let vectors = |flat: Vec<f64>| -> Vec<Vector<D>> {
        flat.chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect()
    };
    let material = f
        .variable(schema::MATERIAL.name)
        .ok_or_else(|| format!("{}: no variable 'material'", path.display()))?
        .get_values::<u8, _>(..)
        .map_err(|e| nc(path, "material", e))?;
    let particles = Particles {
        x: vectors(get(&schema::POSITION)?),
        v: vectors(get(&schema::VELOCITY)?),
        m: get(&schema::MASS)?,
        rho: get(&schema::DENSITY)?,
        e_tot: get(&schema::TOTAL_ENERGY)?,
        material,
    };
    let t = get(&schema::TIME)?
        .first()
        .copied()
        .ok_or_else(|| format!("{}: empty time", path.display()))?;
    let step = match f.attribute("step").map(|a| a.value()) {
        Some(Ok(netcdf::AttributeValue::Longlong(s))) => s as u64,
        other => return Err(format!("{}: attribute step: {other:?}", path.display())),
    };
    Ok(State { particles, t, step })
}

/// The number of snapshots in a file written by [`write_snapshots`], and their times.
pub fn snapshot_times(path: &Path) -> Result<Vec<f64>, String> {
    read_table(path, &schema::SNAPSHOT_TIME)
}

/// Snapshot `k` of a file written by [`write_snapshots`], as a state (step 0: the
/// snapshot file keeps times, not step numbers).
pub fn read_snapshot<const D: usize>(path: &Path, k: usize) -> Result<State<D>, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    let len = |name: &str| {
        f.dimension(name)
            .map(|d| d.len())
            .ok_or_else(|| format!("{}: no dimension '{name}'", path.display()))
    };
    let (dim, count) = (len("dim")?, len("snapshot")?);
    if dim != D {
        return Err(format!("{}: a {dim}D file, expected {D}D", path.display()));
    }
    if k >= count {
        return Err(format!(
            "{}: snapshot {k} asked, the file has {count}",
            path.display()
        ));
    }
    let var = |name: &str| {
        f.variable(name)
            .ok_or_else(|| format!("{}: no variable '{name}'", path.display()))
    };
    let at = |spec: &VarSpec| -> Result<Vec<f64>, String> {
        let v = var(spec.name)?;
        if v.dimensions().len() == 3 {
            v.get_values::<f64, _>((k, .., ..))
        } else {
            v.get_values::<f64, _>((k, ..))
        }
        .map_err(|e| nc(path, spec.name, e))
    };
    let whole = |spec: &VarSpec| -> Result<Vec<f64>, String> {
        var(spec.name)?
            .get_values::<f64, _>(..)
            .map_err(|e| nc(path, spec.name, e))
    };
    let vectors = |flat: Vec<f64>| -> Vec<Vector<D>> {
        flat.chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect()
    };
    let material = var(schema::MATERIAL.name)?
        .get_values::<u8, _>(..)
        .map_err(|e| nc(path, "material", e))?;
    let particles = Particles {
        x: vectors(at(&schema::POSITION)?),
        v: vectors(at(&schema::VELOCITY)?),
        m: whole(&schema::MASS)?,
        rho: at(&schema::DENSITY)?,
        e_tot: at(&schema::TOTAL_ENERGY)?,
        material,
    };
    let t = whole(&schema::SNAPSHOT_TIME)?[k];
    Ok(State {
        particles,
        t,
        step: 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;
    use crate::sph::lattice::{Initial, Lattice};
    use crate::sph::particles::Materials;

    fn state() -> State<3> {
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let lattice = Lattice::<3> {
            spacing: 1e-7,
            lo: Vector::zeros(),
            counts: [6, 3, 2],
        };
        let parts = lattice
            .fill(&materials, |x| Initial {
                material: (x[0] > 3e-7) as u8,
                rho: if x[0] > 3e-7 { 19320.0 } else { 1000.0 },
                p: 1.0e5 * (1.0 + x[1] * 1e6),
                v: Vector::<3>::new(-2000.0 + x[2] * 1e9, 0.1, 0.0),
            })
            .unwrap();
        State {
            particles: parts,
            t: 1.234_567_890_123e-9,
            step: 42,
        }
    }

    #[test]
    fn state_round_trips_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.nc");
        let s = state();
        write_state(&path, &s, &["water", "gold"], &[("stage", "relax")]).unwrap();
        let back = read_state::<3>(&path).unwrap();
        assert_eq!(back, s);
        let f = netcdf::open(&path).unwrap();
        for spec in schema::PARTICLE_VARS {
            let v = f.variable(spec.name).unwrap();
            for attr in ["units", "long_name"] {
                assert!(
                    v.attribute_value(attr).is_some(),
                    "{} lacks {attr}",
                    spec.name
                );
            }
        }
        assert!(read_state::<2>(&path).unwrap_err().contains("expected 2D"));
    }

    /// No time stamps inside: two writes a second apart are byte-equal.
    #[test]
    fn equal_states_give_byte_equal_files() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.nc"), dir.path().join("b.nc"));
        let s = state();
        write_state(&a, &s, &["water", "gold"], &[("key", "k")]).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        write_state(&b, &s, &["water", "gold"], &[("key", "k")]).unwrap();
        assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    }
}
