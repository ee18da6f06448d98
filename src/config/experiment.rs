//! experiments/*.yaml: a base pipeline plus a sweep. `sweep` maps dotted parameter
//! paths to lists and runs every combination (cartesian product); `zip` maps paths to
//! lists of one common length taken together, row by row; both may be given (every
//! zipped row with every combination). `set` overrides the base for every run. Each run
//! is the base with its values put in and is checked like a pipeline file, so a value
//! that is impossible is refused naming the experiment file, its line and the path.
//!
//! ```yaml
//! base: ../pipeline.yaml          # relative to this file
//! set: {impact.t_end: 2.0e-9}
//! sweep:
//!   geometry.phi: [0.1, 0.2, 0.3]
//! zip:
//!   impact.v0: [1000, 2000]
//!   impact.t_end: [3.0e-9, 2.0e-9]
//! ```
//!
//! A study over several scenes (a convergence study runs the same schemes on each exact
//! case) lists `cases` instead of one `base`: each case has its own base, `set`, `sweep`
//! and `zip`, and the top-level ones apply to every case on top (its `set` first, so a
//! case's own `set` wins; every case row with every top-level row). A `convergence`
//! section names the parameter along which each line of the convergence charts runs,
//! and each case names the analysis results charted as errors ([`Case::errors`]).
//!
//! ```yaml
//! cases:
//!   - base: validation/sod.yaml
//!     sweep: {geometry.particles_per_diameter: [2, 4, 8]}
//!     errors: [l1_error_density, star_pressure]
//! zip:
//!   impact.scheme.kind: [contact, monaghan]
//! convergence: {along: geometry.particles_per_diameter}
//! ```
//!
//! A `stability` section makes the study a stability map ([`Stability`]): every run
//! is a result, a completed one (stable, or oscillating above `oscillation_limit`
//! behind the wall shock) or a failed one (how and where it broke down), over the
//! swept impact.v0 and impact.cfl, one chart per scheme (each combination of the
//! swept impact.scheme.* values) with one panel per case.
//!
//! ```yaml
//! stability: {oscillation_limit: 0.1, labels: [contact 1st order, Monaghan AV]}
//! ```

use super::{ConfigError, PipelineConfig, locate, validate};
use serde::Deserialize;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// The experiment file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    #[serde(default)]
    base: Option<PathBuf>,
    #[serde(default)]
    cases: Vec<CaseFile>,
    #[serde(default)]
    set: Mapping,
    #[serde(default)]
    sweep: Mapping,
    #[serde(default)]
    zip: Mapping,
    #[serde(default)]
    convergence: Option<Convergence>,
    #[serde(default)]
    stability: Option<Stability>,
}

/// One case of a multi-scene experiment as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    #[serde(default)]
    name: Option<String>,
    base: PathBuf,
    #[serde(default)]
    set: Mapping,
    #[serde(default)]
    sweep: Mapping,
    #[serde(default)]
    zip: Mapping,
    #[serde(default)]
    errors: Vec<String>,
    #[serde(default)]
    against_finest: Vec<String>,
}

/// What a convergence study charts: lines along one swept parameter (the resolution),
/// one line per combination of the other swept values.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Convergence {
    /// The swept parameter each line runs along (its values are the resolution).
    pub along: String,
    /// Legend labels of the lines, in the order their first run appears; the swept
    /// values joined when absent.
    #[serde(default)]
    pub labels: Vec<String>,
}

/// What a stability study maps: how every run ended, over impact.v0 (columns) and
/// impact.cfl (rows), one chart per scheme, one panel per case. A run that completes
/// is `oscillating` when the fluid's pressure behind the wall shock strays from its
/// plateau by more than `oscillation_limit` (relative), else `stable`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stability {
    /// Largest max |p - plateau| / plateau behind the wall shock a stable run may show.
    #[serde(default = "Stability::default_limit")]
    pub oscillation_limit: f64,
    /// Chart labels of the schemes, in the order their first run appears; the swept
    /// impact.scheme.* values joined when absent.
    #[serde(default)]
    pub labels: Vec<String>,
}

