//! Convergence of a study: for every case, every charted quantity and every line (one
//! combination of the swept values other than the resolution, i.e. one scheme), the
//! error at each resolution beside the run's cost, and the observed order. It reads
//! only the study's summary, so `figures` redraws it from the cache; the charts (error
//! against particle rate evaluations, log-log: an integrator that evaluates the rates
//! once a step costs half as much a step as one that evaluates them twice) let a user
//! read off which scheme reaches a wanted accuracy at the lowest cost.

use super::sweep::Summary;
use crate::config::experiment::{Combination, Convergence, Experiment, plain};
use crate::io::csv_table::{Cell, CsvTable};
use crate::io::results::{Column, write_results};
use crate::io::schema::VarSpec;
use std::fmt::Write as _;
use std::path::Path;

/// One run on a line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Value of the resolution parameter.
    pub resolution: f64,
    /// Particles times time steps of the impact.
    pub particle_steps: f64,
    /// Particles times rate evaluations of the impact: the cost the charts show.
    pub particle_evaluations: f64,
    /// Wall time of the impact when it was computed, s.
    pub wall_time: f64,
    /// The error (see [`Line::quantity`]).
    pub error: f64,
}

/// The error of one quantity over the resolutions of one scheme in one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The case.
    pub case: String,
    /// The line's label (the scheme).
    pub label: String,
    /// The charted quantity: an analysis error itself (`l1_error_pressure`), the
    /// relative difference of a comparison from its exact value (`fluid_pressure`), or
    /// of a result from the finest run of the line (`... vs finest`).
    pub quantity: String,
    /// The runs, coarsest first; the finest is left out for a quantity measured
    /// against it.
    pub points: Vec<Point>,
    /// -d ln(error) / d ln(resolution), least squares over the points with a positive
    /// finite error; NaN with fewer than two (three against the finest run, whose
    /// differences overstate the order: the finest run's own error is left out).
    pub order: f64,
}

/// Every line of `exp`'s convergence charts from its `summary`; empty without a
/// `convergence` section.
pub fn lines(exp: &Experiment, summary: &Summary) -> Vec<Line> {
    let Some(spec) = &exp.convergence else {
        return vec![];
    };
    let along = summary
        .parameters
        .iter()
        .position(|p| *p == spec.along)
        .expect("the experiment checked that `along` is swept");
    // The line of each run: its swept values other than the resolution.
    let (line_of, lines) = exp.combinations(|n| n != spec.along);
    let columns = summary.columns();
    let column = |name: &str| summary.column(name);
    let [steps, evaluations, wall] =
        ["particle_steps", "particle_evaluations", "impact_wall_time"].map(column);
    let resolution: Vec<f64> = summary
        .rows
        .iter()
        .map(|r| r.values[along].parse().unwrap_or(f64::NAN))
        .collect();
    let mut out = vec![];
    for (c, case) in exp.cases.iter().enumerate() {
        let in_case: Vec<usize> = (0..summary.rows.len())
            .filter(|&k| exp.runs[k].case == c)
            .collect();
        for (l, line) in lines.iter().enumerate() {
            let mut rows: Vec<usize> = in_case
                .iter()
                .copied()
                .filter(|&k| line_of[k] == l)
                .collect();
            if rows.is_empty() {
                continue;
            }
            rows.sort_by(|&a, &b| resolution[a].total_cmp(&resolution[b]));
            let label = label(spec, l, line);
            let point = |k: usize, error: f64| Point {
                resolution: resolution[k],
                particle_steps: steps[k],
                particle_evaluations: evaluations[k],
                wall_time: wall[k],
                error,
            };
            for quantity in &case.errors {
                let relative = format!("{quantity}_relative_difference");
                let values = if columns.contains(quantity) {
                    column(quantity)
                } else {
                    column(&relative)
                };
                let points = rows.iter().map(|&k| point(k, values[k].abs())).collect();
                out.push(Line::new(&case.name, &label, quantity, points, 2));
            }
            let finest = *rows.last().expect("not empty");
            for quantity in &case.against_finest {
                let values = column(quantity);
                let reference = values[finest];
                let points = rows[..rows.len() - 1]
                    .iter()
                    .map(|&k| point(k, ((values[k] - reference) / reference).abs()))
                    .collect();
                // Against the finest run the last difference is too small (its own
                // error is left out), so the order wants three points at least.
                out.push(Line::new(
                    &case.name,
                    &label,
                    &format!("{quantity} vs finest"),
                    points,
                    3,
                ));
            }
        }
    }
    out
}

/// Label `l` of the spec, else the line's values joined.
fn label(spec: &Convergence, l: usize, line: &Combination) -> String {
    spec.labels.get(l).cloned().unwrap_or_else(|| {
        line.iter()
            .map(|(_, v)| plain(v))
            .collect::<Vec<_>>()
            .join(" ")
    })
}

impl Line {
    /// A line whose order is fitted when it has at least `fit_from` usable points.
    fn new(case: &str, label: &str, quantity: &str, points: Vec<Point>, fit_from: usize) -> Self {
        let usable = points
            .iter()
            .filter(|p| p.error > 0.0 && p.error.is_finite())
            .count();
        let order = if usable >= fit_from {
            observed_order(&points)
        } else {
            f64::NAN
        };
        Self {
            case: case.into(),
            label: label.into(),
            quantity: quantity.into(),
            points,
            order,
        }
    }
}

