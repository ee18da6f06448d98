//! Studies: every run of an experiment through one cache, so runs share each stage
//! whose key they share (a sweep over v0 computes one geometry and one relaxation), and
//! a summary of the analysis results over the swept parameters, as CSV and NetCDF,
//! read from the runs' analysis outputs (so `figures` redraws it from the cache,
//! computing nothing). A run whose computation broke down is a row too, which says
//! where and why.

use crate::config::IntegratorName;
use crate::config::experiment::{Experiment, plain};
use crate::engine::stage::Breakdown;
use crate::engine::store::read_manifest;
use crate::io::csv_table::{Cell, CsvTable};
use crate::io::netcdf_file::{dimension_lengths, global_attributes};
use crate::io::results::{Column, write_results};
use crate::io::schema::VarSpec;
use std::path::{Path, PathBuf};

/// Analysis results every summary carries, as (attribute stem, units); each gives a
/// `_simulated` and an `_exact` column.
pub const COMPARED: [(&str, &str); 6] = [
    ("fluid_pressure", "Pa"),
    ("fluid_shock_speed", "m s-1"),
    ("mixture_pressure", "Pa"),
    ("mixture_velocity", "m s-1"),
    ("mixture_shock_speed", "m s-1"),
    ("metal_fraction_behind", "1"),
];

/// The two outputs of one run a summary reads: the analysis results and the impact,
/// whose size and manifest give the run's cost.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFiles {
    /// The impact's output file (its manifest.json beside it).
    pub impact: PathBuf,
    /// The analysis output file.
    pub analysis: PathBuf,
}

/// How one run of a study ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunResult {
    /// Through analysis: the files its row reads.
    Done(RunFiles),
    /// A stage broke down (or had broken down before: the cache's failure record).
    Failed {
        /// The stage.
        stage: String,
        /// Where and why.
        breakdown: Breakdown,
    },
    /// Not in the cache yet (a study's figures redrawn before every run is done): why.
    Missing(String),
}

impl RunResult {
    /// What a summary row says of a failed run ("" for one that finished).
    pub fn failure(&self) -> String {
        match self {
            Self::Done(_) => String::new(),
            Self::Failed { stage, breakdown } => describe_breakdown(stage, breakdown),
            Self::Missing(why) => format!("not computed yet: {why}"),
        }
    }
}

/// "impact (eos_limit): step 975, t = ..., particle 127 (gold): ..." for a summary or
/// a log (the breakdown's message names the step, time and particle).
pub fn describe_breakdown(stage: &str, b: &Breakdown) -> String {
    format!("{stage} ({}): {}", b.kind, b.message)
}

/// One row of a summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The case (scene) the run belongs to.
    pub case: String,
    /// The swept values, as written in the experiment, one per parameter of the
    /// summary ("" where this run's case does not sweep it).
    pub values: Vec<String>,
    /// The analysis artifact the numbers come from (empty for a failed run).
    pub analysis: PathBuf,
    /// Where and why the run broke down ("" if it did not; then it has no numbers).
    pub failure: String,
    /// (column, value): relaxation lengths, then [`COMPARED`], then the cost
    /// ([`COST`]), then every other numeric result of the analysis.
    pub numbers: Vec<(String, f64)>,
}

/// The cost columns of every row: particles, time steps, their product, particles
/// times rate evaluations (two a step with SSP-RK2, one with the leapfrog, plus its
/// first), and the wall time the impact took when it was computed (from its manifest;
/// a cached run keeps the time of the run that computed it).
pub const COST: [(&str, &str); 5] = [
    ("particles", "1"),
    ("steps", "1"),
    ("particle_steps", "1"),
    ("particle_evaluations", "1"),
    ("impact_wall_time", "s"),
];

/// A study's results.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Swept parameter paths.
    pub parameters: Vec<String>,
    /// One row per run, in sweep order.
    pub rows: Vec<Row>,
}

