//! The `study` and `figures` commands: run an experiment's sweep through the cache and write its
//! summary and plots; redraw a pipeline's or an experiment's figures from the cache.
//!
//! A run whose computation breaks down (the physics: an EOS limit, a NaN, a particle
//! through a wall) does not stop the study: it is recorded in the cache (under
//! failures/<stage>/<key>.json, which a rerun reads back instead of computing it
//! again), its summary row says where and why, the other runs go on, and the study
//! exits 1 once everything else is written. Bad input stops it before anything runs
//! (exit 2), and any other failure (a disk, a corrupt artifact) at once (exit 1).

use super::convergence;
use super::jobs::Jobs;
use super::pipelines::{
    Failure, LimitRequest, bad, cached_output, failed, guarded_estimate, lacking_stages, lease,
    load_pipeline, open_store, pipeline_of, pool, record_breakdown, recorded_failure, run_failure,
    threads_or_cores,
};
use super::stability_run;
use super::stage_state::StageState;
use super::sweep::{self, RunFiles, RunResult, describe_breakdown};
use crate::config::experiment::{Experiment, is_experiment, load_experiment};
use crate::config::{self, PipelineConfig};
use crate::engine::key::Key;
use crate::engine::runner::{Outcome, Pipeline, RunOptions, StageReport};
use crate::engine::stage::Breakdown;
use crate::engine::store::Store;
use crate::stages::registry;
use crate::studies::report::{Sources, convergence_figures, pipeline_figures, study_figures};
use std::path::{Path, PathBuf};

/// Where a study's summary and plots go: `<out>/studies/<experiment file stem>/`, a
/// folder that belongs to one experiment file (its `.experiment` names the file). An
/// experiment of the same file name elsewhere gets `<stem>-<8 hex of its path's
/// hash>/`, so two experiments never write over each other's summary. Made, and
/// claimed for the experiment, if it is not there.
pub fn study_dir(out: &Path, experiment: &Path) -> Result<PathBuf, String> {
    let source = std::fs::canonicalize(experiment)
        .map_err(|e| format!("{}: {e}", experiment.display()))?
        .display()
        .to_string();
    let dir = study_dir_of(out, experiment);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    if std::fs::read_to_string(dir.join(OWNER)).is_err() {
        crate::engine::atomic::write(&dir.join(OWNER), format!("{source}\n"))?;
    }
    Ok(dir)
}

/// The folder [`study_dir`] names, neither made nor claimed (for a dry run).
pub fn study_dir_of(out: &Path, experiment: &Path) -> PathBuf {
    let stem = experiment
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "study".into());
    let source = std::fs::canonicalize(experiment).map_or_else(
        |_| experiment.display().to_string(),
        |p| p.display().to_string(),
    );
    let studies = out.join("studies");
    let plain = studies.join(&stem);
    match std::fs::read_to_string(plain.join(OWNER)) {
        Ok(o) if o.trim_end() != source => {
            let hash = blake3::hash(source.as_bytes()).to_hex();
            studies.join(format!("{stem}-{}", &hash[..8]))
        }
        _ => plain,
    }
}

/// The file in a study folder that names the experiment it belongs to.
const OWNER: &str = ".experiment";