impl Stability {
    /// The swept parameters a stability map runs along: columns, rows.
    pub const AXES: [&'static str; 2] = ["impact.v0", "impact.cfl"];

    fn default_limit() -> f64 {
        0.1
    }
}

/// One scene of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Its name: as written, else the base file's stem.
    pub name: String,
    /// The base pipeline file, resolved.
    pub base: PathBuf,
    /// Analysis results charted as errors: an attribute that is an error itself
    /// (`l1_error_pressure`), or the stem of a comparison (`fluid_pressure`), whose
    /// relative difference from the exact value is taken.
    pub errors: Vec<String>,
    /// Analysis results with no exact value, charted as the relative difference from
    /// the finest run of the same line.
    pub against_finest: Vec<String>,
}

/// One run of a study: the values it sets and the checked configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Index of its case in [`Experiment::cases`].
    pub case: usize,
    /// (dotted path, value) of every swept parameter, in the file's order.
    pub values: Vec<(String, Value)>,
    /// The base with the values put in.
    pub config: PipelineConfig,
}

/// A parsed experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    /// The experiment file.
    pub file: PathBuf,
    /// Its scenes: one for a file with a single `base`.
    pub cases: Vec<Case>,
    /// Swept parameter paths over all cases, cartesian ones first, then zipped ones.
    pub parameters: Vec<String>,
    /// Every run, case by case, in sweep order (the last cartesian parameter varies
    /// fastest).
    pub runs: Vec<Run>,
    /// The convergence charts asked for, if any.
    pub convergence: Option<Convergence>,
    /// The stability map asked for, if any.
    pub stability: Option<Stability>,
}

/// A swept value as written (YAML, trimmed; a list on one line, `[a, b]`, so a run's
/// description stays one line).
pub fn plain(v: &Value) -> String {
    match v {
        Value::Sequence(items) => {
            let items: Vec<String> = items.iter().map(plain).collect();
            format!("[{}]", items.join(", "))
        }
        _ => serde_yaml::to_string(v)
            .unwrap_or_default()
            .trim()
            .to_string(),
    }
}

/// `path = value, ...` for a run's swept values.
pub fn describe<'a>(values: impl IntoIterator<Item = (&'a String, &'a Value)>) -> String {
    values
        .into_iter()
        .map(|(n, v)| format!("{n} = {}", plain(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The swept values of one group of runs: (path, value) in the run's order.
pub type Combination = Vec<(String, Value)>;

impl Experiment {
    /// The group of each run, by its values of the swept parameters `keep` selects
    /// (the scheme of a convergence line or a stability chart): runs with equal values
    /// share a group, numbered in the order their first run appears; and the groups.
    pub fn combinations(&self, keep: impl Fn(&str) -> bool) -> (Vec<usize>, Vec<Combination>) {
        let mut groups: Vec<Combination> = vec![];
        let of_run = self
            .runs
            .iter()
            .map(|r| {
                let c: Combination = r.values.iter().filter(|(n, _)| keep(n)).cloned().collect();
                groups.iter().position(|g| *g == c).unwrap_or_else(|| {
                    groups.push(c);
                    groups.len() - 1
                })
            })
            .collect();
        (of_run, groups)
    }
}

impl Run {
    /// `path = value, ...` for this run's swept values.
    pub fn describe(&self) -> String {
        describe(self.values.iter().map(|(n, v)| (n, v)))
    }

    /// The value this run gives swept parameter `name`, if it sweeps it.
    pub fn value(&self, name: &str) -> Option<&Value> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

/// Whether YAML text is an experiment (it names a base or cases) rather than a
/// pipeline. Text nested too deep to parse in reasonable time is neither: loading it
/// as a pipeline says why.
pub fn is_experiment(text: &str) -> bool {
    if super::too_deep(text).is_some() {
        return false;
    }
    serde_yaml::from_str::<Value>(text)
        .ok()
        .is_some_and(|v| v.get("base").is_some() || v.get("cases").is_some())
}

/// Where in the text a section of the experiment (or of one of its cases) is written.
#[derive(Clone, Copy)]
struct Place<'a> {
    file: &'a Path,
    text: &'a str,
    /// 0-based line where the case's list item starts; 0 for the top level.
    from: usize,
    /// The case's name, for messages; empty at the top level.
    case: &'a str,
}

impl Place<'_> {
    fn error(&self, section: &str, key: &str, message: String) -> ConfigError {
        let lines: Vec<&str> = self.text.lines().collect();
        let after = |from: usize, name: &str| {
            lines
                .iter()
                .enumerate()
                .skip(from)
                .find(|(_, l)| {
                    l.trim_start()
                        .trim_start_matches("- ")
                        .starts_with(&format!("{name}:"))
                })
                .map(|(k, _)| k)
        };
        let start = if self.case.is_empty() {
            locate::line_of(self.text, section).map(|l| l - 1)
        } else {
            after(self.from, section)
        };
        let line = start.map(|s| after(s, key).map_or(s, |k| k) + 1);
        let message = if self.case.is_empty() {
            message
        } else {
            format!("case {}: {message}", self.case)
        };
        ConfigError {
            file: self.file.to_path_buf(),
            line,
            column: None,
            field: if key.is_empty() {
                section.to_string()
            } else {
                format!("{section}.{key}")
            },
            message,
        }
    }
}

/// The 0-based line of the `k`-th item of the top-level `cases` list.
fn case_line(text: &str, k: usize) -> usize {
    let Some(start) = locate::line_of(text, "cases") else {
        return 0;
    };
    text.lines()
        .enumerate()
        .skip(start)
        .filter(|(_, l)| l.trim_start().starts_with("- "))
        .nth(k)
        .map_or(start, |(n, _)| n)
}

/// The value at dotted `path` of `v`; None if some part is not there.
fn at<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, part| v.get(part))
}

