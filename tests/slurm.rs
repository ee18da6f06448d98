//! `mesoshock study --executor slurm` on a real single-node Slurm (see
//! tests/common/slurm.rs). Four 1D runs sharing one geometry go to sbatch as a job
//! array and a summary job after it; one task is scancelled in the middle of its
//! impact; submitted again, the study sends only that run, which resumes from its
//! checkpoint (`status` names the task computing a run while it runs), and the result
//! is the same study run here with `--jobs 1`: every stage
//! output byte-equal, the summary equal but for the measured wall time, the shared
//! geometry computed once.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
mod common;

use common::process::mesoshock;
use common::slurm::LocalSlurm;
use common::study::summary_without_wall_time;

const BASE: &str =
    "geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 64, fluid_length: 3.0e-6,
           suspension_length: 6.0e-6, cross_section: 1.0e-6, phi: 0.3, seed: 2}
impact: {v0: 2000.0, t_end: 1.6e-9, snapshots: [0.4e-9, 0.8e-9, 1.2e-9],
         checkpoint_interval: 0.05e-9}
";

const EXPERIMENT: &str = "base: base.yaml
sweep:
  impact.v0: [1000.0, 1250.0, 1500.0, 2000.0]
";

fn study_folder() -> tempfile::TempDir {
    common::study::study_folder(BASE, EXPERIMENT)
}

/// `mesoshock ARGS` in `dir` against `slurm`, killed past `limit`.
fn submit(slurm: &LocalSlurm, dir: &Path, args: &[&str], limit: Duration) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .args(args)
        .env("SLURM_CONF", slurm.conf())
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + limit;
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            panic!("mesoshock {args:?} did not end in {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

fn slurm_folder(dir: &Path) -> PathBuf {
    dir.join("artifacts/studies/sweep/slurm")
}

/// The (run, job) of each task of the latest submission.
fn tasks(dir: &Path) -> Vec<(u64, String)> {
    let text = std::fs::read_to_string(slurm_folder(dir).join("submitted.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["run"].as_u64().unwrap(),
                t["job"].as_str().unwrap().into(),
            )
        })
        .collect()
}

/// The runs (from 1) whose impact has at least two checkpoints, with what `status`
/// says of the impact (its state, and who holds it when running).
fn runs_with_checkpoints(dir: &Path) -> Vec<(u64, String)> {
    let (_, out, _) = mesoshock(dir, &["status", "sweep.yaml", "--json"]);
    let Ok(runs) = serde_json::from_str::<serde_json::Value>(&out) else {
        return vec![];
    };
    let impact = dir.join("artifacts/impact");
    (0..4)
        .filter(|&r| {
            let key = runs[r]["stages"][2]["key"].as_str().unwrap_or("");
            std::fs::read_dir(impact.join(format!("{key}.partial"))).is_ok_and(|d| {
                d.filter_map(|f| f.ok())
                    .filter(|f| f.file_name().to_string_lossy().starts_with("ckpt-"))
                    .count()
                    >= 2
            })
        })
        .map(|r| {
            let impact = &runs[r]["stages"][2];
            let said = format!("{} {}", impact["state"], impact["holder"]);
            (r as u64 + 1, said)
        })
        .collect()
}

fn task_logs(dir: &Path) -> String {
    let mut all = String::new();
    for e in std::fs::read_dir(slurm_folder(dir)).unwrap() {
        let p = e.unwrap().path();
        if p.file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("task-")
        {
            all += &std::fs::read_to_string(&p).unwrap();
        }
    }
    all
}

/// Every published stage output under a cache, relative to it.
fn outputs(cache: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    for stage in ["geometry", "relax", "impact", "average", "analysis"] {
        for e in std::fs::read_dir(cache.join(stage)).unwrap() {
            let p = e.unwrap().path().join("output.nc");
            if p.is_file() {
                out.push(p.strip_prefix(cache).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_study_on_slurm_survives_a_cancelled_task_and_gives_the_local_bytes() {
    let slurm = LocalSlurm::start();
    let here = study_folder();
    let (code, out, err) = mesoshock(
        here.path(),
        &["study", "sweep.yaml", "--jobs", "1", "--threads", "1"],
    );
    assert_eq!(code, 0, "{out}\n{err}");

    let there = study_folder();
    let d = there.path();
    let (code, out) = submit(
        &slurm,
        d,
        &["study", "sweep.yaml", "--executor", "slurm"],
        Duration::from_secs(60),
    );
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("submitted: job array"), "{out}");
    let first = tasks(d);
    assert_eq!(
        first.iter().map(|t| t.0).collect::<Vec<_>>(),
        [1, 2, 3, 4],
        "{out}"
    );

    // Cancel a task once its impact has checkpoints.
    let deadline = Instant::now() + Duration::from_secs(120);
    let (victim, said) = loop {
        if let Some(r) = runs_with_checkpoints(d).into_iter().next() {
            break r;
        }
        assert!(
            Instant::now() < deadline,
            "no impact had checkpoints in two minutes; queued {:?}; logs:\n{}",
            slurm.queued(),
            task_logs(d)
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    let job = &first.iter().find(|t| t.0 == victim).unwrap().1;
    // status names the task computing it.
    assert!(
        said.starts_with("\"running\"") && said.contains(&format!("(Slurm job {job})")),
        "{said}"
    );
    let o = slurm.command("scancel").arg(job).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    slurm.wait_until_idle(Duration::from_secs(180));
    // The summary job ran after every task, the cancelled run's row empty.
    let partial = std::fs::read_to_string(d.join("artifacts/studies/sweep/summary.csv")).unwrap();
    assert_eq!(partial.matches("not computed yet").count(), 1, "{partial}");

    // Submitted again: only the cancelled run, which resumes; then the summary.
    let (code, out) = submit(
        &slurm,
        d,
        &["study", "sweep.yaml", "--executor", "slurm", "--wait"],
        Duration::from_secs(180),
    );
    assert_eq!(code, 0, "{out}\n{}", task_logs(d));
    assert_eq!(tasks(d).iter().map(|t| t.0).collect::<Vec<_>>(), [victim]);
    let logs = task_logs(d);
    assert!(logs.contains("resuming from the checkpoint"), "{logs}");
    assert_eq!(logs.matches("geometry: computing").count(), 1, "{logs}");
    assert_eq!(logs.matches("relax: computing").count(), 1, "{logs}");

    let (a, b) = (here.path().join("artifacts"), d.join("artifacts"));
    let files = outputs(&a);
    assert_eq!(files.len(), 1 + 1 + 4 * 3, "{files:?}");
    assert_eq!(files, outputs(&b));
    for f in &files {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{} differs between Slurm and --jobs 1",
            f.display()
        );
    }
    assert_eq!(
        summary_without_wall_time(here.path()),
        summary_without_wall_time(d)
    );
}