/// `mesoshock run PIPELINE`: what the cache lacks of a pipeline, after its estimate is
/// checked against the machine (all of it said, nothing run, with `dry_run`); then its
/// figures. `run EXPERIMENT --run K` is run K (from 1) of an experiment, as its study
/// would compute it: a breakdown is recorded in the cache for the study's summary to
/// read (and exits 1), and a recorded one is read back, not computed again. That is
/// what each task of a study on a cluster runs.
#[allow(clippy::too_many_arguments)]
pub fn run_pipeline(
    pipeline: &Path,
    run: Option<usize>,
    artifacts: &Path,
    until: Option<String>,
    force: Vec<String>,
    threads: Option<usize>,
    dry_run: bool,
    limits: &LimitRequest,
) -> Result<(), Failure> {
    let (cfg, p, keys, of_study) = load_run(pipeline, run)?;
    // Before the cache folder is made, so that a typo creates nothing.
    p.check_stage_names(until.as_deref(), &force).map_err(bad)?;
    let bounds = limits.limits(artifacts)?;
    if dry_run {
        let store = Store::open_read_only(artifacts);
        for (s, k) in p.stages.iter().zip(&keys) {
            out!(
                "{}",
                StageState::of(&store, s.as_ref(), k, true).line(s.name(), k)
            );
        }
        let threads = threads_or_cores(threads)?;
        let e = guarded_estimate(&cfg, pipeline, threads, &bounds, true)?;
        out!("{e}");
        return Ok(());
    }
    let all_cached = lacking_stages(&Store::open_read_only(artifacts), &p, &keys).is_empty();
    if !all_cached {
        let t = threads_or_cores(threads)?;
        guarded_estimate(&cfg, pipeline, t, &bounds, limits.ignore_limits)?;
    }
    let threads = pool(threads)?;
    let store = open_store(artifacts)?;
    let options = RunOptions {
        force,
        until,
        threads,
        lease: lease()?,
    };
    // A run of a study as the study computes it: its breakdown recorded, or read back.
    let reports = if of_study {
        match run_one(&p, &keys, &store, &options)? {
            Ran::Done(reports) => reports,
            Ran::Failed(stage, b) => {
                return Err(failed(format!(
                    "{}: {} (recorded in the cache for the study's summary)",
                    pipeline.display(),
                    describe_breakdown(&stage, &b)
                )));
            }
        }
    } else {
        p.run(&store, &options, |line| note!("{line}"))
            .map_err(|e| run_failure(&e))?
    };
    let computed = reports
        .iter()
        .filter(|r| r.outcome != Outcome::Cached)
        .count();
    for r in &reports {
        out!("{}: {}", r.stage, r.output.display());
    }
    if computed == 0 {
        out!("nothing to compute: every stage came from the cache");
    }
    if reports.iter().any(|r| r.stage == "analysis") {
        draw(&cfg, &Outputs::of(&reports), store.root()).map_err(failed)?;
    }
    Ok(())
}

/// The pipeline of a pipeline file, or of run `run` (from 1) of an experiment file
/// (then the last item is true); bad input for an experiment without `run`, a run it
/// does not have, or `run` given with a pipeline file.
fn load_run(
    file: &Path,
    run: Option<usize>,
) -> Result<(PipelineConfig, Pipeline, Vec<Key>, bool), Failure> {
    let text = config::read(file).map_err(|e| bad(e.to_string()))?;
    if !is_experiment(&text) {
        if let Some(k) = run {
            return Err(bad(format!(
                "--run {k}: {} is a pipeline file, not an experiment",
                file.display()
            )));
        }
        let (cfg, p, keys) = load_pipeline(file)?;
        return Ok((cfg, p, keys, false));
    }
    let exp = load_experiment(file).map_err(|e| bad(e.to_string()))?;
    let n = exp.runs.len();
    let Some(k) = run else {
        return Err(bad(format!(
            "{} is an experiment of {n} runs: give --run K (1 to {n}) for one of them, \
             or run them all with `mesoshock study`",
            file.display()
        )));
    };
    if !(1..=n).contains(&k) {
        return Err(bad(format!(
            "--run {k}: {} has runs 1 to {n}",
            file.display()
        )));
    }
    let cfg = exp.runs[k - 1].config.clone();
    note!("run {k}/{n}: {}", exp.runs[k - 1].describe());
    let (p, keys) = pipeline_of(&cfg)?;
    Ok((cfg, p, keys, true))
}

/// Where a study's runs are computed.
#[derive(Clone, Debug)]
pub enum Executor {
    /// Here, so many at once.
    Local(Jobs),
    /// Submitted to Slurm.
    Slurm(super::slurm::SlurmOptions),
}

