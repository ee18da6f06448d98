//! A stability study (experiments/stability.yaml in small), contact SPH second order
//! with van Leer at CFL 1.0: water onto gold in 1D at 2000 m/s (completes, stable) and
//! at 8000 m/s (the scheme's overshoot drives the first gold particles past gold's EOS
//! limit, though the exact state is within it), and water onto the light metal at
//! 8000 m/s (its exact transmitted state is past its EOS: the run completes, but has no
//! exact state to analyse). Each failure is a row of the table with its kind, stage,
//! step, particle and place, and a record in the cache; `figures` afterwards and a
//! second `study` compute nothing, and the failed runs are read back, not run again.
//! A bad stability section is still bad input.

use std::path::Path;
mod common;

use common::process::mesoshock;

fn experiment(extra: &str) -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/stability");
    format!(
        "cases:
  - name: gold
    base: {}
    zip:
      impact.v0: [2000.0, 8000.0]
      impact.t_end: [2.721e-9, 0.8678e-9]
  - name: light
    base: {}
    zip:
      impact.v0: [8000.0]
      impact.t_end: [0.8678e-9]
set: {{impact.scheme.order: second, impact.scheme.limiter: van_leer}}
sweep:
  impact.cfl: [1.0]
stability: {{oscillation_limit: 0.1{extra}}}
",
        dir.join("water-gold.yaml").display(),
        dir.join("water-light.yaml").display(),
    )
}

fn count(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |d| d.filter_map(|e| e.ok()).count())
}

#[test]
fn a_failed_run_is_recorded_and_read_back_without_computing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("stab.yaml"), experiment("")).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "stab.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains(
            "CFL limit default scheme: 1; EOS limit at every CFL, not counted: gold at 8000 m/s"
        ),
        "{out}"
    );
    let study = d.join("artifacts/studies/stab");
    let csv = std::fs::read_to_string(study.join("stability.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| rows[0].iter().position(|c| *c == name).unwrap();
    assert_eq!(rows.len(), 4, "{csv}");
    let (done, broke, past) = (&rows[1], &rows[2], &rows[3]);
    assert_eq!((done[col("case")], done[col("v0")]), ("gold", "2000"));
    assert_eq!(done[col("outcome")], "stable", "{csv}");
    let amplitude: f64 = done[col("fluid_pressure_oscillation")].parse().unwrap();
    assert!(amplitude < 0.1, "{amplitude}");
    assert_eq!(broke[col("v0")], "8000");
    assert_eq!(broke[col("outcome")], "eos_limit", "{csv}");
    assert_eq!(broke[col("past_eos_limit")], "0");
    assert_eq!(broke[col("stage")], "impact");
    assert_eq!(broke[col("material")], "gold");
    let step: u64 = broke[col("step")].parse().unwrap();
    assert!(step > 100, "{step}");
    let x: f64 = broke[col("x")].parse().unwrap();
    let t: f64 = broke[col("time")].parse().unwrap();
    assert!(
        t > 0.7e-9 && t < 0.8678e-9,
        "after the contact (0.708 ns): {t}"
    );
    assert!(
        x > -8000.0 * t - 1e-6 && x < -8000.0 * t + 2e-6,
        "the failing gold particle is at the contact: {x}"
    );
    assert!(broke[col("particle")].parse::<usize>().unwrap() >= 120);
    assert!(csv.contains("sound speed is imaginary"), "{csv}");
    assert_eq!(past[col("case")], "light");
    assert_eq!(past[col("outcome")], "unanalysed", "{csv}");
    assert_eq!(past[col("past_eos_limit")], "1");
    assert_eq!(past[col("stage")], "analysis");
    // The stability table as its users open it: the CF checker and xarray.
    common::python::check_netcdf(&[study.join("stability.nc")], (0.0, 0.0));
    assert!(study.join("stability_1.png").is_file());
    assert!(study.join("stability_1.svg").is_file());
    let records = d.join("artifacts/failures");
    assert_eq!(
        count(&records.join("impact")),
        1,
        "one impact failure recorded"
    );
    assert_eq!(
        count(&records.join("analysis")),
        1,
        "one analysis failure recorded"
    );
    // The gold run at 2000 m/s and the light one completed; the failed one left nothing.
    let impacts = |d: &Path| {
        std::fs::read_dir(d.join("artifacts/impact"))
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("manifest.json").is_file())
            .count()
    };
    assert_eq!(impacts(d), 2);

    // figures: from the cache alone, the same table.
    std::fs::remove_file(study.join("stability.csv")).unwrap();
    let (code, out, err) = mesoshock(d, &["figures", "stab.yaml"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(!err.contains("computing"), "{err}");
    assert_eq!(
        std::fs::read_to_string(study.join("stability.csv")).unwrap(),
        csv
    );

    // A second study reads the failures back instead of running them again.
    let (code, out, err) = mesoshock(d, &["study", "stab.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(!err.contains("computing"), "{err}");
    assert!(
        err.contains("recorded failure in impact (eos_limit)"),
        "{err}"
    );
    assert!(
        err.contains("recorded failure in analysis (unanalysed)"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(study.join("stability.csv")).unwrap(),
        csv
    );

    // Without the record, the run is computed again and fails the same way.
    std::fs::remove_dir_all(records.join("impact")).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "stab.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(err.matches("impact: computing").count(), 1, "{err}");
    assert_eq!(
        std::fs::read_to_string(study.join("stability.csv")).unwrap(),
        csv
    );
}

#[test]
fn a_bad_stability_section_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let no_cfl = experiment("").replace("sweep:\n  impact.cfl: [1.0]\n", "");
    let cases = [
        (experiment(", limit: 2"), "unknown field"),
        (no_cfl, "impact.cfl: sweep it"),
        (experiment("").replace("0.1}", "-0.1}"), "oscillation_limit"),
    ];
    for (text, why) in cases {
        std::fs::write(d.join("bad.yaml"), text).unwrap();
        let (code, out, err) = mesoshock(d, &["study", "bad.yaml"]);
        assert_eq!(code, 2, "{out}\n{err}");
        assert!(err.contains(why), "{err}");
        assert!(!d.join("artifacts/impact").exists(), "nothing ran");
    }
}
