//! `mesoshock study` on a real (small, 1D) experiment: a sweep over 2 values of phi and
//! 2 of v0 computes 2 geometries, 2 relaxations and 4 impacts (and 4 averages and
//! analyses), counted from the manifests in the cache; its summary has one row per run;
//! `figures` then redraws everything from the cache computing nothing, and names the
//! stage that is missing once one is removed.

use std::path::Path;
mod common;

use common::process::mesoshock;

fn manifests(dir: &Path, stage: &str) -> usize {
    std::fs::read_dir(dir.join("artifacts").join(stage))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.path().join("manifest.json").is_file())
                .count()
        })
        .unwrap_or(0)
}

const BASE: &str =
    "geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 8, fluid_length: 3.0e-6,
           suspension_length: 4.0e-6, cross_section: 1.0e-6, phi: 0.3, seed: 2}
impact: {v0: 2000.0, t_end: 0.8e-9, snapshots: [0.2e-9, 0.4e-9, 0.6e-9]}
";

const EXPERIMENT: &str = "base: base.yaml
sweep:
  geometry.phi: [0.2, 0.3]
  impact.v0: [1500.0, 2000.0]
";

#[test]
fn study_shares_stages_and_figures_compute_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("base.yaml"), BASE).unwrap();
    std::fs::write(d.join("sweep.yaml"), EXPERIMENT).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "sweep.yaml", "--threads", "1"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let counts: Vec<usize> = ["geometry", "relax", "impact", "average", "analysis"]
        .iter()
        .map(|s| manifests(d, s))
        .collect();
    assert_eq!(counts, [2, 2, 4, 4, 4], "{err}");
    let csv = std::fs::read_to_string(d.join("artifacts/studies/sweep/summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "{csv}");
    assert!(
        lines[0].starts_with("geometry.phi,impact.v0,relaxation_length_D_0.1,"),
        "{}",
        lines[0]
    );
    assert!(lines[1].starts_with("0.2,1500.0,"), "{}", lines[1]);
    assert!(lines[4].starts_with("0.3,2000.0,"), "{}", lines[4]);
    for f in [
        "summary.nc",
        "relaxation_length.png",
        "relaxation_length.svg",
    ] {
        assert!(d.join("artifacts/studies/sweep").join(f).is_file(), "{f}");
    }
    // Each run's figures are in the cache's figures folder, one per analysis key.
    assert_eq!(manifests(d, "figures"), 0);
    let figure_sets = std::fs::read_dir(d.join("artifacts/figures"))
        .unwrap()
        .count();
    assert_eq!(figure_sets, 4);

    // A second study computes nothing.
    let (code, _, err) = mesoshock(d, &["study", "sweep.yaml", "--threads", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("computing"), "{err}");

    // figures computes nothing: the cache holds the same manifests afterwards.
    let before = std::fs::read_to_string(d.join("artifacts/studies/sweep/summary.csv")).unwrap();
    std::fs::remove_dir_all(d.join("artifacts/figures")).unwrap();
    let (code, out, err) = mesoshock(d, &["figures", "sweep.yaml"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(!err.contains("computing"), "{err}");
    assert_eq!(
        std::fs::read_dir(d.join("artifacts/figures"))
            .unwrap()
            .count(),
        4
    );
    let after = std::fs::read_to_string(d.join("artifacts/studies/sweep/summary.csv")).unwrap();
    assert_eq!(before, after);

    // With one impact gone, figures says which stage is missing and exits 1.
    let impact = std::fs::read_dir(d.join("artifacts/impact"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::remove_dir_all(&impact).unwrap();
    let (code, _, err) = mesoshock(d, &["figures", "sweep.yaml"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("stage impact") && err.contains("not in the cache"),
        "{err}"
    );
}
