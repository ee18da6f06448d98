//! Runs a pipeline: for each stage in order, compute its key, use the cached artifact
//! if it is intact, else take the key's lock, compute into the unfinished folder
//! (resuming from whatever checkpoints the stage left there) and publish.

use super::key::{Key, stage_key};
use super::lock::{self, Lease, host_name};
use super::stage::{Breakdown, Stage, StageContext, StageError};
use super::store::{Lookup, Manifest, Store, hash_file};
use std::collections::HashMap;
use std::fs;
use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

/// A pipeline: stages in an order where every input comes before its reader.
pub struct Pipeline {
    /// The stages.
    pub stages: Vec<Box<dyn Stage>>,
}

/// How one stage's artifact was obtained.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Read from the cache.
    Cached,
    /// Computed now.
    Computed,
    /// The cached artifact was corrupt (reason); set aside and computed again.
    Recomputed(String),
}

/// One stage's result.
#[derive(Clone, Debug)]
pub struct StageReport {
    /// Stage name.
    pub stage: String,
    /// Its key.
    pub key: Key,
    /// What happened.
    pub outcome: Outcome,
    /// Path of its output file.
    pub output: PathBuf,
}

/// Run options that never enter a key.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Stages to compute again even if cached.
    pub force: Vec<String>,
    /// Stop after this stage.
    pub until: Option<String>,
    /// Threads for the stages.
    pub threads: usize,
    /// The lease of the key locks.
    pub lease: Lease,
}

/// An engine failure: which stage, and why.
#[derive(Debug)]
pub struct EngineError {
    /// The stage ("" for the pipeline itself).
    pub stage: String,
    /// What went wrong.
    pub message: String,
    /// Where the stage's computation broke down, if that is what went wrong (the
    /// message says the same in words).
    pub breakdown: Option<Box<Breakdown>>,
}

impl std::fmt::Display for EngineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.stage.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "stage {}: {}", self.stage, self.message)
        }
    }
}

impl std::error::Error for EngineError {}

