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
use crate::io::netcdf_file::{self, dimension_lengths, global_attributes, scalar_variables};
use crate::io::results::{Column, write_results};
use crate::io::schema::{self, VarSpec};
use std::path::{Path, PathBuf};

/// The stem of a summary's relaxation-length columns: `relaxation_length_D_<threshold>`
/// (the reference snapshot's length, in D), then `_is_lower_bound`, `_mean`, `_sd` and
/// `_snapshots` after the threshold. In summary.nc they are variables on (run,
/// threshold).
pub const LENGTH_COLUMN: &str = "relaxation_length_D_";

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
        let scalars = scalar_variables(&f.analysis)?;
        let number = |name: &str| {
            scalars
                .iter()
                .find(|(n, _)| n == name)
                .map_or(f64::NAN, |(_, v)| *v)
        };
        // The analysis' variables on `threshold`, under the summary's column suffixes.
        let analysis = netcdf_file::open(&f.analysis)?;
        let lengths: Vec<(&str, Vec<f64>)> = LENGTH_KINDS
            .iter()
            .map(|(suffix, name, _)| {
                let column = netcdf_file::values(&analysis, &f.analysis, name)?;
                Ok((*suffix, column))
            })
            .collect::<Result<_, String>>()?;
        let thresholds = &r.config.analysis.thresholds;
        // The reference snapshot's lengths first, the snapshot means after the cost.
        let length_columns = |suffixes: &[(&str, Vec<f64>)]| {
            let mut out = vec![];
            for (k, thr) in thresholds.iter().enumerate() {
                for (suffix, values) in suffixes {
                    let v = values.get(k).copied().unwrap_or(f64::NAN);
                    out.push((format!("{LENGTH_COLUMN}{thr}{suffix}"), v));
                }
            }
            out
        };
        let mut numbers: Vec<(String, f64)> = length_columns(&lengths[..2]);
        for (stem, _) in COMPARED {
            for side in ["simulated", "exact"] {
                let name = format!("{stem}_{side}");
                let v = number(&name);
                numbers.push((name, v));
            }
        }
        numbers.push((
            "aspect_ratio_behind".into(),
            number("reference_aspect_ratio_behind"),
        ));
        for name in ["reference_time", "reference_after_reflection"] {
            numbers.push((name.into(), number(name)));
        }
        numbers.extend(cost(&f.impact)?);
        numbers.extend(length_columns(&lengths[2..]));
        for (name, v) in &scalars {
            if name != "reference_aspect_ratio_behind" && !numbers.iter().any(|(n, _)| n == name) {
                numbers.push((name.clone(), *v));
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
        let columns = self.columns();
        let thresholds = thresholds_of(&columns);
        for c in &columns {
            if !is_length_column(c) {
                names.push((c.clone(), format!("analysis result {c}"), self.column(c)));
            }
        }
        // The relaxation lengths on (run, threshold), one variable per kind.
        let mut by_threshold: Vec<(String, String, Vec<f64>)> = vec![];
        for (suffix, name, what) in LENGTH_KINDS {
            let per_threshold: Vec<Vec<f64>> = thresholds
                .iter()
                .map(|t| self.column(&format!("{LENGTH_COLUMN}{t}{suffix}")))
                .collect();
            let data = (0..self.rows.len())
                .flat_map(|r| per_threshold.iter().map(move |c| c[r]))
                .collect();
            by_threshold.push((name.to_string(), what.to_string(), data));
        }
        let threshold_values: Vec<f64> = thresholds.iter().filter_map(|t| t.parse().ok()).collect();
        // NetCDF names are letters, digits and underscores: a swept parameter's path
        // (impact.v0) becomes impact_v0, its long_name keeps the path.
        let netcdf_names: Vec<String> = names.iter().map(|(n, _, _)| n.replace('.', "_")).collect();
        let mut columns: Vec<Column> = names
            .iter()
            .zip(&netcdf_names)
            .map(|((name, long_name, data), netcdf_name)| Column {
                spec: VarSpec {
                    name: netcdf_name,
                    units: units_of(name),
                    long_name,
                },
                dims: &["run"],
                data,
            })
            .collect();
        if !thresholds.is_empty() {
            columns.push(Column {
                spec: schema::THRESHOLD,
                dims: &["threshold"],
                data: &threshold_values,
            });
            columns.extend(by_threshold.iter().map(|(name, long_name, data)| Column {
                spec: VarSpec {
                    name,
                    units: "1",
                    long_name,
                },
                dims: &["run", "threshold"],
                data,
            }));
        }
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
            &[("run", self.rows.len()), ("threshold", thresholds.len())],
            &attributes,
            &[],
            &columns,
            &[],
        )
    }
}

/// The relaxation-length columns after the threshold, and the analysis variable (on
/// threshold) each is read from, which summary.nc writes on (run, threshold):
/// (suffix, name, long_name there).
const LENGTH_KINDS: [(&str, &str, &str); 5] = [
    (
        "",
        schema::REFERENCE_RELAXATION_LENGTH.name,
        "relaxation length at the reference snapshot over the sphere diameter (L/D)",
    ),
    (
        "_is_lower_bound",
        schema::REFERENCE_RELAXATION_LENGTH_AT_LEAST.name,
        "1 where the reference snapshot's relaxation length is only a lower bound",
    ),
    (
        "_mean",
        schema::RELAXATION_LENGTH_MEAN.name,
        "mean relaxation length over the clean snapshots that see the whole zone, over the sphere diameter (L/D)",
    ),
    (
        "_sd",
        schema::RELAXATION_LENGTH_SD.name,
        "standard deviation of those lengths over the sphere diameter",
    ),
    (
        "_snapshots",
        schema::RELAXATION_LENGTH_SNAPSHOTS.name,
        "number of clean snapshots that see the whole zone",
    ),
];

/// Whether `name` is one of the relaxation-length columns (`LENGTH_COLUMN`...).
fn is_length_column(name: &str) -> bool {
    name.starts_with(LENGTH_COLUMN)
}

/// The thresholds of the length columns "relaxation_length_D_<threshold>", in column
/// order, as written; the columns derived from them (`_mean`, ...) are not ones.
pub fn thresholds_of(columns: &[String]) -> Vec<String> {
    columns
        .iter()
        .filter_map(|c| {
            let t = c.strip_prefix(LENGTH_COLUMN)?;
            t.parse::<f64>().is_ok().then(|| t.to_string())
        })
        .collect()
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
