//! Figures drawn from cached artifacts alone, so `mesoshock figures` redraws them
//! computing nothing: for one pipeline the paper's Fig. 5 (section-averaged P, u_x and
//! volume fractions along x), the phase velocities u_f and u_M with the slip that
//! defines the relaxation zone, an x-t diagram of the mixture pressure and velocity
//! (from the impact's dense time series), and slices of
//! density, pressure and u_x through the particles (the paper's Figs. 2-4); for a study
//! the relaxation length over the first swept parameter. [`super::vtk_export`] exports a cached
//! particle file for ParaView the same way, from the artifact alone.

use super::convergence::Line;
use super::sweep::{LENGTH_COLUMN, Summary, thresholds_of};
use crate::config::PipelineConfig;
use crate::figures::{
    Curve, LineOptions, Map, Panel, Series, finite_range, line_panels, line_panels_with, maps,
    maps_equal_aspect,
};
use crate::io::netcdf_file::{read_column, read_number};
use crate::io::particle_states::read_snapshot;
use crate::io::profiles::{ProfileSet, read_profiles, read_series};
use crate::io::schema;
use crate::sph::particles::State;
use crate::stages::scene;
use std::path::{Path, PathBuf};

/// The cached outputs one pipeline's figures are drawn from.
pub struct Sources<'a> {
    /// The configuration (lengths, v0, thresholds).
    pub config: &'a PipelineConfig,
    /// impact output (particle snapshots).
    pub impact: &'a Path,
    /// average output (profiles).
    pub average: &'a Path,
    /// analysis output (fronts, reference snapshot).
    pub analysis: &'a Path,
}

/// The mixture's colour in every figure (dark grey).
const MIXTURE: (u8, u8, u8) = (40, 40, 40);
/// The fluid's colour in every figure (blue).
const FLUID: (u8, u8, u8) = (31, 119, 180);
/// The metal's colour in every figure (gold).
const METAL: (u8, u8, u8) = (214, 140, 0);
/// Colours of the slip thresholds, none a phase's.
const THRESHOLDS: [(u8, u8, u8); 4] = [
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (23, 190, 207),
];

/// A line in its own colour: a phase's, the front's, a threshold's.
fn phase(label: &str, x: &[f64], y: &[f64], scale: f64, colour: (u8, u8, u8)) -> Series {
    Series {
        colour: Some(colour),
        ..series(label, x, y, scale)
    }
}

fn series(label: &str, x: &[f64], y: &[f64], scale: f64) -> Series {
    Series {
        label: label.into(),
        x: x.to_vec(),
        y: y.iter().map(|v| v * scale).collect(),
        lower_bounds: vec![],
        colour: None,
    }
}

/// Draw every figure of one pipeline into `dir`; the paths written (without
/// extension: each is a .png and an .svg). Where the snapshots are given as times after
/// the contact (the paper's event-aligned times), the section averages and the slices
/// are drawn at every snapshot after it as well, named by that time
/// (`slices_11.1ns`): the paper's Figs. 2-5 at its own times.
pub fn pipeline_figures(src: &Sources, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let c = src.config;
    let set = read_profiles(src.average)?;
    let front = read_column(src.analysis, schema::FRONT_POSITION.name)?;
    let flagged = read_column(src.analysis, schema::AFTER_REFLECTION.name)?;
    // The snapshot shown: the last one no reflected wave has reached, else the last.
    let k = (0..set.times.len())
        .rev()
        .find(|&k| flagged.get(k) == Some(&0.0))
        .unwrap_or(set.times.len().saturating_sub(1));
    let front_at = |k: usize| front.get(k).copied().unwrap_or(f64::NAN);
    let mut written = vec![];
    let stem = dir.join("profiles");
    let reflection = reflection_bound(c, src.analysis)?;
    let marks = |k: usize| (front_at(k), reflection(set.times[k]));
    profiles(c, &set, k, marks(k), &stem, "")?;
    written.push(stem);
    let stem = dir.join("phase_velocities");
    phase_velocities(c, &set, k, front_at(k), &stem)?;
    written.push(stem);
    let stem = dir.join("x_t");
    x_t(c, src, &set, &*reflection, &stem)?;
    written.push(stem);
    if c.geometry.dims >= 2 {
        let stem = dir.join("slices");
        slices_at(src, k, front_at(k), &stem, "")?;
        written.push(stem);
    }
    if let Some(stem) = length_history(src, dir)? {
        written.push(stem);
    }
    if c.impact.snapshots_from_contact {
        let contact = read_number(src.analysis, "contact_time")?;
        for k in (0..set.times.len()).filter(|&k| set.times[k] > contact) {
            let after = format!("{:.1} ns after the contact", (set.times[k] - contact) * 1e9);
            let name = format!("{:.1}ns", (set.times[k] - contact) * 1e9);
            let stem = dir.join(format!("profiles_{name}"));
            profiles(c, &set, k, marks(k), &stem, &after)?;
            written.push(stem);
            if c.geometry.dims >= 2 {
                let stem = dir.join(format!("slices_{name}"));
                slices_at(src, k, front_at(k), &stem, &after)?;
                written.push(stem);
            }
        }
    }
    Ok(written)
}

