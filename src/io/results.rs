//! Small result files (the analysis, a study's summary): named f64 variables on named
//! dimensions, scalar results as 0-d variables, CF units and long_name on every
//! variable (and any further attributes a caller gives one), text as global
//! attributes, no time stamps. Read them back with [`super::netcdf_file`].

use super::netcdf_file::{annotate, create, fail, put, put_scalar};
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

/// One scalar result, written as a 0-d variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Scalar {
    /// Variable name.
    pub name: String,
    /// CF units.
    pub units: String,
    /// CF long_name.
    pub long_name: String,
    /// The value (NaN where it is not measured).
    pub value: f64,
    /// Why it is not measured, or what else a reader must know: the variable's CF
    /// `comment`.
    pub comment: Option<String>,
}

/// A further attribute of a written variable: (variable, attribute, text).
pub type VarAttr<'a> = (&'a str, &'a str, &'a str);

/// Write a results file: `dims` (name, length), the text global attributes, the
/// scalars, the columns and the further attributes `attrs` of columns. Written beside `path` under a temporary name and
/// renamed over it, so a reader never sees half a file, and a file that something
/// else holds open (a viewer; or, with HDF5's file locks, a process that inherited
/// the descriptor of one that was reading it) is replaced rather than truncated: the
/// netCDF library refuses to create over a locked file, as "Permission denied".
pub fn write_results(
    path: &Path,
    dims: &[(&str, usize)],
    text: &[(&str, &str)],
    scalars: &[Scalar],
    columns: &[Column],
    attrs: &[VarAttr],
) -> Result<(), String> {
    crate::engine::atomic::replace_with(path, |tmp| {
        write_file(tmp, dims, text, scalars, columns, attrs)
    })
}

/// [`write_results`] into `path` itself.
fn write_file(
    path: &Path,
    dims: &[(&str, usize)],
    text: &[(&str, &str)],
    scalars: &[Scalar],
    columns: &[Column],
    attrs: &[VarAttr],
) -> Result<(), String> {
    let mut f = create(path, text)?;
    for (name, len) in dims {
        f.add_dimension(name, *len)
            .map_err(|e| fail(path, name, e))?;
    }
    for c in columns {
        put(&mut f, path, &c.spec, c.dims, c.data)?;
    }
    for s in scalars {
        let spec = VarSpec {
            name: &s.name,
            units: &s.units,
            long_name: &s.long_name,
        };
        put_scalar(&mut f, path, &spec, s.value)?;
        if let Some(comment) = &s.comment {
            annotate(&mut f, path, &s.name, &[("comment", comment)])?;
        }
    }
    for (var, name, text) in attrs {
        annotate(&mut f, path, var, &[(name, text)])?;
    }
    f.close().map_err(|e| fail(path, "close", e))
}

#[cfg(test)]
mod tests {
    use super::super::netcdf_file::{read_column, read_number};
    use super::*;

    /// Writing over a results file that is open for reading (which the netCDF library
    /// cannot truncate: "Permission denied") replaces it; the reader keeps the old
    /// file, and no temporary file is left.
    #[test]
    fn rewriting_a_file_held_open_replaces_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.nc");
        let write = |value: f64| {
            let spec = VarSpec {
                name: "x",
                units: "1",
                long_name: "a number",
            };
            let data = [value];
            let column = Column {
                spec,
                dims: &["run"],
                data: &data,
            };
            write_results(&path, &[("run", 1)], &[], &[], &[column], &[])
        };
        write(1.0).unwrap();
        let held = netcdf::open(&path).unwrap();
        write(2.0).unwrap();
        assert_eq!(read_column(&path, "x").unwrap(), vec![2.0]);
        let old: Vec<f64> = held.variable("x").unwrap().get_values(..).unwrap();
        assert_eq!(old, vec![1.0]);
        drop(held);
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("summary.nc")]);
    }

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
            &[Scalar {
                name: "pressure".into(),
                units: "Pa".into(),
                long_name: "a pressure".into(),
                value: 1.5e9,
                comment: Some("measured".into()),
            }],
            &[Column {
                spec,
                dims: &["row", "col"],
                data: &[1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN],
            }],
            &[("length", "axis", "X")],
        )
        .unwrap();
        let back = read_column(&path, "length").unwrap();
        assert_eq!(&back[..5], &[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!(back[5].is_nan());
        assert_eq!(read_number(&path, "pressure").unwrap(), 1.5e9);
        let f = netcdf::open(&path).unwrap();
        let text = |var: &str, name: &str| match f.variable(var).unwrap().attribute_value(name) {
            Some(Ok(netcdf::AttributeValue::Str(s))) => s,
            other => panic!("{var}:{name} is {other:?}"),
        };
        assert_eq!(text("pressure", "units"), "Pa");
        assert_eq!(text("pressure", "comment"), "measured");
        assert_eq!(text("length", "axis"), "X");
        drop(f);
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
