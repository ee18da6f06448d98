//! Every pipeline of experiments/validation/ run as a user runs it (`mesoshock run
//! <file>`, a real process) at the file's own resolution, its analysis read back from
//! the NetCDF it stores: the exact values are the numbers each file's header states,
//! and the measured ones agree with them within tolerances set by the resolution (each
//! justified where it is asserted). One test per file, so they run side by side, each
//! in its own process; together about 10 s of CPU.

use mesoshock::io::netcdf_file::{read_column, read_number};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Run `mesoshock run experiments/validation/<name>.yaml` into a fresh cache; the cache
/// (kept alive with the result) and the analysis output. The printed report must hold
/// the comparison table (and `extra`, where given).
fn run(name: &str, extra: &str) -> (tempfile::TempDir, PathBuf) {
    run_edited(name, extra, |text| text.to_string())
}

/// [`run`] on the file as `edit` changes it (written beside the cache).
fn run_edited(
    name: &str,
    extra: &str,
    edit: impl Fn(&str) -> String,
) -> (tempfile::TempDir, PathBuf) {
    let original = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("experiments/validation")
        .join(format!("{name}.yaml"));
    let text = std::fs::read_to_string(&original).unwrap();
    assert!(
        text.starts_with('#') && text.to_lowercase().contains("exact"),
        "{name}: the header must say what exact solution it checks"
    );
    let dir = tempfile::tempdir().unwrap();
    let edited = edit(&text);
    let file = if edited == text {
        original
    } else {
        let f = dir.path().join(format!("{name}.yaml"));
        std::fs::write(&f, edited).unwrap();
        f
    };
    let out = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .arg("run")
        .arg(&file)
        .args(["--threads", "1", "--artifacts"])
        .arg(dir.path().join("artifacts"))
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{name}: {stderr}");
    for expected in ["quantity", "simulated", "exact", "diff", extra] {
        assert!(
            stderr.contains(expected),
            "{name}: no '{expected}' in {stderr}"
        );
    }
    let analysis = stdout
        .lines()
        .find_map(|l| l.strip_prefix("analysis: "))
        .unwrap_or_else(|| panic!("{name}: no analysis output in {stdout}"));
    (dir, PathBuf::from(analysis))
}

