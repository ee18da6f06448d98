//! A study on a cluster (`study --executor slurm`): Slurm runs it, not a scheduler of
//! ours. The runs the cache lacks go to `sbatch` as one job array, a task a run, each
//! task `mesoshock run EXPERIMENT --run K` against the shared cache; a last job that
//! depends on the array (`afterany`, so it runs however the tasks end) writes the
//! summary and figures from the cache (`mesoshock figures EXPERIMENT`).
//!
//! Everything the tasks share goes through the cache as it does on one machine: a
//! stage two runs share is computed by the first task to take its key's lock, the
//! others wait and read it; a lock whose holder died on another host is taken over once
//! its lease runs out unrenewed; outputs are published by rename, so no task reads half
//! a file. A task the scheduler kills (time limit, preemption, scancel) leaves its
//! checkpoints: submitting the study again submits only the runs still to compute, and
//! each resumes from its newest checkpoint.
//!
//! The scripts and a record of what was submitted (`submitted.json`) go to
//! `<artifacts>/studies/<name>/slurm/`, the tasks' logs beside them.

use super::pipelines::{Failure, bad, failed, lacking_stages, pipeline_of, recorded_failure};
use super::run::{study_dir, study_dir_of};
use crate::config::experiment::Experiment;
use crate::engine::store::Store;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What `sbatch` is told for every job of the study, from the command line.
#[derive(Clone, Debug, Default)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time`, the limit of each task (Slurm's forms: minutes, `H:MM:SS`,
    /// `D-HH:MM`).
    pub time: Option<String>,
    /// `--cpus-per-task`: the threads each run gets.
    pub cpus_per_task: usize,
    /// `--mem`, per task (Slurm's form: `4G`, `800M`).
    pub mem: Option<String>,
    /// `--account`.
    pub account: Option<String>,
    /// More `#SBATCH` options, each as written (`--qos=long`).
    pub extra: Vec<String>,
    /// Wait for the summary job to end (sbatch --wait) and exit as it did.
    pub wait: bool,
}

/// The file in the study's slurm folder that records the latest submission.
pub const SUBMITTED: &str = "submitted.json";

/// The two job scripts of a submission.
struct Scripts {
    /// The job array, one task per run to compute.
    runs: String,
    /// The job that writes the summary and figures once the array has ended.
    summary: String,
}

/// Quote `s` for a POSIX shell.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// An absolute path, for a script run elsewhere on the shared filesystem.
fn absolute(p: &Path) -> Result<PathBuf, Failure> {
    std::path::absolute(p).map_err(|e| bad(format!("{}: {e}", p.display())))
}

/// The `#SBATCH` lines every job of the study carries.
fn common_lines(o: &SlurmOptions) -> Vec<String> {
    let mut lines = vec![];
    for (flag, v) in [
        ("partition", &o.partition),
        ("time", &o.time),
        ("mem", &o.mem),
        ("account", &o.account),
    ] {
        if let Some(v) = v {
            lines.push(format!("#SBATCH --{flag}={v}"));
        }
    }
    lines.extend(o.extra.iter().map(|e| format!("#SBATCH {e}")));
    lines
}

