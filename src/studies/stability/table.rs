//! The stability table (stability.csv and stability.nc, one row per run) and the CFL
//! limits as printed.

use super::{Entry, KINDS, Limit, kind_index};
use crate::io::csv_table::{Cell, CsvTable};
use crate::io::results::{Column, write_results};
use crate::io::schema::VarSpec;
use std::fmt::Write as _;
use std::path::Path;

/// Columns of the table, beside case, scheme, outcome and message.
const NUMBERS: [(&str, &str, &str); 9] = [
    ("v0", "m s-1", "impact velocity"),
    ("cfl", "1", "CFL number"),
    (
        "past_eos_limit",
        "1",
        "1 where the exact state is beyond an EOS limit",
    ),
    ("step", "1", "failed step (NaN: completed)"),
    ("time", "s", "time at the start of the failed step"),
    ("particle", "1", "index of the particle to blame"),
    ("x", "m", "its position at the start of the failed step"),
    (
        "fluid_pressure_oscillation",
        "1",
        "max |p - plateau| / plateau behind the wall shock",
    ),
    (
        "scheme_cfl_limit",
        "1",
        "the CFL limit found for the run's scheme",
    ),
];

/// The numbers of one entry, in [`NUMBERS`] order.
fn numbers(e: &Entry, limit: f64) -> [f64; 9] {
    let o = &e.outcome;
    [
        e.v0,
        e.cfl,
        e.past_eos_limit as u8 as f64,
        o.step.map_or(f64::NAN, |s| s as f64),
        o.time,
        o.particle.map_or(f64::NAN, |p| p as f64),
        o.x,
        o.oscillation,
        limit,
    ]
}

fn limit_of(limits: &[Limit], scheme: &str) -> f64 {
    limits
        .iter()
        .find(|l| l.scheme == scheme)
        .map_or(f64::NAN, |l| l.cfl)
}

/// The table as CSV: one row per run, then the failed stage, material, the source and
/// the diagnosis (quoted).
pub fn csv(entries: &[Entry], limits: &[Limit]) -> String {
    let header = ["case", "scheme", "outcome"]
        .into_iter()
        .chain(NUMBERS.iter().map(|(n, _, _)| *n))
        .chain(["stage", "material", "source", "message"]);
    let mut table = CsvTable::new(header);
    for e in entries {
        let source = e.source.display().to_string();
        let cells = [
            Cell::Text(&e.case),
            Cell::Text(&e.scheme),
            Cell::Text(&e.outcome.kind),
        ]
        .into_iter()
        .chain(
            numbers(e, limit_of(limits, &e.scheme))
                .into_iter()
                .map(Cell::Number),
        )
        .chain([
            Cell::Text(&e.outcome.stage),
            Cell::Text(&e.outcome.material),
            Cell::Text(&source),
            Cell::Text(&e.outcome.message),
        ]);
        table.row(cells);
    }
    table.finish()
}

/// The CFL limits as printed: one line per scheme.
pub fn limits_table(limits: &[Limit]) -> String {
    let mut out = String::new();
    for l in limits {
        let _ = if l.cfl.is_nan() {
            write!(
                out,
                "CFL limit {}: none (not stable at the smallest CFL)",
                l.scheme
            )
        } else {
            write!(out, "CFL limit {}: {}", l.scheme, l.cfl)
        };
        if !l.eos_everywhere.is_empty() {
            let points: Vec<String> = l
                .eos_everywhere
                .iter()
                .map(|(c, v)| format!("{c} at {v} m/s"))
                .collect();
            let _ = write!(
                out,
                "; EOS limit at every CFL, not counted: {}",
                points.join(", ")
            );
        }
        out.push('\n');
    }
    out
}

/// Write stability.csv and stability.nc into `dir`. The NetCDF file holds the numbers
/// on a `run` dimension with the case, scheme and outcome as indices, whose names are
/// global attributes (`cases`, `schemes`, `outcomes`, `;`-separated, 0-based).
pub fn write(
    entries: &[Entry],
    limits: &[Limit],
    dir: &Path,
    experiment: &Path,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let csv_path = dir.join("stability.csv");
    crate::engine::atomic::write(&csv_path, csv(entries, limits))?;
    let names = |get: &dyn Fn(&Entry) -> &str| {
        let mut out: Vec<String> = vec![];
        for e in entries {
            if !out.iter().any(|n| n == get(e)) {
                out.push(get(e).to_string());
            }
        }
        out
    };
    let cases = names(&|e| &e.case);
    let schemes = names(&|e| &e.scheme);
    let index = |list: &[String], n: &str| list.iter().position(|x| x == n).unwrap_or(0) as f64;
    let mut data: Vec<(&str, &str, &str, Vec<f64>)> = vec![
        (
            "case",
            "1",
            "case index (global attribute cases)",
            entries.iter().map(|e| index(&cases, &e.case)).collect(),
        ),
        (
            "scheme",
            "1",
            "scheme index (global attribute schemes)",
            entries.iter().map(|e| index(&schemes, &e.scheme)).collect(),
        ),
        (
            "outcome",
            "1",
            "outcome index (global attribute outcomes)",
            entries
                .iter()
                .map(|e| kind_index(&e.outcome.kind) as f64)
                .collect(),
        ),
    ];
    let rows: Vec<[f64; 9]> = entries
        .iter()
        .map(|e| numbers(e, limit_of(limits, &e.scheme)))
        .collect();
    for (k, (n, u, l)) in NUMBERS.iter().enumerate() {
        data.push((n, u, l, rows.iter().map(|r| r[k]).collect()));
    }
    let columns: Vec<Column> = data
        .iter()
        .map(|(name, units, long_name, d)| Column {
            spec: VarSpec {
                name,
                units,
                long_name,
            },
            dims: &["run"],
            data: d,
        })
        .collect();
    let (cases, schemes) = (cases.join(";"), schemes.join(";"));
    let outcomes = KINDS.map(|k| k.0).join(";");
    let experiment = experiment.display().to_string();
    write_results(
        &dir.join("stability.nc"),
        &[("run", entries.len())],
        &[
            ("experiment", experiment.as_str()),
            ("stage", "stability map"),
            ("cases", cases.as_str()),
            ("schemes", schemes.as_str()),
            ("outcomes", outcomes.as_str()),
        ],
        &[],
        &columns,
        &[],
    )
}