/// The summary of `exp` from the outputs of its runs, in run order.
pub fn collect(exp: &Experiment, results: &[RunResult]) -> Result<Summary, String> {
    let mut rows = vec![];
    for (r, result) in exp.runs.iter().zip(results) {
        let case = exp.cases[r.case].name.clone();
        let values = exp
            .parameters
            .iter()
            .map(|p| r.value(p).map(plain).unwrap_or_default())
            .collect();
        let RunResult::Done(f) = result else {
            rows.push(Row {
                case,
                values,
                analysis: PathBuf::new(),
                failure: result.failure(),
                numbers: vec![],
            });
            continue;
        };
        let attributes = global_attributes(&f.analysis)?;
        let number = |name: &str| {
            attributes
                .iter()
                .find(|(n, _)| n == name)
                .and_then(|(_, v)| v.parse().ok())
                .unwrap_or(f64::NAN)
        };
        let mut names: Vec<String> = r
            .config
            .analysis
            .thresholds
            .iter()
            .flat_map(|thr| {
                [
                    format!("relaxation_length_D_{thr}"),
                    format!("relaxation_length_D_{thr}_is_lower_bound"),
                ]
            })
            .collect();
        for (stem, _) in COMPARED {
            for side in ["simulated", "exact"] {
                names.push(format!("{stem}_{side}"));
            }
        }
        for name in [
            "aspect_ratio_behind",
            "reference_time",
            "reference_after_reflection",
        ] {
            names.push(name.into());
        }
        let mut numbers: Vec<(String, f64)> = names
            .into_iter()
            .map(|n| {
                let v = number(&n);
                (n, v)
            })
            .collect();
        numbers.extend(cost(&f.impact)?);
        for (name, text) in &attributes {
            if name != "key"
                && !numbers.iter().any(|(n, _)| n == name)
                && let Ok(v) = text.parse::<f64>()
            {
                numbers.push((name.clone(), v));
            }
        }
        rows.push(Row {
            case,
            values,
            analysis: f.analysis.clone(),
            failure: String::new(),
            numbers,
        });
    }
    Ok(Summary {
        parameters: exp.parameters.clone(),
        rows,
    })
}

/// The [`COST`] columns of a run from its impact output and manifest.
fn cost(impact: &Path) -> Result<Vec<(String, f64)>, String> {
    let [particles, steps] = dimension_lengths(impact, ["particle", "step"])?.map(|n| n as f64);
    let m = read_manifest(impact.parent().unwrap_or(Path::new(".")))?;
    let evaluations = match integrator_of(impact)? {
        IntegratorName::Rk2 => 2.0 * steps,
        IntegratorName::Leapfrog => steps + 1.0,
    };
    Ok(vec![
        ("particles".into(), particles),
        ("steps".into(), steps),
        ("particle_steps".into(), particles * steps),
        ("particle_evaluations".into(), particles * evaluations),
        ("impact_wall_time".into(), m.finished - m.started),
    ])
}

/// The integrator an impact output was computed with, from its `parameters`
/// attribute (absent: the default).
fn integrator_of(impact: &Path) -> Result<IntegratorName, String> {
    let attrs = global_attributes(impact)?;
    let Some((_, text)) = attrs.iter().find(|(k, _)| k == "parameters") else {
        return Err(format!("{}: no parameters attribute", impact.display()));
    };
    let params: serde_yaml::Value =
        serde_yaml::from_str(text).map_err(|e| format!("{}: parameters: {e}", impact.display()))?;
    match params.get("scheme").and_then(|s| s.get("integrator")) {
        None => Ok(IntegratorName::default()),
        Some(name) => serde_yaml::from_value(name.clone())
            .map_err(|e| format!("{}: parameters: scheme.integrator: {e}", impact.display())),
    }
}

impl Summary {
    /// Whether the rows come from several cases (then the CSV starts with `case`).
    pub fn has_cases(&self) -> bool {
        self.rows.iter().any(|r| r.case != self.rows[0].case)
    }

    /// Every numeric column name, in first-seen order.
    pub fn columns(&self) -> Vec<String> {
        let mut out: Vec<String> = vec![];
        for r in &self.rows {
            for (n, _) in &r.numbers {
                if !out.contains(n) {
                    out.push(n.clone());
                }
            }
        }
        out
    }

    /// Column `name` over the rows (NaN where a row lacks it).
    pub fn column(&self, name: &str) -> Vec<f64> {
        self.rows
            .iter()
            .map(|r| {
                r.numbers
                    .iter()
                    .find(|(n, _)| n == name)
                    .map_or(f64::NAN, |x| x.1)
            })
            .collect()
    }

