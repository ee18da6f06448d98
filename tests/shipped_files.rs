//! Every pipeline and experiment the repository ships loads and plans: `run --dry-run`
//! (pipelines) or `study --dry-run` (experiments) exits 0 on each of pipeline.yaml and
//! experiments/**/*.yaml, so an edit that breaks one is caught before a user runs it;
//! and every image the README and docs/ show is in the repository.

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

/// The targets of the Markdown image links `![...](target)` in `text`.
fn image_links(text: &str) -> Vec<&str> {
    text.match_indices("![")
        .filter_map(|(at, _)| {
            let rest = &text[at..];
            let open = rest.find("](")? + 2;
            let close = rest[open..].find(')')?;
            Some(&rest[open..open + close])
        })
        .collect()
}

#[test]
fn image_links_are_found_in_text() {
    let text = "a ![one](figures/a.png) b ![two](b.png \"t\") ![broken](";
    assert_eq!(image_links(text), ["figures/a.png", "b.png \"t\""]);
}

/// A reader on the repository's web page sees no broken image: every image the README
/// and docs/*.md link to is a file in the repository.
#[test]
fn every_image_the_docs_show_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut documents = vec![root.join("README.md")];
    for entry in std::fs::read_dir(root.join("docs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            documents.push(path);
        }
    }
    let mut shown = 0;
    for doc in &documents {
        let text = std::fs::read_to_string(doc).unwrap();
        for link in image_links(&text) {
            let target = link.split_whitespace().next().unwrap_or(link);
            assert!(
                !target.contains("://"),
                "{}: image {target} is not in the repository",
                doc.display()
            );
            let path = doc.parent().unwrap().join(target);
            assert!(
                path.is_file(),
                "{}: image {target} does not exist",
                doc.display()
            );
            shown += 1;
        }
    }
    assert!(shown > 0, "the docs show no figure at all");
}