/// The colour of the front's marker (light grey).
const FRONT: (u8, u8, u8) = (150, 150, 150);

/// A vertical line at `x` over the finite range of `series`, labelled `label` (the
/// front, the first reflection) in each panel of a profile. None where `x` is not
/// finite (no front yet), lies outside the panel's data (it would stretch the axis) or
/// the panel has no data.
fn marker(label: &str, x: f64, series: &[Series], colour: (u8, u8, u8)) -> Option<Series> {
    let drawn = |s: &Series| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(_, y)| y.is_finite())
            .map(|(&x, _)| x)
            .collect::<Vec<f64>>()
    };
    let (x_lo, x_hi) = finite_range(series.iter().flat_map(drawn))?;
    let (lo, hi) = finite_range(series.iter().flat_map(|s| s.y.iter().copied()))?;
    (x.is_finite() && (x_lo..=x_hi).contains(&x))
        .then(|| phase(label, &[x, x], &[lo, hi], 1.0, colour))
}

/// Where the earliest wave reflected from the left wall can be at each time, as the
/// analysis bounds it (NaN before it has left the wall; in a window, which has no left
/// wall; or in a scene without a suspension, whose analysis has no realised phi).
fn reflection_bound(
    c: &PipelineConfig,
    analysis: &Path,
) -> Result<Box<dyn Fn(f64) -> f64>, String> {
    let Ok(phi) = read_number(analysis, "metal_fraction_ahead_exact") else {
        return Ok(Box::new(|_| f64::NAN));
    };
    let waves = crate::stages::exact::waves::Waves::of(c, phi)?;
    Ok(Box::new(move |t| {
        waves.left_reflection_position(t).unwrap_or(f64::NAN)
    }))
}

/// The paper's Fig. 5 at snapshot `k`: section-averaged pressure, u_x and volume
/// fractions along x, the front at `front` and the earliest reflected wave at
/// `reflection` (m) marked in each panel where they lie in it; `after` (when not empty)
/// says the time after the contact.
fn profiles(
    c: &PipelineConfig,
    set: &ProfileSet,
    k: usize,
    (front, reflection): (f64, f64),
    stem: &Path,
    after: &str,
) -> Result<(), String> {
    let d = c.geometry.diameter;
    let x: Vec<f64> = set.x.iter().map(|x| x / d).collect();
    let mut panels = vec![
        Panel {
            y_label: "pressure (GPa)".into(),
            series: vec![
                phase(
                    "mixture",
                    &x,
                    set.field("pressure_mixture", k),
                    1e-9,
                    MIXTURE,
                ),
                phase("fluid", &x, set.field("pressure_fluid", k), 1e-9, FLUID),
                phase("metal", &x, set.field("pressure_metal", k), 1e-9, METAL),
            ],
            log_y: false,
        },
        Panel {
            y_label: "x velocity (m/s)".into(),
            series: vec![phase(
                "mixture",
                &x,
                set.field("velocity_x_mixture", k),
                1.0,
                MIXTURE,
            )],
            log_y: false,
        },
        Panel {
            y_label: "volume fraction".into(),
            series: vec![
                phase(
                    "fluid",
                    &x,
                    set.field("volume_fraction_fluid", k),
                    1.0,
                    FLUID,
                ),
                phase(
                    "metal",
                    &x,
                    set.field("volume_fraction_metal", k),
                    1.0,
                    METAL,
                ),
            ],
            log_y: false,
        },
    ];
    for panel in &mut panels {
        let marks = [
            marker("front", front / d, &panel.series, FRONT),
            marker(
                "first reflection (earliest)",
                reflection / d,
                &panel.series,
                REFLECTION,
            ),
        ];
        panel.series.extend(marks.into_iter().flatten());
    }
    line_panels(
        stem,
        &format!(
            "Section averages at t = {:.3} ns{} (paper Fig. 5)",
            set.times[k] * 1e9,
            parenthesised(after)
        ),
        "x / D",
        &panels,
    )
}

