//! The command line (clap): turns arguments into calls of the library
//! ([`crate::studies`] for `run`, `study` and `figures`; [`vtk`] for `vtk`) and its
//! [`Failure`] into exit codes, the same for every subcommand: 0 done, 1 something
//! failed or is missing from the cache, 2 bad input (`status`, `show` and `gc`:
//! [`crate::studies::cache_view`]).

mod vtk;

pub use crate::studies::Failure;

use crate::studies::cache_view;
use crate::studies::pipelines::LimitRequest;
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
    /// Run what the cache lacks of a pipeline, or of one run of an experiment.
    Run {
        /// The pipeline file, or an experiment file with --run.
        #[arg(default_value = "pipeline.yaml")]
        pipeline: PathBuf,
        /// Run K (from 1, as `study --dry-run` numbers them) of an experiment file:
        /// what one task of a study on a cluster computes.
        #[arg(long, value_name = "K")]
        run: Option<usize>,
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
        /// Threads in all (default: all cores), split between the jobs. Never changes a
        /// result.
        #[arg(long)]
        threads: Option<usize>,
        /// Runs computed at once (default 1); runs sharing a stage compute it once.
        /// Never changes a result.
        #[arg(long)]
        jobs: Option<usize>,
        /// Where the runs are computed: here, or submitted to Slurm as a job array
        /// (one task per run to compute) and a summary job after it.
        #[arg(long, value_enum, default_value = "local")]
        executor: Executor,
        /// List the runs and their analysis keys, run nothing (with `--executor
        /// slurm`: print the job scripts, submit nothing).
        #[arg(long)]
        dry_run: bool,
        #[command(flatten)]
        slurm: SlurmArgs,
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
        /// A stage of the pipeline, or a key (or its first 4 or more digits).
        what: String,
        /// The pipeline file (to turn a stage name into its key).
        #[arg(default_value = "pipeline.yaml")]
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
    /// Each stage's state in the cache: cached, missing, stale, partial, corrupt or
    /// failed; of a pipeline, or of every run of an experiment.
    Status {
        /// A pipeline or experiment file.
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

/// Where a study's runs are computed.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Executor {
    /// On this machine, `--jobs` at once.
    Local,
    /// Through Slurm's sbatch, against a cache on a filesystem the nodes share.
    Slurm,
}

/// What `study --executor slurm` tells sbatch for each job.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SlurmArgs {
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit of each task, as sbatch takes it (`90`, `4:00:00`, `1-12:00`).
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs of each task: the threads each run gets (default 1).
    #[arg(long, value_name = "N")]
    pub cpus_per_task: Option<usize>,
    /// Memory of each task, as sbatch takes it (`8G`).
    #[arg(long)]
    pub mem: Option<String>,
    /// Account the jobs are charged to.
    #[arg(long)]
    pub account: Option<String>,
    /// Any other sbatch option for every job, as written (`--sbatch=--qos=long`;
    /// repeatable).
    #[arg(long, value_name = "OPTION")]
    pub sbatch: Vec<String>,
    /// Wait until the summary job has ended, and exit as it did.
    #[arg(long)]
    pub wait: bool,
}

impl SlurmArgs {
    /// The flags given, by name: what the local executor refuses.
    fn given(&self) -> Vec<&'static str> {
        let mut out = vec![];
        for (name, set) in [
            ("--partition", self.partition.is_some()),
            ("--time", self.time.is_some()),
            ("--cpus-per-task", self.cpus_per_task.is_some()),
            ("--mem", self.mem.is_some()),
            ("--account", self.account.is_some()),
            ("--sbatch", !self.sbatch.is_empty()),
            ("--wait", self.wait),
        ] {
            if set {
                out.push(name);
            }
        }
        out
    }

    /// The library's form.
    fn options(&self) -> crate::studies::slurm::SlurmOptions {
        crate::studies::slurm::SlurmOptions {
            partition: self.partition.clone(),
            time: self.time.clone(),
            cpus_per_task: self.cpus_per_task.unwrap_or(1),
            mem: self.mem.clone(),
            account: self.account.clone(),
            extra: self.sbatch.clone(),
            wait: self.wait,
        }
    }
}

/// Where the runs of `study` go, checked against the flags that belong to the other
/// executor.
fn executor(
    executor: Executor,
    jobs: Option<usize>,
    threads: Option<usize>,
    slurm: &SlurmArgs,
) -> Result<crate::studies::run::Executor, Failure> {
    use crate::studies::pipelines::bad;
    match executor {
        Executor::Local => {
            if let Some(flag) = slurm.given().first() {
                return Err(bad(format!(
                    "{flag} is for `--executor slurm`; this study runs here"
                )));
            }
            Ok(crate::studies::run::Executor::Local(
                crate::studies::jobs::Jobs::new(jobs, threads)?,
            ))
        }
        Executor::Slurm => {
            for (flag, set) in [("--jobs", jobs.is_some()), ("--threads", threads.is_some())] {
                if set {
                    return Err(bad(format!(
                        "{flag} is for the local executor: on Slurm each run is a task of \
                         --cpus-per-task CPUs"
                    )));
                }
            }
            Ok(crate::studies::run::Executor::Slurm(slurm.options()))
        }
    }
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
            run,
            artifacts,
            until,
            force,
            threads,
            dry_run,
            limits,
        } => crate::studies::run::run_pipeline(
            &pipeline,
            run,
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
            jobs,
            executor: chosen,
            dry_run,
            slurm,
            limits,
        } => crate::studies::run::run_study(
            &experiment,
            &artifacts,
            executor(chosen, jobs, threads, &slurm)?,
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
        } => cache_view::show(&what, &pipeline, &artifacts, json),
        Command::Gc {
            pipelines,
            artifacts,
            dry_run,
        } => cache_view::gc(&pipelines, &artifacts, dry_run),
        Command::Status {
            pipeline,
            artifacts,
            json,
        } => cache_view::status(&pipeline, &artifacts, json),
    }
}
