//! Small result files (the analysis, a study's summary): named f64 variables on named
//! dimensions, numeric scalars as global attributes beside the text ones, CF units and
//! long_name on every variable, no time stamps.

use super::schema::VarSpec;
use std::path::Path;

/// One variable to write: its spec, its dimensions (declared in the file), its data.
#[derive(Clone, Debug)]
pub struct Column<'a> {
    /// Variable name.
    pub name: &'a str,
    /// CF units.
    pub units: &'a str,
    /// CF long_name.
    pub long_name: &'a str,
    /// Dimension names, outermost first.
    pub dims: &'a [&'a str],
    /// Row-major values.
    pub data: &'a [f64],
}

impl<'a> Column<'a> {
    /// A column described by a schema entry.
    pub fn of(spec: &VarSpec, dims: &'a [&'a str], data: &'a [f64]) -> Self {
        Self {
            name: spec.name,
            units: spec.units,
            long_name: spec.long_name,
            dims,
            data,
        }
    }
}

fn nc(path: &Path, what: &str, e: netcdf::Error) -> String {
    format!("{}: {what}: {e}", path.display())
}

/// Write a results file: `dims` (name, length), the text and numeric global
/// attributes, and the columns.
pub fn write_results(
    path: &Path,
    dims: &[(&str, usize)],
    text: &[(&str, &str)],
    numbers: &[(String, f64)],
    columns: &[Column],
) -> Result<(), String> {
    let mut f = netcdf::create(path).map_err(|e| nc(path, "create", e))?;
    f.add_attribute("Conventions", "CF-1.8")
        .map_err(|e| nc(path, "Conventions", e))?;
    for (k, v) in text {
        f.add_attribute(k, *v).map_err(|e| nc(path, k, e))?;
    }
    for (k, v) in numbers {
        f.add_attribute(k, *v).map_err(|e| nc(path, k, e))?;
    }
    for (name, len) in dims {
        f.add_dimension(name, *len).map_err(|e| nc(path, name, e))?;
    }
    for c in columns {
        let mut v = f
            .add_variable::<f64>(c.name, c.dims)
            .map_err(|e| nc(path, c.name, e))?;
        v.put_attribute("units", c.units)
            .map_err(|e| nc(path, c.name, e))?;
        v.put_attribute("long_name", c.long_name)
            .map_err(|e| nc(path, c.name, e))?;
        v.put_values(c.data, ..).map_err(|e| nc(path, c.name, e))?;
    }
    Ok(())
}

/// Variable `name` of a file, flattened row-major.
pub fn read_column(path: &Path, name: &str) -> Result<Vec<f64>, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
    f.variable(name)
        .ok_or_else(|| format!("{}: no variable '{name}'", path.display()))?
        .get_values::<f64, _>(..)
        .map_err(|e| nc(path, name, e))
}

/// Numeric global attribute `name` of a file.
pub fn read_number(path: &Path, name: &str) -> Result<f64, String> {
    let f = netcdf::open(path).map_err(|e| nc(path, "open", e))?;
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
        Some(Err(e)) => Err(nc(path, name, e)),
        None => Err(format!("{}: no attribute '{name}'", path.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.nc");
        let spec = VarSpec {
            name: "length",
            units: "m",
            long_name: "a length",
        };
        write_results(
            &path,
            &[("row", 2), ("col", 3)],
            &[("stage", "analysis"), ("phi", "0.25")],
            &[("pressure".into(), 1.5e9)],
            &[Column::of(
                &spec,
                &["row", "col"],
                &[1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN],
            )],
        )
        .unwrap();
        let back = read_column(&path, "length").unwrap();
        assert_eq!(&back[..5], &[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!(back[5].is_nan());
        assert_eq!(read_number(&path, "pressure").unwrap(), 1.5e9);
        assert_eq!(read_number(&path, "phi").unwrap(), 0.25);
        assert!(
            read_number(&path, "stage")
                .unwrap_err()
                .contains("not a number")
        );
        assert!(
            read_number(&path, "nothing")
                .unwrap_err()
                .contains("no attribute")
        );
    }
}