fn number(analysis: &Path, name: &str) -> f64 {
    read_number(analysis, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The stored exact value of comparison `name` is `expected` (the file's header) to
/// `digits` relative precision.
fn exact_is(analysis: &Path, name: &str, expected: f64, digits: f64) {
    let exact = number(analysis, &format!("{name}_exact"));
    assert!(
        (exact - expected).abs() <= digits * expected.abs(),
        "{name}: exact {exact}, the header says {expected}"
    );
}

/// The stored simulated value of comparison `name` is within `tolerance` (relative) of
/// the stored exact one, and the stored relative difference says the same.
fn agrees(analysis: &Path, name: &str, tolerance: f64) {
    let sim = number(analysis, &format!("{name}_simulated"));
    let exact = number(analysis, &format!("{name}_exact"));
    let diff = number(analysis, &format!("{name}_relative_difference"));
    println!(
        "{name}: simulated {sim:.6e}, exact {exact:.6e}, {:+.4} % (tolerance {} %)",
        100.0 * diff,
        percent(tolerance)
    );
    assert!(((sim - exact) / exact.abs() - diff).abs() < 1e-12, "{name}");
    assert!(
        diff.abs() <= tolerance,
        "{name}: {sim} against {exact} ({:+.4} %, tolerance {} %)",
        100.0 * diff,
        percent(tolerance)
    );
}

/// A fraction in per cent, without trailing zeros: 1.3e-3 is "0.13".
fn percent(x: f64) -> String {
    let s = format!("{:.4}", 100.0 * x);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The stored L1 errors (density, velocity, pressure) against `half`, the same file's
/// at half its resolution (measured once, stated where it is called): the observed
/// order log(e_half / e) / log 2 of each must exceed its bound in `orders`.
fn l1_order_above(analysis: &Path, half: [f64; 3], orders: [f64; 3]) {
    for ((what, e_half), bound) in ["density", "velocity", "pressure"]
        .iter()
        .zip(half)
        .zip(orders)
    {
        let e = number(analysis, &format!("l1_error_{what}"));
        assert!(e.is_finite() && e > 0.0, "L1 error of {what}: {e}");
        let order = (e_half / e).ln() / 2f64.ln();
        println!(
            "L1 error of {what}: {e:.4e}, at half the resolution {e_half:.4e}: observed order \
             {order:.3} (bound {bound})"
        );
        assert!(
            order > bound,
            "L1 error of {what}: {e} against {e_half} at half the resolution, observed order \
             {order:.3}, not above {bound}"
        );
    }
}

/// A column (phi = 0) stores no suspension results.
fn no_suspension_results(analysis: &Path) {
    for name in [
        "mixture_pressure_simulated",
        "metal_fraction_behind_exact",
        "reference_aspect_ratio_behind",
    ] {
        assert!(read_number(analysis, name).is_err(), "{name} is stored");
    }
    let lengths = read_column(analysis, "reference_relaxation_length").unwrap();
    assert!(lengths.iter().all(|l| l.is_nan()), "{lengths:?}");
}

// Tolerances. Each is set by the resolution (justified where it is asserted), except
// where that was 20 or more times the measured difference: there it is
// max(3 x measured, 0.05 %), rounded up to 0.01 %. The runs are deterministic (one
// thread here, and the same bits on any thread count), so the margin covers only a
// change of the code, which must then show. The measured value stands beside each.

/// Water at 2000 m/s onto the wall: 12.32 GPa, 1480.8 kg/m3, 4160 m/s. The plateau is
/// a mean over more than 50 particles of a uniform state and the speed a fit over six
/// fronts 250 spacings apart: 1 % for the pressure (measured +0.139 %); the density
/// and speed (measured +0.033 %, +0.034 %) to 3 times that.
#[test]
fn water_onto_the_wall() {
    let (_dir, a) = run("water-wall", "");
    exact_is(&a, "fluid_pressure", 12.32e9, 1e-12);
    exact_is(&a, "fluid_density", 1480.769, 1e-6);
    exact_is(&a, "fluid_shock_speed", 4160.0, 1e-12);
    for (name, tolerance) in [
        ("fluid_pressure", 0.01),
        // Measured +0.0334 %, +0.0337 %.
        ("fluid_density", 1.1e-3),
        ("fluid_shock_speed", 1.1e-3),
    ] {
        agrees(&a, name, tolerance);
    }
    no_suspension_results(&a);
}

/// Gold at 2000 m/s onto the wall: 175.7 GPa, 34 490.8 kg/m3, 2547 m/s; 1 % as for
/// water for the pressure and the speed (measured +0.077 %, -0.285 %), 0.05 % for the
/// density (measured -0.008 %).
#[test]
fn gold_onto_the_wall() {
    let (_dir, a) = run("gold-wall", "");
    exact_is(&a, "fluid_pressure", 175.7e9, 3e-4);
    exact_is(&a, "fluid_density", 34490.8, 1e-5);
    exact_is(&a, "fluid_shock_speed", 2547.0, 1e-12);
    for (name, tolerance) in [
        ("fluid_pressure", 0.01),
        ("fluid_density", 5e-4),
        ("fluid_shock_speed", 0.01),
    ] {
        agrees(&a, name, tolerance);
    }
    no_suspension_results(&a);
}

/// Wall-shocked water onto a solid gold slab: contact at 31.336 GPa and -1360.74 m/s,
/// gold at 25 827 kg/m3 behind a transmitted shock at 537.19 m/s. By the resolution:
/// the water plateau and shock speed 1 % as in water-wall (measured +0.139 %,
/// +0.107 %); the contact pressure 2 %, the plateau velocity and density 1 % (means
/// over 10 particles or more of a uniform state); the transmitted shock 3 % (it moves
/// 16 spacings between the contact and the last unflagged snapshot, and a front is
/// located to a fraction of a spacing). Measured, those gave +0.042 %, +0.011 %,
/// -0.027 % and +0.067 %, 20 to 90 times below, so each gets max(3 x measured,
/// 0.05 %) instead.
#[test]
fn water_onto_gold() {
    let (_dir, a) = run("water-gold", "L1 error against the exact solution");
    exact_is(&a, "mixture_pressure", 31.336e9, 2e-5);
    exact_is(&a, "mixture_velocity", -1360.74, 1e-5);
    exact_is(&a, "mixture_density", 25827.4, 1e-5);
    exact_is(&a, "mixture_shock_speed", 537.19, 1e-5);
    exact_is(&a, "fluid_pressure", 12.32e9, 1e-12);
    for (name, tolerance) in [
        ("fluid_pressure", 0.01),
        ("fluid_shock_speed", 0.01),
        // Measured +0.0424 %.
        ("mixture_pressure", 1.3e-3),
        // Measured +0.0107 %.
        ("mixture_velocity", 5e-4),
        // Measured -0.0270 %.
        ("mixture_density", 9e-4),
        // Measured +0.0674 %.
        ("mixture_shock_speed", 2.1e-3),
        // The plateau checked against conservation (stages::layers): the density of
        // the lattice layers it holds (measured -0.0309 %; by the resolution 1 %, as
        // the particles' own), and the momentum jump with the measured shock speed
        // (measured +0.0332 %; by the resolution 2 %: the speed's 3 % on 537 m/s is
        // 0.6 % of the speed relative to the gold ahead, 2537 m/s).
        ("mixture_density_from_spacing", 1e-3),
        ("mixture_pressure_from_jump", 1e-3),
    ] {
        agrees(&a, name, tolerance);
    }
    assert_eq!(number(&a, "reference_after_reflection"), 0.0);
    assert!(read_number(&a, "metal_fraction_behind_exact").is_err());
    slab_l1(&a);
}

/// The L1 errors of water-gold at 8 ns against the exact whole-box solution
/// (stages::slab; by then the reflected shock has reached the wall, at 7.02 ns, and a
/// third shock, 31.3 -> 64.2 GPa, runs back from it; exact until it meets the contact
/// at 8.26 ns). They converge: the observed order against the errors of this file at
/// half its resolution (particles_per_diameter 5: density 85.16 kg/m3, velocity
/// 17.18 m/s, pressure 5.287e8 Pa; this resolution gives 42.29, 10.57, 3.168e8, orders
/// 1.010, 0.701, 0.739; 20 per D gives 21.79, 7.056, 2.201e8) must exceed 0.8 times
/// the measured one, rounded down to 0.01. The pressure error is also below 2 % of the
/// contact pressure: the box (26 um at 8 ns) holds two shocks of about 32 GPa (the
/// third one and the transmitted one), each smeared over about 10 particles (0.6 and
/// 0.8 um), and a linear ramp of width w under a jump dp adds dp w / 4 to the integral
/// of |p - p exact|: 1.4 % of p* together, and a shock 0.1 um off its exact position
/// adds 0.4 % more. Measured 1.01 %, almost half of it in the twice-shocked water,
/// where the third shock runs 0.10 um ahead of the exact one: the simulated shocks
/// lead the exact ones by offsets that shrink only slowly with resolution (the
/// reflected shock at 6.5 ns by 0.13, 0.08, 0.06 um at 5, 10, 20 per D; part of it is
/// the wall shock's +0.1 % speed, the same at every resolution, as in water-wall),
/// so the velocity and pressure errors fall at order 0.5 to 0.7, density at order 1.
fn slab_l1(a: &Path) {
    l1_order_above(a, [85.16, 17.18, 5.287e8], [0.8, 0.56, 0.59]);
    let p_star = number(a, "mixture_pressure_exact");
    let e = number(a, "l1_error_pressure");
    println!("L1 error of pressure / p*: {:.4} %", 100.0 * e / p_star);
    assert!(
        e < 0.02 * p_star,
        "L1 error of pressure {e} against p* {p_star}"
    );
}

/// Planar Noh: shock speed 1/3 to 1 % (the front crosses 80 initial spacings; measured
/// +0.108 %). The L1 errors converge: the observed order against the errors of this
/// file at half its resolution (particles_per_diameter 2: density 0.1236, velocity
/// 7.894e-3, pressure 0.04019; this resolution gives 0.1156, 3.946e-3, 0.03761, orders
/// 0.096, 1.000, 0.096) must exceed 0.8 times the measured one, rounded down to 0.01.
/// Density and pressure converge slowly because of the plateau bias
/// (`noh_plateau_is_known_short`).
#[test]
fn noh() {
    let (_dir, a) = run("noh", "L1 error against the exact solution");
    exact_is(&a, "fluid_density", 4.0, 1e-12);
    exact_is(&a, "fluid_pressure", 4.0 / 3.0, 1e-12);
    exact_is(&a, "fluid_shock_speed", 1.0 / 3.0, 1e-12);
    agrees(&a, "fluid_shock_speed", 0.01);
    l1_order_above(&a, [0.1236, 7.894e-3, 0.04019], [0.07, 0.8, 0.07]);
    no_suspension_results(&a);
}

/// A known limit (docs/validation.md, "Known limits"): the Noh plateau comes out 5.4 %
/// dense and 5.4 % over pressure (4.216 and 1.405 against 4 and 4/3) at every
/// resolution, while the shock speed is right. The particles' spacing there gives
/// exactly 4.000 (mass over spacing): the density the continuity equation integrates
/// through the 4 : 1 front exceeds the geometric one by a fixed factor, and the energy
/// per mass is exact (1/2), so the EOS pressure carries the same factor, while the
/// forces (P times the smaller SPH volumes) balance the exact momentum flux. Water
/// (1.48 : 1) and gold (1.79 : 1) show no such bias (below 0.15 %), so it grows with
/// the compression ratio. The test asserts the limit as it stands, at 200, 400 and
/// 800 particles (particles_per_diameter 2, 4, 8): density and pressure between
/// +5.2 % and +5.6 % (measured: density +5.44, +5.40, +5.40 %, pressure +5.40 % at
/// each), the shock speed within the 1 % of `noh` (measured +0.26, +0.11, -0.13 %). A
/// fix or a regression fails it, and either must update docs/validation.md.
#[test]
fn noh_plateau_is_known_short() {
    for n in [2, 4, 8] {
        let (_dir, a) = run_edited("noh", "L1 error against the exact solution", |t| {
            t.replace(
                "particles_per_diameter: 4",
                &format!("particles_per_diameter: {n}"),
            )
        });
        println!("{} particles:", 100 * n);
        agrees(&a, "fluid_shock_speed", 0.01);
        for name in ["fluid_density", "fluid_pressure"] {
            let diff = number(&a, &format!("{name}_relative_difference"));
            println!(
                "{name}: {:+.4} % (known limit +5.2 to +5.6 %)",
                100.0 * diff
            );
            assert!(
                (0.052..0.056).contains(&diff),
                "Noh at {} particles: {name} {:+.3} % from exact, outside the known limit \
                 of +5.2 to +5.6 % (measured +5.40 to +5.44 %): {} update docs/validation.md (Known \
                 limits) and this test",
                100 * n,
                100.0 * diff,
                if diff < 0.052 {
                    "fixed?"
                } else {
                    "a regression?"
                }
            );
        }
    }
}

/// Sod: the star pressure and velocity and both star densities are means over more
/// than 20 particles each, 2 D clear of the wave edges and the contact: 2 % (measured
/// +0.251 %, -0.106 %, -0.630 %, +0.184 %; at half this resolution the left density is
/// -1.7 %). The shock position to 1 % (140 spacings from the diaphragm; measured
/// -0.120 %). The L1 errors converge: the observed order against the errors at half
/// this resolution (particles_per_diameter 2: density 0.01478, velocity 0.01750,
/// pressure 0.01149; this resolution gives 9.154e-3, 1.028e-2, 6.804e-3, orders 0.691,
/// 0.768, 0.756) must exceed 0.8 times the measured one, rounded down to 0.01.
#[test]
fn sod() {
    let (_dir, a) = run("sod", "L1 error against the exact solution");
    exact_is(&a, "star_pressure", 0.30313, 2e-5);
    exact_is(&a, "star_velocity", 0.92745, 2e-5);
    exact_is(&a, "star_density_left", 0.42632, 2e-5);
    exact_is(&a, "star_density_right", 0.26557, 2e-5);
    exact_is(&a, "shock_position", 0.2 * 1.75216, 2e-5);
    for (name, tolerance) in [
        ("star_pressure", 0.02),
        ("star_velocity", 0.02),
        ("star_density_left", 0.02),
        ("star_density_right", 0.02),
        ("shock_position", 0.01),
    ] {
        agrees(&a, name, tolerance);
    }
    l1_order_above(&a, [0.01478, 0.01750, 0.01149], [0.55, 0.61, 0.6]);
    assert_eq!(number(&a, "reference_time"), 0.2);
}
