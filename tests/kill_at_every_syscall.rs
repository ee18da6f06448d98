//! Crash consistency from outside the process: tests/kill_at_every_syscall.sh kills
//! `mesoshock run` with SIGKILL (under strace) at its writes, renames, unlinks, mkdirs,
//! fsyncs and opens, and a rerun on the same cache must finish within a timeout,
//! publish byte-identical outputs and leave every stage cached. The engine's own tests
//! only stop a run where its code chooses to; a crash or `kill -9` can land anywhere,
//! e.g. between creating a lock file and writing its owner into it.

use std::path::Path;
use std::process::Command;

#[test]
fn a_run_killed_at_any_file_syscall_reruns_to_the_same_outputs() {
    let strace = Command::new("strace").arg("-V").output();
    assert!(
        strace.is_ok_and(|o| o.status.success()),
        "strace is not installed, and this test needs it: .ci/setup installs strace \
         (run `bash .ci/setup`)"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("bash")
        .arg(root.join("tests/kill_at_every_syscall.sh"))
        .arg(env!("CARGO_BIN_EXE_mesoshock"))
        .current_dir(root)
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "tests/kill_at_every_syscall.sh failed ({}):\n{stdout}{stderr}",
        out.status
    );
    assert!(
        stdout.lines().any(|l| l.ends_with(" passed, 0 failed")),
        "no summary line in:\n{stdout}{stderr}"
    );
}