/// `mesoshock study EXPERIMENT`: its runs through the cache, up to `jobs.jobs` at
/// once, then its summary and figures, written once when every run has ended.
pub fn run_study(
    experiment: &Path,
    artifacts: &Path,
    executor: Executor,
    dry_run: bool,
    limits: &LimitRequest,
) -> Result<(), Failure> {
    let exp = load_experiment(experiment).map_err(|e| bad(e.to_string()))?;
    let jobs = match executor {
        Executor::Local(jobs) => jobs,
        // Each task checks its own run against the node it lands on.
        Executor::Slurm(o) => return super::slurm::submit(&exp, artifacts, &o, dry_run),
    };
    let cost = guard_study(&exp, artifacts, jobs, limits)?;
    if dry_run {
        // Only read: a cache folder that does not exist yet holds nothing.
        let store = artifacts.is_dir().then(|| Store::open_read_only(artifacts));
        for (k, r) in exp.runs.iter().enumerate() {
            let (p, keys) = pipeline_of(&r.config)?;
            let state = match cost.same_as[k] {
                Some(first) => format!("the same run as run {}", first + 1),
                None => store
                    .as_ref()
                    .map_or_else(|| "to compute".to_string(), |s| run_state(s, &p, &keys)),
            };
            out!(
                "run {}: {} (analysis {}): {state}",
                k + 1,
                r.describe(),
                keys.last().map(|k| k.0.as_str()).unwrap_or("")
            );
        }
        out!("{cost}");
        return Ok(());
    }
    pool(Some(jobs.threads))?;
    let store = open_store(artifacts)?;
    let options = RunOptions {
        threads: jobs.threads,
        lease: lease()?,
        ..RunOptions::default()
    };
    if let Some(st) = &exp.stability {
        return stability_run::run(&exp, st, &store, &options, jobs);
    }
    // Every run's pipeline first: bad input stops the study before anything runs.
    let pipelines = exp
        .runs
        .iter()
        .map(|r| pipeline_of(&r.config))
        .collect::<Result<Vec<_>, _>>()?;
    // A run with another's keys is that run, computed once.
    let distinct: Vec<usize> = (0..exp.runs.len())
        .filter(|&k| cost.same_as[k].is_none())
        .collect();
    let what = |k: usize| {
        format!(
            "run {}/{}: {}",
            k + 1,
            exp.runs.len(),
            exp.runs[k].describe()
        )
    };
    let ran = jobs.each(
        distinct.len(),
        |d| format!("[{}/{}] ", distinct[d] + 1, exp.runs.len()),
        |d, threads| {
            let k = distinct[d];
            let (r, (p, keys)) = (&exp.runs[k], &pipelines[k]);
            note!("{}", what(k));
            let options = RunOptions {
                threads,
                ..options.clone()
            };
            let ran = run_one(p, keys, &store, &options).map_err(|f| f.within(&what(k)))?;
            Ok(match ran {
                Ran::Done(reports) => {
                    let outputs = Outputs::of(&reports);
                    draw(&r.config, &outputs, store.root()).map_err(failed)?;
                    RunResult::Done(outputs.files())
                }
                Ran::Failed(stage, breakdown) => {
                    note!("{}: {}", what(k), describe_breakdown(&stage, &breakdown));
                    RunResult::Failed { stage, breakdown }
                }
            })
        },
    )?;
    let results: Vec<RunResult> = (0..exp.runs.len())
        .map(|k| {
            let first = cost.same_as[k].unwrap_or(k);
            if first != k {
                note!("{}: the same run as run {}", what(k), first + 1);
            }
            let d = distinct.binary_search(&first).expect("a distinct run");
            ran[d].clone()
        })
        .collect();
    let summary = write_study(&exp, &results, store.root()).map_err(failed)?;
    let failures = summary.failures();
    if failures.is_empty() {
        return Ok(());
    }
    Err(failed(format!(
        "{} of {} runs broke down (recorded in the cache, so a rerun reads them back; the \
         summary's failure column says why); the summary and the figures hold the rest:\n  {}",
        failures.len(),
        exp.runs.len(),
        failures.join("\n  ")
    )))
}

