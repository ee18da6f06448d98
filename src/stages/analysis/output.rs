//! The analysis written out: the NetCDF results and the printed report.

use super::AnalysisStage;
use super::findings::{Findings, SnapshotResult};
use super::integrity::Integrity;
use super::zones::ZoneSpread;
use crate::engine::stage::{Stage, StageContext};
use crate::io::results::{Column, write_results};
use crate::io::schema;
use crate::stages::{as_pairs, output_attributes};

impl AnalysisStage {
    /// Write the findings `f` (and the zones' `spreads`) as the stage's NetCDF output.
    pub(super) fn write(
        &self,
        ctx: &StageContext,
        f: &Findings,
        spreads: &[ZoneSpread],
    ) -> Result<(), String> {
        let thresholds = &self.params.thresholds;
        let (n, m) = (f.snapshots.len(), thresholds.len());
        let mut numbers: Vec<(String, f64)> = vec![];
        for c in &f.comparisons {
            numbers.push((format!("{}_simulated", c.name), c.simulated));
            numbers.push((format!("{}_exact", c.name), c.exact));
            numbers.push((
                format!("{}_relative_difference", c.name),
                c.relative_difference(),
            ));
        }
        for (name, t) in f.events.iter().chain(&f.extra) {
            numbers.push((name.to_string(), *t));
        }
        if let Some(k) = f.reference {
            let s = &f.snapshots[k];
            numbers.push(("reference_time".into(), s.t));
            numbers.push((
                "reference_after_reflection".into(),
                s.reflected as u8 as f64,
            ));
            if f.inclusions {
                for ((thr, l), at_least) in thresholds.iter().zip(&s.lengths).zip(&s.at_least) {
                    numbers.push((format!("relaxation_length_D_{thr}"), *l));
                    numbers.push((
                        format!("relaxation_length_D_{thr}_is_lower_bound"),
                        *at_least as u8 as f64,
                    ));
                }
                numbers.push(("aspect_ratio_behind".into(), s.shape_behind));
                numbers.push(("aspect_ratio_ahead".into(), s.shape_ahead));
                numbers.push((
                    "reference_resolution_limited".into(),
                    s.resolution_limited() as u8 as f64,
                ));
            }
        }
        for (thr, z) in thresholds.iter().zip(spreads) {
            numbers.push((format!("relaxation_length_D_{thr}_mean"), z.mean));
            numbers.push((format!("relaxation_length_D_{thr}_sd"), z.sd));
            numbers.push((
                format!("relaxation_length_D_{thr}_snapshots"),
                z.count as f64,
            ));
        }
        if let Some(e) = &f.errors {
            numbers.push(("l1_error_density".into(), e.density));
            numbers.push(("l1_error_velocity".into(), e.velocity));
            numbers.push(("l1_error_pressure".into(), e.pressure));
        }
        let mut attrs = output_attributes(self.name(), ctx.key, &self.params, &f.notes)?;
        attrs.extend(
            f.unmeasured
                .iter()
                .map(|(name, why)| (format!("{name}_not_measured"), why.clone())),
        );
        let per = |get: &dyn Fn(&SnapshotResult) -> f64| {
            f.snapshots.iter().map(get).collect::<Vec<f64>>()
        };
        let times = per(&|s| s.t);
        let front = per(&|s| s.front);
        let exact = &f.front_exact;
        let flag = per(&|s| s.reflected as u8 as f64);
        let behind = per(&|s| s.shape_behind);
        let ahead = per(&|s| s.shape_ahead);
        let measure = |side: usize, get: fn(&Integrity) -> f64| {
            f.snapshots
                .iter()
                .map(|s| get(&s.integrity[side]))
                .collect::<Vec<f64>>()
        };
        let integrity = [
            (schema::METAL_SHARE_BEHIND, measure(0, |i| i.metal_share)),
            (schema::METAL_SHARE_AHEAD, measure(1, |i| i.metal_share)),
            (schema::ISOLATED_METAL_BEHIND, measure(0, |i| i.isolated)),
            (schema::ISOLATED_METAL_AHEAD, measure(1, |i| i.isolated)),
            (schema::FRAGMENTS_BEHIND, measure(0, |i| i.fragments)),
            (schema::FRAGMENTS_AHEAD, measure(1, |i| i.fragments)),
            (schema::INTERIOR_METAL_BEHIND, measure(0, |i| i.interior)),
            (schema::INTERIOR_METAL_AHEAD, measure(1, |i| i.interior)),
            (
                schema::RESOLUTION_LIMITED,
                per(&|s| s.resolution_limited() as u8 as f64),
            ),
        ];
        let lengths: Vec<f64> = f.snapshots.iter().flat_map(|s| s.lengths.clone()).collect();
        let at_least: Vec<f64> = f
            .snapshots
            .iter()
            .flat_map(|s| s.at_least.iter().map(|&b| b as u8 as f64))
            .collect();
        let series_times: Vec<f64> = f.trajectory.iter().map(|p| p.0).collect();
        let series_front: Vec<f64> = f.trajectory.iter().map(|p| p.1).collect();
        let series_exact: Vec<f64> = f.trajectory.iter().map(|p| p.2).collect();
        let one = ["snapshot"];
        let two = ["snapshot", "threshold"];
        write_results(
            &ctx.output_path(self),
            &[
                ("snapshot", n),
                ("threshold", m),
                ("series", series_times.len()),
            ],
            &as_pairs(&attrs),
            &numbers,
            &[
                Column {
                    spec: schema::SNAPSHOT_TIME,
                    dims: &one,
                    data: &times,
                },
                Column {
                    spec: schema::THRESHOLD,
                    dims: &["threshold"],
                    data: thresholds,
                },
                Column {
                    spec: schema::FRONT_POSITION,
                    dims: &one,
                    data: &front,
                },
                Column {
                    spec: schema::FRONT_POSITION_EXACT,
                    dims: &one,
                    data: exact,
                },
                Column {
                    spec: schema::RELAXATION_LENGTH,
                    dims: &two,
                    data: &lengths,
                },
                Column {
                    spec: schema::RELAXATION_LENGTH_AT_LEAST,
                    dims: &two,
                    data: &at_least,
                },
                Column {
                    spec: schema::SERIES_TIME,
                    dims: &["series"],
                    data: &series_times,
                },
                Column {
                    spec: schema::SERIES_FRONT,
                    dims: &["series"],
                    data: &series_front,
                },
                Column {
                    spec: schema::SERIES_FRONT_EXACT,
                    dims: &["series"],
                    data: &series_exact,
                },
                Column {
                    spec: schema::AFTER_REFLECTION,
                    dims: &one,
                    data: &flag,
                },
                Column {
                    spec: schema::ASPECT_RATIO_BEHIND,
                    dims: &one,
                    data: &behind,
                },
                Column {
                    spec: schema::ASPECT_RATIO_AHEAD,
                    dims: &one,
                    data: &ahead,
                },
            ]
            .into_iter()
            .chain(integrity.iter().map(|(spec, data)| Column {
                spec: *spec,
                dims: &one,
                data,
            }))
            .collect::<Vec<_>>(),
        )
    }
}

