//! `mesoshock study` on a real (small, 1D) experiment: a sweep over 2 values of phi and
//! 2 of v0 computes 2 geometries, 2 relaxations and 4 impacts (and 4 averages and
//! analyses), counted from the manifests in the cache; its summary has one row per run;
//! `figures` then redraws everything from the cache computing nothing, and names the
//! stage that is missing once one is removed.
//!
//! A run that breaks down does not stop the study: the other runs finish, the failed
//! one is a row that says where and why, the study exits 1, and a rerun (or
//! `figures`) reads its failure record back instead of computing it again.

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
    let (_, out, _) = mesoshock(d, &["study", "sweep.yaml", "--dry-run"]);
    assert_eq!(out.matches("): cached").count(), 3, "{out}");
    assert_eq!(out.matches("): to compute from impact").count(), 1, "{out}");
    // status of the experiment says the same, run by run, and reads only.
    let (code, out, err) = mesoshock(d, &["status", "sweep.yaml", "--json"]);
    assert_eq!(code, 0, "{err}");
    let runs: serde_json::Value = serde_json::from_str(&out).unwrap();
    let states: Vec<String> = (0..4)
        .map(|r| runs[r]["stages"][2]["state"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(states.iter().filter(|s| *s == "cached").count(), 3, "{out}");
    assert_eq!(
        states.iter().filter(|s| *s == "missing").count(),
        1,
        "{out}"
    );
    assert_eq!(runs[0]["stages"][0]["state"], "cached", "{out}");
    // What is there is still drawn, and the summary says which run is missing.
    let out_dir = d.join("partial");
    let (code, _, err) = mesoshock(
        d,
        &["figures", "sweep.yaml", "--out", out_dir.to_str().unwrap()],
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("stage impact") && err.contains("not in the cache"),
        "{err}"
    );
    assert!(
        err.contains("1 of its 4 runs are not in the cache yet"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_dir(out_dir.join("figures")).unwrap().count(),
        3
    );
    let partial = std::fs::read_to_string(out_dir.join("studies/sweep/summary.csv")).unwrap();
    assert_eq!(partial.matches("not computed yet").count(), 1, "{partial}");
}

/// Water onto gold in 1D, second order with van Leer at CFL 1.0: at 2000 m/s it runs
/// through; at 8000 m/s the overshoot drives the first gold particles past gold's EOS
/// limit (tests/stability.rs measures the same scene as a stability map).
fn failing_sweep() -> String {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/stability/water-gold.yaml");
    format!(
        "base: {}
set: {{impact.scheme.order: second, impact.scheme.limiter: van_leer, impact.cfl: 1.0}}
zip:
  impact.v0: [8000.0, 2000.0]
  impact.t_end: [0.8678e-9, 2.721e-9]
",
        base.display()
    )
}

#[test]
fn a_run_that_breaks_down_is_a_row_and_the_others_go_on() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("v.yaml"), failing_sweep()).unwrap();
    // A dry run before anything ran: everything to compute, and no cache folder made.
    let (code, out, _) = mesoshock(d, &["study", "v.yaml", "--dry-run"]);
    assert_eq!(code, 0);
    assert_eq!(out.matches("): to compute").count(), 2, "{out}");
    assert!(out.contains("to compute: 2 runs (2 impacts,"), "{out}");
    assert!(!d.join("artifacts").exists());
    let (code, out, err) = mesoshock(d, &["study", "v.yaml", "--threads", "2"]);
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(err.contains("1 of 2 runs broke down"), "{err}");
    assert!(err.contains("run 1: impact (eos_limit): step"), "{err}");
    // The failed run came first; the second still ran through analysis.
    assert_eq!(manifests(d, "impact"), 1);
    assert_eq!(manifests(d, "analysis"), 1);
    assert_eq!(count_files(&d.join("artifacts/failures/impact")), 1);
    let csv = std::fs::read_to_string(d.join("artifacts/studies/v/summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(lines[0].ends_with(",analysis,failure"), "{}", lines[0]);
    // The failed row: its numbers and analysis empty, the reason quoted (it has commas
    // or not, it is one cell either way).
    assert!(lines[1].starts_with("8000.0,"), "{}", lines[1]);
    assert!(
        lines[1].contains("impact (eos_limit): step"),
        "{}",
        lines[1]
    );
    assert!(lines[1].contains(",,"), "{}", lines[1]);
    assert!(
        lines[2].starts_with("2000.0,") && lines[2].ends_with(','),
        "{}",
        lines[2]
    );
    let attributes =
        mesoshock::io::netcdf_file::global_attributes(&d.join("artifacts/studies/v/summary.nc"))
            .unwrap();
    let failed = attributes
        .iter()
        .find(|(n, _)| n == "failed_runs")
        .expect("failed_runs");
    assert!(
        failed.1.starts_with("run 1: impact (eos_limit): step"),
        "{}",
        failed.1
    );

    // A dry run now tells the failed run from the cached one.
    let (_, out, _) = mesoshock(d, &["study", "v.yaml", "--dry-run"]);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].ends_with("): recorded failure in impact (eos_limit)"),
        "{out}"
    );
    assert!(lines[1].ends_with("): cached"), "{out}");

    // A rerun reads the record back: nothing is computed, the same summary.
    let (code, _, err) = mesoshock(d, &["study", "v.yaml", "--threads", "2"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("recorded failure in impact, not computed again"),
        "{err}"
    );
    assert!(!err.contains("computing"), "{err}");
    let again = std::fs::read_to_string(d.join("artifacts/studies/v/summary.csv")).unwrap();
    assert_eq!(again, csv);

    // figures redraws the run that finished and names the one that broke down.
    let (code, out, err) = mesoshock(d, &["figures", "v.yaml"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(err.contains("run 1/2: impact (eos_limit): step"), "{err}");
    assert!(!err.contains("computing"), "{err}");
}

fn count_files(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |d| d.filter_map(|e| e.ok()).count())
}

/// `study --dry-run` names a run that repeats another's keys, counts it once in the
/// cost, and computes nothing.
#[test]
fn a_dry_run_says_which_runs_are_the_same_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/stability/water-gold.yaml");
    let sweep = format!(
        "base: {}\nzip:\n  impact.v0: [2000.0, 2500.0, 2000.0]\n",
        base.display()
    );
    std::fs::write(d.join("same.yaml"), sweep).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "same.yaml", "--dry-run"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].ends_with("): to compute"), "{out}");
    assert!(lines[2].ends_with("): the same run as run 1"), "{out}");
    assert!(
        out.contains("to compute: 2 runs (2 impacts,")
            && out.contains("1 run repeats another run's keys and is computed once"),
        "{out}"
    );
    assert!(!d.join("artifacts").exists());
}
