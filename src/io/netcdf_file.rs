//! What every NetCDF file of mesoshock shares: the header (CF convention and the
//! caller's text attributes), variables written with units and long_name, errors that
//! name the file, and the readers of a variable, a numeric attribute and all global
//! attributes by name.

use super::schema::VarSpec;
use std::path::Path;

/// Keep HDF5 from printing its error stack on this thread. netCDF probes for
/// attributes that may be absent and turns HDF5's printing of the failed probes off,
/// but only on the thread that first opens a file (HDF5 keeps the setting per thread),
/// so every other thread that reads or writes a file (the pools of runs computed at
/// once) calls this first; the errors themselves still come back as netCDF's.
pub fn quiet_hdf5_on_this_thread() {
    use hdf5_metno_sys::h5e::{H5E_DEFAULT, H5Eset_auto2};
    let _serialised = hdf5_metno_sys::LOCK.lock();
    // SAFETY: no printing function and no client data; HDF5 only stores the null pair
    // for the calling thread's default error stack, under the lock netCDF's calls hold.
    unsafe {
        H5Eset_auto2(H5E_DEFAULT, None, std::ptr::null_mut());
    }
}

/// A netCDF error, naming the file and what was being done.
pub(crate) fn fail(path: &Path, what: &str, e: netcdf::Error) -> String {
    format!("{}: {what}: {e}", path.display())
}

/// A new file (replacing `path`) with the CF convention and `globals` (name, text).
pub(crate) fn create(path: &Path, globals: &[(&str, &str)]) -> Result<netcdf::FileMut, String> {
    let mut f = netcdf::create(path).map_err(|e| fail(path, "create", e))?;
    f.add_attribute("Conventions", "CF-1.8")
        .map_err(|e| fail(path, "Conventions", e))?;
    for (k, v) in globals {
        f.add_attribute(k, *v).map_err(|e| fail(path, k, e))?;
    }
    Ok(f)
}

/// Add variable `spec` on `dims`, with its units and long_name, and fill it with `data`.
pub(crate) fn put<T: netcdf::NcTypeDescriptor>(
    f: &mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
    data: &[T],
) -> Result<(), String> {
    let mut v = add_typed::<T>(f, path, spec, dims)?;
    v.put_values(data, ..).map_err(|e| fail(path, spec.name, e))
}

/// Add the 0-d f64 variable `spec` holding `value`.
pub(crate) fn put_scalar(
    f: &mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    value: f64,
) -> Result<(), String> {
    put(f, path, spec, &[], &[value])
}

/// Variable `name` of a file being written, for its attributes.
fn variable_mut<'f>(
    f: &'f mut netcdf::FileMut,
    path: &Path,
    name: &str,
) -> Result<netcdf::VariableMut<'f>, String> {
    f.variable_mut(name)
        .ok_or_else(|| format!("{}: no variable '{name}'", path.display()))
}

/// Give variable `name` the text attributes `attrs` beside its units and long_name
/// (CF's axis, comment and the like).
pub(crate) fn annotate(
    f: &mut netcdf::FileMut,
    path: &Path,
    name: &str,
    attrs: &[(&str, &str)],
) -> Result<(), String> {
    let mut v = variable_mut(f, path, name)?;
    for (k, text) in attrs {
        v.put_attribute(k, *text)
            .map_err(|e| fail(path, &format!("{name}:{k}"), e))?;
    }
    Ok(())
}

/// Give the ubyte variable `name` CF's flag_values (0, 1, ...) and flag_meanings
/// (`names`, spaces made underscores), so that a reader sees each id's name.
pub(crate) fn flags(
    f: &mut netcdf::FileMut,
    path: &Path,
    name: &str,
    names: &[&str],
) -> Result<(), String> {
    let mut v = variable_mut(f, path, name)?;
    let ids: Vec<u8> = (0..names.len()).map(|k| k as u8).collect();
    let meanings: Vec<String> = names.iter().map(|n| n.replace(' ', "_")).collect();
    v.put_attribute("flag_values", ids)
        .map_err(|e| fail(path, &format!("{name}:flag_values"), e))?;
    v.put_attribute("flag_meanings", meanings.join(" "))
        .map_err(|e| fail(path, &format!("{name}:flag_meanings"), e))?;
    Ok(())
}

/// Add f64 variable `spec` on `dims`, with its units and long_name, to be filled in
/// parts later (a snapshot at a time).
pub(crate) fn add(
    f: &mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
) -> Result<(), String> {
    add_typed::<f64>(f, path, spec, dims).map(drop)
}

fn add_typed<'f, T: netcdf::NcTypeDescriptor>(
    f: &'f mut netcdf::FileMut,
    path: &Path,
    spec: &VarSpec,
    dims: &[&str],
) -> Result<netcdf::VariableMut<'f>, String> {
    let mut v = f
        .add_variable::<T>(spec.name, dims)
        .map_err(|e| fail(path, spec.name, e))?;
    v.put_attribute("units", spec.units)
        .map_err(|e| fail(path, spec.name, e))?;
    v.put_attribute("long_name", spec.long_name)
        .map_err(|e| fail(path, spec.name, e))?;
    Ok(v)
}

/// Open `path` for reading.
pub(crate) fn open(path: &Path) -> Result<netcdf::File, String> {
    netcdf::open(path).map_err(|e| fail(path, "open", e))
}

