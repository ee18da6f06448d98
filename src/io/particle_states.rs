//! Particle states in NetCDF-4 (CF-style: every variable has units and long_name):
//! dimensions `particle` and `dim`, one variable per state field of
//! [`crate::sph::particles::Particles`], the simulated time and step as scalars, and the
//! caller's global attributes (program version, stage, key, parameters as YAML).
//! float64 throughout, so a state read back is the state written, bit for bit.

use super::netcdf_file::{
    add, annotate, create, fail, flags, open, put, put_scalar, read_column, values,
};
use super::schema::{self, VarSpec};
use crate::sph::Vector;
use crate::sph::particles::{Particles, State};
use std::path::Path;

fn write_tables(f: &mut netcdf::FileMut, path: &Path, tables: &[Table]) -> Result<(), String> {
    for t in tables {
        let row_len = t.row_len();
        let rows = t.data.len().checked_div(row_len).unwrap_or(0);
        f.add_dimension(t.row_dim, rows)
            .map_err(|e| fail(path, t.row_dim, e))?;
        let mut offset = 0;
        for c in &t.columns {
            let (dims, width) = match c.width {
                Some((dim, n)) => {
                    if f.dimension(dim).is_none() {
                        f.add_dimension(dim, n).map_err(|e| fail(path, dim, e))?;
                    }
                    (vec![t.row_dim, dim], n)
                }
                None => (vec![t.row_dim], 1),
            };
            let data: Vec<f64> = t
                .data
                .chunks_exact(row_len)
                .flat_map(|row| &row[offset..offset + width])
                .copied()
                .collect();
            put(f, path, &c.spec, &dims, &data)?;
            annotate(f, path, c.spec.name, c.attrs)?;
            offset += width;
        }
    }
    Ok(())
}

/// One column of a [`Table`]: a variable on the table's row dimension, one value a row
/// or (`width`) a run of values on a dimension of its own.
#[derive(Clone, Debug)]
pub struct TableColumn<'a> {
    /// Name, units, long name.
    pub spec: VarSpec<'a>,
    /// The dimension and length of a column with several values a row.
    pub width: Option<(&'a str, usize)>,
    /// Further CF attributes (axis, coordinates).
    pub attrs: &'a [(&'a str, &'a str)],
}

impl<'a> TableColumn<'a> {
    /// A column of one value a row.
    pub fn scalar(spec: VarSpec<'a>) -> Self {
        Self {
            spec,
            width: None,
            attrs: &[],
        }
    }

    /// A column of `n` values a row, on dimension `dim`.
    pub fn wide(spec: VarSpec<'a>, dim: &'a str, n: usize) -> Self {
        Self {
            spec,
            width: Some((dim, n)),
            attrs: &[],
        }
    }
}

/// A table written beside the particles: rows of f64, row-major in memory, each
/// column its own variable on the file's `row_dim`, so every variable has one meaning
/// and one unit.
#[derive(Clone, Debug)]
pub struct Table<'a> {
    /// Row dimension name (e.g. "inclusion").
    pub row_dim: &'a str,
    /// The columns, in row order.
    pub columns: Vec<TableColumn<'a>>,
    /// The data, row-major.
    pub data: &'a [f64],
}

impl Table<'_> {
    /// Values in one row.
    pub fn row_len(&self) -> usize {
        self.columns
            .iter()
            .map(|c| c.width.map_or(1, |(_, n)| n))
            .sum()
    }
}

/// The rows of a table that [`write_state_with`] or [`write_snapshots`] wrote: the
/// variables `names` (its columns, in row order) on dimension `row_dim`, interleaved
/// back into rows.
pub fn read_table(path: &Path, row_dim: &str, names: &[&str]) -> Result<Vec<f64>, String> {
    let f = open(path)?;
    let rows = f
        .dimension(row_dim)
        .map(|d| d.len())
        .ok_or_else(|| format!("{}: no dimension '{row_dim}'", path.display()))?;
    let columns: Vec<Vec<f64>> = names
        .iter()
        .map(|name| values(&f, path, name))
        .collect::<Result<_, _>>()?;
    let mut out = Vec::with_capacity(columns.iter().map(Vec::len).sum());
    if rows == 0 {
        return Ok(out);
    }
    let widths: Vec<usize> = columns.iter().map(|c| c.len() / rows).collect();
    for r in 0..rows {
        for (c, w) in columns.iter().zip(&widths) {
            out.extend_from_slice(&c[r * w..(r + 1) * w]);
        }
    }
    Ok(out)
}

