//! `study` and `figures`: run an experiment's sweep through the cache and write its
//! summary and plots; redraw a pipeline's or an experiment's figures from the cache.
//!
//! A run whose computation breaks down (the physics: an EOS limit, a NaN, a particle
//! through a wall) does not stop the study: it is recorded in the cache (under
//! failures/<stage>/<key>.json, which a rerun reads back instead of computing it
//! again), its summary row says where and why, the other runs go on, and the study
//! exits 1 once everything else is written. Bad input stops it before anything runs
//! (exit 2), and any other failure (a disk, a corrupt artifact) at once (exit 1).

use super::{
    Failure, bad, cached_output, failed, open_store, pipeline_of, pool, record_breakdown,
    recorded_failure,
};
use crate::config::experiment::{Experiment, is_experiment, load_experiment};
use crate::config::{self, PipelineConfig};
use crate::convergence;
use crate::engine::key::Key;
use crate::engine::runner::{Pipeline, RunOptions, StageReport};
use crate::engine::stage::Breakdown;
use crate::engine::store::{Lookup, Store};
use crate::report::{Sources, convergence_figures, pipeline_figures, study_figures};
use crate::stages::registry;
use crate::study::{self, RunFiles, RunResult, describe_breakdown};
use std::path::{Path, PathBuf};

/// Where a study's summary and plots go: <artifacts>/studies/<experiment file stem>/.
pub fn study_dir(store: &Store, experiment: &Path) -> PathBuf {
    let stem = experiment
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "study".into());
    store.root().join("studies").join(stem)
}

