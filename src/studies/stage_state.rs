//! Where one stage of a pipeline stands in the cache, as one fixed set of states that
//! `status`, `run --dry-run` and `study --dry-run` print alike, in text and in JSON.

use crate::engine::key::Key;
use crate::engine::stage::Stage;
use crate::engine::store::{Lookup, Store};

/// A stage's state in the cache at its current key.
#[derive(Clone, Debug, PartialEq)]
pub enum StageState {
    /// Published and its output checks out: a run reads it back.
    Cached,
    /// Never computed with any parameters.
    Missing,
    /// Computed before, but not with these inputs: the parameters that changed since
    /// the latest artifact of the stage (empty when only an upstream stage changed).
    Stale(Vec<String>),
    /// Being computed now: who holds the key's lock (process, host, Slurm job).
    Running(String),
    /// An interrupted computation of this very key: a run resumes it.
    Partial,
    /// Published but its output does not match its manifest (a run sets it aside and
    /// computes it again): why.
    Corrupt(String),
    /// Broke down with these inputs before (a run reads the record back instead of
    /// computing it again): the kind of breakdown and where it happened.
    Failed(String),
}

impl StageState {
    /// Where `stage` at `key` stands in `store`. `stale_against_latest`: a key never
    /// computed is stale against the stage's latest artifact, with what changed (for
    /// one pipeline being edited); else missing (for the runs of a study, which differ
    /// from each other by design).
    pub fn of(
        store: &Store,
        stage: &dyn Stage,
        key: &Key,
        stale_against_latest: bool,
    ) -> StageState {
        let name = stage.name();
        match store.lookup(name, key) {
            Lookup::Valid(_) => return StageState::Cached,
            Lookup::Corrupt(why) => return StageState::Corrupt(why),
            Lookup::Missing => {}
        }
        if let Some(b) = store.recorded_failure(name, key) {
            return StageState::Failed(format!("{} at step {}", b.kind, b.step));
        }
        let lease = crate::engine::lock::Lease::from_env().unwrap_or_default();
        if let Some(holder) = crate::engine::lock::live_holder(&store.lock_path(name, key), lease) {
            return StageState::Running(
                holder.map_or("by a holder the lock does not name".into(), |h| {
                    format!("by {h}")
                }),
            );
        }
        if store.partial_dir(name, key).exists() {
            return StageState::Partial;
        }
        if !stale_against_latest {
            return StageState::Missing;
        }
        let current = crate::engine::canon::canonical(&stage.params()).unwrap_or_default();
        match store.changed_since_latest(name, &current) {
            Some(changed) => StageState::Stale(changed),
            None => StageState::Missing,
        }
    }

    /// The state's name, one of a fixed set: cached, missing, stale, running, partial,
    /// corrupt, failed.
    pub fn name(&self) -> &'static str {
        match self {
            StageState::Cached => "cached",
            StageState::Missing => "missing",
            StageState::Stale(_) => "stale",
            StageState::Running(_) => "running",
            StageState::Partial => "partial",
            StageState::Corrupt(_) => "corrupt",
            StageState::Failed(_) => "failed",
        }
    }

    /// What the state means for a run, in words: what changed, why it is corrupt, how
    /// it failed; none for cached and missing.
    pub fn detail(&self) -> Option<String> {
        match self {
            StageState::Cached | StageState::Missing => None,
            StageState::Stale(changed) if changed.is_empty() => {
                Some("an input changed".to_string())
            }
            StageState::Stale(changed) => Some(changed.join(", ")),
            StageState::Partial => Some("resumable".to_string()),
            StageState::Running(who) | StageState::Corrupt(who) | StageState::Failed(who) => {
                Some(who.clone())
            }
        }
    }

    /// One row of `status --json`: stage, key, state, and `changed` (stale), `holder`
    /// (running) or `reason` (corrupt, failed) where there is one.
    pub fn json(&self, stage: &str, key: &Key) -> serde_json::Value {
        let mut row = serde_json::json!({"stage": stage, "key": key.0, "state": self.name()});
        match self {
            StageState::Stale(changed) => row["changed"] = serde_json::json!(changed),
            StageState::Corrupt(why) | StageState::Failed(why) => {
                row["reason"] = serde_json::json!(why)
            }
            StageState::Running(who) => row["holder"] = serde_json::json!(who),
            _ => {}
        }
        row
    }

    /// One line of text: the stage, the state, the key's first 12 digits (which `show`
    /// takes), and the detail after them.
    pub fn line(&self, stage: &str, key: &Key) -> String {
        let head = format!("{stage:<10} {:<8} {}", self.name(), &key.0[..12]);
        match self.detail() {
            Some(d) => format!("{head}  {d}"),
            None => head,
        }
    }
}
