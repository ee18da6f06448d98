//! One pipeline through the cache, as every command runs it: load and key it, estimate
//! its cost and refuse what cannot fit the machine, size the thread pool, open the
//! store, find a stage's cached output or recorded breakdown, record a breakdown. And
//! the [`Failure`] every command returns, whose kind is its exit code.

use crate::config;
use crate::engine::key::Key;
use crate::engine::lock::Lease;
use crate::engine::runner::{EngineError, Pipeline};
use crate::engine::stage::Breakdown;
use crate::engine::store::{Lookup, Store};
use crate::stages::registry;
use std::path::{Path, PathBuf};

/// What a run may take of the machine (see [`crate::resources`]), as asked for.
#[derive(Debug, Clone, Copy, Default)]
pub struct LimitRequest {
    /// Run even what the estimate says exceeds the machine's memory or disk.
    pub ignore_limits: bool,
    /// The memory a run may use, GB (default: what the machine has available).
    pub max_memory: Option<f64>,
    /// The disk the cache may take, GB (default: the free space where it is).
    pub max_disk: Option<f64>,
}

impl LimitRequest {
    /// The limits for a cache at `artifacts`; a limit that is not a positive number is
    /// bad input.
    pub fn limits(&self, artifacts: &Path) -> Result<crate::resources::Limits, Failure> {
        for (flag, v) in [
            ("--max-memory", self.max_memory),
            ("--max-disk", self.max_disk),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(bad(format!("{flag} {v}: give a positive number of GB")));
            }
        }
        Ok(crate::resources::Limits::of_machine(
            artifacts,
            self.max_memory,
            self.max_disk,
        ))
    }
}

/// The estimate of pipeline `cfg` (file `file`), refused if it is degenerate or
/// exceeds `limits` (unless they are to be ignored, when it is only said).
pub fn guarded_estimate(
    cfg: &config::PipelineConfig,
    file: &Path,
    threads: usize,
    limits: &crate::resources::Limits,
    ignore: bool,
) -> Result<crate::estimate::Estimate, Failure> {
    use crate::resources::{Refusal, check_run};
    let e = crate::estimate::estimate(cfg, threads)
        .map_err(|m| bad(format!("{}: {m}", file.display())))?;
    match check_run(&e, limits) {
        Ok(()) => Ok(e),
        Err(Refusal::TooLarge(m)) if ignore => {
            note!("{}: {m}; going on (--ignore-limits)", file.display());
            Ok(e)
        }
        Err(r) => Err(bad(format!("{}: {r}", file.display()))),
    }
}

/// The threads a command may use: 1 to four times the cores (more only slows a run,
/// and each costs a stack).
pub fn threads_or_cores(threads: Option<usize>) -> Result<usize, Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match threads {
        None => Ok(cores),
        Some(0) => Err(bad("--threads 0: give at least one thread")),
        Some(t) if t > 4 * cores => Err(bad(format!(
            "--threads {t}: more than four times this machine's {cores} cores cannot make a \
             run faster"
        ))),
        Some(t) => Ok(t),
    }
}

/// Why a command could not do what it was asked; each kind is one exit code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// Bad input (exit 2): a configuration error, a bad argument, a request that cannot
    /// fit the machine; nothing was run.
    BadInput(String),
    /// A stage failed, or one is missing from the cache (exit 1).
    Failed(String),
}