/// The least-squares slope of ln(error) over ln(resolution), negated, over the points
/// with a positive finite error and resolution; NaN with fewer than two distinct ones.
pub fn observed_order(points: &[Point]) -> f64 {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.error > 0.0 && p.error.is_finite() && p.resolution > 0.0)
        .map(|p| (p.resolution.ln(), p.error.ln()))
        .collect();
    let n = xy.len() as f64;
    if xy.len() < 2 {
        return f64::NAN;
    }
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / n,
        xy.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return f64::NAN;
    }
    -sxy / sxx
}

/// The points as CSV, one row per (case, line, quantity, resolution).
pub fn points_csv(lines: &[Line], along: &str) -> String {
    let mut table = CsvTable::new([
        "case",
        "line",
        "quantity",
        along,
        "particle_steps",
        "particle_evaluations",
        "impact_wall_time",
        "error",
        "observed_order",
    ]);
    for l in lines {
        for p in &l.points {
            table.row([
                Cell::Text(&l.case),
                Cell::Text(&l.label),
                Cell::Text(&l.quantity),
                Cell::Number(p.resolution),
                Cell::Number(p.particle_steps),
                Cell::Number(p.particle_evaluations),
                Cell::Number(p.wall_time),
                Cell::Number(p.error),
                Cell::Number(l.order),
            ]);
        }
    }
    table.finish()
}

/// A plain-text table of the lines: case, quantity, line, observed order, and the
/// error and cost of the finest point.
pub fn orders_table(lines: &[Line]) -> String {
    let mut out = format!(
        "  {:<12} {:<34} {:<26} {:>6} {:>12} {:>12}\n",
        "case", "quantity", "line", "order", "finest err", "part-evals"
    );
    for l in lines {
        let last = l.points.last();
        let _ = writeln!(
            out,
            "  {:<12} {:<34} {:<26} {:>6.2} {:>12.3e} {:>12.3e}",
            l.case,
            l.quantity,
            l.label,
            l.order,
            last.map_or(f64::NAN, |p| p.error),
            last.map_or(f64::NAN, |p| p.particle_evaluations)
        );
    }
    out
}

/// Write convergence.csv and convergence.nc into `dir`. In the NetCDF file the case,
/// line and quantity of a point are indices into the comma-separated names stored as
/// global attributes `cases`, `lines` and `quantities`.
pub fn write(lines: &[Line], along: &str, dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv = dir.join("convergence.csv");
    crate::engine::atomic::write(&csv, points_csv(lines, along))?;
    let names = |get: &dyn Fn(&Line) -> &str| {
        let mut out: Vec<String> = vec![];
        for l in lines {
            if !out.iter().any(|n| n == get(l)) {
                out.push(get(l).into());
            }
        }
        out
    };
    let cases = names(&|l| &l.case);
    let labels = names(&|l| &l.label);
    let quantities = names(&|l| &l.quantity);
    let index = |names: &[String], n: &str| names.iter().position(|x| x == n).unwrap() as f64;
    let mut data: [Vec<f64>; 9] = Default::default();
    for l in lines {
        for p in &l.points {
            for (k, v) in [
                index(&cases, &l.case),
                index(&labels, &l.label),
                index(&quantities, &l.quantity),
                p.resolution,
                p.particle_steps,
                p.particle_evaluations,
                p.wall_time,
                p.error,
                l.order,
            ]
            .into_iter()
            .enumerate()
            {
                data[k].push(v);
            }
        }
    }
    let specs = [
        ("case", "1", "index into the global attribute cases"),
        (
            "line",
            "1",
            "index into the global attribute lines (schemes)",
        ),
        (
            "quantity",
            "1",
            "index into the global attribute quantities",
        ),
        ("resolution", "1", "value of the swept resolution parameter"),
        ("particle_steps", "1", "particles times impact time steps"),
        (
            "particle_evaluations",
            "1",
            "particles times impact rate evaluations",
        ),
        (
            "impact_wall_time",
            "s",
            "wall time of the impact when computed",
        ),
        (
            "error",
            "1",
            "error of the quantity (L1 errors in SI units)",
        ),
        (
            "observed_order",
            "1",
            "fitted convergence order of the line",
        ),
    ];
    let columns: Vec<Column> = specs
        .iter()
        .zip(&data)
        .map(|(&(name, units, long_name), data)| Column {
            spec: VarSpec {
                name,
                units,
                long_name,
            },
            dims: &["point"],
            data,
        })
        .collect();
    let [cases, labels, quantities] = [cases, labels, quantities].map(|n| n.join(","));
    write_results(
        &dir.join("convergence.nc"),
        &[("point", data[0].len())],
        &[
            ("stage", "convergence"),
            ("resolution_parameter", along),
            ("cases", &cases),
            ("lines", &labels),
            ("quantities", &quantities),
        ],
        &[],
        &columns,
        &[],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(errors: &[(f64, f64)]) -> Vec<Point> {
        errors
            .iter()
            .map(|&(resolution, error)| Point {
                resolution,
                particle_steps: resolution * resolution,
                particle_evaluations: 2.0 * resolution * resolution,
                wall_time: 1.0,
                error,
            })
            .collect()
    }

    #[test]
    fn order_of_an_exact_power_law_and_of_degenerate_lines() {
        let p = points(&[(10.0, 3.0), (20.0, 0.75), (40.0, 0.1875)]);
        assert!((observed_order(&p) - 2.0).abs() < 1e-12);
        let p = points(&[(10.0, 3.0), (20.0, 0.0), (40.0, f64::NAN), (80.0, 1.5)]);
        assert!((observed_order(&p) - 1.0 / 3.0).abs() < 1e-12);
        assert!(observed_order(&points(&[(10.0, 1.0)])).is_nan());
        assert!(observed_order(&points(&[(10.0, 1.0), (10.0, 2.0)])).is_nan());
    }
}
