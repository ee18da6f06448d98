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

use super::{ConfigError, PipelineConfig, locate, validate};
use serde::Deserialize;
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

/// The experiment file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    base: PathBuf,
    #[serde(default)]
    set: Mapping,
    #[serde(default)]
    sweep: Mapping,
    #[serde(default)]
    zip: Mapping,
}

/// One run of a study: the values it sets and the checked configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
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
    /// The base pipeline file, resolved.
    pub base: PathBuf,
    /// Swept parameter paths, cartesian ones first, then zipped ones.
    pub parameters: Vec<String>,
    /// Every run, in sweep order (the last cartesian parameter varies fastest).
    pub runs: Vec<Run>,
}

/// Whether YAML text is an experiment (it names a base) rather than a pipeline.
pub fn is_experiment(text: &str) -> bool {
    serde_yaml::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("base").cloned())
        .is_some()
}

fn error(file: &Path, text: &str, section: &str, key: &str, message: String) -> ConfigError {
    let line = locate::line_of(text, section).map(|start| {
        text.lines()
            .enumerate()
            .skip(start)
            .find(|(_, l)| l.trim_start().starts_with(&format!("{key}:")))
            .map_or(start, |(k, _)| k + 1)
    });
    ConfigError {
        file: file.to_path_buf(),
        line,
        column: None,
        field: format!("{section}.{key}"),
        message,
    }
}

/// The value at dotted `path` of `v`; None if some part is not there.
fn at<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(v, |v, part| v.get(part))
}

/// The value at dotted `path` of `v`, mutably; None if some part is not there.
fn slot<'a>(v: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    path.split('.').try_fold(v, |v, part| v.get_mut(part))
}

/// Read and expand an experiment file.
pub fn load_experiment(path: &Path) -> Result<Experiment, ConfigError> {
    let text = super::read(path)?;
    let file: ExperimentFile =
        serde_yaml::from_str(&text).map_err(|e| super::yaml_error(path, e))?;
    let base = path.parent().unwrap_or(Path::new(".")).join(&file.base);
    let base_config = super::load(&base)?;
    // The full parameter tree, defaults filled in: every sweepable path is a leaf of it.
    let tree =
        serde_yaml::to_value(&base_config).map_err(|e| ConfigError::whole(path, e.to_string()))?;
    let key_of = |section: &str, k: &Value| -> Result<String, ConfigError> {
        let name = k
            .as_str()
            .ok_or_else(|| {
                error(
                    path,
                    &text,
                    section,
                    "",
                    format!("parameter {k:?} is not a dotted path"),
                )
            })?
            .to_string();
        match at(&tree, &name) {
            Some(v) if !v.is_mapping() => Ok(name),
            Some(_) => Err(error(
                path,
                &text,
                section,
                &name,
                format!("'{name}' is a section, not a parameter"),
            )),
            None => Err(error(
                path,
                &text,
                section,
                &name,
                format!("unknown parameter '{name}' (not in {})", base.display()),
            )),
        }
    };
    let list = |section: &str, name: &str, v: &Value| -> Result<Vec<Value>, ConfigError> {
        match v {
            Value::Sequence(s) if !s.is_empty() => Ok(s.clone()),
            _ => Err(error(
                path,
                &text,
                section,
                name,
                "give a non-empty list of values".into(),
            )),
        }
    };
    let mut fixed = vec![];
    for (k, v) in &file.set {
        fixed.push((key_of("set", k)?, v.clone()));
    }
    let mut cartesian = vec![];
    for (k, v) in &file.sweep {
        let name = key_of("sweep", k)?;
        cartesian.push((name.clone(), list("sweep", &name, v)?));
    }
    let mut zipped = vec![];
    for (k, v) in &file.zip {
        let name = key_of("zip", k)?;
        zipped.push((name.clone(), list("zip", &name, v)?));
    }
    if let Some((first, values)) = zipped.first() {
        for (name, other) in &zipped[1..] {
            if other.len() != values.len() {
                return Err(error(
                    path,
                    &text,
                    "zip",
                    name,
                    format!(
                        "{} values, but {first} has {}: zipped lists go together and need one length",
                        other.len(),
                        values.len()
                    ),
                ));
            }
        }
    }
    // Rows: the cartesian product, last parameter fastest, then each zipped row.
    let mut rows: Vec<Vec<(String, Value, &str)>> = vec![vec![]];
    for (name, values) in &cartesian {
        rows = rows
            .into_iter()
            .flat_map(|row| {
                values.iter().map(move |v| {
                    let mut r = row.clone();
                    r.push((name.clone(), v.clone(), "sweep"));
                    r
                })
            })
            .collect();
    }
    if let Some((_, first)) = zipped.first() {
        rows = rows
            .into_iter()
            .flat_map(|row| {
                let zipped = &zipped;
                (0..first.len()).map(move |i| {
                    let mut r = row.clone();
                    r.extend(
                        zipped
                            .iter()
                            .map(|(n, vs)| (n.clone(), vs[i].clone(), "zip")),
                    );
                    r
                })
            })
            .collect();
    }
    let mut runs = vec![];
    for row in rows {
        let all: Vec<(String, Value, &str)> = fixed
            .iter()
            .map(|(n, x)| (n.clone(), x.clone(), "set"))
            .chain(row.iter().cloned())
            .collect();
        let mut v = tree.clone();
        for (name, value, _) in &all {
            *slot(&mut v, name).expect("checked above") = value.clone();
        }
        // The value a complaint about `field` is most likely about, and its section.
        let culprit = |field: &str| -> (&str, String) {
            all.iter()
                .find(|(n, _, _)| field.contains(n.as_str()))
                .map_or(("sweep", field.to_string()), |(n, _, s)| (*s, n.clone()))
        };
        let described = row
            .iter()
            .map(|(n, x, _)| {
                let x = serde_yaml::to_string(x).unwrap_or_default();
                format!("{n} = {}", x.trim())
            })
            .collect::<Vec<_>>()
            .join(", ");
        let config: PipelineConfig = serde_yaml::from_value(v).map_err(|e| {
            let why = e.to_string();
            let (section, name) = culprit(&why);
            error(
                path,
                &text,
                section,
                &name,
                format!("run with {described}: {why}"),
            )
        })?;
        validate::check(&config).map_err(|(field, message)| {
            let (section, name) = culprit(&field);
            error(
                path,
                &text,
                section,
                &name,
                format!("run with {described}: {field}: {message}"),
            )
        })?;
        runs.push(Run {
            values: row.into_iter().map(|(n, x, _)| (n, x)).collect(),
            config,
        });
    }
    Ok(Experiment {
        file: path.to_path_buf(),
        base,
        parameters: cartesian
            .iter()
            .chain(&zipped)
            .map(|(n, _)| n.clone())
            .collect(),
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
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