/// Write `state` to `path` (replacing it), with `materials` (names, in id order) and
/// the global attributes `globals` (name, value).
pub fn write_state<const D: usize>(
    path: &Path,
    state: &State<D>,
    materials: &[&str],
    globals: &[(&str, &str)],
) -> Result<(), String> {
    write_state_with(path, state, materials, globals, &[], &[])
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
    // Attribute order as ever (it is part of the bytes): convention, materials, globals.
    let mut f = create(path, &[])?;
    f.add_attribute("materials", materials.join(","))
        .map_err(|e| fail(path, "materials", e))?;
    for (k, v) in globals {
        f.add_attribute(k, *v).map_err(|e| fail(path, k, e))?;
    }
    f.add_dimension("particle", n)
        .map_err(|e| fail(path, "particle", e))?;
    f.add_dimension("dim", dim)
        .map_err(|e| fail(path, "dim", e))?;
    Ok(f)
}

/// D-vectors as one row-major run of f64.
fn flat<const D: usize>(a: &[Vector<D>]) -> impl Iterator<Item = f64> + '_ {
    a.iter().flat_map(|v| v.iter().copied())
}

/// [`write_state`] plus tables (sphere centres and the like) and scalar results as
/// 0-d variables (the geometry's volume fractions).
pub fn write_state_with<const D: usize>(
    path: &Path,
    state: &State<D>,
    materials: &[&str],
    globals: &[(&str, &str)],
    tables: &[Table],
    scalars: &[(VarSpec, f64)],
) -> Result<(), String> {
    let p = &state.particles;
    let mut f = create_particle_file(path, materials, globals, p.len(), D)?;
    f.add_attribute("step", state.step as i64)
        .map_err(|e| fail(path, "step", e))?;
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
    put(&mut f, path, &schema::mass(D), &["particle"], &p.m)?;
    put(&mut f, path, &schema::DENSITY, &["particle"], &p.rho)?;
    put(&mut f, path, &schema::TOTAL_ENERGY, &["particle"], &p.e_tot)?;
    put(&mut f, path, &schema::MATERIAL, &["particle"], &p.material)?;
    flags(&mut f, path, schema::MATERIAL.name, materials)?;
    for (spec, value) in scalars {
        put_scalar(&mut f, path, spec, *value)?;
    }
    write_tables(&mut f, path, tables)
}

