//! The whole pipeline on a 1D scene, read through its analysis: the post-shock state in
//! the water and the shock speed it prints match the Hugoniot (12.32 GPa,
//! 1480.8 kg/m3, 4160 m/s for water hit at 2000 m/s onto the wall), and the analysis's
//! own front positions follow the exact front before the contact.

use mesoshock::config;
use mesoshock::engine::runner::RunOptions;
use mesoshock::engine::store::Store;
use mesoshock::io::netcdf_file::{read_column, read_number, variable_text};
use mesoshock::stages::registry;
use std::path::{Path, PathBuf};

const SCENE: &str = "
geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 20, fluid_length: 20.0e-6,
           suspension_length: 10.0e-6, cross_section: 1.0e-6, phi: 0.3, seed: 3}
impact: {v0: 2000.0, t_end: 4.5e-9, snapshots: [1.0e-9, 2.0e-9, 3.0e-9, 3.5e-9, 4.0e-9]}
";

/// Run every stage of the pipeline `text` into a fresh cache, on one thread; the cache
/// (kept alive with the result) and the analysis output.
fn run_scene(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config::parse(text, Path::new("scene.yaml")).unwrap();
    let pipeline = registry::pipeline(&cfg).unwrap();
    let store = Store::open(&dir.path().join("artifacts")).unwrap();
    let options = RunOptions {
        threads: 1,
        ..RunOptions::default()
    };
    let reports = pipeline.run(&store, &options, |_| {}).unwrap();
    let analysis = reports.last().unwrap().output.clone();
    (dir, analysis)
}

#[test]
fn analysis_of_a_1d_run_matches_the_hugoniot_in_the_water() {
    let (_dir, analysis) = run_scene(SCENE);
    let analysis = &analysis;
    // The plateau is a mean over more than 50 particles and the speed a fit over the
    // fronts: 1 % each (measured: P +0.139 %, speed +0.116 %), and for the density,
    // measured +0.033 %, max(3 x measured, 0.05 %) rounded up to 0.01 %.
    for (name, tolerance) in [
        ("fluid_pressure", 0.01),
        ("fluid_density", 1.1e-3),
        ("fluid_shock_speed", 0.01),
    ] {
        let sim = read_number(analysis, &format!("{name}_simulated")).unwrap();
        let exact = read_number(analysis, &format!("{name}_exact")).unwrap();
        println!(
            "{name}: simulated {sim:.6e}, exact {exact:.6e} ({:+.4} %)",
            100.0 * (sim / exact - 1.0)
        );
        assert!(
            (sim - exact).abs() < tolerance * exact,
            "{name}: {sim} against {exact}"
        );
    }
    assert!((read_number(analysis, "fluid_pressure_exact").unwrap() - 12.32e9).abs() < 1e6);
    // Before the contact (3.25 ns) every measured front is within two particle spacings
    // of the exact one.
    let t = read_column(analysis, "time").unwrap();
    let front = read_column(analysis, "front_position").unwrap();
    let exact = read_column(analysis, "front_position_exact").unwrap();
    for k in 0..t.len() {
        println!(
            "t = {:.2} ns: front {:+.4} um, exact {:+.4} um",
            t[k] * 1e9,
            front[k] * 1e6,
            exact[k] * 1e6
        );
        if t[k] < 3.25e-9 {
            assert!((front[k] - exact[k]).abs() < 0.1e-6, "t = {}", t[k]);
        }
    }
    // The suspension's results. Exact: the equilibrium mixture's Hugoniot at phi = 0.3
    // (physics::mixture, `gold_water_phi_0_3_at_2000`), to the printed digits. The
    // simulated ones are of gold layers, not of an equilibrium mixture, so they are no
    // measure against those (the fitted speed, over the snapshots after the contact,
    // follows the layers, not a shock); they are pinned at the values measured, to
    // max(3 x 0, 0.05 %): the run is deterministic, so any change is a change of the
    // code, and must show here.
    // The front sweeps too little suspension before the wall's reflection for a speed
    // (it was -118 m/s, a fit to the layers' first motion): not measured, and why.
    let speed = read_number(analysis, "mixture_shock_speed_simulated").unwrap();
    assert!(speed.is_nan(), "{speed}");
    let why = variable_text(analysis, "mixture_shock_speed_simulated", "comment").unwrap();
    assert!(why.starts_with("not measured: "), "{why}");
    assert!(why.contains("a speed needs 3 D"), "{why}");
    for (name, simulated, exact) in [
        ("mixture_pressure", 3.318273e10, 2.371655e10),
        ("metal_fraction_behind", 1.0, 0.3489127),
    ] {
        let sim = read_number(analysis, &format!("{name}_simulated")).unwrap();
        let ex = read_number(analysis, &format!("{name}_exact")).unwrap();
        println!(
            "{name}: simulated {sim:.6e}, exact {ex:.6e} (layers, not an equilibrium mixture)"
        );
        assert!(
            (ex / exact - 1.0).abs() < 1e-6,
            "{name}: exact {ex}, the mixture Hugoniot gives {exact}"
        );
        assert!(
            (sim / simulated - 1.0).abs() < 5e-4,
            "{name}: simulated {sim}, measured before {simulated}: if the change is meant, \
             update this value and docs/validation.md"
        );
    }
}

