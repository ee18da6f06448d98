//! A convergence study (experiments/convergence.yaml in small): two exact cases of
//! experiments/validation/ (water onto the wall, Sod), three resolutions each, contact
//! SPH and the Monaghan baseline. The L1 errors fall with resolution for both schemes,
//! at an observed order above a bound set from the measured one ([`ORDER_BOUNDS`],
//! for each doubling and for the fitted line); the cost column
//! is particles times steps; one more resolution computes only its own runs; and
//! `figures` redraws the same tables and charts from the cache, computing nothing.

use std::path::Path;
mod common;

use common::process::mesoshock;

fn impacts(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("artifacts/impact"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("manifest.json").is_file())
        .count()
}

fn experiment(sod_resolutions: &str) -> String {
    let validation = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/validation");
    format!(
        "cases:
  - name: wall
    base: {wall}
    sweep: {{geometry.particles_per_diameter: [5, 10, 20]}}
    errors: [l1_error_density, l1_error_pressure, fluid_pressure]
  - name: sod
    base: {sod}
    sweep: {{geometry.particles_per_diameter: {sod_resolutions}}}
    errors: [l1_error_density, l1_error_velocity, star_pressure]
zip:
  impact.scheme.kind: [contact, monaghan]
convergence:
  along: geometry.particles_per_diameter
  labels: [contact, baseline]
",
        wall = validation.join("water-wall.yaml").display(),
        sod = validation.join("sod.yaml").display(),
    )
}

/// The observed order of every L1 error of the study, each doubling and the fitted
/// line, must exceed its bound: 0.8 times the lowest measured order of the line,
/// rounded down to 0.01 (measured in the comments: the orders of 5 -> 10 -> 20 per D
/// for the wall, 2 -> 4 -> 8 for Sod, then the least-squares fit).
const ORDER_BOUNDS: [(&str, &str, &str, f64); 8] = [
    // Measured 0.80, 0.69 (fit 0.74).
    ("wall", "contact", "l1_error_density", 0.54),
    // Measured 0.59, 0.83 (fit 0.71).
    ("wall", "contact", "l1_error_pressure", 0.46),
    // Measured 0.96, 0.62 (fit 0.79).
    ("wall", "baseline", "l1_error_density", 0.49),
    // Measured 0.71, 0.84 (fit 0.77).
    ("wall", "baseline", "l1_error_pressure", 0.56),
    // Measured 0.69, 0.71 (fit 0.70).
    ("sod", "contact", "l1_error_density", 0.55),
    // Measured 0.77, 0.78 (fit 0.78).
    ("sod", "contact", "l1_error_velocity", 0.61),
    // Measured 0.94, 0.95 (fit 0.94).
    ("sod", "baseline", "l1_error_density", 0.75),
    // Measured 0.99, 0.95 (fit 0.97).
    ("sod", "baseline", "l1_error_velocity", 0.75),
];

/// (case, line, quantity, resolution, particle-steps, error, order) of convergence.csv.
type Point = (String, String, String, f64, f64, f64, f64);

fn points(csv: &str) -> Vec<Point> {
    csv.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let num = |k: usize| c[k].parse::<f64>().unwrap();
            (
                c[0].into(),
                c[1].into(),
                c[2].into(),
                num(3),
                num(4),
                num(7),
                num(8),
            )
        })
        .collect()
}

#[test]
fn errors_fall_with_resolution_and_a_new_resolution_computes_only_itself() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("convergence.yaml"), experiment("[2, 4, 8]")).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "convergence.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(impacts(d), 12);
    let study = d.join("artifacts/studies/convergence");
    let csv = std::fs::read_to_string(study.join("convergence.csv")).unwrap();
    let rows = points(&csv);
    assert_eq!(rows.len(), 2 * 3 * 2 * 3, "{csv}");
    for (case, line, quantity, _, _, error, _) in &rows {
        assert!(
            error.is_finite() && *error > 0.0,
            "{case} {line} {quantity}"
        );
    }
    for (case, line, quantity, bound) in ORDER_BOUNDS {
        let points: Vec<&Point> = rows
            .iter()
            .filter(|r| r.0 == case && r.1 == line && r.2 == quantity)
            .collect();
        assert_eq!(points.len(), 3, "{case} {line} {quantity}");
        let fitted = points[0].6;
        let pairwise: Vec<f64> = points
            .windows(2)
            .map(|w| (w[0].5 / w[1].5).ln() / (w[1].3 / w[0].3).ln())
            .collect();
        println!(
            "{case} {line} {quantity}: errors {:.4e} {:.4e} {:.4e}, observed order {:.3} {:.3} \
             (fitted {fitted:.3}; bound {bound})",
            points[0].5, points[1].5, points[2].5, pairwise[0], pairwise[1]
        );
        for o in pairwise.iter().chain([&fitted]) {
            assert!(
                *o > bound,
                "{case} {line} {quantity}: observed order {o:.3} not above {bound}"
            );
        }
    }
    // The cost is particles times steps (times two rate evaluations a step with
    // SSP-RK2), and grows with the resolution.
    let summary = std::fs::read_to_string(study.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    assert_eq!(header[0], "case");
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in summary.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let num = |name: &str| c[col(name)].parse::<f64>().unwrap();
        assert_eq!(num("particle_steps"), num("particles") * num("steps"));
        assert_eq!(num("particle_evaluations"), 2.0 * num("particle_steps"));
    }
    let wall_density: Vec<f64> = rows
        .iter()
        .filter(|r| r.0 == "wall" && r.1 == "contact" && r.2 == "l1_error_density")
        .map(|r| r.4)
        .collect();
    assert!(wall_density.windows(2).all(|w| w[1] > w[0]));
    for f in [
        "convergence.nc",
        "convergence_wall.png",
        "convergence_wall.svg",
        "convergence_sod.png",
        "summary.nc",
    ] {
        assert!(study.join(f).is_file(), "{f}");
    }
    // The tables as their users open them: the CF checker and xarray.
    common::python::check_netcdf(
        &[study.join("convergence.nc"), study.join("summary.nc")],
        (0.0, 0.0),
    );

    // figures: the same tables from the cache, nothing computed.
    std::fs::remove_file(study.join("convergence.csv")).unwrap();
    let (code, out, err) = mesoshock(d, &["figures", "convergence.yaml"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(!err.contains("computing"), "{err}");
    assert_eq!(
        std::fs::read_to_string(study.join("convergence.csv")).unwrap(),
        csv
    );

    // One more Sod resolution: two impacts (one per scheme), nothing else.
    std::fs::write(d.join("convergence.yaml"), experiment("[2, 3, 4, 8]")).unwrap();
    let (code, out, err) = mesoshock(d, &["study", "convergence.yaml", "--threads", "2"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(impacts(d), 14);
    assert_eq!(err.matches("impact: computing").count(), 2, "{err}");
}
