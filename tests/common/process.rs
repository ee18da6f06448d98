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

/// The path a `mesoshock run` in `dir` printed for `stage`'s output on `stdout`.
pub fn printed_output(dir: &Path, stdout: &str, stage: &str) -> std::path::PathBuf {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(&format!("{stage}: ")))
        .map(|p| dir.join(p))
        .unwrap_or_else(|| panic!("the run prints no {stage} output in {stdout}"))
}
