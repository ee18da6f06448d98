//! The Python environment that `.ci/setup` makes (`.venv` at the repository root, with
//! the readers researchers use: VTK, meshio, ...), for tests that open our files with
//! those tools. A test that needs it and cannot find it fails, naming the command that
//! makes it: a reader check that silently skips checks nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The environment's interpreter: `MESOSHOCK_PYTHON` if set, else `.venv/bin/python`.
pub fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("MESOSHOCK_PYTHON") {
        return PathBuf::from(p);
    }
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    assert!(
        p.is_file(),
        "{} is missing: `bash .ci/setup` makes the Python environment these tests read \
         files with (or set MESOSHOCK_PYTHON)",
        p.display()
    );
    p
}

/// Run `tests/readers/<script>` with `args`; its standard output parsed as JSON. A
/// script that fails fails the test with its standard error.
pub fn run_reader(script: &str, args: &[&Path]) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/readers")
        .join(script);
    let out = Command::new(python())
        .arg(&path)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", python().display()));
    assert!(
        out.status.success(),
        "{script} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{script} wrote no JSON ({e}):\n{}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// The published CF standard name table that `.ci/setup` puts beside the environment.
pub fn standard_names() -> PathBuf {
    let venv = python()
        .parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap();
    let table = venv.join("share/cf/cf-standard-name-table.xml");
    assert!(
        table.is_file(),
        "{} is missing: `bash .ci/setup` installs it",
        table.display()
    );
    table
}

/// Open `files` with the CF checker and xarray (tests/readers/check_netcdf.py, at time
/// `t` and position `x` for profiles), assert that the checker reports no error and
/// no warning, that xarray finds units on every variable and that no global attribute
/// holds a number as text; the report, by file.
pub fn check_netcdf(files: &[PathBuf], (t, x): (f64, f64)) -> serde_json::Value {
    let table = standard_names();
    let (t_arg, x_arg) = (PathBuf::from(t.to_string()), PathBuf::from(x.to_string()));
    let mut args: Vec<&Path> = vec![&table, &t_arg, &x_arg];
    args.extend(files.iter().map(PathBuf::as_path));
    let report = run_reader("check_netcdf.py", &args);
    for f in files {
        let r = &report[f.to_str().unwrap()];
        let cf = &r["cf"];
        assert_eq!(
            (cf["errors"].as_u64(), cf["warnings"].as_u64()),
            (Some(0), Some(0)),
            "{}: {:#}",
            f.display(),
            cf["messages"]
        );
        assert_eq!(r["without_units"], serde_json::json!([]), "{}", f.display());
        assert_eq!(
            r["numbers_as_text"],
            serde_json::json!([]),
            "{}",
            f.display()
        );
    }
    report
}
