//! The command line (clap): turns arguments into calls of the library
//! ([`crate::studies`] for `run`, `study` and `figures`; [`vtk`] for `vtk`) and its
//! [`Failure`] into exit codes: 0 done, 1 a stage failed, 2 bad input. `status`,
//! `show` and `gc` read the cache here.

mod vtk;

pub use crate::studies::Failure;

use crate::config;
use crate::engine::key::Key;
use crate::engine::store::{Lookup, Store};
use crate::studies::pipelines::{LimitRequest, bad, lease, load_pipeline, pipeline_of};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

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
    /// The library's form of these flags.
    pub fn request(&self) -> LimitRequest {
        LimitRequest {
            ignore_limits: self.ignore_limits,
            max_memory: self.max_memory,
            max_disk: self.max_disk,
        }
    }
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
        } => crate::studies::run::run_pipeline(
            &pipeline,
            &artifacts,
            until,
            force,
            threads,
            dry_run,
            &limits.request(),
        ),
        Command::Study {
            experiment,
            artifacts,
            threads,
            dry_run,
            limits,
        } => crate::studies::run::run_study(
            &experiment,
            &artifacts,
            threads,
            dry_run,
            &limits.request(),
        ),
        Command::Figures {
            file,
            artifacts,
            out,
        } => crate::studies::run::figures(&file, &artifacts, out.as_deref()),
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