/// ", text" for a non-empty text.
fn parenthesised(text: &str) -> String {
    if text.is_empty() {
        String::new()
    } else {
        format!(", {text}")
    }
}

/// Phase velocities and the slip at snapshot `k`, with the thresholds that define the
/// zone drawn over the stretch the slip is measured on (a window's profiles are NaN
/// outside the window, whose virtual box may be a hundred times longer).
fn phase_velocities(
    c: &PipelineConfig,
    set: &ProfileSet,
    k: usize,
    front: f64,
    stem: &Path,
) -> Result<(), String> {
    let d = c.geometry.diameter;
    let x: Vec<f64> = set.x.iter().map(|x| x / d).collect();
    let v0 = c.impact.v0;
    let (uf, um) = (
        set.field("velocity_x_fluid", k),
        set.field("velocity_x_metal", k),
    );
    // The slip axis spans what the zone is read from: down to a twentieth of the
    // smallest threshold; less (round-off ahead of the front) is drawn on that floor.
    let smallest = c
        .analysis
        .thresholds
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let floor = if smallest.is_finite() {
        smallest / 20.0
    } else {
        1e-3
    };
    let slip: Vec<f64> = uf
        .iter()
        .zip(um)
        .map(|(a, b)| {
            let s = (a - b).abs() / v0;
            if s.is_nan() { s } else { s.max(floor) }
        })
        .collect();
    let measured = x.iter().zip(&slip).filter(|(_, s)| s.is_finite());
    let (lo, hi) = finite_range(measured.map(|(&x, _)| x)).unwrap_or((x[0], x[x.len() - 1]));
    let mut slip_series = vec![phase("|u_fluid − u_metal| / v0", &x, &slip, 1.0, MIXTURE)];
    for (k, thr) in c.analysis.thresholds.iter().enumerate() {
        slip_series.push(phase(
            &format!("threshold {thr}"),
            &[lo, hi],
            &[*thr, *thr],
            1.0,
            THRESHOLDS[k % THRESHOLDS.len()],
        ));
    }
    line_panels(
        stem,
        &format!(
            "Phase velocities at t = {:.3} ns, front at x = {:.2} D",
            set.times[k] * 1e9,
            front / d
        ),
        "x / D",
        &[
            Panel {
                y_label: "x velocity (m/s)".into(),
                series: vec![
                    phase("fluid", &x, uf, 1.0, FLUID),
                    phase("metal", &x, um, 1.0, METAL),
                ],
                log_y: false,
            },
            Panel {
                y_label: format!("slip / v0 (floor {floor:.0e})"),
                series: slip_series,
                log_y: true,
            },
        ],
    )
}

