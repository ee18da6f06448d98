//! What the cache holds for a pipeline or experiment, read and tidied: `status` (each
//! stage's [`StageState`]), `show` (an artifact's manifest and scalar results) and
//! `gc` (remove what no given file refers to). The command line only parses their
//! arguments and maps a [`Failure`].

use super::pipelines::{Failure, bad, failed, lease, load_pipeline, pipeline_of};
use super::stage_state::StageState;
use crate::config;
use crate::engine::key::Key;
use crate::engine::store::{Lookup, Store};
use std::path::{Path, PathBuf};

/// The shortest key prefix `show` takes (as git takes a short hash); no stage name is
/// all hexadecimal digits, so the two never mix.
const MIN_KEY_PREFIX: usize = 4;

/// Each stage's state in the cache `artifacts`, a line each (or JSON): of the pipeline
/// `file`, or of every run of the experiment `file`, each run under its name.
pub fn status(file: &Path, artifacts: &Path, json: bool) -> Result<(), Failure> {
    let text = config::read(file).map_err(|e| bad(e.to_string()))?;
    let store = Store::open_read_only(artifacts);
    if !config::experiment::is_experiment(&text) {
        let (_, p, keys) = load_pipeline(file)?;
        let states = stage_states(&store, &p, &keys, true);
        if json {
            out!(
                "{}",
                serde_json::to_string_pretty(&states_json(&states)).expect("json")
            );
        } else {
            for (name, key, state) in &states {
                out!("{}", state.line(name, key));
            }
        }
        return Ok(());
    }
    let exp = config::experiment::load_experiment(file).map_err(|e| bad(e.to_string()))?;
    let mut runs = vec![];
    for (k, r) in exp.runs.iter().enumerate() {
        let (p, keys) = pipeline_of(&r.config)?;
        runs.push((k + 1, r.describe(), stage_states(&store, &p, &keys, false)));
    }
    if json {
        let rows: Vec<serde_json::Value> = runs
            .iter()
            .map(|(k, what, states)| {
                serde_json::json!({"run": k, "values": what, "stages": states_json(states)})
            })
            .collect();
        out!("{}", serde_json::to_string_pretty(&rows).expect("json"));
    } else {
        for (k, what, states) in &runs {
            out!("run {k}: {what}");
            for (name, key, state) in states {
                out!("  {}", state.line(name, key));
            }
        }
    }
    Ok(())
}

/// Each stage of a pipeline with its key and its state in `store` (see
/// [`StageState::of`] for `stale_against_latest`).
fn stage_states(
    store: &Store,
    p: &crate::engine::runner::Pipeline,
    keys: &[Key],
    stale_against_latest: bool,
) -> Vec<(String, Key, StageState)> {
    p.stages
        .iter()
        .zip(keys)
        .map(|(s, k)| {
            let state = StageState::of(store, s.as_ref(), k, stale_against_latest);
            (s.name().to_string(), k.clone(), state)
        })
        .collect()
}

/// The rows of `status --json` for one pipeline.
fn states_json(states: &[(String, Key, StageState)]) -> Vec<serde_json::Value> {
    states
        .iter()
        .map(|(name, key, state)| state.json(name, key))
        .collect()
}

