//! `study` and `figures`: run an experiment's sweep through the cache and write its
//! summary and plots; redraw a pipeline's or an experiment's figures from the cache.

use super::{Failure, bad, cached_output, failed, open_store, pipeline_of, pool};
use crate::config::experiment::{Experiment, is_experiment, load_experiment};
use crate::config::{self, PipelineConfig};
use crate::convergence;
use crate::engine::key::Key;
use crate::engine::runner::{RunOptions, StageReport};
use crate::engine::store::Store;
use crate::report::{Sources, convergence_figures, pipeline_figures, study_figures};
use crate::stages::registry;
use crate::study::{self, RunFiles};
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
        for (k, r) in exp.runs.iter().enumerate() {
            let (_, keys) = pipeline_of(&r.config)?;
            println!(
                "run {}: {} (analysis {})",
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
    let reports =
        study::run(&exp, &store, &options, |line| eprintln!("{line}")).map_err(|e| Failure {
            code: if e.stage.is_empty() { 2 } else { 1 },
            message: e.to_string(),
        })?;
    let mut files = vec![];
    for (r, reports) in exp.runs.iter().zip(&reports) {
        let outputs = Outputs::of(reports);
        draw(&r.config, &outputs, &store).map_err(failed)?;
        files.push(outputs.files());
    }
    write_study(&exp, &files, &store).map_err(failed)
}

fn write_study(exp: &Experiment, files: &[RunFiles], store: &Store) -> Result<(), String> {
    let summary = study::collect(exp, files)?;
    let dir = study_dir(store, &exp.file);
    summary.write(&dir, &exp.file)?;
    println!("summary: {}", dir.join("summary.csv").display());
    println!("summary: {}", dir.join("summary.nc").display());
    let Some(spec) = &exp.convergence else {
        for stem in study_figures(&summary, &dir)? {
            println!("figure: {}.png", stem.display());
        }
        return Ok(());
    };
    let lines = convergence::lines(exp, &summary);
    convergence::write(&lines, &spec.along, &dir)?;
    println!("convergence: {}", dir.join("convergence.csv").display());
    print!("{}", convergence::orders_table(&lines));
    for stem in convergence_figures(&lines, &dir)? {
        println!("figure: {}.png", stem.display());
    }
    Ok(())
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
        let mut files = vec![];
        for r in &exp.runs {
            let outputs = Outputs::cached(&r.config, &store).map_err(failed)?;
            draw(&r.config, &outputs, &store).map_err(failed)?;
            files.push(outputs.files());
        }
        write_study(&exp, &files, &store).map_err(failed)
    } else {
        let c = config::load(file).map_err(|e| bad(e.to_string()))?;
        let outputs = Outputs::cached(&c, &store).map_err(failed)?;
        draw(&c, &outputs, &store).map_err(failed)
    }
}
