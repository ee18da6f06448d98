//! The command line (clap): turns arguments into options for the library and errors
//! into exit codes: 0 done, 1 a stage failed, 2 bad input: `run`, `status`, `show`,
//! `gc`, (in [`study`]) `study` and `figures` (in [`stability`] for an experiment
//! with a stability section), and (in [`vtk`]) `vtk`.

mod stability;
mod study;
mod vtk;

use crate::config;
use crate::engine::key::Key;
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
    },
    /// Redraw the figures of a pipeline or experiment from the cache, computing nothing.
    Figures {
        /// A pipeline or experiment file.
        #[arg(default_value = "pipeline.yaml")]
        file: PathBuf,
        /// The cache folder.
        #[arg(long, default_value = "artifacts")]
        artifacts: PathBuf,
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
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .map_err(|e| bad(format!("--threads {threads}: {e}")))?;
    Ok(threads)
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
        } => {
            let (cfg, p, keys) = load_pipeline(&pipeline)?;
            if dry_run {
                for (s, k) in p.stages.iter().zip(&keys) {
                    println!("{}: key {k}", s.name());
                }
                let threads = threads
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                let e = crate::estimate::estimate(&cfg, threads).map_err(|message| Failure {
                    code: 2,
                    message: format!("{}: {message}", pipeline.display()),
                })?;
                println!("{e}");
                return Ok(());
            }
            let store = open_store(&artifacts)?;
            let threads = pool(threads)?;
            let options = RunOptions {
                force,
                until,
                threads,
            };
            let reports = p
                .run(&store, &options, |line| eprintln!("{line}"))
                .map_err(|e| Failure {
                    code: if e.stage.is_empty() { 2 } else { 1 },
                    message: e.to_string(),
                })?;
            let computed = reports
                .iter()
                .filter(|r| r.outcome != Outcome::Cached)
                .count();
            for r in &reports {
                println!("{}: {}", r.stage, r.output.display());
            }
            if computed == 0 {
                println!("nothing to compute: every stage came from the cache");
            }
            if reports.iter().any(|r| r.stage == "analysis") {
                study::draw(&cfg, &study::Outputs::of(&reports), &store)
                    .map_err(|message| Failure { code: 1, message })?;
            }
            Ok(())
        }
        Command::Study {
            experiment,
            artifacts,
            threads,
            dry_run,
        } => study::run_study(&experiment, &artifacts, threads, dry_run),
        Command::Figures { file, artifacts } => study::figures(&file, &artifacts),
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
            let store = open_store(&artifacts)?;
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
                println!("{}", serde_json::to_string_pretty(&rows).expect("json"));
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
                        println!("{:<10} stale    {what}", r["stage"].as_str().unwrap_or(""));
                        continue;
                    }
                    println!(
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
    let store = open_store(artifacts)?;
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
    let attrs = crate::io::nc::global_attributes(&output).map_err(bad)?;
    if json {
        let attrs: serde_json::Map<String, serde_json::Value> = attrs
            .into_iter()
            .map(|(k, v)| (k, serde_json::Value::String(v)))
            .collect();
        let doc = serde_json::json!({"manifest": manifest, "output": output, "attributes": attrs});
        println!("{}", serde_json::to_string_pretty(&doc).expect("json"));
    } else {
        println!("{stage} {key}\noutput {}", output.display());
        println!(
            "computed {:.1} s on {}",
            manifest.finished - manifest.started,
            manifest.host
        );
        for (k, v) in attrs {
            if k != "parameters" {
                println!("{k}: {v}");
            }
        }
        println!("parameters: {}", manifest.params);
    }
    Ok(())
}

/// Remove every artifact (and set-aside copy) whose key no given pipeline uses.
/// Unfinished folders of unused keys go too; those of used keys stay, to be resumed.
fn gc(pipelines: &[PathBuf], artifacts: &std::path::Path, dry_run: bool) -> Result<(), Failure> {
    let mut keep = std::collections::HashSet::new();
    for p in pipelines {
        let text = std::fs::read_to_string(p)
            .map_err(|e| bad(format!("{}: cannot read: {e}", p.display())))?;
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
    let store = open_store(artifacts)?;
    let mut removed = 0;
    let subfolders = |dir: &std::path::Path| -> std::io::Result<Vec<PathBuf>> {
        Ok(std::fs::read_dir(dir)?
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect())
    };
    // Keyed folders: <stage>/<key>, and one level down the VTK exports
    // (vtk/<stage>/<key>/) and the failure records (failures/<stage>/<key>.json).
    let mut stage_dirs = vec![];
    for dir in subfolders(store.root()).map_err(|e| bad(format!("{}: {e}", artifacts.display())))? {
        match dir.file_name().and_then(|n| n.to_str()) {
            Some("vtk" | "failures") => stage_dirs.extend(subfolders(&dir).unwrap_or_default()),
            _ => stage_dirs.push(dir),
        }
    }
    for stage in &stage_dirs {
        for entry in std::fs::read_dir(stage)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
        {
            let name = entry.file_name().to_string_lossy().into_owned();
            let key = name.split('.').next().unwrap_or("");
            if key.len() != 64
                || name.ends_with(".lock")
                || (keep.contains(key) && !name.contains(".corrupt-"))
            {
                continue;
            }
            println!(
                "{} {}",
                if dry_run { "would remove" } else { "removing" },
                entry.path().display()
            );
            if !dry_run {
                let r = if entry.path().is_dir() {
                    std::fs::remove_dir_all(entry.path())
                } else {
                    std::fs::remove_file(entry.path())
                };
                r.map_err(|e| Failure {
                    code: 1,
                    message: format!("{}: {e}", entry.path().display()),
                })?;
            }
            removed += 1;
        }
    }
    println!(
        "{removed} entries {}",
        if dry_run {
            "would be removed"
        } else {
            "removed"
        }
    );
    Ok(())
}