/// What the runs of a study still to compute would cost, for `study --dry-run`.
struct StudyCost {
    /// Runs whose analysis the cache lacks, each distinct run once.
    runs: usize,
    /// For each run, the earlier run with the same keys, if one has them: the two are
    /// one run, computed once.
    same_as: Vec<Option<usize>>,
    /// Impacts to compute among them.
    impacts: usize,
    /// Particle-steps of those impacts.
    particle_steps: f64,
    /// Their wall time at the measured throughput, s: the runs taken in order by the
    /// first free job.
    seconds: f64,
    /// The jobs and threads the time is for.
    jobs: Jobs,
    /// Every stage's output of the runs to compute, bytes.
    disk: f64,
}

impl std::fmt::Display for StudyCost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.runs == 0 {
            return write!(f, "to compute: nothing, every run is in the cache");
        }
        write!(
            f,
            "to compute: {} run{} ({} impact{}, {:.2e} particle-steps): about {} on {} \
             thread{} at the measured throughput, {} (estimate good to about a factor of \
             two), and {} of outputs",
            self.runs,
            if self.runs == 1 { "" } else { "s" },
            self.impacts,
            if self.impacts == 1 { "" } else { "s" },
            self.particle_steps,
            crate::estimate::duration(self.seconds),
            self.jobs.threads,
            if self.jobs.threads == 1 { "" } else { "s" },
            match self.jobs.jobs {
                1 => "one run after another".to_string(),
                n => format!("{n} runs at once"),
            },
            crate::estimate::size(self.disk)
        )?;
        let repeats = self.same_as.iter().flatten().count();
        if repeats > 0 {
            write!(
                f,
                "; {} run{} repeat{} another run's keys and {} computed once",
                repeats,
                if repeats == 1 { "" } else { "s" },
                if repeats == 1 { "s" } else { "" },
                if repeats == 1 { "is" } else { "are" }
            )?;
        }
        Ok(())
    }
}

/// Refuse a study with a degenerate run, a run that exceeds the machine, runs
/// computed at once that together need more memory than there is, or runs to compute
/// that together need more disk (see [`crate::resources`]); what the runs to compute
/// cost, each distinct run counted once, each estimated on the threads of one job.
fn guard_study(
    exp: &Experiment,
    artifacts: &Path,
    jobs: Jobs,
    limits: &LimitRequest,
) -> Result<StudyCost, Failure> {
    let bounds = limits.limits(artifacts)?;
    let threads = jobs.threads_per_run();
    let store = Store::open_read_only(artifacts);
    let mut cost = StudyCost {
        runs: 0,
        same_as: vec![],
        impacts: 0,
        particle_steps: 0.0,
        seconds: 0.0,
        jobs,
        disk: 0.0,
    };
    let mut first_with = std::collections::HashMap::new();
    let mut impacts_seen = std::collections::HashSet::new();
    // Each run to compute: its memory, and its impact's time if it computes one.
    let mut needs: Vec<(f64, f64)> = vec![];
    for (k, r) in exp.runs.iter().enumerate() {
        let (p, keys) = pipeline_of(&r.config)?;
        let first = *first_with.entry(keys.clone()).or_insert(k);
        cost.same_as.push((first != k).then_some(first));
        if first != k {
            continue;
        }
        let lacking = lacking_stages(&store, &p, &keys);
        if lacking.is_empty() {
            continue;
        }
        let label = PathBuf::from(format!("{} run {}", exp.file.display(), k + 1));
        let e = guarded_estimate(&r.config, &label, threads, &bounds, limits.ignore_limits)?;
        cost.runs += 1;
        cost.disk += e.outputs;
        let mut seconds = 0.0;
        let impact = p.stages.iter().position(|s| s.name() == "impact");
        if let Some(i) = impact
            && lacking.contains(&"impact")
            && impacts_seen.insert(keys[i].clone())
        {
            cost.impacts += 1;
            cost.particle_steps += e.mean_held * e.steps;
            seconds = e.seconds;
        }
        needs.push((e.memory, seconds));
    }
    cost.seconds = jobs.makespan(needs.iter().map(|n| n.1));
    let memory = jobs.memory_at_once(needs.iter().map(|n| n.0));
    let checked = crate::resources::check_study(cost.runs, cost.disk, &bounds)
        .and_then(|()| crate::resources::check_at_once(jobs.jobs.min(cost.runs), memory, &bounds));
    match checked {
        Err(r) if !limits.ignore_limits => Err(bad(format!("{}: {r}", exp.file.display()))),
        _ => Ok(cost),
    }
}