/// The scripts for runs `runs` (numbered from 1) of `exp`.
fn scripts(
    exp: &Experiment,
    runs: &[usize],
    artifacts: &Path,
    dir: &Path,
    o: &SlurmOptions,
) -> Result<Scripts, Failure> {
    let program =
        std::env::current_exe().map_err(|e| failed(format!("the path of this program: {e}")))?;
    let program = quoted(&program.display().to_string());
    // The jobs start where the study was submitted and name the files as it did, so
    // the summary they write reads as the one `study` writes here.
    let submitted_from =
        std::env::current_dir().map_err(|e| failed(format!("the current folder: {e}")))?;
    let experiment = quoted(&exp.file.display().to_string());
    let cache = quoted(&artifacts.display().to_string());
    let chdir = format!(
        "#SBATCH --chdir={}\n",
        quoted(&submitted_from.display().to_string())
    );
    let stem = exp
        .file
        .file_stem()
        .map_or("study".into(), |s| s.to_string_lossy().into_owned());
    let stem: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let logs = absolute(dir)?.display().to_string();
    let common: String = common_lines(o).iter().map(|l| format!("{l}\n")).collect();
    let header = |what: &str| {
        format!(
            "#!/bin/bash\n# {what}: written by `mesoshock study --executor slurm` for {}.\n",
            exp.file.display()
        )
    };
    let mut a = header("The runs the cache lacks, one task each");
    a += &format!("#SBATCH --job-name=mesoshock-{stem}\n");
    a += &format!("#SBATCH --array=0-{}\n", runs.len() - 1);
    a += &chdir;
    a += &format!("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
    a += &format!(
        "#SBATCH --output={}\n",
        quoted(&format!("{logs}/task-%A_%a.log"))
    );
    a += &common;
    a += "set -euo pipefail\n";
    a += &format!(
        "# Task i computes run RUNS[i] of the experiment.\nRUNS=({})\n",
        runs.iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    );
    a += &format!(
        "exec {program} run {experiment} --run \"${{RUNS[$SLURM_ARRAY_TASK_ID]}}\" \
         --artifacts {cache} --threads \"${{SLURM_CPUS_PER_TASK:-1}}\"\n"
    );
    let mut s = header("The summary and figures, once the runs' tasks have ended");
    s += &format!("#SBATCH --job-name=mesoshock-{stem}-summary\n");
    s += &chdir;
    s += "#SBATCH --cpus-per-task=1\n";
    s += &format!(
        "#SBATCH --output={}\n",
        quoted(&format!("{logs}/summary-%j.log"))
    );
    s += &common;
    s += &format!("exec {program} figures {experiment} --artifacts {cache}\n");
    Ok(Scripts {
        runs: a,
        summary: s,
    })
}

/// The runs of `exp` (numbered from 1) a submission computes: each distinct run (the
/// first of those with the same keys) that has no recorded failure and whose analysis
/// the cache lacks.
fn runs_to_compute(exp: &Experiment, store: &Store) -> Result<Vec<usize>, Failure> {
    let mut seen = std::collections::HashSet::new();
    let mut out = vec![];
    for (k, r) in exp.runs.iter().enumerate() {
        let (p, keys) = pipeline_of(&r.config)?;
        if !seen.insert(keys.clone()) || recorded_failure(store, &p, &keys).is_some() {
            continue;
        }
        if !lacking_stages(store, &p, &keys).is_empty() {
            out.push(k + 1);
        }
    }
    Ok(out)
}

/// `sbatch --parsable ARGS SCRIPT`: the job id, and with `--wait` among the args
/// whether the job ended well (sbatch then exits as the job did).
fn sbatch(args: &[String], script: &Path) -> Result<(String, bool), Failure> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| {
            failed(format!(
                "sbatch: {e} (is this a host that submits to Slurm, with sbatch on PATH?)"
            ))
        })?;
    let text = String::from_utf8_lossy(&out.stdout);
    // "ID" or "ID;cluster".
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(failed(format!(
            "sbatch {} failed ({}): {}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    Ok((id, out.status.success()))
}

/// `mesoshock study EXPERIMENT --executor slurm`: submit the runs the cache lacks and
/// the summary after them (print the scripts and submit nothing with `dry_run`).
pub fn submit(
    exp: &Experiment,
    artifacts: &Path,
    o: &SlurmOptions,
    dry_run: bool,
) -> Result<(), Failure> {
    if o.cpus_per_task == 0 {
        return Err(bad("--cpus-per-task 0: give each task at least one CPU"));
    }
    if exp.stability.is_some() {
        return Err(bad(format!(
            "{}: a stability study runs with the local executor (its runs are cheap)",
            exp.file.display()
        )));
    }
    let store = Store::open_read_only(artifacts);
    let runs = runs_to_compute(exp, &store)?;
    let dir = if dry_run {
        study_dir_of(artifacts, &exp.file)
    } else {
        // The cache first: the study folder is made inside it.
        super::pipelines::open_store(artifacts)?;
        study_dir(artifacts, &exp.file).map_err(failed)?
    };
    let dir = absolute(&dir.join("slurm"))?;
    if runs.is_empty() {
        out!("to compute: nothing, every run is in the cache or a recorded failure");
        if dry_run {
            return Ok(());
        }
        return super::run::figures(&exp.file, artifacts, None);
    }
    let scripts = scripts(exp, &runs, artifacts, &dir, o)?;
    let (array, summary) = (dir.join("runs.sbatch"), dir.join("summary.sbatch"));
    if dry_run {
        out!("# {}\n{}", array.display(), scripts.runs);
        out!(
            "# {} (submitted with --dependency=afterany:<the array's job id>)\n{}",
            summary.display(),
            scripts.summary
        );
        return Ok(());
    }
    std::fs::create_dir_all(&dir).map_err(|e| failed(format!("{}: {e}", dir.display())))?;
    crate::engine::atomic::write(&array, &scripts.runs).map_err(failed)?;
    crate::engine::atomic::write(&summary, &scripts.summary).map_err(failed)?;
    let (array_job, _) = sbatch(&[], &array)?;
    let tasks: Vec<serde_json::Value> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| serde_json::json!({"run": r, "job": format!("{array_job}_{i}")}))
        .collect();
    let summary_args = |wait: bool| {
        let mut a = vec![format!("--dependency=afterany:{array_job}")];
        if wait {
            a.push("--wait".into());
        }
        a
    };
    // Submitted without waiting first, so the record exists while the jobs run.
    let record = |summary_job: &str| {
        let r = serde_json::json!({
            "experiment": absolute(&exp.file).map(|p| p.display().to_string()).unwrap_or_default(),
            "array_job": array_job,
            "summary_job": summary_job,
            "tasks": tasks,
            "logs": dir.display().to_string(),
        });
        crate::engine::atomic::write(
            &dir.join(SUBMITTED),
            serde_json::to_string_pretty(&r).expect("json") + "\n",
        )
    };
    if !o.wait {
        let (summary_job, _) = sbatch(&summary_args(false), &summary)?;
        record(&summary_job).map_err(failed)?;
        say_submitted(&array_job, &runs, &summary_job, &dir, exp);
        return Ok(());
    }
    record("").map_err(failed)?;
    out!(
        "submitted: job array {array_job} ({} run{}: {}); waiting for the summary job",
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        list(&runs)
    );
    let (summary_job, ended_well) = sbatch(&summary_args(true), &summary)?;
    record(&summary_job).map_err(failed)?;
    let study = study_dir_of(artifacts, &exp.file);
    out!("summary: {}", study.join("summary.csv").display());
    out!("summary: {}", study.join("summary.nc").display());
    if ended_well {
        return Ok(());
    }
    Err(failed(format!(
        "the summary job {summary_job} ended with a failure (a run failed or is missing; \
         its log {} says which, the tasks' logs beside it why)",
        dir.join(format!("summary-{summary_job}.log")).display()
    )))
}

fn list(runs: &[usize]) -> String {
    runs.iter()
        .map(|r| r.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn say_submitted(array_job: &str, runs: &[usize], summary_job: &str, dir: &Path, exp: &Experiment) {
    out!(
        "submitted: job array {array_job} ({} run{}: {}), then job {summary_job} for the \
         summary and figures; logs in {}",
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        list(runs),
        dir.display()
    );
    out!(
        "`mesoshock status {}` says where each run stands; submit the study again to \
         compute what a killed task left",
        exp.file.display()
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_with_a_quote_stays_one_word() {
        assert_eq!(quoted("/a b/it's"), r"'/a b/it'\''s'");
    }

    #[test]
    fn options_become_sbatch_lines() {
        let o = SlurmOptions {
            partition: Some("short".into()),
            time: Some("2:00:00".into()),
            account: Some("shock".into()),
            extra: vec!["--qos=long".into()],
            cpus_per_task: 4,
            ..SlurmOptions::default()
        };
        assert_eq!(
            common_lines(&o),
            [
                "#SBATCH --partition=short",
                "#SBATCH --time=2:00:00",
                "#SBATCH --account=shock",
                "#SBATCH --qos=long"
            ]
        );
    }
}