/// x-t diagram: mixture pressure and velocity over the impact's dense time series (the
/// snapshots when the run recorded none), with the front and the `reflection` bound
/// drawn over it ([`x_t_curves`]).
fn x_t(
    c: &PipelineConfig,
    src: &Sources,
    set: &ProfileSet,
    reflection: &dyn Fn(f64) -> f64,
    stem: &Path,
) -> Result<(), String> {
    let d = c.geometry.diameter;
    let dense = read_series(src.average)?;
    let (xt, what) = if dense.times.len() >= 2 {
        (&dense, format!("{} records", dense.times.len()))
    } else {
        (set, format!("{} snapshots", set.times.len()))
    };
    let curves = x_t_curves(c, src, &xt.times, reflection)?;
    let map = |title: &str, field: &str, scale: f64, colour_label: &str| Map {
        title: title.into(),
        x: xt.x.iter().map(|x| x / d).collect(),
        y: xt.times.iter().map(|t| t * 1e9).collect(),
        values: (0..xt.times.len())
            .flat_map(|k| xt.field(field, k).iter().map(move |v| v * scale))
            .collect(),
        colour_label: colour_label.into(),
        log_colour: false,
        curves: curves.clone(),
    };
    maps(
        stem,
        &format!("x-t diagram of the section averages ({what})"),
        "x / D",
        "t (ns)",
        &[
            map(
                "mixture pressure",
                "pressure_mixture",
                1e-9,
                "pressure (GPa)",
            ),
            map(
                "mixture x velocity",
                "velocity_x_mixture",
                1.0,
                "x velocity (m/s)",
            ),
        ],
    )
}

/// The colour of the first reflection's bound on the x-t maps (red).
const REFLECTION: (u8, u8, u8) = (230, 50, 50);

/// The lines over an x-t map (x in D, t in ns) at `times`: the measured front (white),
/// and the earliest a wave reflected from a wall can be, as the analysis bounds it (red:
/// the left wall's reflection running back at the fastest signal speed, and the time
/// the transmitted shock reaches the right wall, after which everything may feel it).
fn x_t_curves(
    c: &PipelineConfig,
    src: &Sources,
    times: &[f64],
    reflection: &dyn Fn(f64) -> f64,
) -> Result<Vec<Curve>, String> {
    let d = c.geometry.diameter;
    let t = read_column(src.analysis, schema::SERIES_TIME.name)?;
    let x = read_column(src.analysis, schema::SERIES_FRONT.name)?;
    let mut curves = vec![Curve {
        label: "front".into(),
        points: t.iter().zip(&x).map(|(t, x)| (x / d, t * 1e9)).collect(),
        colour: (255, 255, 255),
    }];
    let points: Vec<(f64, f64)> = times
        .iter()
        .map(|&t| (reflection(t) / d, t * 1e9))
        .collect();
    if points.iter().any(|p| p.0.is_finite()) {
        curves.push(Curve {
            label: "first reflection (earliest)".into(),
            points,
            colour: REFLECTION,
        });
    }
    let wall = read_number(src.analysis, "right_wall_time").unwrap_or(f64::INFINITY) * 1e9;
    if times.last().is_some_and(|&t| t * 1e9 >= wall) {
        let (lo, hi) = (-c.geometry.fluid_length, c.geometry.suspension_length);
        curves.push(Curve {
            label: "right wall reached".into(),
            points: vec![(lo / d, wall), (hi / d, wall)],
            colour: REFLECTION,
        });
    }
    Ok(curves)
}

/// The slices of snapshot `k` centred on its front (the box's start when it has none).
fn slices_at(src: &Sources, k: usize, front: f64, stem: &Path, after: &str) -> Result<(), String> {
    let centre = if front.is_finite() { front } else { 0.0 };
    match src.config.geometry.dims {
        2 => slices::<2>(src, k, centre, stem, after),
        _ => slices::<3>(src, k, centre, stem, after),
    }
}