/// Put `value` at dotted `path` of `v`, adding the last part to its section if it is
/// not there (a field serialised only when it differs from its default); false if the
/// section is not there.
fn put(v: &mut Value, path: &str, value: Value) -> bool {
    let (section, leaf) = path.rsplit_once('.').unwrap_or(("", path));
    let parent = if section.is_empty() {
        Some(v)
    } else {
        section.split('.').try_fold(v, |v, part| v.get_mut(part))
    };
    match parent {
        Some(Value::Mapping(m)) => {
            m.insert(Value::String(leaf.into()), value);
            true
        }
        _ => false,
    }
}

/// Whether `name` is a parameter of `tree`: a leaf of it, or a field its section takes
/// that is left out while it holds its default (`impact.scheme.kind`), found by
/// parsing the tree with `sample` put there.
fn is_parameter(tree: &Value, name: &str, sample: &Value) -> bool {
    if at(tree, name).is_some() {
        return true;
    }
    let mut v = tree.clone();
    put(&mut v, name, sample.clone())
        && serde_yaml::from_value::<PipelineConfig>(v)
            .err()
            .is_none_or(|e| !e.to_string().contains("unknown field"))
}

/// One (section, mapping) of overrides as written: where it stands and what it says.
struct Written<'a> {
    place: Place<'a>,
    section: &'static str,
    map: &'a Mapping,
}

/// A swept or set parameter: its path, its values, and where it was written.
struct Parameter<'a> {
    name: String,
    values: Vec<Value>,
    written: &'a Written<'a>,
}

/// The most runs one experiment may make (each is a pipeline of minutes to hours; a
/// study this large is a mistake or wants splitting).
pub const MAX_RUNS: usize = 10_000;

