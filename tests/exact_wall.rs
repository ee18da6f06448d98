//! Planar impacts against exact Hugoniot states (docs/validation.md; the method's validation step 2-3):
//! water and gold onto a rigid wall, water onto gold, in 1D and as a 3D lattice column.

mod common;

use common::*;
use mesoshock::physics::hugoniot::{impedance_match, wall_reflection};
use mesoshock::physics::material::Material;
use mesoshock::sph::domain::Wall;
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::{Limiter, Order};
use mesoshock::sph::solver::Integrator;

const DX: f64 = 1e-6;

// Tolerances. The plateau is a mean over the middle half of the shocked column (more
// than 100 particles of a uniform state) and the speed a least-squares fit over five
// fronts: 1 % each, the bar every scheme option meets. Where 1 % was 20 or more times
// the measured difference, the tolerance is max(3 x measured, 0.05 %) instead, rounded
// up to 0.01 %: the runs are deterministic (the same bits on any thread count), so
// the margin covers only a change of the code, which must then show. The measured
// value stands beside each.

#[test]
fn water_wall_reflection_matches_hugoniot_1d() {
    let r = wall_impact::<1>(Material::water(), 2000.0, 400, 1, first_order());
    // Measured: P +0.139 % (1 % is 7 times that), rho +0.033 %, speed +0.026 %.
    assert_wall_state(
        "1D water",
        &r,
        &Material::water(),
        2000.0,
        [0.01, 1e-3, 8e-4],
    );
}

/// The same impact on a 3D lattice column, 4 x 4 particles across, periodic: the
/// shock compresses the lattice along x only, so this checks the anisotropic part of
/// the pair normalisation (src/sph/consistency.rs); with a scalar normalisation the
/// shock speed came out 2.6 % high.
#[test]
fn water_wall_reflection_matches_hugoniot_3d_column() {
    let r = wall_impact::<3>(Material::water(), 2000.0, 200, 4, first_order());
    // Measured: P +0.151 %, rho +0.035 %, speed +0.028 %.
    assert_wall_state(
        "3D water",
        &r,
        &Material::water(),
        2000.0,
        [0.01, 1.1e-3, 9e-4],
    );
}

#[test]
fn gold_wall_reflection_matches_hugoniot() {
    let r = wall_impact::<1>(Material::gold(), 2000.0, 400, 1, first_order());
    // Measured: P +0.116 % (1 % is 9 times that), rho +0.016 %, speed +0.058 %.
    assert_wall_state(
        "1D gold",
        &r,
        &Material::gold(),
        2000.0,
        [0.01, 5e-4, 1.8e-3],
    );
}

#[test]
fn water_onto_gold_contact_matches_impedance_match() {
    let (u_exact, p_exact) =
        impedance_match(&Material::water(), 1000.0, &Material::gold(), 0.0).unwrap();
    let (u, pm) = water_onto_gold(first_order());
    // Means within 40 spacings of the contact. Measured: u* -0.058 %, P* +0.037 %.
    assert_close("water->gold: u*", u, u_exact, 1.8e-3);
    assert_close("water->gold: P*", pm, p_exact, 1.2e-3);
}

/// One scheme option on the 1D water wall impact: the mean plateau pressure.
fn wall_pressure_with(
    material: Material,
    order: Order,
    limiter: Limiter,
    shock_switch: bool,
    integrator: Integrator,
) -> f64 {
    use mesoshock::sph::scheme::{ContactConfig, ContactSph};
    use mesoshock::sph::solver::Solver;
    use mesoshock::sph::timestep::TimeStepRule;
    let n = 300;
    let rho0 = material.eos.reference_density().unwrap();
    let (_, speed) = wall_reflection(&material, 2000.0).unwrap();
    let materials = vec![material];
    let parts = column::<1>(DX, n, 1)
        .fill(&Materials(materials.clone()), |_| at(0, rho0, 0.0, -2000.0))
        .unwrap();
    let domain = walled_x::<1>(
        Wall::fixed(0.0),
        Wall {
            x0: n as f64 * DX,
            velocity: -2000.0,
        },
        DX,
    );
    let scheme = ContactSph::new(ContactConfig {
        order,
        limiter,
        shock_switch,
        ..ContactConfig::default()
    });
    let mut solver = Solver::new(
        Materials(materials.clone()),
        domain,
        Box::new(scheme),
        integrator,
        TimeStepRule::default(),
    )
    .unwrap();
    let mut state = State::new(parts);
    let t = 0.5 * n as f64 * DX / (speed + 2000.0);
    run(&mut solver, &mut state, t);
    let xs = speed * t;
    let p = pressures(&materials, &state, &domain);
    mean_in(&state, 0.25 * xs, 0.75 * xs, |i| p[i])
}

