//! The stability charts: one per scheme, the outcome of every run over (v0, CFL),
//! one panel per case.

use super::{Entry, KINDS, Limit, kind_index};
use crate::figures::{Category, OutcomePanel, outcome_maps};
use std::path::{Path, PathBuf};

/// One chart per scheme, `stability_<n>.{png,svg}` (n = 1, 2, ... in scheme order):
/// the outcome of every run over (v0, CFL), one panel per case; the legend lists the
/// outcome kinds that occur in it (stable always). Returns the stems.
pub fn figures(entries: &[Entry], limits: &[Limit], dir: &Path) -> Result<Vec<PathBuf>, String> {
    let values = |get: &dyn Fn(&Entry) -> f64| {
        let mut v: Vec<f64> = entries.iter().map(get).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (v0s, cfls) = (values(&|e| e.v0), values(&|e| e.cfl));
    let mut cases: Vec<&str> = vec![];
    for e in entries {
        if !cases.contains(&e.case.as_str()) {
            cases.push(&e.case);
        }
    }
    let mut stems = vec![];
    for (
        n,
        Limit {
            scheme, cfl: limit, ..
        },
    ) in limits.iter().enumerate()
    {
        let mine: Vec<&Entry> = entries.iter().filter(|e| e.scheme == *scheme).collect();
        let mut used: Vec<usize> = vec![0];
        for e in &mine {
            let k = kind_index(&e.outcome.kind);
            if !used.contains(&k) {
                used.push(k);
            }
        }
        used.sort_unstable();
        let categories: Vec<Category> = used
            .iter()
            .map(|&k| Category {
                label: KINDS[k].1.into(),
                colour: KINDS[k].2,
            })
            .collect();
        let panels: Vec<OutcomePanel> = cases
            .iter()
            .map(|case| {
                let cells = cfls
                    .iter()
                    .flat_map(|&c| v0s.iter().map(move |&v| (c, v)))
                    .map(|(c, v)| {
                        mine.iter()
                            .find(|e| e.case == *case && e.cfl == c && e.v0 == v)
                            .map(|e| {
                                let k = kind_index(&e.outcome.kind);
                                used.iter().position(|&u| u == k).expect("listed")
                            })
                    })
                    .collect();
                let past: Vec<String> = v0s
                    .iter()
                    .filter(|&&v| {
                        mine.iter()
                            .any(|e| e.case == *case && e.v0 == v && e.past_eos_limit)
                    })
                    .map(|v| format!("{v}"))
                    .collect();
                OutcomePanel {
                    title: if past.is_empty() {
                        case.to_string()
                    } else {
                        format!(
                            "{case} (exact state past the EOS limit at v0 = {})",
                            past.join(", ")
                        )
                    },
                    x: v0s.iter().map(|v| format!("{v}")).collect(),
                    y: cfls.iter().map(|c| format!("{c}")).collect(),
                    cells,
                }
            })
            .collect();
        let limit = if limit.is_nan() {
            "none".to_string()
        } else {
            format!("{limit}")
        };
        let stem = dir.join(format!("stability_{}", n + 1));
        outcome_maps(
            &stem,
            &format!("Outcome of each run: {scheme} (CFL limit {limit} of the swept)"),
            "impact velocity v0 (m/s)",
            "CFL number",
            &panels,
            &categories,
        )?;
        stems.push(stem);
    }
    Ok(stems)
}
