//! Every stage's NetCDF output and a study's summary, opened with the tools researchers
//! use: the CF checker (cfchecker) must report no error and no warning, xarray must
//! find units on every variable and select a profile by time and position (the value
//! our own reader reads there), on a 3D suspension, a 1D window scene and a 1D study.
//! The Python environment comes from `.ci/setup`; a test that cannot find it fails.

mod common;

use common::process::{mesoshock, printed_output};
use common::python::check_netcdf;
use mesoshock::io::profiles::read_profiles;
use std::path::{Path, PathBuf};

const STAGES: [&str; 5] = ["geometry", "relax", "impact", "average", "analysis"];

/// The default pipeline cut to a 3D box of a few thousand particles and 0.2 ns.
fn suspension() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(root.join("pipeline.yaml")).unwrap();
    for (from, to) in [
        ("fluid_length: 4.0e-6", "fluid_length: 1.0e-6"),
        ("suspension_length: 8.0e-6", "suspension_length: 2.0e-6"),
        ("t_end: 1.6e-9", "t_end: 0.2e-9"),
        (
            "snapshots: [0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9, 1.2e-9, 1.4e-9, 1.6e-9]",
            "snapshots: [0.1e-9, 0.2e-9]",
        ),
    ] {
        assert!(text.contains(from), "pipeline.yaml no longer has '{from}'");
        text = text.replace(from, to);
    }
    text
}

/// Gold layers at phi 0.3 in 1D, in a window that follows the transmitted shock.
const WINDOW: &str = "geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 60.0e-6
  suspension_length: 30.0e-6
  cross_section: 1.0e-6
  phi: 0.3
  seed: 1
  window:
    fluid: 4.0e-6
    ahead: 2.0e-6
    behind: 6.0e-6
impact:
  v0: 2000.0
  t_end: 12.0e-9
  snapshots_from_contact: true
  snapshots: [0.5e-9, 1.5e-9]
";

/// A two-run 1D study.
const BASE: &str =
    "geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 8, fluid_length: 3.0e-6,
           suspension_length: 4.0e-6, cross_section: 1.0e-6, phi: 0.3, seed: 2}
impact: {v0: 2000.0, t_end: 0.8e-9, snapshots: [0.2e-9, 0.4e-9, 0.6e-9]}
";
const STUDY: &str = "base: base.yaml\nsweep:\n  impact.v0: [1500.0, 2000.0]\n";

/// Run `yaml` as the pipeline of `dir`; every stage's output.
fn run(dir: &Path, yaml: &str) -> Vec<PathBuf> {
    std::fs::write(dir.join("pipeline.yaml"), yaml).unwrap();
    let (code, out, err) = mesoshock(dir, &["run", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    STAGES
        .iter()
        .map(|s| printed_output(dir, &out, s))
        .collect()
}

#[test]
fn cf_checker_and_xarray_accept_every_output() {
    let dirs: Vec<tempfile::TempDir> = (0..3).map(|_| tempfile::tempdir().unwrap()).collect();
    let mut files = run(dirs[0].path(), &suspension());
    files.extend(run(dirs[1].path(), WINDOW));
    let d = dirs[2].path();
    std::fs::write(d.join("base.yaml"), BASE).unwrap();
    std::fs::write(d.join("v.yaml"), STUDY).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "v.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let summary = d.join("artifacts/studies/v/summary.nc");
    files.push(summary.clone());

    // The profile at 0.15 ns and 1.3 um of the 3D run, as our reader has it.
    let (t, x) = (0.15e-9, 1.3e-6);
    let average = &files[3];
    let ours = read_profiles(average).unwrap();
    let nearest = |values: &[f64], v: f64| {
        (0..values.len())
            .min_by(|&a, &b| (values[a] - v).abs().total_cmp(&(values[b] - v).abs()))
            .unwrap()
    };
    let (k, i) = (nearest(&ours.times, t), nearest(&ours.x, x));

    let report = check_netcdf(&files, (t, x));
    for (k, stage) in STAGES.iter().enumerate().skip(2) {
        for f in [&files[k], &files[k + 5]] {
            let coords = &report[f.to_str().unwrap()]["coords"];
            assert!(
                coords.as_array().unwrap().contains(&"time".into()),
                "{stage}: {coords}"
            );
        }
    }
    let r = &report[average.to_str().unwrap()];
    assert_eq!(r["selected_time"].as_f64(), Some(ours.times[k]), "{r}");
    assert_eq!(r["selected_x"].as_f64(), Some(ours.x[i]), "{r}");
    assert_eq!(
        r["selected_pressure_mixture"].as_f64(),
        Some(ours.field("pressure_mixture", k)[i]),
        "{r}"
    );
    let summary = &report[summary.to_str().unwrap()];
    assert_eq!(summary["dims"]["run"], 2, "{summary}");
    assert_eq!(summary["dims"]["threshold"], 3, "{summary}");
}
