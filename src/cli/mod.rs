//! The command line (clap): turns arguments into options for the library and errors
//! into exit codes: 0 done, 1 a stage failed, 2 bad input: `run`, `status`, `show`,
//! `gc`, (in [`study`]) `study` and `figures` (in [`stability`] for an experiment
//! with a stability section), and (in [`vtk`]) `vtk`.

mod stability;
mod study;
mod vtk;

use crate::config;
use crate::engine::key::Key;
use crate::engine::lock::Lease;
use crate::engine::runner::{Outcome, Pipeline, RunOptions};
use crate::engine::stage::Breakdown;
use crate::engine::store::{Lookup, Store};
use crate::stages::registry;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

/// mesoshock: shock waves through suspensions of metal spheres, as a cached pipeline.
#[derive(Parser, Debug)]
#[command(version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run what the cache lacks of a pipeline.
    Run {
        /// The pipeline file.
        #[arg(default_value = "pipeline.yaml")]
        pipeline: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Stop after this stage.
        #[arg(long)]
        until: Option<String>,
        /// Compute this stage again even if cached (repeatable).
        #[arg(long)]
        force: Vec<String>,
        /// Threads (default: all cores). Never changes a result.
        #[arg(long)]
        threads: Option<usize>,
        /// Say what would run and what it would cost (particles, memory, disk, steps and
        /// time at the measured throughput), run nothing.
        #[arg(long)]
        dry_run: bool,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Run every run of an experiment's sweep, sharing cached stages; write its summary
    /// (CSV and NetCDF) and plots under <artifacts>/studies/<name>/.
    Study {
        /// The experiment file (experiments/*.yaml).
        experiment: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Threads (default: all cores). Never changes a result.
        #[arg(long)]
        threads: Option<usize>,
        /// List the runs and their analysis keys, run nothing.
        #[arg(long)]
        dry_run: bool,
        #[command(flatten)]
        limits: LimitArgs,
    },
    /// Redraw the figures of a pipeline or experiment from the cache, computing nothing.
    Figures {
        /// A pipeline or experiment file.
        #[arg(default_value = "pipeline.yaml")]
        file: PathBuf,
        /// The cache folder (only read).
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Where the figures go, as figures/<key>/ and studies/<name>/ (default: the
        /// cache folder; give another for a read-only cache).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Export a stage's particles from the cache to VTK for ParaView, computing nothing:
    /// impact's snapshots as snapshot_NNN.vtu and a snapshots.pvd time series, or the
    /// state of geometry or relax as state.vtu.
    Vtk {
        /// The pipeline file.
        #[arg(default_value = "pipeline.yaml")]
        pipeline: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Where the files go (default: <artifacts>/vtk/<stage>/<key>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The stage whose particles to export.
        #[arg(long, value_enum, default_value = "impact")]
        stage: vtk::ParticleStage,
    },
    /// An artifact's manifest and scalar results, by stage name or key.
    Show {
        /// A stage of the pipeline, or a key.
        what: String,
        /// The pipeline file (to turn a stage name into its key).
        #[arg(long, default_value = "pipeline.yaml")]
        pipeline: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
    },
    /// Remove artifacts that none of the given pipeline or experiment files refers to.
    Gc {
        /// Pipeline or experiment files whose artifacts stay.
        #[arg(default_value = "pipeline.yaml")]
        pipelines: Vec<PathBuf>,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Say what would go, remove nothing.
        #[arg(long)]
        dry_run: bool,
    },
    /// Each stage's state in the cache.
    Status {
        /// The pipeline file.
        #[arg(default_value = "pipeline.yaml")]
        pipeline: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
    },
}

/// What a run may take of the machine (see [`crate::resources`]).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct LimitArgs {
    /// Run even what the estimate says exceeds the machine's memory or disk.
    #[arg(long)]
    pub ignore_limits: bool,
    /// The memory a run may use, GB (default: what the machine has available).
    #[arg(long, value_name = "GB")]
    pub max_memory: Option<f64>,
    /// The disk the cache may take, GB (default: the free space where it is).
    #[arg(long, value_name = "GB")]
    pub max_disk: Option<f64>,
}

impl LimitArgs {
    /// The limits for a cache at `artifacts`; a limit that is not a positive number is
    /// bad input.
    fn limits(&self, artifacts: &Path) -> Result<crate::resources::Limits, Failure> {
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
fn guarded_estimate(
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
fn threads_or_cores(threads: Option<usize>) -> Result<usize, Failure> {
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

/// A failure with its exit code.
#[derive(Debug)]
pub struct Failure {
    /// 1: a stage failed; 2: bad input.
    pub code: i32,
    /// What to tell the user.
    pub message: String,
}

fn bad(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

/// A stage failure, or a stage missing from the cache (exit code 1).
fn failed(message: String) -> Failure {
    Failure { code: 1, message }
}

/// The output file and key of stage `name` of pipeline `p` (keys `keys`) in the cache,
/// checked; an error naming the stage if it is missing or corrupt. Computes nothing.
fn cached_output(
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
        Lookup::Valid(m) => Ok((store.artifact_dir(name, k).join(m.output), k.clone())),
        Lookup::Corrupt(why) => Err(format!(
            "stage {name} ({k}) is corrupt: {why}; run it again"
        )),
        Lookup::Missing => Err(format!(
            "stage {name} ({k}) is not in the cache {}: run the pipeline first",
            store.root().display()
        )),
    }
}

/// The first stage of pipeline `p` (keys `keys`) with a failure record in the cache:
/// its name, the record's path and the breakdown it holds.
fn recorded_failure(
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
fn record_breakdown(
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
fn load_pipeline(path: &Path) -> Result<(config::PipelineConfig, Pipeline, Vec<Key>), Failure> {
    let cfg = config::load(path).map_err(|e| bad(e.to_string()))?;
    let (p, keys) = pipeline_of(&cfg)?;
    Ok((cfg, p, keys))
}

/// The pipeline of a checked configuration and its stage keys; any fault is bad input.
fn pipeline_of(cfg: &config::PipelineConfig) -> Result<(Pipeline, Vec<Key>), Failure> {
    let p = registry::pipeline(cfg).map_err(bad)?;
    let keys = p.keys().map_err(|e| bad(e.to_string()))?;
    Ok((p, keys))
}

/// Size rayon's global pool to `threads` (default: every core) and return it. The
/// command itself stays on the main thread: HDF5 keeps its error-printing switch per
/// thread and netCDF turns it off only on the thread that first opens a file, so all
/// file work happens on one thread and only the solver's loops fan out.
fn pool(threads: Option<usize>) -> Result<usize, Failure> {
    let threads = threads_or_cores(threads)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .map_err(|e| bad(format!("--threads {threads}: {e}")))?;
    Ok(threads)
}

/// The lease of the key locks, from the environment.
fn lease() -> Result<Lease, Failure> {
    Lease::from_env().map_err(bad)
}

fn open_store(dir: &std::path::Path) -> Result<Store, Failure> {
    Store::open(dir).map_err(|e| bad(format!("{}: cannot use as the cache: {e}", dir.display())))
}

/// Carry out a parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Run {
            pipeline,
            artifacts,
            until,
            force,
            threads,
            dry_run,
            limits,
        } => {
            let (cfg, p, keys) = load_pipeline(&pipeline)?;
            let bounds = limits.limits(&artifacts)?;
            if dry_run {
                for (s, k) in p.stages.iter().zip(&keys) {
                    out!("{}: key {k}", s.name());
                }
                let threads = threads_or_cores(threads)?;
                let e = guarded_estimate(&cfg, &pipeline, threads, &bounds, true)?;
                out!("{e}");
                return Ok(());
            }
            let all_cached = {
                let store = Store::open_read_only(&artifacts);
                p.stages
                    .iter()
                    .zip(&keys)
                    .all(|(s, k)| matches!(store.lookup(s.name(), k), Lookup::Valid(_)))
            };
            if !all_cached {
                let t = threads_or_cores(threads)?;
                guarded_estimate(&cfg, &pipeline, t, &bounds, limits.ignore_limits)?;
            }
            let store = open_store(&artifacts)?;
            let threads = pool(threads)?;
            let options = RunOptions {
                force,
                until,
                threads,
                lease: lease()?,
            };
            let reports = p
                .run(&store, &options, |line| note!("{line}"))
                .map_err(|e| Failure {
                    code: if e.stage.is_empty() { 2 } else { 1 },
                    message: e.to_string(),
                })?;
            let computed = reports
                .iter()
                .filter(|r| r.outcome != Outcome::Cached)
                .count();
            for r in &reports {
                out!("{}: {}", r.stage, r.output.display());
            }
            if computed == 0 {
                out!("nothing to compute: every stage came from the cache");
            }
            if reports.iter().any(|r| r.stage == "analysis") {
                study::draw(&cfg, &study::Outputs::of(&reports), store.root())
                    .map_err(|message| Failure { code: 1, message })?;
            }
            Ok(())
        }
        Command::Study {
            experiment,
            artifacts,
            threads,
            dry_run,
            limits,
        } => study::run_study(&experiment, &artifacts, threads, dry_run, &limits),
        Command::Figures {
            file,
            artifacts,
            out,
        } => study::figures(&file, &artifacts, out.as_deref()),
        Command::Vtk {
            pipeline,
            artifacts,
            out,
            stage,
        } => vtk::vtk(&pipeline, &artifacts, out.as_deref(), stage),
        Command::Show {
            what,
            pipeline,
            artifacts,
            json,
        } => show(&what, &pipeline, &artifacts, json),
        Command::Gc {
            pipelines,
            artifacts,
            dry_run,
        } => gc(&pipelines, &artifacts, dry_run),
        Command::Status {
            pipeline,
            artifacts,
            json,
        } => {
            let (_, p, keys) = load_pipeline(&pipeline)?;
            let store = Store::open_read_only(&artifacts);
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
                            let items: Vec<&str> =
                                changed.iter().filter_map(|c| c.as_str()).collect();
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
    }
}

/// Find an artifact by stage name (through the pipeline) or by key.
fn show(
    what: &str,
    pipeline: &std::path::Path,
    artifacts: &std::path::Path,
    json: bool,
) -> Result<(), Failure> {
    let store = Store::open_read_only(artifacts);
    let (stage, key) = if what.len() == 64 && what.chars().all(|c| c.is_ascii_hexdigit()) {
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
    } else {
        let (_, p, keys) = load_pipeline(pipeline)?;
        let k = p
            .stages
            .iter()
            .position(|s| s.name() == what)
            .ok_or_else(|| {
                bad(format!(
                    "'{what}' is neither a stage of {} nor a key",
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
fn gc(pipelines: &[PathBuf], artifacts: &std::path::Path, dry_run: bool) -> Result<(), Failure> {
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