/// Find an artifact by stage name (through the pipeline), by key or by a key's first
/// [`MIN_KEY_PREFIX`] or more digits, and print its manifest and global attributes (or
/// JSON).
pub fn show(what: &str, pipeline: &Path, artifacts: &Path, json: bool) -> Result<(), Failure> {
    let store = Store::open_read_only(artifacts);
    let hex = what.chars().all(|c| c.is_ascii_hexdigit());
    let (stage, key) = if hex && what.len() == 64 {
        let stage = store
            .stage_holding(&Key(what.to_string()))
            .map_err(|e| bad(format!("{}: {e}", artifacts.display())))?
            .ok_or_else(|| {
                bad(format!(
                    "no artifact with key {what} in {}",
                    artifacts.display()
                ))
            })?;
        (stage, Key(what.to_string()))
    } else if hex && (MIN_KEY_PREFIX..64).contains(&what.len()) {
        let found = store
            .keys_with_prefix(&what.to_ascii_lowercase())
            .map_err(|e| bad(format!("{}: {e}", artifacts.display())))?;
        match found.as_slice() {
            [one] => one.clone(),
            [] => {
                return Err(bad(format!(
                    "no published artifact in {} has a key starting with {what}",
                    artifacts.display()
                )));
            }
            many => {
                let list: Vec<String> = many.iter().map(|(s, k)| format!("{s} {}", k.0)).collect();
                return Err(bad(format!(
                    "the key prefix {what} is ambiguous in {}: {}",
                    artifacts.display(),
                    list.join(", ")
                )));
            }
        }
    } else {
        let (_, p, keys) = load_pipeline(pipeline)?;
        let k = p
            .stages
            .iter()
            .position(|s| s.name() == what)
            .ok_or_else(|| {
                bad(format!(
                    "'{what}' is neither a stage of {} nor a key (a key may be shortened \
                     to {MIN_KEY_PREFIX} or more digits)",
                    pipeline.display()
                ))
            })?;
        (what.to_string(), keys[k].clone())
    };
    let manifest = match store.lookup(&stage, &key) {
        Lookup::Valid(m) => *m,
        Lookup::Corrupt(why) => return Err(failed(format!("{stage} {key}: corrupt: {why}"))),
        Lookup::Missing => return Err(failed(format!("{stage} {key}: not computed yet"))),
    };
    let output = store.artifact_dir(&stage, &key).join(&manifest.output);
    if json {
        let mut attrs = crate::io::netcdf_file::global_attributes_json(&output).map_err(failed)?;
        if let Some(serde_json::Value::String(yaml)) = attrs.get("parameters")
            && let Ok(object) = serde_yaml::from_str::<serde_json::Value>(yaml)
        {
            attrs.insert("parameters".into(), object);
        }
        // The file's scalar results as numbers (null where not measured).
        let results: serde_json::Map<String, serde_json::Value> =
            crate::io::netcdf_file::scalar_variables(&output)
                .map_err(failed)?
                .into_iter()
                .map(|(name, v)| (name, serde_json::json!(v.is_finite().then_some(v))))
                .collect();
        let doc = serde_json::json!({
            "stage": stage,
            "key": key.0,
            "output": output,
            "manifest": manifest_json(&manifest),
            "attributes": attrs,
            "results": results,
        });
        out!("{}", serde_json::to_string_pretty(&doc).expect("json"));
    } else {
        let attrs = crate::io::netcdf_file::global_attributes(&output).map_err(failed)?;
        out!("{stage} {key}\noutput {}", output.display());
        out!(
            "computed {:.1} s on {}, finished {}",
            manifest.finished - manifest.started,
            manifest.host,
            iso_8601(manifest.finished)
        );
        out!(
            "by mesoshock {} (commit {}){}",
            manifest.program_version,
            manifest.git_commit,
            if manifest.command.is_empty() {
                String::new()
            } else {
                format!(": {}", manifest.command.join(" "))
            }
        );
        for (k, v) in attrs {
            if k != "parameters" {
                out!("{k}: {v}");
            }
        }
        for s in crate::io::netcdf_file::scalar_results(&output).map_err(failed)? {
            let mut line = format!("{} = {}", s.name, s.value);
            if s.units != "1" && !s.units.is_empty() {
                line += &format!(" {}", s.units);
            }
            if let Some(c) = &s.comment {
                line += &format!("  ({c})");
            }
            out!("{line}");
        }
        out!("parameters: {}", manifest.params);
    }
    Ok(())
}

/// A manifest as JSON for a reader: its parameters as an object (not the canonical
/// text that was hashed), and its times in ISO 8601 (UTC) beside the epoch seconds.
fn manifest_json(m: &crate::engine::store::Manifest) -> serde_json::Value {
    let mut doc = serde_json::to_value(m).expect("a manifest is JSON");
    if let Ok(params) = serde_json::from_str::<serde_json::Value>(&m.params) {
        doc["params"] = params;
    }
    doc["started_utc"] = serde_json::json!(iso_8601(m.started));
    doc["finished_utc"] = serde_json::json!(iso_8601(m.finished));
    doc
}

/// Seconds since the Unix epoch as an ISO 8601 time in UTC, to the millisecond.
fn iso_8601(epoch_seconds: f64) -> String {
    let t = std::time::UNIX_EPOCH + std::time::Duration::from_secs_f64(epoch_seconds.max(0.0));
    humantime::format_rfc3339_millis(t).to_string()
}

/// Remove every artifact (and set-aside copy) whose key no given pipeline uses, in a
/// marked cache only, never through a link, never of a key a run holds now.
/// Unfinished folders of unused keys go too; those of used keys stay, to be resumed.
pub fn gc(pipelines: &[PathBuf], artifacts: &Path, dry_run: bool) -> Result<(), Failure> {
    let mut keep = std::collections::HashSet::new();
    for p in pipelines {
        let text = config::read(p).map_err(|e| bad(e.to_string()))?;
        let configs = if crate::config::experiment::is_experiment(&text) {
            crate::config::experiment::load_experiment(p)
                .map_err(|e| bad(e.to_string()))?
                .runs
                .into_iter()
                .map(|r| r.config)
                .collect()
        } else {
            vec![config::load(p).map_err(|e| bad(e.to_string()))?]
        };
        for c in &configs {
            for k in pipeline_of(c)?.1 {
                keep.insert(k.0);
            }
        }
    }
    let c = crate::engine::gc::collect(artifacts, &keep, dry_run, lease()?).map_err(bad)?;
    for (path, why) in &c.kept {
        out!("keeping {}: {why}", path.display());
    }
    for path in &c.removed {
        out!(
            "{} {}",
            if dry_run { "would remove" } else { "removed" },
            path.display()
        );
    }
    out!(
        "{} entries {}",
        c.removed.len(),
        if dry_run {
            "would be removed"
        } else {
            "removed"
        }
    );
    Ok(())
}