/// The relaxation lengths against time after the contact, one line per threshold (open
/// circles: lower bounds; snapshots a reflected wave may have reached left out), over
/// the gold's integrity behind the front: does a steady zone form, when, and how
/// resolved are the spheres it is read from? `dir/relaxation_lengths.{png,svg}`; none
/// where the scene has no zone (no snapshot measures a length).
fn length_history(src: &Sources, dir: &Path) -> Result<Option<PathBuf>, String> {
    let a = src.analysis;
    let times = read_column(a, schema::SNAPSHOT_TIME.name)?;
    let thresholds = read_column(a, schema::THRESHOLD.name)?;
    let lengths = read_column(a, schema::RELAXATION_LENGTH.name)?;
    if !lengths.iter().any(|l| l.is_finite()) || thresholds.is_empty() {
        return Ok(None);
    }
    let at_least = read_column(a, schema::RELAXATION_LENGTH_AT_LEAST.name)?;
    let flagged = read_column(a, schema::AFTER_REFLECTION.name)?;
    let contact = read_number(a, "contact_time")?;
    let m = thresholds.len();
    let x: Vec<f64> = times.iter().map(|t| (t - contact) * 1e9).collect();
    let clean = |k: usize| flagged.get(k) == Some(&0.0);
    let lines: Vec<Series> = thresholds
        .iter()
        .enumerate()
        .map(|(i, thr)| Series {
            label: format!("|u_f - u_M| > {thr} v0"),
            x: x.clone(),
            y: (0..times.len())
                .map(|k| {
                    if clean(k) {
                        lengths[k * m + i]
                    } else {
                        f64::NAN
                    }
                })
                .collect(),
            lower_bounds: (0..times.len())
                .map(|k| at_least[k * m + i] == 1.0)
                .collect(),
            colour: None,
        })
        .collect();
    let share = |spec: schema::VarSpec, label: &str| -> Result<Series, String> {
        Ok(series(label, &x, &read_column(a, spec.name)?, 1.0))
    };
    let integrity = vec![
        share(
            schema::METAL_SHARE_BEHIND,
            "metal share of metal neighbours",
        )?,
        share(
            schema::INTERIOR_METAL_BEHIND,
            "interior metal (no fluid within 1.5 spacings)",
        )?,
    ];
    let stem = dir.join("relaxation_lengths");
    line_panels_with(
        &stem,
        "Relaxation lengths against time after the contact",
        "t - t_contact (ns)",
        &[
            Panel {
                y_label: "relaxation length / D".into(),
                series: lines,
                log_y: false,
            },
            Panel {
                y_label: "gold behind the front".into(),
                series: integrity,
                log_y: false,
            },
        ],
        LineOptions {
            log_x: false,
            markers: true,
            categorical: false,
        },
    )?;
    Ok(Some(stem))
}