/// Variable `name` of an open file, flattened row-major.
pub(crate) fn values<T: netcdf::NcTypeDescriptor + Copy>(
    f: &netcdf::File,
    path: &Path,
    name: &str,
) -> Result<Vec<T>, String> {
    f.variable(name)
        .ok_or_else(|| format!("{}: no variable '{name}'", path.display()))?
        .get_values::<T, _>(..)
        .map_err(|e| fail(path, name, e))
}

/// Variable `name` of a file, flattened row-major.
pub fn read_column(path: &Path, name: &str) -> Result<Vec<f64>, String> {
    values(&open(path)?, path, name)
}

/// Lengths of dimensions `names` of a file, read with one open.
pub fn dimension_lengths<const N: usize>(
    path: &Path,
    names: [&str; N],
) -> Result<[usize; N], String> {
    let f = open(path)?;
    let mut out = [0; N];
    for (len, name) in out.iter_mut().zip(names) {
        *len = f
            .dimension(name)
            .map(|d| d.len())
            .ok_or_else(|| format!("{}: no dimension '{name}'", path.display()))?;
    }
    Ok(out)
}

/// The number `name` of a file: its 0-d variable of that name (the analysis' results),
/// or else its numeric global attribute (a number, or text that parses as one).
pub fn read_number(path: &Path, name: &str) -> Result<f64, String> {
    let f = open(path)?;
    if let Some(v) = f.variable(name)
        && v.dimensions().is_empty()
    {
        return v.get_value::<f64, _>(..).map_err(|e| fail(path, name, e));
    }
    match f.attribute(name).map(|a| a.value()) {
        Some(Ok(netcdf::AttributeValue::Double(v))) => Ok(v),
        Some(Ok(netcdf::AttributeValue::Str(s))) => s.trim().parse().map_err(|_| {
            format!(
                "{}: attribute {name} = '{s}' is not a number",
                path.display()
            )
        }),
        Some(Ok(other)) => Err(format!(
            "{}: attribute {name} is {other:?}, not a number",
            path.display()
        )),
        Some(Err(e)) => Err(fail(path, name, e)),
        None => Err(format!("{}: no attribute '{name}'", path.display())),
    }
}

/// Text attribute `attr` of variable `var` of a file (its units, or the `comment`
/// that says why a result is not measured).
pub fn variable_text(path: &Path, var: &str, attr: &str) -> Result<String, String> {
    let f = open(path)?;
    let v = f
        .variable(var)
        .ok_or_else(|| format!("{}: no variable '{var}'", path.display()))?;
    match v.attribute_value(attr) {
        Some(Ok(netcdf::AttributeValue::Str(s))) => Ok(s),
        Some(Ok(other)) => Err(format!(
            "{}: {var}:{attr} is {other:?}, not text",
            path.display()
        )),
        Some(Err(e)) => Err(fail(path, &format!("{var}:{attr}"), e)),
        None => Err(format!(
            "{}: {var} has no attribute '{attr}'",
            path.display()
        )),
    }
}

/// Every 0-d variable of a file (the analysis' scalar results), by name, in file
/// order.
pub fn scalar_variables(path: &Path) -> Result<Vec<(String, f64)>, String> {
    Ok(scalar_results(path)?
        .into_iter()
        .map(|s| (s.name, s.value))
        .collect())
}

/// Every 0-d variable of a file with its units, long_name and comment, in file order.
pub fn scalar_results(path: &Path) -> Result<Vec<super::results::Scalar>, String> {
    let f = open(path)?;
    let text = |v: &netcdf::Variable, name: &str| match v.attribute_value(name) {
        Some(Ok(netcdf::AttributeValue::Str(s))) => Some(s),
        _ => None,
    };
    f.variables()
        .filter(|v| v.dimensions().is_empty())
        .map(|v| {
            let value = v
                .get_value::<f64, _>(..)
                .map_err(|e| fail(path, &v.name(), e))?;
            Ok(super::results::Scalar {
                name: v.name(),
                units: text(&v, "units").unwrap_or_default(),
                long_name: text(&v, "long_name").unwrap_or_default(),
                value,
                comment: text(&v, "comment"),
            })
        })
        .collect()
}

/// The global attributes of a file as JSON values of the file's own types: text as
/// strings, numbers as numbers, arrays as arrays.
pub fn global_attributes_json(
    path: &Path,
) -> Result<serde_json::Map<String, serde_json::Value>, String> {
    use netcdf::AttributeValue as A;
    use serde_json::{Value, json};
    let f = open(path)?;
    let mut out = serde_json::Map::new();
    for a in f.attributes() {
        let value = match a.value().map_err(|e| fail(path, a.name(), e))? {
            A::Str(s) => Value::String(s),
            A::Strs(s) => json!(s),
            A::Short(v) => json!(v),
            A::Shorts(v) => json!(v),
            A::Int(v) => json!(v),
            A::Ints(v) => json!(v),
            A::Uint(v) => json!(v),
            A::Uints(v) => json!(v),
            A::Longlong(v) => json!(v),
            A::Longlongs(v) => json!(v),
            A::Ulonglong(v) => json!(v),
            A::Ulonglongs(v) => json!(v),
            A::Float(v) => json!(v),
            A::Floats(v) => json!(v),
            A::Double(v) => json!(v),
            A::Doubles(v) => json!(v),
            other => Value::String(format!("{other:?}")),
        };
        out.insert(a.name().to_string(), value);
    }
    Ok(out)
}

/// The global attributes of a file as (name, text) pairs, numbers printed.
pub fn global_attributes(path: &Path) -> Result<Vec<(String, String)>, String> {
    let f = open(path)?;
    let mut out = vec![];
    for a in f.attributes() {
        let text = match a.value().map_err(|e| fail(path, a.name(), e))? {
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