fn err(stage: &str, message: impl Into<String>) -> EngineError {
    EngineError {
        stage: stage.to_string(),
        message: message.into(),
        breakdown: None,
    }
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

impl Pipeline {
    /// The key of every stage, in order; fails on an unknown input or bad parameters.
    pub fn keys(&self) -> Result<Vec<Key>, EngineError> {
        let mut keys: HashMap<String, Key> = HashMap::new();
        let mut out = Vec::new();
        for s in &self.stages {
            let inputs = s
                .inputs()
                .iter()
                .map(|name| {
                    keys.get(name).cloned().ok_or_else(|| {
                        err(s.name(), format!("input '{name}' is not an earlier stage"))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            let key = stage_key(s.name(), s.version(), &s.params(), &inputs)
                .map_err(|e| err(s.name(), format!("parameters: {e}")))?;
            keys.insert(s.name().to_string(), key.clone());
            out.push(key);
        }
        Ok(out)
    }

    /// That `until` and every `force` name a stage of this pipeline; else which does
    /// not, with the stages there are. Checked before anything is opened or computed.
    pub fn check_stage_names(&self, until: Option<&str>, force: &[String]) -> Result<(), String> {
        let flagged = until
            .map(|u| ("--until", u))
            .into_iter()
            .chain(force.iter().map(|f| ("--force", f.as_str())));
        for (flag, name) in flagged {
            if !self.stages.iter().any(|s| s.name() == name) {
                let names: Vec<&str> = self.stages.iter().map(|s| s.name()).collect();
                return Err(format!(
                    "{flag} {name}: no such stage (the stages: {})",
                    names.join(", ")
                ));
            }
        }
        Ok(())
    }

    /// Run every stage (up to `until`), computing only what the cache lacks.
    /// `progress` hears one line per event (cached, waiting for a lock, computing).
    pub fn run(
        &self,
        store: &Store,
        options: &RunOptions,
        mut progress: impl FnMut(&str),
    ) -> Result<Vec<StageReport>, EngineError> {
        self.check_stage_names(options.until.as_deref(), &options.force)
            .map_err(|m| err("", m))?;
        let keys = self.keys()?;
        // Each finished stage's output and key, for the stages that read it.
        let mut done: HashMap<String, (PathBuf, Key)> = HashMap::new();
        let mut reports = Vec::new();
        // Every key this run reads or computes stays pinned until the run ends, so gc
        // cannot remove an input a later stage still has to read.
        let mut pins = Vec::new();
        for (s, key) in self.stages.iter().zip(&keys) {
            let name = s.name();
            let folder = store.root().join(name);
            fs::create_dir_all(&folder).map_err(|e| err(name, e.to_string()))?;
            pins.push(
                lock::pin(&folder, &key.0, options.lease).map_err(|e| err(name, e.to_string()))?,
            );
            let forced = options.force.iter().any(|f| f == name);
            let report = self.obtain(
                store,
                s.as_ref(),
                key,
                forced,
                &done,
                options,
                &mut progress,
            )?;
            done.insert(name.to_string(), (report.output.clone(), key.clone()));
            reports.push(report);
            if options.until.as_deref() == Some(name) {
                break;
            }
        }
        Ok(reports)
    }

    #[allow(clippy::too_many_arguments)]
    fn obtain(
        &self,
        store: &Store,
        s: &dyn Stage,
        key: &Key,
        forced: bool,
        done: &HashMap<String, (PathBuf, Key)>,
        options: &RunOptions,
        progress: &mut impl FnMut(&str),
    ) -> Result<StageReport, EngineError> {
        let name = s.name();
        let io = |e: std::io::Error| err(name, e.to_string());
        let report = |outcome, m: &Manifest| StageReport {
            stage: name.to_string(),
            key: key.clone(),
            outcome,
            output: store.artifact_dir(name, key).join(&m.output),
        };
        let mut corrupt = None;
        if !forced {
            match store.lookup(name, key) {
                Lookup::Valid(m) => {
                    progress(&format!("{name}: cached ({key})"));
                    return Ok(report(Outcome::Cached, &m));
                }
                Lookup::Corrupt(why) => {
                    progress(&format!("{name}: cached artifact is corrupt: {why}"));
                    corrupt = Some(why);
                }
                Lookup::Missing => {}
            }
        }
        fs::create_dir_all(store.root().join(name)).map_err(io)?;
        let said = std::cell::RefCell::new(&mut *progress);
        let lock = lock::acquire(
            &store.lock_path(name, key),
            options.lease,
            |w| {
                (said.borrow_mut())(&format!(
                    "{name}: waiting for {w}, which is computing {key}"
                ))
            },
            |why| (said.borrow_mut())(&format!("{name}: {why}")),
        )
        .map_err(io)?;
        // Look again under the lock: another run may have published (or repaired) it.
        let mut replaced = None;
        match store.lookup(name, key) {
            Lookup::Valid(m) if !forced => {
                progress(&format!("{name}: computed by another run ({key})"));
                return Ok(report(Outcome::Cached, &m));
            }
            Lookup::Valid(_) => {
                replaced = Some(store.set_aside(name, key, "replaced").map_err(io)?)
            }
            Lookup::Corrupt(why) => {
                let aside = store.set_aside(name, key, "corrupt").map_err(io)?;
                progress(&format!(
                    "{name}: corrupt artifact moved to {}",
                    aside.display()
                ));
                corrupt = Some(why);
            }
            Lookup::Missing => {}
        }
        let partial = store.partial_dir(name, key);
        fs::create_dir_all(&partial).map_err(io)?;
        // keys() checked that every input is an earlier stage.
        let (inputs, input_keys): (Vec<PathBuf>, Vec<String>) = s
            .inputs()
            .iter()
            .map(|i| (done[i].0.clone(), done[i].1.0.clone()))
            .unzip();
        let ctx = StageContext {
            work_dir: &partial,
            inputs,
            threads: options.threads,
            key: &key.0,
        };
        progress(&format!("{name}: computing {key}"));
        let started = now();
        s.run_checked(&ctx).map_err(|e| match e {
            StageError::Failed(m) => err(name, m),
            StageError::Breakdown(b) => EngineError {
                breakdown: Some(Box::new(b.clone())),
                ..err(name, b.message)
            },
        })?;
        let output = ctx.output_path(s);
        let (hash, bytes) = hash_file(&output)
            .map_err(|e| err(name, format!("no output {}: {e}", output.display())))?;
        // Only the output and the manifest are published; checkpoints go.
        for entry in fs::read_dir(&partial).map_err(io)? {
            let path = entry.map_err(io)?.path();
            if path != output {
                if path.is_dir() {
                    fs::remove_dir_all(&path).map_err(io)?;
                } else {
                    fs::remove_file(&path).map_err(io)?;
                }
            }
        }
        if lock.lost() {
            return Err(err(
                name,
                format!(
                    "another run took over the lock of {key} while this one computed (it \
                     went unrenewed past its lease); this result is not published"
                ),
            ));
        }
        let manifest = Manifest {
            stage: name.to_string(),
            key: key.0.clone(),
            version: s.version(),
            params: super::canon::canonical(&s.params()).map_err(|e| err(name, e))?,
            inputs: input_keys,
            program_version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: env!("MESOSHOCK_GIT_COMMIT").to_string(),
            command: std::env::args().collect(),
            output: s.output_name().to_string(),
            output_blake3: hash,
            output_bytes: bytes,
            started,
            finished: now(),
            host: host_name(),
        };
        store.publish(name, key, &manifest).map_err(io)?;
        if let Some(old) = replaced {
            // Forced recomputation published; the old copy has served its purpose.
            fs::remove_dir_all(old).map_err(io)?;
        }
        let outcome = match corrupt {
            Some(why) => Outcome::Recomputed(why),
            None => Outcome::Computed,
        };
        Ok(report(outcome, &manifest))
    }
}