/// Where a run of a study stands in the cache, for `study --dry-run`: "cached" (its
/// analysis is), "recorded failure in STAGE", or "to compute from STAGE" (the first
/// stage the cache lacks; a corrupt artifact counts as lacking).
fn run_state(store: &Store, p: &Pipeline, keys: &[Key]) -> String {
    if let Some((stage, _, b)) = recorded_failure(store, p, keys) {
        return format!("recorded failure in {stage} ({})", b.kind);
    }
    match lacking_stages(store, p, keys).first() {
        None => "cached".into(),
        Some(s) => format!("to compute from {s}"),
    }
}

/// How one run of a study went.
enum Ran {
    /// Through the stages asked for: their reports.
    Done(Vec<StageReport>),
    /// Stage `.0` broke down, now or in an earlier run (its failure record).
    Failed(String, Breakdown),
}

/// One run of a study: its recorded failure, or its computation through the cache,
/// a breakdown recorded as its result.
fn run_one(
    p: &Pipeline,
    keys: &[Key],
    store: &Store,
    options: &RunOptions,
) -> Result<Ran, Failure> {
    if let Some((stage, _, breakdown)) = recorded_failure(store, p, keys) {
        note!("recorded failure in {stage}, not computed again");
        return Ok(Ran::Failed(stage, breakdown));
    }
    match p.run(store, options, |line| note!("{line}")) {
        Ok(reports) => Ok(Ran::Done(reports)),
        Err(e) => {
            let Some(b) = e.breakdown.as_deref() else {
                return Err(run_failure(&e));
            };
            record_breakdown(store, p, keys, &e.stage, b)?;
            Ok(Ran::Failed(e.stage.clone(), b.clone()))
        }
    }
}

/// Write the summary (and plots) of a study from its runs' results; the summary.
fn write_study(
    exp: &Experiment,
    results: &[RunResult],
    out: &Path,
) -> Result<sweep::Summary, String> {
    let summary = sweep::collect(exp, results)?;
    let dir = study_dir(out, &exp.file)?;
    summary.write(&dir, &exp.file)?;
    out!("summary: {}", dir.join("summary.csv").display());
    out!("summary: {}", dir.join("summary.nc").display());
    let Some(spec) = &exp.convergence else {
        for stem in study_figures(&summary, &dir)? {
            out!("figure: {}.png", stem.display());
        }
        return Ok(summary);
    };
    let lines = convergence::lines(exp, &summary);
    convergence::write(&lines, &spec.along, &dir)?;
    out!("convergence: {}", dir.join("convergence.csv").display());
    crate::console::out_text(&convergence::orders_table(&lines));
    for stem in convergence_figures(&lines, &dir)? {
        out!("figure: {}.png", stem.display());
    }
    Ok(summary)
}

/// The outputs a pipeline's figures are drawn from, and the analysis key that names
/// their folder.
pub struct Outputs {
    impact: PathBuf,
    average: PathBuf,
    analysis: PathBuf,
    analysis_key: Key,
}

impl Outputs {
    /// From the reports of a run that went through analysis.
    pub fn of(reports: &[StageReport]) -> Self {
        let get = |name: &str| {
            reports
                .iter()
                .find(|r| r.stage == name)
                .unwrap_or_else(|| panic!("a run through analysis reports {name}"))
        };
        Self {
            impact: get("impact").output.clone(),
            average: get("average").output.clone(),
            analysis: get("analysis").output.clone(),
            analysis_key: get("analysis").key.clone(),
        }
    }

    /// What a study's summary reads of the run.
    fn files(&self) -> RunFiles {
        RunFiles {
            impact: self.impact.clone(),
            analysis: self.analysis.clone(),
        }
    }