/// Read and expand an experiment file.
pub fn load_experiment(path: &Path) -> Result<Experiment, ConfigError> {
    let text = super::read(path)?;
    let file: ExperimentFile =
        serde_yaml::from_str(&text).map_err(|e| super::yaml_error(path, e))?;
    let top = Place {
        file: path,
        text: &text,
        from: 0,
        case: "",
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let single = match (&file.base, file.cases.is_empty()) {
        (Some(base), true) => Some(CaseFile {
            name: None,
            base: base.clone(),
            set: Mapping::new(),
            sweep: Mapping::new(),
            zip: Mapping::new(),
            errors: vec![],
            against_finest: vec![],
        }),
        (None, false) => None,
        (Some(_), false) => {
            return Err(top.error(
                "base",
                "",
                "give either one base or a list of cases, not both".into(),
            ));
        }
        (None, true) => {
            return Err(ConfigError::whole(
                path,
                "an experiment names a base pipeline (base:) or a list of cases (cases:)".into(),
            ));
        }
    };
    let written: Vec<(CaseFile, usize)> = match single {
        Some(c) => vec![(c, 0)],
        None => file
            .cases
            .iter()
            .enumerate()
            .map(|(k, c)| (c.clone(), case_line(&text, k)))
            .collect(),
    };
    let mut cases = vec![];
    let mut runs = vec![];
    let mut parameters: Vec<String> = vec![];
    for (k, (case, from)) in written.iter().enumerate() {
        let base = dir.join(&case.base);
        let name = case.name.clone().unwrap_or_else(|| {
            base.file_stem()
                .map_or_else(|| format!("case {}", k + 1), |s| s.to_string_lossy().into())
        });
        if cases.iter().any(|c: &Case| c.name == name) {
            return Err(top.error(
                "cases",
                "name",
                format!("two cases are called '{name}': give each a distinct name"),
            ));
        }
        let here = Place {
            file: path,
            text: &text,
            from: *from,
            case: if file.cases.is_empty() { "" } else { &name },
        };
        if !base.extension().is_some_and(|e| e == "yaml" || e == "yml") {
            return Err(here.error(
                "base",
                "",
                format!(
                    "{} is not a pipeline file: a base names a .yaml or .yml pipeline",
                    case.base.display()
                ),
            ));
        }
        let sections = [
            Written {
                place: top,
                section: "set",
                map: &file.set,
            },
            Written {
                place: here,
                section: "set",
                map: &case.set,
            },
            Written {
                place: here,
                section: "sweep",
                map: &case.sweep,
            },
            Written {
                place: top,
                section: "sweep",
                map: &file.sweep,
            },
            Written {
                place: here,
                section: "zip",
                map: &case.zip,
            },
            Written {
                place: top,
                section: "zip",
                map: &file.zip,
            },
        ];
        let (names, case_runs) = expand(k, &base, &sections)?;
        for n in names {
            if !parameters.contains(&n) {
                parameters.push(n);
            }
        }
        runs.extend(case_runs);
        cases.push(Case {
            name,
            base,
            errors: case.errors.clone(),
            against_finest: case.against_finest.clone(),
        });
    }
    if let Some(conv) = &file.convergence
        && !parameters.contains(&conv.along)
    {
        return Err(top.error(
            "convergence",
            "along",
            format!(
                "'{}' is not a swept parameter of this experiment",
                conv.along
            ),
        ));
    }
    if let Some(st) = &file.stability {
        if file.convergence.is_some() {
            return Err(top.error(
                "stability",
                "",
                "a study is either a convergence or a stability study, not both".into(),
            ));
        }
        if !(st.oscillation_limit.is_finite() && st.oscillation_limit > 0.0) {
            return Err(top.error(
                "stability",
                "oscillation_limit",
                format!(
                    "{} is not a positive relative amplitude (0.1 = 10 %)",
                    st.oscillation_limit
                ),
            ));
        }
        for axis in Stability::AXES {
            if !parameters.iter().any(|p| p == axis) {
                return Err(top.error(
                    "stability",
                    "",
                    format!("a stability map runs over {axis}: sweep it"),
                ));
            }
        }
    }
    Ok(Experiment {
        file: path.to_path_buf(),
        cases,
        parameters,
        runs,
        convergence: file.convergence,
        stability: file.stability,
    })
}

/// The parameters one section writes, checked against the parameter tree of `base`.
fn parameters_of<'a>(
    tree: &Value,
    base: &Path,
    w: &'a Written<'a>,
) -> Result<Vec<Parameter<'a>>, ConfigError> {
    let mut out = vec![];
    for (k, v) in w.map {
        let name = k
            .as_str()
            .ok_or_else(|| {
                w.place.error(
                    w.section,
                    "",
                    format!("parameter {k:?} is not a dotted path"),
                )
            })?
            .to_string();
        if at(tree, &name).is_some_and(Value::is_mapping) {
            return Err(w.place.error(
                w.section,
                &name,
                format!("'{name}' is a section, not a parameter"),
            ));
        }
        let sample = match v {
            Value::Sequence(s) if w.section != "set" => s.first().unwrap_or(v),
            v => v,
        };
        if !is_parameter(tree, &name, sample) {
            return Err(w.place.error(
                w.section,
                &name,
                format!("unknown parameter '{name}' (not in {})", base.display()),
            ));
        }
        let values = match (w.section, v) {
            ("set", v) => vec![v.clone()],
            (_, Value::Sequence(s)) if !s.is_empty() => s.clone(),
            _ => {
                return Err(w.place.error(
                    w.section,
                    &name,
                    "give a non-empty list of values".into(),
                ));
            }
        };
        out.push(Parameter {
            name,
            values,
            written: w,
        });
    }
    Ok(out)
}

