//! `study` and `figures` for an experiment with a `stability` section: every run is a
//! result, so a run whose computation breaks down is recorded (in the cache, under
//! failures/<stage>/<key>.json) and the study goes on; a rerun, or `figures`, reads the
//! record back instead of computing the run again. Bad input still stops the study
//! before anything runs (exit 2), and any other failure of a stage stops it (exit 1),
//! but for an analysis that fails where the exact state of the scene does not exist
//! (past an EOS's limit): that run is recorded as `unanalysed`.

use super::jobs::Jobs;
use super::pipelines::{
    Failure, cached_output, failed, pipeline_of, record_breakdown, recorded_failure, run_failure,
};
use super::run::study_dir;
use super::stability::{self, Entry, Outcome};
use crate::config::experiment::{Experiment, Stability};
use crate::engine::runner::RunOptions;
use crate::engine::store::Store;
use std::path::Path;

/// The entry of every run of `exp`, computing what the cache lacks when `compute`
/// (else a run with neither a failure record nor an analysis is named and exit 1).
/// Up to `jobs.jobs` runs are computed at once.
pub fn entries(
    exp: &Experiment,
    st: &Stability,
    store: &Store,
    options: &RunOptions,
    compute: bool,
    jobs: Jobs,
) -> Result<Vec<Entry>, Failure> {
    let labels = stability::scheme_labels(exp, st);
    let label = |k: usize| format!("[{}/{}] ", k + 1, exp.runs.len());
    jobs.each(exp.runs.len(), label, |k, threads| {
        let r = &exp.runs[k];
        let options = RunOptions {
            threads,
            ..options.clone()
        };
        let (p, keys) = pipeline_of(&r.config)?;
        let what = format!("run {}/{}: {}", k + 1, exp.runs.len(), r.describe());
        let (outcome, source) = match recorded_failure(store, &p, &keys) {
            Some((stage, path, b)) => {
                note!("{what}: recorded failure in {stage} ({})", b.kind);
                (Outcome::failed(&stage, &b), path)
            }
            None if !compute => {
                let (analysis, _) = cached_output(store, &p, &keys, "analysis").map_err(failed)?;
                let o = Outcome::from_analysis(&analysis, st.oscillation_limit).map_err(failed)?;
                (o, analysis)
            }
            None => {
                note!("{what}");
                match p.run(store, &options, |line| note!("{line}")) {
                    Ok(reports) => {
                        let analysis = reports
                            .iter()
                            .find(|r| r.stage == "analysis")
                            .map(|r| r.output.clone())
                            .ok_or_else(|| failed("the run has no analysis".into()))?;
                        let o = Outcome::from_analysis(&analysis, st.oscillation_limit)
                            .map_err(failed)?;
                        (o, analysis)
                    }
                    Err(e) => {
                        // An analysis that fails where the exact state does not exist
                        // is that run's result too; any other failure stops the study.
                        let unanalysed = (e.stage == "analysis"
                            && stability::past_eos_limit(&r.config))
                        .then(|| stability::unanalysed(&e.message));
                        let Some(b) = e.breakdown.as_deref().or(unanalysed.as_ref()) else {
                            return Err(run_failure(&e).within(&what));
                        };
                        let path = record_breakdown(store, &p, &keys, &e.stage, b)?;
                        note!("{what}: {} failed ({}): {}", e.stage, b.kind, b.message);
                        (Outcome::failed(&e.stage, b), path)
                    }
                }
            }
        };
        Ok(Entry {
            case: exp.cases[r.case].name.clone(),
            scheme: labels[k].clone(),
            v0: r.config.impact.v0,
            cfl: r.config.impact.cfl,
            past_eos_limit: stability::past_eos_limit(&r.config),
            outcome,
            source,
        })
    })
}

/// Write the table, the CFL limits and the charts of a stability study.
pub fn write(exp: &Experiment, entries: &[Entry], out: &Path) -> Result<(), Failure> {
    let dir = study_dir(out, &exp.file).map_err(failed)?;
    let limits = stability::cfl_limits(entries);
    stability::write(entries, &limits, &dir, &exp.file).map_err(failed)?;
    out!("stability: {}", dir.join("stability.csv").display());
    out!("stability: {}", dir.join("stability.nc").display());
    crate::console::out_text(&stability::limits_table(&limits));
    for stem in stability::figures(entries, &limits, &dir).map_err(failed)? {
        out!("figure: {}.png", stem.display());
    }
    Ok(())
}

/// `study` of a stability experiment.
pub fn run(
    exp: &Experiment,
    st: &Stability,
    store: &Store,
    options: &RunOptions,
    jobs: Jobs,
) -> Result<(), Failure> {
    let entries = entries(exp, st, store, options, true, jobs)?;
    write(exp, &entries, store.root())
}

/// `figures` of a stability experiment: from the cache alone.
pub fn redraw(exp: &Experiment, st: &Stability, store: &Store, out: &Path) -> Result<(), Failure> {
    let one = Jobs {
        jobs: 1,
        threads: 1,
    };
    let entries = entries(exp, st, store, &RunOptions::default(), false, one)?;
    write(exp, &entries, out)
}