    /// The failed runs, as "run k: why" (k from 1).
    pub fn failures(&self) -> Vec<String> {
        self.rows
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.failure.is_empty())
            .map(|(k, r)| format!("run {}: {}", k + 1, r.failure))
            .collect()
    }

    /// The summary as CSV: the swept parameters, the numbers, the analysis file, and
    /// for a failed run (its numbers empty) where and why it broke down.
    pub fn csv(&self) -> String {
        let columns = self.columns();
        let case = self.has_cases().then_some("case");
        let header = case
            .into_iter()
            .chain(self.parameters.iter().map(String::as_str))
            .chain(columns.iter().map(String::as_str))
            .chain(["analysis", "failure"]);
        let mut table = CsvTable::new(header);
        let values: Vec<Vec<f64>> = columns.iter().map(|c| self.column(c)).collect();
        for (k, r) in self.rows.iter().enumerate() {
            let analysis = r.analysis.display().to_string();
            let cells = case
                .map(|_| Cell::Text(&r.case))
                .into_iter()
                .chain(r.values.iter().map(|v| Cell::Text(v)))
                .chain(values.iter().map(|column| Cell::Number(column[k])))
                .chain([Cell::Text(&analysis), Cell::Text(&r.failure)]);
            table.row(cells);
        }
        table.finish()
    }

    /// Write summary.csv and summary.nc into `dir`.
    pub fn write(&self, dir: &Path, experiment: &Path) -> Result<(), String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let csv = dir.join("summary.csv");
        crate::engine::atomic::write(&csv, self.csv())?;
        // NetCDF: numeric swept parameters and every number on a `run` dimension.
        let mut names: Vec<(String, String, Vec<f64>)> = vec![];
        for (p, name) in self.parameters.iter().enumerate() {
            // A case that does not sweep it reads NaN there.
            let values: Option<Vec<f64>> = self
                .rows
                .iter()
                .map(|r| match r.values[p].as_str() {
                    "" => Some(f64::NAN),
                    v => v.parse().ok(),
                })
                .collect();
            if let Some(values) = values {
                names.push((name.clone(), format!("swept parameter {name}"), values));
            }
        }
        for c in self.columns() {
            names.push((c.clone(), format!("analysis result {c}"), self.column(&c)));
        }
        let columns: Vec<Column> = names
            .iter()
            .map(|(name, long_name, data)| Column {
                spec: VarSpec {
                    name,
                    units: units_of(name),
                    long_name,
                },
                dims: &["run"],
                data,
            })
            .collect();
        let experiment = experiment.display().to_string();
        let failures = self.failures().join("; ");
        let mut attributes = vec![
            ("experiment", experiment.as_str()),
            ("stage", "study summary"),
        ];
        if !failures.is_empty() {
            attributes.push(("failed_runs", failures.as_str()));
        }
        write_results(
            &dir.join("summary.nc"),
            &[("run", self.rows.len())],
            &attributes,
            &[],
            &columns,
        )
    }
}

/// CF units of a summary column.
fn units_of(name: &str) -> &'static str {
    if name.starts_with("relaxation_length") {
        return "1";
    }
    if let Some((_, u)) = COST.iter().find(|(n, _)| *n == name) {
        return u;
    }
    if name.ends_with("_relative_difference") || name.ends_with("_is_lower_bound") {
        return "1";
    }
    if name.ends_with("_time") {
        return "s";
    }
    match name {
        "l1_error_density" => return "kg m-3",
        "l1_error_velocity" => return "m s-1",
        "l1_error_pressure" => return "Pa",
        _ => {}
    }
    COMPARED
        .iter()
        .find(|(stem, _)| name.starts_with(stem))
        .map_or(
            match name {
                "reference_time" => "s",
                n if n.ends_with("v0") => "m s-1",
                n if n.ends_with("length") || n.ends_with("diameter") => "m",
                _ => "1",
            },
            |(_, u)| u,
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_cells_with_commas_stay_one_cell() {
        let summary = Summary {
            parameters: vec!["impact.v0".into(), "impact.snapshots".into()],
            rows: vec![Row {
                case: "gold, Table 1".into(),
                values: vec!["500.0".into(), "[8e-10, 1.2e-9]".into()],
                analysis: PathBuf::from("artifacts/analysis/k/output.nc"),
                failure: String::new(),
                numbers: vec![("relaxation_length_D_0.1".into(), 2.0)],
            }],
        };
        let csv = summary.csv();
        let row = csv.lines().nth(1).expect("one row");
        assert_eq!(
            row, "500.0,\"[8e-10, 1.2e-9]\",2,artifacts/analysis/k/output.nc,",
            "{csv}"
        );
    }
}
