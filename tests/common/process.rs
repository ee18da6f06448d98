//! Running the real `mesoshock` binary, as the command-line tests do.

use std::path::Path;
use std::process::Command;

/// Run `mesoshock args` in `dir`: (exit code, stdout, stderr).
pub fn mesoshock(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