/// One value of a run: the parameter, the value, where it was written.
type Cell<'a> = (String, Value, &'a Written<'a>);

/// The runs of case `case` (base pipeline `base`) with the overrides of `sections`
/// (two `set`, two `sweep`, two `zip`, in that order); the swept parameter names too.
fn expand(
    case: usize,
    base: &Path,
    sections: &[Written; 6],
) -> Result<(Vec<String>, Vec<Run>), ConfigError> {
    let base_config = super::load(base)?;
    // The full parameter tree, defaults filled in: every sweepable path is a leaf of it.
    let tree = serde_yaml::to_value(&base_config)
        .map_err(|e| ConfigError::whole(sections[0].place.file, e.to_string()))?;
    let mut fixed = vec![];
    for w in &sections[0..2] {
        fixed.extend(parameters_of(&tree, base, w)?);
    }
    let mut cartesian = vec![];
    for w in &sections[2..4] {
        cartesian.extend(parameters_of(&tree, base, w)?);
    }
    let mut zips: Vec<Vec<Parameter>> = vec![];
    for w in &sections[4..6] {
        let zipped = parameters_of(&tree, base, w)?;
        if let Some(first) = zipped.first() {
            for other in &zipped[1..] {
                if other.values.len() != first.values.len() {
                    return Err(w.place.error(
                        "zip",
                        &other.name,
                        format!(
                            "{} values, but {} has {}: zipped lists go together and need one length",
                            other.values.len(),
                            first.name,
                            first.values.len()
                        ),
                    ));
                }
            }
            zips.push(zipped);
        }
    }
    let swept: Vec<&Parameter> = cartesian.iter().chain(zips.iter().flatten()).collect();
    for (k, p) in swept.iter().enumerate() {
        if swept[..k].iter().any(|q| q.name == p.name) {
            return Err(p.written.place.error(
                p.written.section,
                &p.name,
                format!("'{}' is swept twice", p.name),
            ));
        }
    }
    // How many runs, before any is made: a sweep of a billion runs is refused here,
    // not after it has filled the memory.
    let count = cartesian
        .iter()
        .map(|p| p.values.len() as f64)
        .chain(zips.iter().map(|z| z[0].values.len() as f64))
        .product::<f64>();
    if count > MAX_RUNS as f64 {
        let w = swept.first().map_or(&sections[2], |p| p.written);
        return Err(w.place.error(
            w.section,
            "",
            format!(
                "the sweep makes {count:.0} runs; an experiment holds at most {MAX_RUNS}: \
                 split it into several"
            ),
        ));
    }
    // Rows: the cartesian product, last parameter fastest, then each zipped row of
    // each zip section.
    let mut rows: Vec<Vec<Cell>> = vec![vec![]];
    for p in &cartesian {
        rows = rows
            .into_iter()
            .flat_map(|row| {
                p.values.iter().map(move |v| {
                    let mut r = row.clone();
                    r.push((p.name.clone(), v.clone(), p.written));
                    r
                })
            })
            .collect();
    }
    for zipped in &zips {
        let len = zipped[0].values.len();
        rows = rows
            .into_iter()
            .flat_map(|row| {
                (0..len).map(move |i| {
                    let mut r = row.clone();
                    r.extend(
                        zipped
                            .iter()
                            .map(|p| (p.name.clone(), p.values[i].clone(), p.written)),
                    );
                    r
                })
            })
            .collect();
    }
    let mut runs = vec![];
    for row in rows {
        let all: Vec<Cell> = fixed
            .iter()
            .map(|p| (p.name.clone(), p.values[0].clone(), p.written))
            .chain(row.iter().cloned())
            .collect();
        let mut v = tree.clone();
        for (name, value, _) in &all {
            assert!(put(&mut v, name, value.clone()), "checked above");
        }
        // The value a complaint about `field` is most likely about, and where it is.
        let culprit = |field: &str| -> (&Written, String) {
            all.iter()
                .rev()
                .find(|(n, _, _)| field.contains(n.as_str()))
                .map_or((&sections[2], field.to_string()), |(n, _, w)| {
                    (*w, n.clone())
                })
        };
        let described = || describe(row.iter().map(|(n, x, _)| (n, x)));
        let mut config: PipelineConfig = serde_yaml::from_value(v).map_err(|e| {
            let why = e.to_string();
            let (w, name) = culprit(&why);
            w.place
                .error(w.section, &name, format!("run with {}: {why}", described()))
        })?;
        // Never serialised (it is no part of a key), so the tree lost the base's.
        config.impact.checkpoint_interval = config
            .impact
            .checkpoint_interval
            .or(base_config.impact.checkpoint_interval);
        validate::check(&config).map_err(|(field, message)| {
            let (w, name) = culprit(&field);
            w.place.error(
                w.section,
                &name,
                format!("run with {}: {field}: {message}", described()),
            )
        })?;
        runs.push(Run {
            case,
            values: row.into_iter().map(|(n, x, _)| (n, x)).collect(),
            config,
        });
    }
    Ok((swept.iter().map(|p| p.name.clone()).collect(), runs))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn a_swept_list_is_described_on_one_line() {
        let v: Value = serde_yaml::from_str("[8.0e-10, 1.2e-9]").unwrap();
        assert_eq!(plain(&v), "[8e-10, 1.2e-9]");
        assert_eq!(plain(&Value::from(500.0)), "500.0");
    }

    const BASE: &str = "geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 4, fluid_length: 2.0e-6, suspension_length: 4.0e-6, cross_section: 1.0e-6, phi: 0.3}\nimpact: {v0: 2000.0, t_end: 1.0e-9}\n";

    #[test]
    fn cartesian_times_zipped_rows_in_order() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "base.yaml", BASE);
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nset:\n  relax.p0: 0.0\nsweep:\n  geometry.phi: [0.1, 0.2]\n  geometry.seed: [1, 2, 3]\nzip:\n  impact.v0: [1000, 2000]\n  impact.t_end: [2.0e-9, 1.0e-9]\n",
        );
        let x = load_experiment(&e).unwrap();
        assert_eq!(x.runs.len(), 12);
        assert_eq!(
            x.parameters,
            ["geometry.phi", "geometry.seed", "impact.v0", "impact.t_end"]
        );
        let r = &x.runs[3];
        assert_eq!((r.config.geometry.phi, r.config.geometry.seed), (0.1, 2));
        assert_eq!((r.config.impact.v0, r.config.impact.t_end), (2000.0, 1e-9));
        assert_eq!(x.runs[11].config.geometry.phi, 0.2);
        assert_eq!(x.runs[0].config.impact.cfl, 0.3, "defaults stay filled in");
        // A field left out of the serialised defaults is sweepable all the same.
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nzip:\n  impact.scheme.kind: [contact, monaghan]\n  impact.scheme.alpha: [1.0, 0.5]\n",
        );
        let x = load_experiment(&e).unwrap();
        assert_eq!(
            x.runs[1].config.impact.scheme.kind,
            crate::config::params::SchemeKind::Monaghan
        );
        assert_eq!(x.runs[1].config.impact.scheme.alpha, 0.5);
    }

    /// The checkpoint interval never enters a key (it is left out of the serialised
    /// configuration), so it must be carried to the runs by hand: a study's runs
    /// checkpoint as their base says, or as the experiment sets.
    #[test]
    fn runs_checkpoint_as_their_base_or_the_experiment_says() {
        let dir = tempfile::tempdir().unwrap();
        write(
            dir.path(),
            "base.yaml",
            &BASE.replace(
                "t_end: 1.0e-9}",
                "t_end: 1.0e-9, checkpoint_interval: 2.5e-11}",
            ),
        );
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nsweep:\n  impact.v0: [1000.0, 2000.0]\n",
        );
        let x = load_experiment(&e).unwrap();
        for r in &x.runs {
            assert_eq!(r.config.impact.checkpoint_interval, Some(2.5e-11));
        }
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nset:\n  impact.checkpoint_interval: 1.0e-10\nsweep:\n  impact.v0: [1000.0, 2000.0]\n",
        );
        let x = load_experiment(&e).unwrap();
        for r in &x.runs {
            assert_eq!(r.config.impact.checkpoint_interval, Some(1e-10));
        }
    }

    #[test]
    fn cases_take_the_top_level_sweep_and_errors_name_their_case_line() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "base.yaml", BASE);
        write(
            dir.path(),
            "other.yaml",
            &BASE.replace("phi: 0.3", "phi: 0.2"),
        );
        let text = "cases:\n  - base: base.yaml\n    sweep:\n      geometry.particles_per_diameter: [4, 8]\n    errors: [l1_error_density]\n  - name: second\n    base: other.yaml\n    set: {relax.p0: 0.0}\n    sweep:\n      geometry.seed: [1, 2, 3]\nzip:\n  impact.v0: [1000, 2000]\nconvergence: {along: geometry.particles_per_diameter}\n";
        let e = write(dir.path(), "e.yaml", text);
        let x = load_experiment(&e).unwrap();
        let names: Vec<&str> = x.cases.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["base", "second"]);
        assert_eq!(x.cases[0].errors, ["l1_error_density"]);
        assert_eq!(x.runs.len(), 2 * 2 + 3 * 2);
        assert_eq!(
            x.parameters,
            [
                "geometry.particles_per_diameter",
                "impact.v0",
                "geometry.seed"
            ]
        );
        let r = &x.runs[7];
        assert_eq!(r.case, 1);
        assert_eq!(r.config.geometry.phi, 0.2);
        assert_eq!((r.config.geometry.seed, r.config.impact.v0), (2, 2000.0));
        assert!(r.value("geometry.particles_per_diameter").is_none());
        assert_eq!(
            x.convergence.unwrap().along,
            "geometry.particles_per_diameter"
        );
        // A bad value in the second case names that case and its own line.
        let e = write(
            dir.path(),
            "e.yaml",
            &text.replace(
                "seed: [1, 2, 3]",
                "seed: [1, 2, 3]\n      geometry.phi: [0.9]",
            ),
        );
        let err = load_experiment(&e).unwrap_err();
        assert_eq!(err.line, Some(11), "{err}");
        assert!(err.to_string().contains("case second"), "{err}");
        let e = write(
            dir.path(),
            "e.yaml",
            &text.replace(
                "along: geometry.particles_per_diameter",
                "along: geometry.phi",
            ),
        );
        let err = load_experiment(&e).unwrap_err();
        assert!(err.to_string().contains("not a swept parameter"), "{err}");
        let e = write(dir.path(), "e.yaml", "sweep: {geometry.phi: [0.1]}\n");
        assert!(
            load_experiment(&e)
                .unwrap_err()
                .to_string()
                .contains("names a base pipeline")
        );
    }

    #[test]
    fn unknown_parameter_and_impossible_value_name_line_and_path() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "base.yaml", BASE);
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nsweep:\n  geometry.phi: [0.1]\n  impact.speed: [1, 2]\n",
        );
        let err = load_experiment(&e).unwrap_err();
        assert_eq!(err.line, Some(4), "{err}");
        assert!(
            err.to_string().contains("unknown parameter 'impact.speed'"),
            "{err}"
        );
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nsweep:\n  geometry.phi: [0.3, 0.9]\n",
        );
        let err = load_experiment(&e).unwrap_err();
        assert_eq!(err.line, Some(3), "{err}");
        assert!(err.to_string().contains("geometry.phi = 0.9"), "{err}");
        let e = write(
            dir.path(),
            "e.yaml",
            "base: base.yaml\nzip:\n  impact.v0: [1, 2]\n  impact.t_end: [1.0e-9]\n",
        );
        assert!(
            load_experiment(&e)
                .unwrap_err()
                .to_string()
                .contains("one length")
        );
    }
}
