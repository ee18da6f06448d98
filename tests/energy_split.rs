//! The energy equation's share of each pair's work (sph/scheme/contact.rs,
//! `EnergySplit`; `impact.scheme.energy`). With the centred density rate, the seed's
//! split at u* lets a particle's internal energy leave its own P dV path: in a 2D
//! suspension of gold cylinders in water (5 per D, 4 D of water, 2 ns: the wall shock,
//! its reflection off the suspension and back off the wall) water particles between
//! the cylinders fall far below zero internal energy. The centred split gives each
//! particle P* times its own volume change, so none goes below round-off, and it still
//! conserves momentum and energy to 1e-9 against the walls' impulse and work, and puts
//! the water-wall plateau within 1 % of the Hugoniot.

mod common;

use common::process::{mesoshock, printed_output};
use common::{check_books, piston, rel, wall_impact};
use mesoshock::io::particle_states::{read_snapshot, snapshot_times};
use mesoshock::physics::material::Material;
use mesoshock::sph::scheme::{ContactConfig, ContactSph, EnergySplit};

fn centred() -> Box<ContactSph> {
    Box::new(ContactSph::new(ContactConfig {
        energy: EnergySplit::Centred,
        ..ContactConfig::default()
    }))
}

const SCENE: &str = "geometry:
  dims: 2
  diameter: 1.0e-6
  particles_per_diameter: 5
  fluid_length: 4.0e-6
  suspension_length: 16.0e-6
  cross_section: 4.0e-6
  phi: 0.3
  seed: 1
  fluid: water
  metal: gold
impact:
  v0: 2000.0
  t_end: 2.0e-9
  snapshots: [2.0e-9]
  scheme: {energy: SPLIT}
";

/// The lowest specific internal energy of any particle at the end of the scene, J/kg.
fn lowest_internal_energy(split: &str) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("scene.yaml"), SCENE.replace("SPLIT", split)).unwrap();
    let (code, out, err) = mesoshock(d, &["run", "scene.yaml", "--until", "impact"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let impact = printed_output(d, &out, "impact");
    let k = snapshot_times(&impact).unwrap().len() - 1;
    let state = read_snapshot::<2>(&impact, k).unwrap();
    let p = &state.particles;
    (0..p.len())
        .map(|i| p.e_tot[i] - 0.5 * p.v[i].norm_squared())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn centred_split_keeps_internal_energy_positive_where_the_star_split_does_not() {
    let star = lowest_internal_energy("star");
    let centred = lowest_internal_energy("centred");
    println!("lowest internal energy at 2 ns: star {star:.4e} J/kg, centred {centred:.4e} J/kg");
    // The shocked water holds v0^2 / 2 = 2 MJ/kg; 0.1 MJ/kg below zero is no round-off.
    assert!(
        star < -1e5,
        "the star split no longer goes negative here ({star} J/kg): revisit the default"
    );
    // Round-off of E - v^2/2 at 2000 m/s is about 1e-8 J/kg.
    assert!(
        centred > -1e-3,
        "centred split: internal energy {centred} J/kg"
    );
}

#[test]
fn centred_split_conserves_and_keeps_the_wall_plateau() {
    let r = piston::<3>(40, 4, centred(), 500.0, 200);
    check_books("3D first order, centred split", &r);
    let w = wall_impact::<1>(Material::water(), 2000.0, 400, 1, centred());
    println!(
        "water onto the wall, centred split: P {:.4e} Pa, rho {:.2} kg/m3, speed {:.1} m/s",
        w.p, w.rho, w.speed
    );
    assert!(rel(w.p, 12.32e9) < 0.01, "P {}", w.p);
    assert!(rel(w.rho, 1480.77) < 0.01, "rho {}", w.rho);
    assert!(rel(w.speed, 4160.0) < 0.01, "speed {}", w.speed);
}
