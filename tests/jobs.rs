//! `mesoshock study --jobs N`: runs computed at once on one machine. Three 1D runs
//! sharing one geometry and one relaxation, two at a time: the shared stages are
//! computed once, the two impacts run at the same time, a study killed in the middle
//! of them resumes from their checkpoints, and every stage output, every figure and the
//! summary (but for the measured wall time) are the bytes of the same study run with
//! `--jobs 1`. And the flags of the two executors are checked before anything runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
mod common;

use common::process::mesoshock;
use common::study::summary_without_wall_time;

const BASE: &str =
    "geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 32, fluid_length: 3.0e-6,
           suspension_length: 6.0e-6, cross_section: 1.0e-6, phi: 0.3, seed: 2}
impact: {v0: 2000.0, t_end: 1.6e-9, snapshots: [0.4e-9, 0.8e-9, 1.2e-9],
         checkpoint_interval: 0.05e-9}
";

const EXPERIMENT: &str = "base: base.yaml
sweep:
  impact.v0: [1000.0, 1500.0, 2000.0]
";

fn study_folder() -> tempfile::TempDir {
    common::study::study_folder(BASE, EXPERIMENT)
}

/// Every file under `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// The impact checkpoints written so far, per unfinished impact.
fn checkpoints(dir: &Path) -> Vec<usize> {
    let Ok(rd) = std::fs::read_dir(dir.join("artifacts/impact")) else {
        return vec![];
    };
    rd.filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .map(|e| {
            std::fs::read_dir(e.path()).map_or(0, |f| {
                f.filter_map(|f| f.ok())
                    .filter(|f| f.file_name().to_string_lossy().starts_with("ckpt-"))
                    .count()
            })
        })
        .collect()
}

#[test]
fn runs_at_once_share_stages_resume_when_killed_and_give_one_jobs_bytes() {
    let one = study_folder();
    let (code, out, err) = mesoshock(
        one.path(),
        &["study", "sweep.yaml", "--jobs", "1", "--threads", "1"],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        !err.contains("[1/3]"),
        "one job prints no run prefix:\n{err}"
    );

    // Two jobs, killed once both impacts have checkpoints: they ran at the same time.
    let two = study_folder();
    let mut child = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(["study", "sweep.yaml", "--jobs", "2", "--threads", "2"])
        .current_dir(two.path())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let at = checkpoints(two.path());
        if at.iter().filter(|&&n| n >= 2).count() == 2 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study ended before two impacts had checkpoints at once: {at:?}"
        );
        assert!(Instant::now() < deadline, "no checkpoints appeared: {at:?}");
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    let killed = child.wait_with_output().unwrap();
    let log = String::from_utf8_lossy(&killed.stderr);
    // The geometry and relaxation all three runs share were computed once.
    for stage in ["geometry", "relax"] {
        let computed = log.matches(&format!("{stage}: computing")).count();
        assert_eq!(computed, 1, "{stage} computed {computed} times:\n{log}");
    }
    assert!(
        log.contains("[1/3] impact: computing") && log.contains("[2/3] impact: computing"),
        "each run's lines carry its prefix:\n{log}"
    );

    let (code, out, err) = mesoshock(
        two.path(),
        &["study", "sweep.yaml", "--jobs", "2", "--threads", "2"],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(
        err.matches("resuming from the checkpoint").count(),
        2,
        "{err}"
    );
    assert!(
        !err.contains("HDF5"),
        "HDF5 stays quiet on every thread:\n{err}"
    );
    assert!(!err.contains("geometry: computing"), "{err}");

    // Every stage output and figure the same bytes; the summary but for wall time.
    let (a, b) = (one.path().join("artifacts"), two.path().join("artifacts"));
    let outputs: Vec<PathBuf> = files(&a)
        .into_iter()
        .filter(|f| {
            let name = f.file_name().unwrap().to_string_lossy();
            (name == "output.nc" || name.ends_with(".png")) && !f.starts_with("studies")
        })
        .collect();
    assert_eq!(
        outputs.iter().filter(|f| f.ends_with("output.nc")).count(),
        1 + 1 + 3 * 3,
        "{outputs:?}"
    );
    for f in &outputs {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{} differs between --jobs 1 and --jobs 2",
            f.display()
        );
    }
    assert_eq!(
        summary_without_wall_time(one.path()),
        summary_without_wall_time(two.path())
    );
}

/// Flags that belong to the other executor, more jobs than threads, and a run an
/// experiment does not have are bad input (exit 2) that creates nothing.
#[test]
fn executor_flags_and_runs_are_checked_before_anything_runs() {
    let dir = study_folder();
    let d = dir.path();
    for (args, says) in [
        (
            &["study", "sweep.yaml", "--jobs", "3", "--threads", "2"][..],
            "--jobs 3 with 2 threads",
        ),
        (
            &["study", "sweep.yaml", "--time", "1:00:00"],
            "--time is for `--executor slurm`",
        ),
        (
            &["study", "sweep.yaml", "--executor", "slurm", "--jobs", "2"],
            "--jobs is for the local executor",
        ),
        (&["run", "sweep.yaml"], "give --run K (1 to 3)"),
        (&["run", "sweep.yaml", "--run", "4"], "has runs 1 to 3"),
        (
            &["run", "base.yaml", "--run", "1"],
            "is a pipeline file, not an experiment",
        ),
    ] {
        let (code, _, err) = mesoshock(d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!d.join("artifacts").exists());
    // A dry run on Slurm prints the scripts and submits nothing.
    let (code, out, err) = mesoshock(
        d,
        &["study", "sweep.yaml", "--executor", "slurm", "--dry-run"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("#SBATCH --array=0-2") && out.contains("RUNS=(1 2 3)"),
        "{out}"
    );
    assert!(out.contains("--dependency=afterany"), "{out}");
    assert!(!d.join("artifacts").exists());
}