/// Print the findings: each measured value beside its analytic one, and each
/// threshold's length over the snapshots (`spreads`, from [`super::zones::zone_spreads`]).
pub fn report(f: &Findings, thresholds: &[f64], spreads: &[ZoneSpread]) {
    note!("analysis: {}", f.summary);
    note!(
        "  {:<56} {:>12} {:>12} {:>9}",
        "quantity",
        "simulated",
        "exact",
        "diff"
    );
    // The rows read at the reference snapshot are marked when a reflected wave may
    // have reached it (all but the fluid's, measured before the contact, and the
    // speed, fitted over the clean records).
    let disturbed = f.reference.is_some_and(|k| f.snapshots[k].reflected);
    for c in &f.comparisons {
        let exact = if c.exact.is_finite() {
            format!("{:>12.4}", c.exact * c.scale)
        } else {
            format!("{:>12}", "n/a")
        };
        if !c.simulated.is_finite() {
            let why = f
                .unmeasured
                .iter()
                .find(|(name, _)| *name == c.name)
                .map_or("", |(_, why)| why.as_str());
            note!("  {:<56} {:>12} {exact}  {why}", c.label, "not measured");
            continue;
        }
        let mark = if disturbed
            && !c.name.starts_with("fluid_")
            && !c.name.starts_with("mixture_shock_speed")
        {
            " [after reflection]"
        } else {
            ""
        };
        let diff = if c.exact.is_finite() {
            format!(" {:>+8.2}%", 100.0 * c.relative_difference())
        } else {
            String::new()
        };
        note!(
            "  {:<56} {:>12.4} {exact}{diff}{mark}",
            c.label,
            c.simulated * c.scale
        );
    }
    if let (Some(e), Some(k)) = (&f.errors, f.reference) {
        note!(
            "  L1 error against the exact solution at t = {}: density {:.4e} kg/m3, velocity {:.4e} m/s, pressure {:.4e} Pa",
            f.units.time(f.snapshots[k].t),
            e.density,
            e.velocity,
            e.pressure
        );
    }
    for s in &f.snapshots {
        let mut line = format!(
            "  t = {}: front {}",
            f.units.time(s.t),
            f.units.position(s.front)
        );
        if f.inclusions {
            let lengths: Vec<String> = thresholds
                .iter()
                .zip(s.lengths.iter().zip(&s.at_least))
                .map(|(t, (l, at_least))| {
                    let relation = if *at_least { ">=" } else { "=" };
                    format!("L({t}) {relation} {l:.2} D")
                })
                .collect();
            let [b, a] = &s.integrity;
            if s.lengths.iter().all(|l| l.is_nan()) {
                // No zone yet: only the unshocked inclusions to describe.
                line += &format!(
                    ", no zone yet (the front is not in the suspension); ahead: aspect \
                     {:.3}, metal share of metal neighbours {:.2}, isolated {:.2}, fragments \
                     an inclusion {:.2}, interior {:.2}",
                    s.shape_ahead, a.metal_share, a.isolated, a.fragments, a.interior
                );
                if s.reflected {
                    line += " [after reflection]";
                }
                note!("{line}");
                continue;
            }
            line += &format!(
                ", {}, aspect behind {:.3} ahead {:.3}, metal share of metal neighbours \
                 behind {:.2} ahead {:.2}, isolated {:.2} / {:.2}, fragments an inclusion \
                 {:.2} / {:.2}, interior {:.2} / {:.2}",
                lengths.join(", "),
                s.shape_behind,
                s.shape_ahead,
                b.metal_share,
                a.metal_share,
                b.isolated,
                a.isolated,
                b.fragments,
                a.fragments,
                b.interior,
                a.interior
            );
            if s.resolution_limited() {
                line += " [resolution-limited]";
            }
        }
        if s.reflected {
            line += " [after reflection]";
        }
        note!("{line}");
    }
    if !spreads.is_empty() {
        let spreads: Vec<String> = thresholds
            .iter()
            .zip(spreads)
            .map(|(t, z)| match z.count {
                0 => format!("L({t}): no snapshot"),
                1 => format!("L({t}) = {:.2} D from one", z.mean),
                n => format!("L({t}) = {:.2} +- {:.2} D over {n}", z.mean, z.sd),
            })
            .collect();
        note!(
            "  mean and sd over the clean snapshots that see the whole zone: {}",
            spreads.join(", ")
        );
    }
}
