//! What the cache holds for a pipeline or experiment, read and tidied: `status` (each
//! stage's state: cached, partial, missing or stale, and what changed), `show` (an
//! artifact's manifest and scalar results) and `gc` (remove what no given file refers
//! to). The command line only parses their arguments and maps a [`Failure`].

use super::pipelines::{Failure, bad, lease, load_pipeline, pipeline_of};
use crate::config;
use crate::engine::key::Key;
use crate::engine::store::{Lookup, Store};
use std::path::{Path, PathBuf};

/// The shortest key prefix `show` takes (as git takes a short hash); no stage name is
/// all hexadecimal digits, so the two never mix.
const MIN_KEY_PREFIX: usize = 4;

/// Each stage of `pipeline`'s state in the cache `artifacts`, a line each (or JSON).
pub fn status(pipeline: &Path, artifacts: &Path, json: bool) -> Result<(), Failure> {
    let (_, p, keys) = load_pipeline(pipeline)?;
    let store = Store::open_read_only(artifacts);
    let mut rows = Vec::new();
    for (s, k) in p.stages.iter().zip(&keys) {
        let state = match store.lookup(s.name(), k) {
            Lookup::Valid(_) => "cached".to_string(),
            Lookup::Corrupt(why) => format!("corrupt: {why}"),
            Lookup::Missing if store.partial_dir(s.name(), k).exists() => {
                "partial (resumable)".to_string()
            }
            Lookup::Missing => "missing".to_string(),
        };
        let mut row = serde_json::json!({"stage": s.name(), "key": k.0, "state": state});
        if state == "missing" {
            let current = crate::engine::canon::canonical(&s.params()).unwrap_or_default();
            if let Some(changed) = store.changed_since_latest(s.name(), &current) {
                row["changed"] = serde_json::json!(changed);
            }
        }
        rows.push(row);
    }
    if json {
        out!("{}", serde_json::to_string_pretty(&rows).expect("json"));
    } else {
        for r in &rows {
            if let Some(changed) = r.get("changed").and_then(|c| c.as_array()) {
                let what = if changed.is_empty() {
                    "an input changed".to_string()
                } else {
                    let items: Vec<&str> = changed.iter().filter_map(|c| c.as_str()).collect();
                    items.join(", ")
                };
                out!("{:<10} stale    {what}", r["stage"].as_str().unwrap_or(""));
                continue;
            }
            out!(
                "{:<10} {:<9} {}",
                r["stage"].as_str().unwrap_or(""),
                r["state"].as_str().unwrap_or(""),
                r["key"].as_str().unwrap_or("")
            );
        }
    }
    Ok(())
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
        Lookup::Valid(m) => m,
        Lookup::Corrupt(why) => return Err(bad(format!("{stage} {key}: corrupt: {why}"))),
        Lookup::Missing => return Err(bad(format!("{stage} {key}: not computed yet"))),
    };
    let output = store.artifact_dir(&stage, &key).join(&manifest.output);
    let attrs = crate::io::netcdf_file::global_attributes(&output).map_err(bad)?;
    if json {
        let attrs: serde_json::Map<String, serde_json::Value> = attrs
            .into_iter()
            .map(|(k, v)| (k, serde_json::Value::String(v)))
            .collect();
        let doc = serde_json::json!({"manifest": manifest, "output": output, "attributes": attrs});
        out!("{}", serde_json::to_string_pretty(&doc).expect("json"));
    } else {
        out!("{stage} {key}\noutput {}", output.display());
        out!(
            "computed {:.1} s on {}",
            manifest.finished - manifest.started,
            manifest.host
        );
        for (k, v) in attrs {
            if k != "parameters" {
                out!("{k}: {v}");
            }
        }
        out!("parameters: {}", manifest.params);
    }
    Ok(())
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
