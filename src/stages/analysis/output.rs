//! The analysis written out: the NetCDF results and the printed report.

use super::AnalysisStage;
use super::findings::{Findings, SnapshotResult};
use super::integrity::Integrity;
use super::zones::ZoneSpread;
use crate::engine::stage::{Stage, StageContext};
use crate::io::results::{Column, Scalar, write_results};
use crate::io::schema::{self, VarSpec};
use crate::stages::{as_pairs, output_attributes};

/// Units and long_name of a scalar result that is not a comparison.
fn describe(name: &str) -> (&'static str, String) {
    let long_name = match name {
        "contact_time" => "time the wall shock reaches the suspension, from the Hugoniots",
        "right_wall_time" => "time the transmitted shock reaches the far wall, from the Hugoniots",
        "right_wall_reached_time" => {
            "time a wave from the far wall may first reach the measured region"
        }
        "fluid_pressure_oscillation" => {
            "rms oscillation of the fluid pressure behind the wall shock over its mean"
        }
        "reference_time" => "time of the reference snapshot the plateaus are read in",
        "reference_after_reflection" => {
            "1 where a reflected wave may have reached the reference snapshot's zone"
        }
        "reference_aspect_ratio_behind" => {
            "mean aspect ratio of the inclusions behind the front at the reference snapshot"
        }
        "reference_aspect_ratio_ahead" => {
            "mean aspect ratio of the inclusions ahead of the front at the reference snapshot"
        }
        "reference_resolution_limited" => {
            "1 where the reference snapshot's relaxation lengths are resolution-limited"
        }
        "l1_error_density" => "L1 error of the density against the exact solution",
        "l1_error_velocity" => "L1 error of the x velocity against the exact solution",
        "l1_error_pressure" => "L1 error of the pressure against the exact solution",
        other => return ("1", other.replace('_', " ")),
    };
    let units = match name {
        n if n.ends_with("_time") => "s",
        "l1_error_density" => "kg m-3",
        "l1_error_velocity" => "m s-1",
        "l1_error_pressure" => "Pa",
        _ => "1",
    };
    (units, long_name.to_string())
}

/// The CF units of a length given in sphere diameters: the diameter in metres
/// ("1e-6 m"), which UDUNITS reads as a scaled metre.
pub fn diameter_units(diameter: f64) -> String {
    format!("{diameter:e} m")
}