/// Write a snapshot file (replacing `path`): `count` states, loaded one at a time by
/// `load(k)` so that memory holds one snapshot however many there are (the paper's
/// scene has 24.3 M particles, about 2 GB a snapshot), on dimensions (time,
/// particle[, dim]); mass and material once, as they never change.
pub fn write_snapshots<const D: usize>(
    path: &Path,
    count: usize,
    mut load: impl FnMut(usize) -> Result<State<D>, String>,
    materials: &[&str],
    globals: &[(&str, &str)],
    tables: &[Table],
) -> Result<(), String> {
    if count == 0 {
        return Err(format!("{}: no snapshot to write", path.display()));
    }
    let first = load(0)?;
    let n = first.particles.len();
    let mut f = create_particle_file(path, materials, globals, n, D)?;
    let time = schema::SNAPSHOT_DIM;
    f.add_dimension(time, count)
        .map_err(|e| fail(path, time, e))?;
    let (vector_dims, scalar_dims) = ([time, "particle", "dim"], [time, "particle"]);
    add(&mut f, path, &schema::SNAPSHOT_TIME, &[time])?;
    add(&mut f, path, &schema::POSITION, &vector_dims)?;
    add(&mut f, path, &schema::VELOCITY, &vector_dims)?;
    add(&mut f, path, &schema::DENSITY, &scalar_dims)?;
    add(&mut f, path, &schema::TOTAL_ENERGY, &scalar_dims)?;
    put(
        &mut f,
        path,
        &schema::mass(D),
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
    flags(&mut f, path, schema::MATERIAL.name, materials)?;
    write_tables(&mut f, path, tables)?;
    let mut times = Vec::with_capacity(count);
    let mut next = Some(first);
    for k in 0..count {
        let s = match next.take() {
            Some(s) => s,
            None => load(k)?,
        };
        if s.particles.len() != n {
            return Err(format!(
                "{}: snapshot {k} has {} particles, snapshot 0 has {n}",
                path.display(),
                s.particles.len()
            ));
        }
        times.push(s.t);
        let p = &s.particles;
        let x: Vec<f64> = flat(&p.x).collect();
        let v: Vec<f64> = flat(&p.v).collect();
        slab(&mut f, path, schema::POSITION.name, &x, [k, n, D])?;
        slab(&mut f, path, schema::VELOCITY.name, &v, [k, n, D])?;
        slab(&mut f, path, schema::DENSITY.name, &p.rho, [k, n, 1])?;
        slab(&mut f, path, schema::TOTAL_ENERGY.name, &p.e_tot, [k, n, 1])?;
    }
    let mut t = f
        .variable_mut(schema::SNAPSHOT_TIME.name)
        .ok_or_else(|| format!("{}: no variable time", path.display()))?;
    t.put_values(&times, ..)
        .map_err(|e| fail(path, schema::SNAPSHOT_TIME.name, e))
}

/// Snapshot `k` of variable `name` on (snapshot, particle[, dim]); `shape` is
/// [k, particles, components] (components 1 for a scalar on two dimensions).
fn slab(
    f: &mut netcdf::FileMut,
    path: &Path,
    name: &str,
    data: &[f64],
    [k, n, d]: [usize; 3],
) -> Result<(), String> {
    let mut v = f
        .variable_mut(name)
        .ok_or_else(|| format!("{}: no variable '{name}'", path.display()))?;
    let written = if v.dimensions().len() == 3 {
        v.put_values(data, [k..k + 1, 0..n, 0..d])
    } else {
        v.put_values(data, [k..k + 1, 0..n])
    };
    written.map_err(|e| fail(path, name, e))
}

/// The particles of an open particle file: the whole state (`snapshot` None) or
/// snapshot k of a snapshot file; its `dim` must equal D.
fn read_particles<const D: usize>(
    f: &netcdf::File,
    path: &Path,
    snapshot: Option<usize>,
) -> Result<Particles<D>, String> {
    let len = |name: &str| {
        f.dimension(name)
            .map(|d| d.len())
            .ok_or_else(|| format!("{}: no dimension '{name}'", path.display()))
    };
    let dim = len("dim")?;
    if dim != D {
        return Err(format!("{}: a {dim}D state, expected {D}D", path.display()));
    }
    if let Some(k) = snapshot {
        let count = len(schema::SNAPSHOT_DIM)?;
        if k >= count {
            return Err(format!(
                "{}: snapshot {k} asked, the file has {count}",
                path.display()
            ));
        }
    }
    // Fields that change over time: the whole variable, or snapshot k's slice of it.
    let moving = |spec: &VarSpec| -> Result<Vec<f64>, String> {
        let Some(k) = snapshot else {
            return values(f, path, spec.name);
        };
        let v = f
            .variable(spec.name)
            .ok_or_else(|| format!("{}: no variable '{}'", path.display(), spec.name))?;
        if v.dimensions().len() == 3 {
            v.get_values::<f64, _>((k, .., ..))
        } else {
            v.get_values::<f64, _>((k, ..))
        }
        .map_err(|e| fail(path, spec.name, e))
    };
    let vectors = |flat: Vec<f64>| -> Vec<Vector<D>> {
        flat.chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect()
    };
    Ok(Particles {
        x: vectors(moving(&schema::POSITION)?),
        v: vectors(moving(&schema::VELOCITY)?),
        m: values(f, path, schema::MASS.name)?,
        rho: moving(&schema::DENSITY)?,
        e_tot: moving(&schema::TOTAL_ENERGY)?,
        material: values(f, path, schema::MATERIAL.name)?,
    })
}

/// Read a state written by [`write_state`]; the file's `dim` must equal D.
pub fn read_state<const D: usize>(path: &Path) -> Result<State<D>, String> {
    let f = open(path)?;
    let particles = read_particles(&f, path, None)?;
    let t = values::<f64>(&f, path, schema::TIME.name)?
        .first()
        .copied()
        .ok_or_else(|| format!("{}: empty time", path.display()))?;
    let step = match f.attribute("step").map(|a| a.value()) {
        Some(Ok(netcdf::AttributeValue::Longlong(s))) => s as u64,
        other => return Err(format!("{}: attribute step: {other:?}", path.display())),
    };
    Ok(State { particles, t, step })
}

/// The times of the snapshots in a file written by [`write_snapshots`].
pub fn snapshot_times(path: &Path) -> Result<Vec<f64>, String> {
    read_column(path, schema::SNAPSHOT_TIME.name)
}

/// Snapshot `k` of a file written by [`write_snapshots`], as a state (step 0: the
/// snapshot file keeps times, not step numbers).
pub fn read_snapshot<const D: usize>(path: &Path, k: usize) -> Result<State<D>, String> {
    let f = open(path)?;
    let particles = read_particles(&f, path, Some(k))?;
    let t = values::<f64>(&f, path, schema::SNAPSHOT_TIME.name)?[k];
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