/// Density, pressure and x velocity in the lattice plane nearest mid-depth in z (3D)
/// over a stretch of x centred on the front (10 D, or three cross-sections if wider;
/// the whole box if shorter), drawn to scale, density on a log scale so that the
/// water's shock shows beside the gold.
fn slices<const D: usize>(
    src: &Sources,
    k: usize,
    centre: f64,
    stem: &Path,
    after: &str,
) -> Result<(), String> {
    let c = src.config;
    let g = &c.geometry;
    let h = g.diameter / g.particles_per_diameter as f64;
    let state: State<D> = read_snapshot(src.impact, k)?;
    let materials = scene::materials(c)?;
    // Wide enough for a few spheres either side of the front, narrow enough that the
    // cross-section, drawn to scale, is not a sliver.
    let half = (5.0 * g.diameter).max(1.5 * g.cross_section);
    let (lo, hi) = (
        (centre - half).max(-g.fluid_length),
        (centre + half).min(g.suspension_length),
    );
    let nx = (((hi - lo) / h).round() as usize).max(1);
    let ny = ((g.cross_section / h).round() as usize).max(1);
    let mut sums = vec![[0.0f64; 4]; nx * ny];
    let p = &state.particles;
    // The lattice plane nearest the middle, with room for particles that moved a little.
    let plane = ((ny / 2) as f64 + 0.5) * h;
    for i in 0..p.len() {
        let x = p.x[i];
        if D == 3 && (x[2] - plane).abs() > 0.75 * h {
            continue;
        }
        if x[0] < lo || x[0] >= hi {
            continue;
        }
        let ix = (((x[0] - lo) / h) as usize).min(nx - 1);
        let iy = ((x[1].rem_euclid(g.cross_section) / h) as usize).min(ny - 1);
        let m = materials.get(p.material[i]);
        let pressure = m
            .eos
            .state(p.rho[i], p.internal_energy(i))
            .map(|s| s.p)
            .unwrap_or(f64::NAN);
        let cell = &mut sums[iy * nx + ix];
        cell[0] += p.rho[i];
        cell[1] += pressure;
        cell[2] += p.v[i][0];
        cell[3] += 1.0;
    }
    let field = |f: usize, scale: f64| -> Vec<f64> {
        sums.iter()
            .map(|s| {
                if s[3] > 0.0 {
                    s[f] / s[3] * scale
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let xs: Vec<f64> = (0..nx)
        .map(|i| (lo + (i as f64 + 0.5) * h) / g.diameter)
        .collect();
    let ys: Vec<f64> = (0..ny).map(|i| (i as f64 + 0.5) * h / g.diameter).collect();
    let map = |title: &str, values, label: &str| Map {
        title: title.into(),
        x: xs.clone(),
        y: ys.clone(),
        values,
        colour_label: label.into(),
        log_colour: false,
        curves: vec![],
    };
    // A title that also names the time after the contact has room for less.
    let plane = match (D, after.is_empty()) {
        (3, true) => "the lattice plane nearest mid-depth in z",
        (3, false) => "the mid-depth plane",
        _ => "the plane",
    };
    maps_equal_aspect(
        stem,
        &format!(
            "Particles in {plane}, t = {:.3} ns{} (paper Figs. 2-4)",
            state.t * 1e9,
            parenthesised(after)
        ),
        "x / D",
        "y / D",
        &[
            Map {
                log_colour: true,
                curves: vec![],
                ..map("density (log scale)", field(0, 1.0), "kg/m³")
            },
            map("pressure", field(1, 1e-9), "GPa"),
            map("x velocity", field(2, 1.0), "m/s"),
        ],
    )
}

/// The study's plot: relaxation length (in D) over the first swept parameter.
/// With one group of runs (see [`line_groups`]), one line per threshold: the top panel
/// at each run's reference snapshot, the bottom one the mean over the snapshots that
/// see the whole zone, which one snapshot's sphere-by-sphere noise moves less. With
/// several (cases, or a resolution study's schemes), one panel per threshold and a line
/// per group, so that the groups can be compared: [`grouped_lines`].
/// `dir/relaxation_length.{png,svg}`.
pub fn study_figures(summary: &Summary, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Some(parameter) = summary.parameters.first() else {
        return Ok(vec![]);
    };
    let groups = line_groups(summary);
    let thresholds = thresholds_of(&summary.columns());
    let stem = dir.join("relaxation_length");
    // A seed names a placement, not a quantity: its runs are categories.
    let options = LineOptions {
        log_x: false,
        markers: true,
        categorical: parameter.rsplit('.').next() == Some("seed"),
    };
    if groups.len() > 1 {
        let panels: Vec<Panel> = thresholds
            .iter()
            .map(|t| Panel {
                y_label: format!("L({t} v0) / D"),
                series: grouped_lines(summary, &groups, t),
                log_y: false,
            })
            .collect();
        if !panels.is_empty() {
            line_panels_with(
                &stem,
                &format!("Relaxation length over {parameter}: snapshot means (open: lower bounds)"),
                parameter,
                &panels,
                options,
            )?;
            return Ok(vec![stem]);
        }
    }
    let at_reference = thresholds
        .iter()
        .flat_map(|t| length_lines(summary, &groups, t, ""))
        .collect();
    let mean = thresholds
        .iter()
        .flat_map(|t| length_lines(summary, &groups, t, "_mean"))
        .collect();
    line_panels_with(
        &stem,
        &format!("Relaxation length over {parameter}"),
        parameter,
        &[
            Panel {
                y_label: "at the reference snapshot / D".into(),
                series: at_reference,
                log_y: false,
            },
            Panel {
                y_label: "mean over the snapshots / D".into(),
                series: mean,
                log_y: false,
            },
        ],
        options,
    )?;
    Ok(vec![stem])
}

/// Threshold `threshold`'s line of each group: the snapshot mean of each run, or where
/// no snapshot saw the whole zone, the length at its reference snapshot (an open circle
/// where that is a lower bound).
fn grouped_lines(summary: &Summary, groups: &[LineGroup], threshold: &str) -> Vec<Series> {
    let column = format!("{LENGTH_COLUMN}{threshold}");
    let mean = summary.column(&format!("{column}_mean"));
    let at_reference = summary.column(&column);
    let bound = summary.column(&format!("{column}_is_lower_bound"));
    groups
        .iter()
        .map(|g| {
            let value = |k: usize| {
                if mean[k].is_finite() {
                    (mean[k], false)
                } else {
                    (at_reference[k], bound[k] == 1.0)
                }
            };
            Series {
                label: if g.label.is_empty() {
                    "all runs".into()
                } else {
                    g.label.clone()
                },
                x: g.x(summary),
                y: g.rows.iter().map(|&k| value(k).0).collect(),
                lower_bounds: g.rows.iter().map(|&k| value(k).1).collect(),
                colour: None,
            }
        })
        .collect()
}

/// Runs drawn as one line: the same case and the same values of every swept parameter
/// but the first. Its label (empty when the study has one group), and its rows.
struct LineGroup {
    label: String,
    rows: Vec<usize>,
}

impl LineGroup {
    /// Its runs' values of the first swept parameter (NaN where a run has none).
    fn x(&self, summary: &Summary) -> Vec<f64> {
        self.rows
            .iter()
            .map(|&k| summary.rows[k].values[0].parse().unwrap_or(f64::NAN))
            .collect()
    }
}

/// The study's line groups, in the order their first run appears; a label names the
/// case where there are several and each other parameter that varies, by the last part
/// of its path ("kind contact, smoothing 1.3").
fn line_groups(summary: &Summary) -> Vec<LineGroup> {
    let key = |k: usize| {
        let r = &summary.rows[k];
        (
            r.case.clone(),
            r.values.get(1..).unwrap_or_default().to_vec(),
        )
    };
    let mut keys: Vec<(String, Vec<String>)> = vec![];
    let mut rows: Vec<Vec<usize>> = vec![];
    for k in 0..summary.rows.len() {
        let kk = key(k);
        match keys.iter().position(|x| *x == kk) {
            Some(g) => rows[g].push(k),
            None => {
                keys.push(kk);
                rows.push(vec![k]);
            }
        }
    }
    let several_cases = keys.iter().any(|(c, _)| *c != keys[0].0);
    let others = keys.first().map_or(0, |k| k.1.len());
    let varies: Vec<bool> = (0..others)
        .map(|i| keys.iter().any(|(_, v)| v.get(i) != keys[0].1.get(i)))
        .collect();
    keys.into_iter()
        .zip(rows)
        .map(|((case, values), rows)| {
            let mut parts = vec![];
            if several_cases {
                parts.push(case);
            }
            for (i, v) in values.iter().enumerate() {
                if varies.get(i) == Some(&true) && !v.is_empty() {
                    let path = &summary.parameters[i + 1];
                    let name = path.rsplit('.').next().unwrap_or(path);
                    parts.push(format!("{name} {v}"));
                }
            }
            LineGroup {
                label: parts.join(", "),
                rows,
            }
        })
        .collect()
}

/// One line per group of column `relaxation_length_D_<threshold><suffix>` over the
/// first swept parameter; the reference snapshot's lengths (no suffix) mark lower
/// bounds.
fn length_lines(
    summary: &Summary,
    groups: &[LineGroup],
    threshold: &str,
    suffix: &str,
) -> Vec<Series> {
    let column = format!("{LENGTH_COLUMN}{threshold}");
    let y = summary.column(&format!("{column}{suffix}"));
    let bound = summary.column(&format!("{column}_is_lower_bound"));
    let mut lines = vec![];
    for group in groups {
        let rows = &group.rows;
        let lower_bounds: Vec<bool> = rows
            .iter()
            .map(|&k| suffix.is_empty() && bound[k] == 1.0)
            .collect();
        let bounded = lower_bounds.contains(&true);
        let x = group.x(summary);
        // A case that does not sweep this parameter has nothing to draw here.
        if !x.iter().any(|v| v.is_finite()) {
            continue;
        }
        lines.push(Series {
            label: format!(
                "{}|u_f - u_M| > {threshold} v0{}",
                if group.label.is_empty() {
                    String::new()
                } else {
                    format!("{}: ", group.label)
                },
                if bounded {
                    " (open circles: lower bounds)"
                } else {
                    ""
                }
            ),
            x,
            y: rows.iter().map(|&k| y[k]).collect(),
            lower_bounds,
            colour: None,
        });
    }
    lines
}

/// A convergence study's charts: per case, one log-log panel per quantity of its error
/// against the impact's particle-steps, one line per scheme with its observed order in
/// the legend; `dir/convergence_<case>.{png,svg}`.
pub fn convergence_figures(lines: &[Line], dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut cases: Vec<&str> = vec![];
    for l in lines {
        if !cases.contains(&l.case.as_str()) {
            cases.push(&l.case);
        }
    }
    let mut stems = vec![];
    for case in cases {
        let mut quantities: Vec<&str> = vec![];
        for l in lines.iter().filter(|l| l.case == case) {
            if !quantities.contains(&l.quantity.as_str()) {
                quantities.push(&l.quantity);
            }
        }
        let panels: Vec<Panel> = quantities
            .iter()
            .map(|q| Panel {
                y_label: quantity_label(q),
                series: lines
                    .iter()
                    .filter(|l| l.case == case && l.quantity == *q)
                    .map(|l| Series {
                        label: if l.order.is_finite() {
                            format!("{} (order {:.2})", l.label, l.order)
                        } else {
                            format!("{} (order n/a)", l.label)
                        },
                        x: l.points.iter().map(|p| p.particle_evaluations).collect(),
                        y: l.points.iter().map(|p| p.error).collect(),
                        lower_bounds: vec![],
                        colour: None,
                    })
                    .collect(),
                log_y: true,
            })
            .collect();
        let stem = dir.join(format!("convergence_{case}"));
        line_panels_with(
            &stem,
            &format!("Error against cost: {case}"),
            "cost: particles x rate evaluations of the impact",
            &panels,
            LineOptions {
                log_x: true,
                markers: true,
                categorical: false,
            },
        )?;
        stems.push(stem);
    }
    Ok(stems)
}

/// The y label of a convergence panel.
fn quantity_label(q: &str) -> String {
    match q {
        "l1_error_density" => "L1 error of density (kg/m³)".into(),
        "l1_error_velocity" => "L1 error of x velocity (m/s)".into(),
        "l1_error_pressure" => "L1 error of pressure (Pa)".into(),
        q => {
            let (name, against) = match q.strip_suffix(" vs finest") {
                Some(name) => (name.trim_end_matches("_simulated"), "vs finest"),
                None => (q, "rel. error"),
            };
            format!("{} ({against})", name.replace('_', " "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_length_columns_name_thresholds() {
        let columns: Vec<String> = [
            "relaxation_length_D_0.1",
            "relaxation_length_D_0.1_is_lower_bound",
            "relaxation_length_D_0.1_mean",
            "relaxation_length_D_0.1_sd",
            "relaxation_length_D_0.05",
            "relaxation_length_D_0.05_snapshots",
            "fluid_pressure_simulated",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(thresholds_of(&columns), ["0.1", "0.05"]);
    }

    #[test]
    fn runs_that_differ_only_in_the_first_parameter_make_one_line() {
        use crate::studies::sweep::Row;
        let row = |case: &str, values: [&str; 3]| Row {
            case: case.into(),
            values: values.iter().map(|v| v.to_string()).collect(),
            analysis: PathBuf::new(),
            failure: String::new(),
            numbers: vec![],
        };
        let summary = Summary {
            parameters: vec![
                "geometry.particles_per_diameter".into(),
                "impact.scheme.kind".into(),
                "impact.cfl".into(),
            ],
            rows: vec![
                row("base", ["5", "contact", "0.3"]),
                row("base", ["5", "monaghan", "0.3"]),
                row("base", ["8", "contact", "0.3"]),
                row("base", ["8", "monaghan", "0.3"]),
            ],
        };
        let groups = line_groups(&summary);
        let seen: Vec<(&str, &[usize])> = groups
            .iter()
            .map(|g| (g.label.as_str(), g.rows.as_slice()))
            .collect();
        // The cfl is the same in every run, so it is not named.
        assert_eq!(
            seen,
            [
                ("kind contact", &[0, 2][..]),
                ("kind monaghan", &[1, 3][..])
            ]
        );
        // One case and one swept parameter: one line, no label.
        let single = Summary {
            parameters: vec!["impact.v0".into()],
            rows: vec![row("base", ["1", "", ""]), row("base", ["2", "", ""])],
        };
        let groups = line_groups(&single);
        assert_eq!(groups.len(), 1);
        assert_eq!(groups[0].label, "");
        assert_eq!(groups[0].rows, [0, 1]);
    }
}