    /// From the cache, checked; an error naming the first of the three stages missing.
    fn cached(c: &PipelineConfig, store: &Store) -> Result<Self, String> {
        let p = registry::pipeline(c)?;
        let keys = p.keys().map_err(|e| e.to_string())?;
        let get = |name: &str| cached_output(store, &p, &keys, name);
        let (impact, _) = get("impact")?;
        let (average, _) = get("average")?;
        let (analysis, analysis_key) = get("analysis")?;
        Ok(Self {
            impact,
            average,
            analysis,
            analysis_key,
        })
    }
}

/// Draw one pipeline's figures into <out>/figures/<analysis key>/ (`out` is the cache,
/// or where `figures --out` says).
pub fn draw(c: &PipelineConfig, outputs: &Outputs, out: &Path) -> Result<(), String> {
    let dir = out.join("figures").join(&outputs.analysis_key.0);
    let src = Sources {
        config: c,
        impact: &outputs.impact,
        average: &outputs.average,
        analysis: &outputs.analysis,
    };
    for stem in pipeline_figures(&src, &dir)? {
        out!("figure: {}.png", stem.display());
    }
    Ok(())
}

/// `mesoshock figures FILE`: a pipeline's figures, or every run's and the summary of an
/// experiment, from the cache alone (which is only read), into `out` (default: the
/// cache itself, in the same layout).
pub fn figures(file: &Path, artifacts: &Path, out: Option<&Path>) -> Result<(), Failure> {
    let text = config::read(file).map_err(|e| bad(e.to_string()))?;
    let store = Store::open_read_only(artifacts);
    let out = out.unwrap_or(artifacts);
    writable(out)?;
    if is_experiment(&text) {
        let exp = load_experiment(file).map_err(|e| bad(e.to_string()))?;
        if let Some(st) = &exp.stability {
            return stability_run::redraw(&exp, st, &store, out);
        }
        let mut results = vec![];
        for (k, r) in exp.runs.iter().enumerate() {
            // A run that broke down is its failure record.
            let (p, keys) = pipeline_of(&r.config)?;
            if let Some((stage, _, breakdown)) = recorded_failure(&store, &p, &keys) {
                note!(
                    "run {}/{}: {}",
                    k + 1,
                    exp.runs.len(),
                    describe_breakdown(&stage, &breakdown)
                );
                results.push(RunResult::Failed { stage, breakdown });
                continue;
            }
            // A run not computed yet leaves its row empty: what is there is drawn.
            match Outputs::cached(&r.config, &store) {
                Ok(outputs) => {
                    draw(&r.config, &outputs, out).map_err(failed)?;
                    results.push(RunResult::Done(outputs.files()));
                }
                Err(why) => {
                    note!("run {}/{}: {why}", k + 1, exp.runs.len());
                    results.push(RunResult::Missing(why));
                }
            }
        }
        let missing = results
            .iter()
            .filter(|r| matches!(r, RunResult::Missing(_)))
            .count();
        if missing == results.len() {
            return Err(failed(format!(
                "{}: none of its {missing} runs is in the cache {}: run the study first",
                file.display(),
                artifacts.display()
            )));
        }
        write_study(&exp, &results, out).map_err(failed)?;
        if missing > 0 {
            return Err(failed(format!(
                "{}: {missing} of its {} runs are not in the cache yet, their rows empty (`mesoshock study` computes them)",
                file.display(),
                results.len()
            )));
        }
        Ok(())
    } else {
        let c = config::load(file).map_err(|e| bad(e.to_string()))?;
        let outputs = Outputs::cached(&c, &store).map_err(failed)?;
        draw(&c, &outputs, out).map_err(failed)
    }
}

/// Whether figures can be written under `out`: a read-only cache is named as such,
/// with the way out.
fn writable(out: &Path) -> Result<(), Failure> {
    let probe = crate::engine::atomic::temporary_beside(&out.join(".write-probe"));
    std::fs::create_dir_all(out)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| {
            bad(format!(
                "{}: cannot write the figures there ({e}): give --out DIR for them",
                out.display()
            ))
        })
}
