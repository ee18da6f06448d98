//! Each kind of figure drawn into a temporary folder and checked on disk. Set
//! `FIGURES_SAMPLES=/some/dir` to keep a copy of every figure for looking at.

use std::path::Path;

use super::*;

/// Checks `stem.png` (size, mostly not blank) and `stem.svg` (contains `texts`).
fn check(stem: &Path, width: u32, height: u32, texts: &[&str]) {
    let png = with_ext(stem, "png");
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.len() > 10_000,
        "{} is only {} bytes",
        png.display(),
        bytes.len()
    );
    let mut reader = png::Decoder::new(bytes.as_slice()).read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((frame.width, frame.height), (width, height));
    let inked = pixels.iter().filter(|&&b| b < 200).count();
    assert!(inked > pixels.len() / 100, "{} looks blank", png.display());

    let svg = std::fs::read_to_string(with_ext(stem, "svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for t in texts {
        assert!(svg.contains(t), "{}.svg lacks {t:?}", stem.display());
    }
    // The PNG's font travels with the SVG, and all its text is set in it.
    assert!(
        svg.contains(
            "@font-face{font-family:\"mesoshock-ubuntu-light\";src:url(data:font/ttf;base64,AAEAAA"
        ),
        "{}.svg embeds no font",
        stem.display()
    );
    assert!(
        !svg.contains("font-family=\"sans-serif\""),
        "{}.svg",
        stem.display()
    );
    if let Ok(dir) = std::env::var("FIGURES_SAMPLES") {
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["png", "svg"] {
            let from = with_ext(stem, ext);
            std::fs::copy(&from, Path::new(&dir).join(from.file_name().unwrap())).unwrap();
        }
    }
}

fn series(label: &str, x: &[f64], f: impl Fn(f64) -> f64) -> Series {
    Series {
        label: label.into(),
        x: x.to_vec(),
        y: x.iter().map(|&x| f(x)).collect(),
        lower_bounds: vec![],
        colour: None,
    }
}

#[test]
fn stacked_line_panels() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("probe_history");
    let t: Vec<f64> = (0..400).map(|i| i as f64 * 2.5e-9).collect();
    let pressure = Panel {
        y_label: "pressure [Pa]".into(),
        series: (0..3)
            .map(|k| {
                let delay = 2e-7 * k as f64;
                series(&format!("probe {k}"), &t, |t| {
                    1e9 / (1.0 + (-(t - delay) / 2e-8).exp())
                })
            })
            .collect(),
        log_y: false,
    };
    let velocity = Panel {
        y_label: "velocity [m/s]".into(),
        series: vec![series("particle velocity", &t, |t| 300.0 * (t * 1e7).sin())],
        log_y: false,
    };
    line_panels(&stem, "Probe histories", "time [s]", &[pressure, velocity]).unwrap();
    check(
        &stem,
        1000,
        TITLE_HEIGHT + 2 * PANEL_HEIGHT,
        &[
            "Probe histories",
            "time [s]",
            "pressure [Pa]",
            "velocity [m/s]",
            "probe 2",
        ],
    );
}

#[test]
fn log_log_sweep_with_markers() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("convergence");
    let cost = [1e2, 4e2, 1.6e3, 6.4e3, 2.56e4];
    let panel = Panel {
        y_label: "L1 density error".into(),
        series: vec![
            series("contact SPH", &cost, |c| 3.0 / c.sqrt()),
            Series {
                // The last two points only lower bounds: drawn as open circles.
                lower_bounds: vec![false, false, false, true, true],
                colour: None,
                ..series("first order", &cost, |c| 10.0 / c)
            },
        ],
        log_y: true,
    };
    let options = LineOptions {
        log_x: true,
        markers: true,
        categorical: false,
    };
    line_panels_with(
        &stem,
        "Error against cost",
        "CPU seconds",
        &[panel],
        options,
    )
    .unwrap();
    check(
        &stem,
        1000,
        TITLE_HEIGHT + PANEL_HEIGHT,
        &[
            "Error against cost",
            "CPU seconds",
            "L1 density error",
            "first order",
        ],
    );
}

/// A categorical x axis (seeds): one labelled place per distinct value in order, the
/// values between them unlabelled, dots not joined by lines.
#[test]
fn categorical_axis_labels_each_value_and_joins_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("seeds");
    let panel = Panel {
        y_label: "L / D".into(),
        series: vec![Series {
            label: "L(0.1)".into(),
            x: vec![7.0, 1.0, 3.0],
            y: vec![150.0, 120.0, 180.0],
            ..Series::default()
        }],
        log_y: false,
    };
    let options = LineOptions {
        categorical: true,
        ..LineOptions::default()
    };
    line_panels_with(&stem, "Over the seed", "geometry.seed", &[panel], options).unwrap();
    check(&stem, 1000, TITLE_HEIGHT + PANEL_HEIGHT, &["geometry.seed"]);
    let svg = std::fs::read_to_string(with_ext(&stem, "svg")).unwrap();
    let tick = |v: &str| svg.contains(&format!(">\n{v}\n</text>"));
    assert!(tick("1") && tick("3") && tick("7"), "{svg}");
    assert!(
        !tick("2") && !tick("5"),
        "a place between the seeds is labelled"
    );
    // A polyline through points in the series' colour (tab10's first) would be a line
    // joining dots (the legend's swatch is an empty one).
    let joined = svg.lines().any(|l| {
        l.starts_with("<polyline") && l.contains("stroke=\"#1F77B4\"") && !l.contains("points=\"\"")
    });
    assert!(!joined, "the seeds' dots are joined");
}

