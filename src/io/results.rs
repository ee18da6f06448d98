//! Small result files (the analysis, a study's summary): named f64 variables on named
//! dimensions, numeric scalars as global attributes beside the text ones, CF units and
//! long_name on every variable, no time stamps. Read them back with [`super::nc`].

use super::nc::{create, fail, put};
use super::schema::VarSpec;
use std::path::Path;

/// One variable to write: its spec, its dimensions (declared in the file), its data.
#[derive(Clone, Debug)]
pub struct Column<'a> {
    /// Name, units, long name.
    pub spec: VarSpec<'a>,
    /// Dimension names, outermost first.
    pub dims: &'a [&'a str],
    /// Row-major values.
    pub data: &'a [f64],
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
    let mut f = create(path, text)?;
    for (k, v) in numbers {
        f.add_attribute(k, *v).map_err(|e| fail(path, k, e))?;
    }
    for (name, len) in dims {
        f.add_dimension(name, *len)
            .map_err(|e| fail(path, name, e))?;
    }
    for c in columns {
        put(&mut f, path, &c.spec, c.dims, c.data)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::nc::{read_column, read_number};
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
            &[Column {
                spec,
                dims: &["row", "col"],
                data: &[1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN],
            }],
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