/// `mesoshock study EXPERIMENT`.
pub fn run_study(
    experiment: &Path,
    artifacts: &Path,
    threads: Option<usize>,
    dry_run: bool,
) -> Result<(), Failure> {
    let exp = load_experiment(experiment).map_err(|e| bad(e.to_string()))?;
    if dry_run {
        // A cache folder that does not exist yet holds nothing: do not create it.
        let store = artifacts
            .is_dir()
            .then(|| open_store(artifacts))
            .transpose()?;
        for (k, r) in exp.runs.iter().enumerate() {
            let (p, keys) = pipeline_of(&r.config)?;
            let state = store
                .as_ref()
                .map_or_else(|| "to compute".to_string(), |s| run_state(s, &p, &keys));
            println!(
                "run {}: {} (analysis {}): {state}",
                k + 1,
                r.describe(),
                keys.last().map(|k| k.0.as_str()).unwrap_or("")
            );
        }
        return Ok(());
    }
    let store = open_store(artifacts)?;
    let threads = pool(threads)?;
    let options = RunOptions {
        threads,
        ..RunOptions::default()
    };
    if let Some(st) = &exp.stability {
        return super::stability::run(&exp, st, &store, &options);
    }
    // Every run's pipeline first: bad input stops the study before anything runs.
    let pipelines = exp
        .runs
        .iter()
        .map(|r| pipeline_of(&r.config))
        .collect::<Result<Vec<_>, _>>()?;
    let mut results = vec![];
    for (k, (r, (p, keys))) in exp.runs.iter().zip(&pipelines).enumerate() {
        let what = format!("run {}/{}: {}", k + 1, exp.runs.len(), r.describe());
        eprintln!("{what}");
        let ran = run_one(p, keys, &store, &options).map_err(|f| Failure {
            message: format!("{what}: {}", f.message),
            ..f
        })?;
        results.push(match ran {
            Ran::Done(outputs) => {
                draw(&r.config, &outputs, &store).map_err(failed)?;
                RunResult::Done(outputs.files())
            }
            Ran::Failed(stage, breakdown) => {
                eprintln!("{what}: {}", describe_breakdown(&stage, &breakdown));
                RunResult::Failed { stage, breakdown }
            }
        });
    }
    let summary = write_study(&exp, &results, &store).map_err(failed)?;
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

/// Where a run of a study stands in the cache, for `study --dry-run`: "cached" (its
/// analysis is), "recorded failure in STAGE", or "to compute from STAGE" (the first
/// stage the cache lacks; a corrupt artifact counts as lacking).
fn run_state(store: &Store, p: &Pipeline, keys: &[Key]) -> String {
    if let Some((stage, _, b)) = recorded_failure(store, p, keys) {
        return format!("recorded failure in {stage} ({})", b.kind);
    }
    let missing = p
        .stages
        .iter()
        .zip(keys)
        .find(|(s, key)| !matches!(store.lookup(s.name(), key), Lookup::Valid(_)));
    match missing {
        None => "cached".into(),
        Some((s, _)) => format!("to compute from {}", s.name()),
    }
}

/// How one run of a study went.
enum Ran {
    /// Through analysis.
    Done(Outputs),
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
        eprintln!("recorded failure in {stage}, not computed again");
        return Ok(Ran::Failed(stage, breakdown));
    }
    match p.run(store, options, |line| eprintln!("{line}")) {
        Ok(reports) => Ok(Ran::Done(Outputs::of(&reports))),
        Err(e) => {
            let Some(b) = e.breakdown.as_deref() else {
                return Err(Failure {
                    code: if e.stage.is_empty() { 2 } else { 1 },
                    message: e.to_string(),
                });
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
    store: &Store,
) -> Result<study::Summary, String> {
    let summary = study::collect(exp, results)?;
    let dir = study_dir(store, &exp.file);
    summary.write(&dir, &exp.file)?;
    println!("summary: {}", dir.join("summary.csv").display());
    println!("summary: {}", dir.join("summary.nc").display());
    let Some(spec) = &exp.convergence else {
        for stem in study_figures(&summary, &dir)? {
            println!("figure: {}.png", stem.display());
        }
        return Ok(summary);
    };
    let lines = convergence::lines(exp, &summary);
    convergence::write(&lines, &spec.along, &dir)?;
    println!("convergence: {}", dir.join("convergence.csv").display());
    print!("{}", convergence::orders_table(&lines));
    for stem in convergence_figures(&lines, &dir)? {
        println!("figure: {}.png", stem.display());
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

/// Draw one pipeline's figures into <artifacts>/figures/<analysis key>/.
pub fn draw(c: &PipelineConfig, outputs: &Outputs, store: &Store) -> Result<(), String> {
    let dir = store.root().join("figures").join(&outputs.analysis_key.0);
    let src = Sources {
        config: c,
        impact: &outputs.impact,
        average: &outputs.average,
        analysis: &outputs.analysis,
    };
    for stem in pipeline_figures(&src, &dir)? {
        println!("figure: {}.png", stem.display());
    }
    Ok(())
}

/// `mesoshock figures FILE`: a pipeline's figures, or every run's and the summary of an
/// experiment, from the cache alone.
pub fn figures(file: &Path, artifacts: &Path) -> Result<(), Failure> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| bad(format!("{}: cannot read: {e}", file.display())))?;
    let store = open_store(artifacts)?;
    if is_experiment(&text) {
        let exp = load_experiment(file).map_err(|e| bad(e.to_string()))?;
        if let Some(st) = &exp.stability {
            return super::stability::redraw(&exp, st, &store);
        }
        let mut results = vec![];
        for (k, r) in exp.runs.iter().enumerate() {
            // A run that broke down is its failure record.
            let (p, keys) = pipeline_of(&r.config)?;
            if let Some((stage, _, breakdown)) = recorded_failure(&store, &p, &keys) {
                eprintln!(
                    "run {}/{}: {}",
                    k + 1,
                    exp.runs.len(),
                    describe_breakdown(&stage, &breakdown)
                );
                results.push(RunResult::Failed { stage, breakdown });
                continue;
            }
            let outputs = Outputs::cached(&r.config, &store).map_err(failed)?;
            draw(&r.config, &outputs, &store).map_err(failed)?;
            results.push(RunResult::Done(outputs.files()));
        }
        write_study(&exp, &results, &store).map_err(failed)?;
        Ok(())
    } else {
        let c = config::load(file).map_err(|e| bad(e.to_string()))?;
        let outputs = Outputs::cached(&c, &store).map_err(failed)?;
        draw(&c, &outputs, &store).map_err(failed)
    }
}