impl AnalysisStage {
    /// Write the findings `f` (and the zones' `spreads`) as the stage's NetCDF output:
    /// every result a variable with units and long_name (scalars 0-d, the reference
    /// snapshot's lengths and the snapshot means on `threshold`), text as global
    /// attributes.
    pub(super) fn write(
        &self,
        ctx: &StageContext,
        f: &Findings,
        spreads: &[ZoneSpread],
    ) -> Result<(), String> {
        let thresholds = &self.params.thresholds;
        let (n, m) = (f.snapshots.len(), thresholds.len());
        let mut scalars: Vec<Scalar> = vec![];
        let mut scalar = |name: String, units: &str, long_name: String, value: f64| {
            scalars.push(Scalar {
                name,
                units: units.into(),
                long_name,
                value,
                comment: None,
            });
        };
        for c in &f.comparisons {
            let what = c.description();
            scalar(
                format!("{}_simulated", c.name),
                c.units(),
                format!("{what}, simulated"),
                c.simulated,
            );
            scalar(
                format!("{}_exact", c.name),
                c.units(),
                format!("{what}, analytic"),
                c.exact,
            );
            scalar(
                format!("{}_relative_difference", c.name),
                "1",
                format!("{what}, (simulated - analytic) / |analytic|"),
                c.relative_difference(),
            );
        }
        let mut plain = |name: &str, value: f64| {
            let (units, long_name) = describe(name);
            scalar(name.to_string(), units, long_name, value);
        };
        for (name, t) in f.events.iter().chain(&f.extra) {
            plain(name, *t);
        }
        let reference = f.reference.map(|k| &f.snapshots[k]);
        if let Some(s) = reference {
            plain("reference_time", s.t);
            plain("reference_after_reflection", s.reflected as u8 as f64);
            if f.inclusions {
                plain("reference_aspect_ratio_behind", s.shape_behind);
                plain("reference_aspect_ratio_ahead", s.shape_ahead);
                plain(
                    "reference_resolution_limited",
                    s.resolution_limited() as u8 as f64,
                );
            }
        }
        if let Some(e) = &f.errors {
            plain("l1_error_density", e.density);
            plain("l1_error_velocity", e.velocity);
            plain("l1_error_pressure", e.pressure);
        }
        for (name, why) in &f.unmeasured {
            let var = format!("{name}_simulated");
            if let Some(s) = scalars.iter_mut().find(|s| s.name == var) {
                s.comment = Some(format!("not measured: {why}"));
            }
        }
        let attrs = output_attributes(self.name(), ctx.key, &self.params, &f.notes)?;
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
        // Lengths are in sphere diameters: their unit is the diameter, in metres.
        let diameter = diameter_units(self.config.geometry.diameter);
        let in_diameters = |spec: VarSpec<'static>| VarSpec {
            units: &diameter,
            ..spec
        };
        // The reference snapshot's lengths and the means over the clean snapshots, on
        // `threshold` (NaN without a reference snapshot or inclusions).
        let nan = vec![f64::NAN; m];
        let (ref_lengths, ref_at_least) = match reference {
            Some(s) if f.inclusions => (
                s.lengths.clone(),
                s.at_least.iter().map(|&b| b as u8 as f64).collect(),
            ),
            _ => (nan.clone(), nan.clone()),
        };
        let spread = |get: fn(&ZoneSpread) -> f64| -> Vec<f64> {
            if spreads.is_empty() {
                nan.clone()
            } else {
                spreads.iter().map(get).collect()
            }
        };
        let (means, sds, counts) = (
            spread(|z| z.mean),
            spread(|z| z.sd),
            spread(|z| z.count as f64),
        );
        let time = [schema::SNAPSHOT_DIM];
        let two = [schema::SNAPSHOT_DIM, "threshold"];
        let by_threshold = ["threshold"];
        let series = [schema::SERIES_DIM];
        let mut columns = vec![
            Column {
                spec: schema::SNAPSHOT_TIME,
                dims: &time,
                data: &times,
            },
            Column {
                spec: schema::THRESHOLD,
                dims: &by_threshold,
                data: thresholds,
            },
            Column {
                spec: schema::FRONT_POSITION,
                dims: &time,
                data: &front,
            },
            Column {
                spec: schema::FRONT_POSITION_EXACT,
                dims: &time,
                data: exact,
            },
            Column {
                spec: in_diameters(schema::RELAXATION_LENGTH),
                dims: &two,
                data: &lengths,
            },
            Column {
                spec: schema::RELAXATION_LENGTH_AT_LEAST,
                dims: &two,
                data: &at_least,
            },
            Column {
                spec: in_diameters(schema::REFERENCE_RELAXATION_LENGTH),
                dims: &by_threshold,
                data: &ref_lengths,
            },
            Column {
                spec: schema::REFERENCE_RELAXATION_LENGTH_AT_LEAST,
                dims: &by_threshold,
                data: &ref_at_least,
            },
            Column {
                spec: in_diameters(schema::RELAXATION_LENGTH_MEAN),
                dims: &by_threshold,
                data: &means,
            },
            Column {
                spec: in_diameters(schema::RELAXATION_LENGTH_SD),
                dims: &by_threshold,
                data: &sds,
            },
            Column {
                spec: schema::RELAXATION_LENGTH_SNAPSHOTS,
                dims: &by_threshold,
                data: &counts,
            },
            Column {
                spec: schema::SERIES_TIME,
                dims: &series,
                data: &series_times,
            },
            Column {
                spec: schema::SERIES_FRONT,
                dims: &series,
                data: &series_front,
            },
            Column {
                spec: schema::SERIES_FRONT_EXACT,
                dims: &series,
                data: &series_exact,
            },
            Column {
                spec: schema::AFTER_REFLECTION,
                dims: &time,
                data: &flag,
            },
            Column {
                spec: schema::ASPECT_RATIO_BEHIND,
                dims: &time,
                data: &behind,
            },
            Column {
                spec: schema::ASPECT_RATIO_AHEAD,
                dims: &time,
                data: &ahead,
            },
        ];
        columns.extend(integrity.iter().map(|(spec, data)| Column {
            spec: *spec,
            dims: &time,
            data,
        }));
        write_results(
            &ctx.output_path(self),
            &[
                (schema::SNAPSHOT_DIM, n),
                ("threshold", m),
                (schema::SERIES_DIM, series_times.len()),
            ],
            &as_pairs(&attrs),
            &scalars,
            &columns,
            &[],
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
                // No zone: only the inclusions ahead of the front to describe.
                line += &format!(
                    ", no zone ({}); ahead: aspect \
                     {:.3}, metal share of metal neighbours {:.2}, isolated {:.2}, fragments \
                     an inclusion {:.2}, interior {:.2}",
                    s.no_zone.unwrap_or("none measured"),
                    s.shape_ahead,
                    a.metal_share,
                    a.isolated,
                    a.fragments,
                    a.interior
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