#[test]
fn nan_gaps_all_nan_and_empty_series() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("gaps");
    let x: Vec<f64> = (0..100).map(f64::from).collect();
    let gappy = series("with gaps", &x, |x| {
        if (30.0..40.0).contains(&x) || x == 60.0 || x == 62.0 {
            f64::NAN
        } else {
            (x / 10.0).sin()
        }
    });
    let all_nan = series("all NaN", &x, |_| f64::NAN);
    let empty = Series {
        label: "empty".into(),
        x: vec![],
        y: vec![],
        lower_bounds: vec![],
        colour: None,
    };
    let linear = Panel {
        y_label: "signal".into(),
        series: vec![gappy.clone(), all_nan.clone(), empty.clone()],
        log_y: false,
    };
    // On a log axis the negative half of the sine is a gap too.
    let log = Panel {
        y_label: "log signal".into(),
        series: vec![gappy, all_nan.clone()],
        log_y: true,
    };
    let nothing = Panel {
        y_label: "nothing".into(),
        series: vec![all_nan, empty],
        log_y: true,
    };
    line_panels(&stem, "Gaps", "index", &[linear, log, nothing]).unwrap();
    check(
        &stem,
        1000,
        TITLE_HEIGHT + 3 * PANEL_HEIGHT,
        &["Gaps", "index", "all NaN (no data)", "empty (no data)"],
    );
}

#[test]
fn stacked_maps_with_nan_cells() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("maps");
    let (nx, nt) = (200, 80);
    let x: Vec<f64> = (0..nx).map(|i| (i as f64 + 0.5) * 1e-5).collect();
    let t: Vec<f64> = (0..nt).map(|i| i as f64 * 1e-8).collect();
    let mut p = Vec::new();
    for &ti in &t {
        for &xi in &x {
            p.push(if xi < 1500.0 * ti { 2e9 } else { 1e5 });
        }
    }
    let xt = Map {
        title: "pressure over x and t".into(),
        x: x.clone(),
        y: t,
        values: p,
        colour_label: "pressure [Pa]".into(),
        log_colour: false,
        curves: vec![],
    };
    let ny = 50;
    let y: Vec<f64> = (0..ny).map(|i| (i as f64 + 0.5) * 1e-5).collect();
    let mut rho = Vec::new();
    for &yi in &y {
        for &xi in &x {
            let r = ((xi - 1e-3).powi(2) + (yi - 2.5e-4).powi(2)).sqrt();
            rho.push(if r < 1e-4 {
                f64::NAN
            } else {
                1000.0 + 5000.0 * (-r / 3e-4).exp()
            });
        }
    }
    let slice = Map {
        title: "density slice, hole of NaN".into(),
        x,
        y,
        values: rho,
        colour_label: "density [kg/m3]".into(),
        log_colour: false,
        curves: vec![],
    };
    maps(&stem, "Shock maps", "x [m]", "t or y [m, s]", &[xt, slice]).unwrap();
    check(
        &stem,
        1000,
        TITLE_HEIGHT + 2 * PANEL_HEIGHT,
        &[
            "Shock maps",
            "x [m]",
            "t or y [m, s]",
            "pressure [Pa]",
            "density [kg/m3]",
        ],
    );
}

#[test]
fn degenerate_maps_and_fine_grids() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("odd_maps");
    let all_nan = Map {
        title: "all NaN".into(),
        x: vec![0.0, 1.0, 2.0],
        y: vec![0.0, 1.0],
        values: vec![f64::NAN; 6],
        colour_label: "nothing".into(),
        log_colour: false,
        curves: vec![],
    };
    let one_cell = Map {
        title: "one cell".into(),
        x: vec![5.0],
        y: vec![7.0],
        values: vec![3.0],
        colour_label: "constant".into(),
        log_colour: false,
        curves: vec![],
    };
    // Finer than the picture in both directions: drawn block-averaged.
    let (nx, ny) = (3000, 700);
    let fine = Map {
        title: "fine grid".into(),
        x: (0..nx).map(f64::from).collect(),
        y: (0..ny).map(f64::from).collect(),
        values: (0..nx * ny)
            .map(|i| f64::from(i % nx).sin() + f64::from(i / nx) / 100.0)
            .collect(),
        colour_label: "wiggle".into(),
        log_colour: false,
        curves: vec![],
    };
    maps(&stem, "Odd maps", "x", "y", &[all_nan, one_cell, fine]).unwrap();
    check(
        &stem,
        1000,
        TITLE_HEIGHT + 3 * PANEL_HEIGHT,
        &["Odd maps", "all NaN (no data)", "fine grid"],
    );
    let svg = std::fs::metadata(with_ext(&stem, "svg")).unwrap().len();
    assert!(svg < 20_000_000, "SVG of {svg} bytes");
}

