//! What the engine knows of a stage: a name, an algorithm version, the parameters that
//! change its output, the stages it reads, and a function from those to one output
//! file. The stage writes into a working folder that survives an interrupted run, so a
//! long stage keeps its checkpoints there and resumes from them.

use serde::{Deserialize, Serialize};
use serde_yaml::Value;
use std::path::{Path, PathBuf};

/// Everything a stage's `run` gets.
#[derive(Debug)]
pub struct StageContext<'a> {
    /// The unfinished folder of this key: write the output here; checkpoints may live
    /// here too and are still there when an interrupted run is repeated.
    pub work_dir: &'a Path,
    /// The verified outputs of the input stages, in the order of [`Stage::inputs`].
    pub inputs: Vec<PathBuf>,
    /// Threads the stage may use (never part of the key).
    pub threads: usize,
    /// This stage's cache key, for the output's global attributes.
    pub key: &'a str,
}

impl StageContext<'_> {
    /// Where the stage must write its output.
    pub fn output_path(&self, stage: &dyn Stage) -> PathBuf {
        self.work_dir.join(stage.output_name())
    }
}

/// A computation that broke down on its own terms (the state it reached is unphysical:
/// NaN, negative density, an equation-of-state limit, ...) rather than on bad input or
/// a failing disk. A stability study keeps it as a result: the engine knows it only as
/// these located fields, so it stays free of the physics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Breakdown {
    /// Short machine-readable kind (`eos_limit`, `not_finite`, ...), named by the stage.
    pub kind: String,
    /// The step being taken when it happened (1 for the first).
    pub step: u64,
    /// Time at the start of that step, in the stage's units (s).
    pub time: f64,
    /// Index of the item to blame, if one is.
    pub particle: Option<usize>,
    /// Its material, if known.
    pub material: Option<String>,
    /// Its position along the first axis, if known.
    pub x: Option<f64>,
    /// The full diagnosis, as the error message would print it.
    pub message: String,
}

/// Why a stage's [`Stage::run_checked`] did not produce its output.
#[derive(Clone, Debug, PartialEq)]
pub enum StageError {
    /// Anything else: bad parameters, I/O, a missing input.
    Failed(String),
    /// The computation broke down ([`Breakdown`]).
    Breakdown(Breakdown),
}

impl std::fmt::Display for StageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StageError::Failed(m) => write!(f, "{m}"),
            StageError::Breakdown(b) => write!(f, "{}", b.message),
        }
    }
}

impl From<String> for StageError {
    fn from(m: String) -> Self {
        StageError::Failed(m)
    }
}

/// One pipeline stage.
pub trait Stage: Send + Sync {
    /// Stage name: the folder under the cache root, and how other stages refer to it.
    fn name(&self) -> &str;
    /// Bumped whenever the output for the same inputs changes.
    fn version(&self) -> u32;
    /// The parameters that change the output, defaults filled in.
    fn params(&self) -> Value;
    /// Names of the stages whose outputs this one reads.
    fn inputs(&self) -> Vec<String>;
    /// File name of the output inside the artifact folder.
    fn output_name(&self) -> &str {
        "output.nc"
    }
    /// Compute the output into `ctx.output_path(self)`.
    fn run(&self, ctx: &StageContext) -> Result<(), String>;
    /// [`Stage::run`], telling a breakdown of the computation apart from other
    /// failures; what the engine calls. A stage whose computation can break down
    /// overrides it (and has `run` return its message).
    fn run_checked(&self, ctx: &StageContext) -> Result<(), StageError> {
        self.run(ctx).map_err(StageError::Failed)
    }
}
