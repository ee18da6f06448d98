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
