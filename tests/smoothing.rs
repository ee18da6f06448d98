//! The smoothing length (`impact.smoothing`, h / d). A 3D lattice of water compressed
//! along x by the wall shock (12.3 GPa, x spacing 0.675 of y and z) is unstable at the
//! seed's h = d: sideways displacements grow from round-off (1e-15 of a spacing) with an
//! e-folding time of about 0.1 ns, first in the layers shocked first, by the wall, until
//! the lattice rearranges and a wall particle comes within reach of the wall (the
//! failure that stops experiments/paper.yaml at 6.21 ns). With h = 1.3 d they stay at
//! round-off over the same run, and the water plateau stays within 1 % of the Hugoniot.

mod common;

use common::process::{mesoshock, printed_output as output};
use mesoshock::io::netcdf_file::read_number;
use mesoshock::io::particle_states::{read_snapshot, read_state, snapshot_times};

/// 5 per D, 24 um of water with 8 um more behind it (phi = 0: water alone), 1.2 um
/// (6 particles) across, hit at 2000 m/s, run for 3.2 ns (the shock reaches the right
/// wall at 5.2 ns).
const SCENE: &str = "geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 5
  fluid_length: 24.0e-6
  suspension_length: 8.0e-6
  cross_section: 1.2e-6
  phi: 0.0
  fluid: water
impact:
  v0: 2000.0
  t_end: 3.2e-9
  snapshots: [3.2e-9]
  smoothing: SMOOTHING
";

const SPACING: f64 = 0.2e-6;
const CROSS: f64 = 1.2e-6;

/// (largest sideways displacement within 2 um of the wall in spacings, the analysis's
/// water plateau pressure in Pa) at smoothing `eta`.
fn run(eta: &str) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("scene.yaml"), SCENE.replace("SMOOTHING", eta)).unwrap();
    let (code, out, err) = mesoshock(d, &["run", "scene.yaml"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let initial = read_state::<3>(&output(d, &out, "geometry")).unwrap();
    let impact = output(d, &out, "impact");
    let k = snapshot_times(&impact).unwrap().len() - 1;
    let last = read_snapshot::<3>(&impact, k).unwrap();
    let wall = -24.0e-6;
    let wrap = |a: f64| (a + 0.5 * CROSS).rem_euclid(CROSS) - 0.5 * CROSS;
    let sideways = (0..last.particles.len())
        .filter(|&i| last.particles.x[i][0] < wall + 2.0e-6)
        .map(|i| {
            let (a, b) = (last.particles.x[i], initial.particles.x[i]);
            wrap(a[1] - b[1]).abs().max(wrap(a[2] - b[2]).abs()) / SPACING
        })
        .fold(0.0, f64::max);
    let pressure = read_number(&output(d, &out, "analysis"), "fluid_pressure_simulated").unwrap();
    (sideways, pressure)
}

#[test]
fn wider_smoothing_keeps_a_compressed_lattice_in_place() {
    let (seed, p_seed) = run("1.0");
    let (wide, p_wide) = run("1.3");
    println!(
        "largest sideways displacement near the wall at 3.2 ns: h = d {seed:.2e}, h = 1.3 d {wide:.2e} spacings; plateau {p_seed:.5e} and {p_wide:.5e} Pa"
    );
    assert!(
        seed > 1e-8,
        "h = d no longer grows a sideways displacement ({seed:e}): revisit the default"
    );
    assert!(wide < 1e-9, "h = 1.3 d: sideways displacement {wide:e}");
    assert!(
        (p_wide / 12.32e9 - 1.0).abs() < 0.01,
        "h = 1.3 d: plateau {p_wide} Pa"
    );
}
