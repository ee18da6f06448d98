//! `study` and `figures`: run an experiment's sweep through the cache and write its
//! summary and plots; redraw a pipeline's or an experiment's figures from the cache.

use super::{Failure, bad, open_store, pool};
use crate::config::experiment::{is_experiment, load_experiment};
use crate::config::{self, PipelineConfig};
use crate::engine::runner::RunOptions;
use crate::engine::store::{Lookup, Store};
use crate::report::{Sources, pipeline_figures, study_figures};
use crate::stages::registry;
use crate::study;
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
            let (_, keys) = pipeline_keys(&r.config)?;
            println!(
                "run {}: {} (analysis {})",
                k + 1,
                study::describe(&r.values),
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
    study::run(&exp, &store, &options, |line| eprintln!("{line}")).map_err(|e| Failure {
        code: if e.stage.is_empty() { 2 } else { 1 },
        message: e.to_string(),
    })?;
    for r in &exp.runs {
        draw_pipeline(&r.config, &store).map_err(|m| Failure {
            code: 1,
            message: m,
        })?;
    }
    write_study(&exp, &store).map_err(|m| Failure {
        code: 1,
        message: m,
    })
}

fn pipeline_keys(
    c: &PipelineConfig,
) -> Result<
    (
        crate::engine::runner::Pipeline,
        Vec<crate::engine::key::Key>,
    ),
    Failure,
> {
    let p = registry::pipeline(c).map_err(bad)?;
    let keys = p.keys().map_err(|e| bad(e.to_string()))?;
    Ok((p, keys))
}

fn write_study(exp: &crate::config::experiment::Experiment, store: &Store) -> Result<(), String> {
    let summary = study::collect(exp, store)?;
    let dir = study_dir(store, &exp.file);
    summary.write(&dir, &exp.file)?;
    study_figures(&summary, &dir)?;
    println!("summary: {}", dir.join("summary.csv").display());
    println!("summary: {}", dir.join("summary.nc").display());
    println!("figure: {}", dir.join("relaxation_length.png").display());
    Ok(())
}

/// Draw one pipeline's figures from the cache into <artifacts>/figures/<analysis key>/;
/// an error naming the first stage not in the cache.
pub fn draw_pipeline(c: &PipelineConfig, store: &Store) -> Result<PathBuf, String> {
    let p = registry::pipeline(c)?;
    let keys = p.keys().map_err(|e| e.to_string())?;
    let mut outputs = std::collections::HashMap::new();
    for (s, k) in p.stages.iter().zip(&keys) {
        match store.lookup(s.name(), k) {
            Lookup::Valid(m) => {
                outputs.insert(
                    s.name().to_string(),
                    store.artifact_dir(s.name(), k).join(m.output),
                );
            }
            Lookup::Corrupt(why) => {
                return Err(format!(
                    "stage {} ({k}) is corrupt: {why}; run it again",
                    s.name()
                ));
            }
            Lookup::Missing => {
                return Err(format!(
                    "stage {} ({k}) is not in the cache {}: run the pipeline first",
                    s.name(),
                    store.root().display()
                ));
            }
        }
    }
    let dir = store
        .root()
        .join("figures")
        .join(&keys.last().expect("stages").0);
    let src = Sources {
        config: c,
        impact: &outputs["impact"],
        average: &outputs["average"],
        analysis: &outputs["analysis"],
    };
    for stem in pipeline_figures(&src, &dir)? {
        println!("figure: {}.png", stem.display());
    }
    Ok(dir)
}

/// `mesoshock figures FILE`: a pipeline's figures, or every run's and the summary of an
/// experiment, from the cache alone.
pub fn figures(file: &Path, artifacts: &Path) -> Result<(), Failure> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| bad(format!("{}: cannot read: {e}", file.display())))?;
    let store = open_store(artifacts)?;
    let missing = |m: String| Failure {
        code: 1,
        message: m,
    };
    if is_experiment(&text) {
        let exp = load_experiment(file).map_err(|e| bad(e.to_string()))?;
        for r in &exp.runs {
            draw_pipeline(&r.config, &store).map_err(missing)?;
        }
        write_study(&exp, &store).map_err(missing)
    } else {
        let c = config::load(file).map_err(|e| bad(e.to_string()))?;
        draw_pipeline(&c, &store).map(|_| ()).map_err(missing)
    }
}
