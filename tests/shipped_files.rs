//! Every pipeline and experiment the repository ships loads and plans: `run --dry-run`
//! (pipelines) or `study --dry-run` (experiments) exits 0 on each of pipeline.yaml and
//! experiments/**/*.yaml, so an edit that breaks one is caught before a user runs it.

use std::path::{Path, PathBuf};
mod common;

use common::process::mesoshock;

fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            yaml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "yaml") {
            out.push(path);
        }
    }
}

#[test]
fn every_shipped_pipeline_and_experiment_plans() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("pipeline.yaml")];
    yaml_files(&root.join("experiments"), &mut files);
    files.sort();
    assert!(files.len() > 10, "{files:?}");
    let cache = tempfile::tempdir().unwrap();
    let artifacts = cache.path().to_str().unwrap();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let file = f.to_str().unwrap();
        let is_experiment = mesoshock::config::experiment::is_experiment(&text);
        let command = if is_experiment { "study" } else { "run" };
        let (code, out, err) = mesoshock(
            root,
            &[command, file, "--dry-run", "--artifacts", artifacts],
        );
        assert_eq!(code, 0, "{command} {file} --dry-run:\n{out}\n{err}");
    }
}

/// The repository's own cache folder (artifacts/, holding only its README and
/// .gitignore) may become a cache, so the README's first `mesoshock run` writes into it.
#[test]
fn the_shipped_cache_folder_may_become_a_cache() {
    use mesoshock::engine::store::{Recognition, recognise};
    let artifacts = Path::new(env!("CARGO_MANIFEST_DIR")).join("artifacts");
    assert_ne!(recognise(&artifacts).unwrap(), Recognition::Foreign);
}
