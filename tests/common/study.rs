//! What the tests of a study's executors share: a folder holding a base pipeline and
//! an experiment, and the summary compared without the one column a rerun measures
//! anew.

use std::path::Path;

/// A temporary folder with `base.yaml` and `sweep.yaml`.
pub fn study_folder(base: &str, experiment: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.yaml"), base).unwrap();
    std::fs::write(dir.path().join("sweep.yaml"), experiment).unwrap();
    dir
}

/// The summary of study `sweep` in the folder's cache, without its wall-time column.
pub fn summary_without_wall_time(dir: &Path) -> String {
    let csv = std::fs::read_to_string(dir.join("artifacts/studies/sweep/summary.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let wall = header
        .iter()
        .position(|c| *c == "impact_wall_time")
        .expect("a wall-time column");
    csv.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(wall);
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}