#[test]
fn bad_input_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("bad");
    let panel = Panel {
        y_label: "y".into(),
        series: vec![Series {
            label: "short".into(),
            x: vec![1.0, 2.0],
            y: vec![1.0],
            lower_bounds: vec![],
            colour: None,
        }],
        log_y: false,
    };
    let e = line_panels(&stem, "Bad", "x", &[panel]).unwrap_err();
    assert!(e.contains("bad.png") && e.contains("short"), "{e}");
    assert!(line_panels(&stem, "Bad", "x", &[]).is_err());
    let map = Map {
        title: "wrong size".into(),
        x: vec![0.0, 1.0],
        y: vec![0.0, 1.0],
        values: vec![1.0; 3],
        colour_label: String::new(),
        log_colour: false,
        curves: vec![],
    };
    let e = maps(&stem, "Bad", "x", "y", &[map]).unwrap_err();
    assert!(e.contains("bad.png") && e.contains("wrong size"), "{e}");
    // A folder where the file should go cannot be written over.
    std::fs::create_dir(with_ext(&stem, "png")).unwrap();
    let ok = Panel {
        y_label: "y".into(),
        series: vec![series("s", &[1.0, 2.0], |x| x)],
        log_y: false,
    };
    let e = line_panels(&stem, "Bad", "x", &[ok]).unwrap_err();
    assert!(e.contains("bad.png"), "{e}");
}

#[test]
fn tick_labels() {
    let linear = |lo: f64, hi: f64, v: f64| Ticks::new(&(lo..hi), false).label(v);
    assert_eq!(linear(-1.0, 1.0, -2.2e-16), "0");
    assert_eq!(linear(-1.0, 1.0, 0.3 + 1e-17), "0.3");
    assert_eq!(linear(-1.0, 1.0, 0.25), "0.25");
    assert_eq!(linear(0.0, 2000.0, 1200.0), "1200");
    assert_eq!(linear(1000.0, 1000.5, 1000.1), "1000.1");
    assert_eq!(linear(0.0, 2e-3, 8e-4), "8e-4");
    assert_eq!(linear(0.0, 2e-3, 1e-3), "1e-3");
    assert_eq!(linear(0.0, 2e-3, 1.2e-3), "1.2e-3");
    assert_eq!(linear(0.0, 5e-4, -1.7e-21), "0");
    assert_eq!(linear(0.0, 2e9, 1.8e9), "1.8e9");
    assert_eq!(linear(-2e6, 0.0, -1.5e6), "-1.5e6");
    let log = |lo: f64, hi: f64, v: f64| Ticks::new(&(lo..hi), true).label(v);
    assert_eq!(log(1.0, 100.0, 20.0), "20");
    assert_eq!(log(1e-4, 1.0, 1.0000000000000002e-4), "1e-4");
    assert_eq!(log(1e-4, 1.0, 1.0), "1e0");
}

#[test]
fn outcome_maps_colour_each_run_and_refuse_bad_grids() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("outcomes");
    let categories = [
        Category {
            label: "stable".into(),
            colour: (76, 175, 80),
        },
        Category {
            label: "EOS limit hit".into(),
            colour: (126, 87, 194),
        },
    ];
    let panel = |title: &str, ny: usize| OutcomePanel {
        title: title.into(),
        x: vec!["500".into(), "1000".into(), "8000".into()],
        y: (0..ny).map(|k| format!("0.{}", k + 1)).collect(),
        cells: (0..3 * ny)
            .map(|k| match k % 3 {
                2 => Some(1),
                1 if k == 1 => None,
                _ => Some(0),
            })
            .collect(),
    };
    // One row only (a single CFL) draws as well as several.
    let panels = [panel("gold", 2), panel("light", 1)];
    outcome_maps(&stem, "Outcomes", "v0 (m/s)", "CFL", &panels, &categories).unwrap();
    check(
        &stem,
        WIDTH,
        TITLE_HEIGHT + 2 * PANEL_HEIGHT,
        &["gold", "light", "EOS limit hit", "8000", "0.2"],
    );
    let mut bad = panel("bad", 2);
    bad.cells.pop();
    let err = outcome_maps(&stem, "t", "x", "y", &[bad], &categories).unwrap_err();
    assert!(err.contains("5 cells for 3 x 2"), "{err}");
    let mut bad = panel("bad", 1);
    bad.cells[0] = Some(2);
    let err = outcome_maps(&stem, "t", "x", "y", &[bad], &categories).unwrap_err();
    assert!(err.contains("unknown category"), "{err}");
    assert!(outcome_maps(&stem, "t", "x", "y", &[], &categories).is_err());
}