/// The scheme options on the same 1D wall impact: second order with minmod, with and
/// without the shock switch, van Leer with the switch, the Euler/Pade integrator, and
/// gold at second order with the switch, each within 1 % (the Hugoniot does not
/// depend on the scheme); the leapfrog (one evaluation a step) at first order, water
/// and gold, within about three times its measured error.
#[test]
fn wall_reflection_holds_for_scheme_options() {
    use Integrator::{EulerPade, Leapfrog, SspRk2};
    let (first, second, minmod) = (Order::First, Order::Second, Limiter::Minmod);
    let options = [
        (
            "water second/minmod",
            Material::water(),
            second,
            false,
            SspRk2,
            0.01,
        ),
        (
            "water second/switch",
            Material::water(),
            second,
            true,
            SspRk2,
            0.01,
        ),
        (
            "water second/van Leer+switch",
            Material::water(),
            second,
            true,
            SspRk2,
            0.01,
        ),
        (
            "water first/Euler-Pade",
            Material::water(),
            first,
            false,
            EulerPade,
            0.01,
        ),
        (
            "gold second/switch",
            Material::gold(),
            second,
            true,
            SspRk2,
            0.01,
        ),
        (
            "water first/leapfrog",
            Material::water(),
            first,
            false,
            Leapfrog,
            4e-3,
        ),
        (
            "gold first/leapfrog",
            Material::gold(),
            first,
            false,
            Leapfrog,
            6e-3,
        ),
    ];
    for (name, material, order, switch, integrator, tolerance) in options {
        let (exact, _) = wall_reflection(&material, 2000.0).unwrap();
        let limiter = if name.contains("van Leer") {
            Limiter::VanLeer
        } else {
            minmod
        };
        let p = wall_pressure_with(material, order, limiter, switch, integrator);
        println!("{name}: P {:+.3} %", 100.0 * (p / exact.p - 1.0));
        // Measured: +0.92 %, +0.62 %, +0.69 %, -0.73 %, +0.11 %; the leapfrog +0.12 %
        // (water) and +0.20 % (gold).
        assert_close(&format!("{name}: P"), p, exact.p, tolerance);
    }
}

/// A known limit (docs/validation.md, "Known limits"): second order with van Leer and
/// no shock switch gives +1.21 % on the wall-shock pressure (12.469 GPa; with the
/// switch, the default, +0.69 %), above the 1 % the other options meet. The sharper
/// front leaves the integrated density 0.45 % above the particle spacing (second order
/// with minmod: 1484.1 against 1477.5 kg/m3 from the spacing), because the pair weights
/// differ between the two sides of a particle inside the front. The test asserts the
/// limit as it stands, between 1.0 % and 1.5 % (measured +1.21 %): a fix (below 1 %) or
/// a regression (above 1.5 %) fails it, and either must update docs/validation.md.
#[test]
fn van_leer_without_the_shock_switch_is_known_to_miss_the_wall_pressure_by_1_2_percent() {
    let (exact, _) = wall_reflection(&Material::water(), 2000.0).unwrap();
    let p = wall_pressure_with(
        Material::water(),
        Order::Second,
        Limiter::VanLeer,
        false,
        Integrator::SspRk2,
    );
    let d = p / exact.p - 1.0;
    println!(
        "second/van Leer, no switch: P {p:.5e} ({:+.3} %)",
        100.0 * d
    );
    assert!(
        (0.010..0.015).contains(&d),
        "second order, van Leer, no shock switch: the wall-shock pressure is {:+.3} % from \
         the Hugoniot, outside the known limit of +1.0 to +1.5 % (measured +1.21 %): {} \
         update docs/validation.md (Known limits) and this test",
        100.0 * d,
        if d < 0.010 { "fixed?" } else { "a regression?" }
    );
}