/// Gold layers at phi = 0.1 in water, 1D: the wave through the layers runs ahead of the
/// equilibrium-mixture shock, so its leading edge meets the right wall before the
/// Hugoniots' time (measured: 1.80 ns against 2.20 ns). The analysis must take the wall's
/// reflection from the earlier moment and flag every snapshot from then on.
const LAYERS_TO_THE_WALL: &str = "
geometry: {dims: 1, diameter: 1.0e-6, particles_per_diameter: 20, fluid_length: 4.0e-6,
           suspension_length: 6.0e-6, cross_section: 1.0e-6, phi: 0.1, seed: 3}
impact: {v0: 2000.0, t_end: 2.2e-9, snapshots: [1.0e-9, 1.4e-9, 1.8e-9, 2.0e-9, 2.2e-9]}
";

#[test]
fn a_wave_that_outruns_the_hugoniot_flags_results_from_when_it_meets_the_right_wall() {
    let (_dir, analysis) = run_scene(LAYERS_TO_THE_WALL);
    let analysis = &analysis;
    let number = |name: &str| read_number(analysis, name).unwrap();
    let (hugoniot, reached) = (number("right_wall_time"), number("right_wall_reached_time"));
    println!("right wall: Hugoniots {hugoniot:.4e} s, leading edge {reached:.4e} s");
    assert!(number("contact_time") < reached && reached < 0.9 * hugoniot);
    let t = read_column(analysis, "time").unwrap();
    let flagged = read_column(analysis, "after_reflection").unwrap();
    for (t, flagged) in t.iter().zip(&flagged) {
        if *t >= reached {
            assert_eq!(*flagged, 1.0, "t = {t}: not flagged");
        }
    }
}

/// The inclusions' integrity in 1D, where layers cannot interpenetrate. Before the
/// shock reaches the suspension (L_f / (c + s v0) = 3.25 ns) every layer lies
/// undisturbed ahead of the front, and a layer of n lattice nodes (n = 20 +- 1 at 20
/// per D) has a metal share of its neighbours of (n - 1) / n: its two end particles see
/// one metal and one water neighbour within 1.5 spacings. (Later, the wave's leading
/// edge compresses the layers just ahead of the front, and a compressed end sees more
/// water.) At every snapshot no particle is isolated and every layer is one fragment,
/// behind the front as ahead of it.
#[test]
fn inclusion_integrity_in_1d_is_that_of_whole_layers() {
    let (_dir, analysis) = run_scene(SCENE);
    let t = read_column(&analysis, "time").unwrap();
    let read = |name: &str| read_column(&analysis, name).unwrap();
    let share_ahead = read("metal_neighbour_share_ahead");
    let mut behind_seen = false;
    for k in 0..t.len() {
        assert!(
            t[k] > 3.2e-9 || (19.0 / 20.0 - 1e-12..=20.0 / 21.0 + 1e-12).contains(&share_ahead[k]),
            "t = {:e}: {}",
            t[k],
            share_ahead[k]
        );
        assert_eq!(read("isolated_metal_share_ahead")[k], 0.0);
        assert_eq!(read("fragments_per_inclusion_ahead")[k], 1.0);
        let fragments_behind = read("fragments_per_inclusion_behind")[k];
        if !fragments_behind.is_nan() {
            behind_seen = true;
            assert_eq!(fragments_behind, 1.0, "t = {:e}", t[k]);
            assert_eq!(read("isolated_metal_share_behind")[k], 0.0);
        }
    }
    assert!(behind_seen, "no snapshot has layers behind the front");
}