impl Failure {
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self {
            Failure::BadInput(_) => 2,
            Failure::Failed(_) => 1,
        }
    }

    /// What to tell the user.
    pub fn message(&self) -> &str {
        match self {
            Failure::BadInput(m) | Failure::Failed(m) => m,
        }
    }

    /// The same failure, its message prefixed by `what`.
    pub fn within(self, what: &str) -> Self {
        match self {
            Failure::BadInput(m) => Failure::BadInput(format!("{what}: {m}")),
            Failure::Failed(m) => Failure::Failed(format!("{what}: {m}")),
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

/// Bad input (exit 2).
pub fn bad(message: impl Into<String>) -> Failure {
    Failure::BadInput(message.into())
}

/// A stage failure, or a stage missing from the cache (exit 1).
pub fn failed(message: String) -> Failure {
    Failure::Failed(message)
}

/// The failure of a pipeline run: bad input when it names no stage (the pipeline
/// could not start), else that stage's failure.
pub fn run_failure(e: &EngineError) -> Failure {
    if e.stage.is_empty() {
        bad(e.to_string())
    } else {
        failed(e.to_string())
    }
}

/// The output file and key of stage `name` of pipeline `p` (keys `keys`) in the cache,
/// checked; an error naming the stage if it is missing or corrupt. Computes nothing.
pub fn cached_output(
    store: &Store,
    p: &Pipeline,
    keys: &[Key],
    name: &str,
) -> Result<(PathBuf, Key), String> {
    let k = p
        .stages
        .iter()
        .position(|s| s.name() == name)
        .map(|i| &keys[i])
        .ok_or_else(|| format!("the pipeline has no stage {name}"))?;
    match store.lookup(name, k) {
        Lookup::Valid(m) => Ok((store.artifact_dir(name, k).join(&m.output), k.clone())),
        Lookup::Corrupt(why) => Err(format!(
            "stage {name} ({k}) is corrupt: {why}; run it again"
        )),
        Lookup::Missing => Err(format!(
            "stage {name} ({k}) is not in the cache {}: run the pipeline first",
            store.root().display()
        )),
    }
}

/// The stages of pipeline `p` (keys `keys`) the cache lacks, in order: those with no
/// valid artifact (a corrupt one counts as lacking).
pub fn lacking_stages<'p>(store: &Store, p: &'p Pipeline, keys: &[Key]) -> Vec<&'p str> {
    p.stages
        .iter()
        .zip(keys)
        .filter(|(s, k)| !matches!(store.lookup(s.name(), k), Lookup::Valid(_)))
        .map(|(s, _)| s.name())
        .collect()
}

/// The first stage of pipeline `p` (keys `keys`) with a failure record in the cache:
/// its name, the record's path and the breakdown it holds.
pub fn recorded_failure(
    store: &Store,
    p: &Pipeline,
    keys: &[Key],
) -> Option<(String, PathBuf, Breakdown)> {
    p.stages.iter().zip(keys).find_map(|(s, key)| {
        store
            .recorded_failure(s.name(), key)
            .map(|b| (s.name().to_string(), store.failure_path(s.name(), key), b))
    })
}

/// Record that stage `stage` of pipeline `p` broke down, as the result of that run
/// (a rerun reads it back instead of computing again); the record's path. The
/// unfinished folder of the stage has served and is removed.
pub fn record_breakdown(
    store: &Store,
    p: &Pipeline,
    keys: &[Key],
    stage: &str,
    b: &Breakdown,
) -> Result<PathBuf, Failure> {
    let i = p
        .stages
        .iter()
        .position(|s| s.name() == stage)
        .expect("the failed stage is the pipeline's");
    let key = &keys[i];
    let path = store
        .record_failure(stage, key, b)
        .map_err(|io| failed(format!("recording the failure: {io}")))?;
    let _ = std::fs::remove_dir_all(store.partial_dir(stage, key));
    Ok(path)
}

/// The pipeline a file describes and its stage keys; any fault is bad input.
pub fn load_pipeline(path: &Path) -> Result<(config::PipelineConfig, Pipeline, Vec<Key>), Failure> {
    let cfg = config::load(path).map_err(|e| bad(e.to_string()))?;
    let (p, keys) = pipeline_of(&cfg)?;
    Ok((cfg, p, keys))
}

/// The pipeline of a checked configuration and its stage keys; any fault is bad input.
pub fn pipeline_of(cfg: &config::PipelineConfig) -> Result<(Pipeline, Vec<Key>), Failure> {
    let p = registry::pipeline(cfg).map_err(bad)?;
    let keys = p.keys().map_err(|e| bad(e.to_string()))?;
    Ok((p, keys))
}

/// Size rayon's global pool to `threads` (default: every core) and return it. The
/// command itself stays on the main thread: HDF5 keeps its error-printing switch per
/// thread and netCDF turns it off only on the thread that first opens a file, so all
/// file work of a command happens on one thread and only the solver's loops fan out
/// (runs of a study at once each keep to their own thread, which quiets HDF5 itself:
/// [`super::jobs`]).
pub fn pool(threads: Option<usize>) -> Result<usize, Failure> {
    let threads = threads_or_cores(threads)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .map_err(|e| bad(format!("--threads {threads}: {e}")))?;
    Ok(threads)
}

/// The lease of the key locks, from the environment.
pub fn lease() -> Result<Lease, Failure> {
    Lease::from_env().map_err(bad)
}

pub fn open_store(dir: &std::path::Path) -> Result<Store, Failure> {
    Store::open(dir).map_err(|e| bad(format!("{}: cannot use as the cache: {e}", dir.display())))
}
