//! The Monaghan baseline (SPH with artificial viscosity, alpha 1, beta 2,
//! src/sph/scheme/monaghan.rs) on the scenes contact SPH is checked on, with the same
//! particles, kernel, walls, integrator and time-step rule: the wall shock in water
//! against its exact Hugoniot state, water onto gold against the impedance match, Sod's
//! tube against the exact Riemann solution (errors falling with resolution), the books
//! of momentum and energy against the walls, rest states, and thread-count
//! independence. Both weightings are run where both work; where the textbook (mass)
//! weighting fails, a test shows how, and that it is the particle set and not the code.

mod common;

use common::spheres;
use common::*;
use mesoshock::physics::exact_riemann::sod;
use mesoshock::physics::hugoniot::impedance_match;
use mesoshock::physics::material::Material;
use mesoshock::sph::Vector;
use mesoshock::sph::domain::{Axis, Domain, Wall};
use mesoshock::sph::particles::{Materials, Particles, State};
use mesoshock::sph::scheme::{MonaghanConfig, MonaghanForm, MonaghanSph, Scheme};

/// The baseline with its usual coefficients and the given weighting.
fn monaghan_form<const D: usize>(form: MonaghanForm) -> Box<dyn Scheme<D>> {
    Box::new(MonaghanSph::new(MonaghanConfig {
        form,
        ..MonaghanConfig::default()
    }))
}

/// The baseline as a scene names it (kind: monaghan, the volume form).
fn monaghan<const D: usize>() -> Box<dyn Scheme<D>> {
    monaghan_form(MonaghanForm::default())
}

const FORMS: [MonaghanForm; 2] = [MonaghanForm::Volume, MonaghanForm::Standard];

/// Water at 2000 m/s onto the fixed wall, 400 particles (tests/exact_wall.rs's scene):
/// exact P = 12.32 GPa, rho = 1480.8 kg/m3, wall-frame shock speed 4160 m/s
/// (docs/validation.md; the method's validation step 2). Both weightings, and contact
/// SPH on the same particles for reference, each within 1 %, the bar contact SPH's own
/// test sets, or, where 1 % is 20 or more times the measured difference,
/// max(3 x measured, 0.05 %) rounded up to 0.01 % (the runs are deterministic; the
/// measured values stand beside the tolerances). Where 1 % comes from: a conservative
/// scheme's steady plateau satisfies the Rankine-Hugoniot conditions whatever its
/// dissipation, as long as the density it integrates is the one the particle spacing
/// gives; what is left is the continuity equation's drift from the spacing inside the
/// front (measured +0.04 % in rho for the volume form, 0.00 % for the standard form),
/// which P amplifies by d ln P / d ln rho, about 3 here (measured +0.16 %). Front speed:
/// least squares over five samples.
#[test]
fn monaghan_water_wall_reflection_matches_hugoniot_1d() {
    let water = Material::water();
    let contact = wall_impact::<1>(water.clone(), 2000.0, 400, 1, first_order());
    // Measured: P +0.139 %, rho +0.033 %, speed +0.026 % (tests/exact_wall.rs).
    assert_wall_state("contact", &contact, &water, 2000.0, [0.01, 1e-3, 8e-4]);
    // Measured: volume form P +0.157 %, rho +0.039 %, speed +0.032 %; standard form
    // P +0.002 %, rho +0.0005 %, speed +0.0005 %.
    for (form, tolerances) in [
        (MonaghanForm::Volume, [0.01, 1.2e-3, 1e-3]),
        (MonaghanForm::Standard, [5e-4, 5e-4, 5e-4]),
    ] {
        let r = wall_impact::<1>(water.clone(), 2000.0, 400, 1, monaghan_form(form));
        assert_wall_state(
            &format!("monaghan {form:?}"),
            &r,
            &water,
            2000.0,
            tolerances,
        );
    }
}

/// Water at 1000 m/s onto gold (19.3 times denser, 19.3 times heavier particles): the
/// contact velocity and pressure from the Hugoniot intersection (physics::hugoniot),
/// within 2 % as contact SPH's test in tests/exact_wall.rs asked, or max(3 x measured,
/// 0.05 %) where 2 % is 20 or more times the measured difference, for both weightings.
/// Measured: volume form u* +0.0005 %, P* +0.024 %; standard form u* -0.011 %, P*
/// -0.529 %.
#[test]
fn monaghan_water_onto_gold_matches_impedance_match() {
    let (u_exact, p_exact) =
        impedance_match(&Material::water(), 1000.0, &Material::gold(), 0.0).unwrap();
    for (form, [tol_u, tol_p]) in [
        (MonaghanForm::Volume, [5e-4, 8e-4]),
        (MonaghanForm::Standard, [5e-4, 0.02]),
    ] {
        let (u, p) = water_onto_gold(monaghan_form(form));
        assert_close(
            &format!("water->gold, monaghan {form:?}: u*"),
            u,
            u_exact,
            tol_u,
        );
        assert_close(
            &format!("water->gold, monaghan {form:?}: P*"),
            p,
            p_exact,
            tol_p,
        );
    }
}

/// Sod's tube on the equal-spacing lattice of tests/sod_noh.rs (the same particles as
/// contact SPH): the L1 errors of rho, u and P fall with each doubling at an observed
/// order above a bound, 0.8 times the lowest measured order rounded down to 0.01
/// (measured, 100 -> 200 -> 400 particles: rho 0.933, 0.939, u 0.927, 0.985, P 0.946,
/// 0.949); contact SPH's first-order errors are printed beside them. Expected: below
/// 1, since the shock and the contact are spread over a fixed number of particles.
#[test]
fn monaghan_sod_l1_errors_fall_with_resolution() {
    let ns = [100, 200, 400];
    let errs = ns.map(|n| sod_errors(n, monaghan()));
    let contact = ns.map(|n| sod_errors(n, first_order()));
    for (k, var) in ["rho", "u", "P"].iter().enumerate() {
        println!(
            "Sod contact first order {var}: L1 {:.4e} {:.4e} {:.4e}",
            contact[0][k], contact[1][k], contact[2][k]
        );
    }
    assert_orders("Sod monaghan", &ns, &errs, [0.74, 0.74, 0.75]);
}

/// Sod's tube, equal spacing, 100 particles: the light particle at the contact with
/// the mass-weighted (standard) form runs away. Its m_j continuity sum sees the heavy
/// neighbours' mass, 8 times its own, and its P_i / rho_i^2 term 8 times its pressure
/// against them, so within 200 steps some density falls below 0.01, twelve times below
/// the lowest density of the exact solution (0.125, the undisturbed right state), and
/// the step shrinks without end. The volume form keeps every density within the exact
/// range over the same steps (above 0.1).
#[test]
fn standard_form_runs_away_at_sods_contact_on_equal_spacing() {
    let lowest = |form: MonaghanForm| {
        let gas = Material::ideal_gas("gas", 1.4);
        let n = 100;
        let dx = 1.0 / n as f64;
        let parts = column::<1>(dx, n, 1)
            .fill(&Materials(vec![gas.clone()]), |x| {
                if x[0] < 0.5 {
                    at(0, 1.0, 1.0, 0.0)
                } else {
                    at(0, 0.125, 0.1, 0.0)
                }
            })
            .unwrap();
        let mut solver = solver(vec![gas], tube_domain(), monaghan_form(form));
        let mut state = State::new(parts);
        for _ in 0..200 {
            if solver.step(&mut state, 0.2).is_err() {
                break;
            }
        }
        let rho_min = state.particles.rho.iter().copied().fold(f64::MAX, f64::min);
        println!(
            "Sod, monaghan {form:?}: t = {:.4} after {} steps, lowest density {rho_min:.4e}",
            state.t, state.step
        );
        rho_min
    };
    assert!(lowest(MonaghanForm::Standard) < 0.01);
    assert!(lowest(MonaghanForm::Volume) > 0.1);
}

/// Fixed walls at 0 and 1.
fn tube_domain() -> Domain<1> {
    Domain {
        axes: [Axis::Walls {
            lo: Some(Wall::fixed(0.0)),
            hi: Some(Wall::fixed(1.0)),
        }],
    }
}

/// The standard form is sound where its weighting fits: Sod's tube on equal-mass
/// particles (spacing 8 times wider on the light side), the textbook set-up, converges
/// (L1 errors fall with each doubling at an observed order above 0.8 times the lowest
/// measured, rounded down to 0.01; measured, 200 -> 400 -> 800 particles on the left:
/// rho 0.970, 0.991, u 1.075, 0.990, P 0.953, 0.994).
#[test]
fn standard_form_sod_converges_on_equal_mass_particles() {
    let gas = Material::ideal_gas("gas", 1.4);
    let errs = [200usize, 400, 800].map(|n_left| {
        let n_right = n_left / 8;
        let (dx_l, dx_r) = (0.5 / n_left as f64, 0.5 / n_right as f64);
        let e = |rho: f64, p: f64| gas.eos.energy_at(rho, p).unwrap();
        let mut parts = Particles::<1>::default();
        for k in 0..n_left {
            let x = Vector::<1>::new((k as f64 + 0.5) * dx_l);
            parts.push(x, Vector::zeros(), dx_l, 1.0, e(1.0, 1.0), 0);
        }
        for k in 0..n_right {
            let x = Vector::<1>::new(0.5 + (k as f64 + 0.5) * dx_r);
            parts.push(x, Vector::zeros(), dx_l, 0.125, e(0.125, 0.1), 0);
        }
        let mut solver = solver(
            vec![gas.clone()],
            tube_domain(),
            monaghan_form(MonaghanForm::Standard),
        );
        let mut state = State::new(parts);
        run(&mut solver, &mut state, 0.2);
        let exact = sod();
        gas_errors(&gas, &state, |x| exact.at(x, 0.2, 0.5))
    });
    assert_orders(
        "Sod equal mass, monaghan Standard",
        &[200, 400, 800],
        &errs,
        [0.77, 0.79, 0.76],
    );
}

/// The piston books of tests/conservation.rs (500 m/s into water, 200 steps): momentum
/// and energy change by the walls' impulse and work to 1e-9 relative (the round-off
/// bound derived there), in 1D and in a 3D column, both weightings.
#[test]
fn monaghan_momentum_and_energy_change_equal_wall_impulse_and_work() {
    for form in FORMS {
        let r1 = piston::<1>(150, 1, monaghan_form(form), 500.0, 200);
        check_books(&format!("monaghan {form:?} 1D"), &r1);
        let r3 = piston::<3>(40, 4, monaghan_form(form), 500.0, 200);
        check_books(&format!("monaghan {form:?} 3D"), &r3);
    }
}

/// Water at its reference state at rest between fixed walls (3D column, periodic y, z):
/// P = 0 and v = 0 make every pair term zero (no pair approaches, so no viscosity), so
/// every update adds zero. Tolerance: zero, by bits.
#[test]
fn monaghan_uniform_rest_state_stays_at_rest_bit_for_bit() {
    const DX: f64 = 1e-6;
    let water = Material::water();
    let (nx, n_cross) = (12, 4);
    for form in FORMS {
        let parts = column::<3>(DX, nx, n_cross)
            .fill(&Materials(vec![water.clone()]), |_| at(0, 1000.0, 0.0, 0.0))
            .unwrap();
        let domain = walled_x::<3>(
            Wall::fixed(0.0),
            Wall::fixed(nx as f64 * DX),
            n_cross as f64 * DX,
        );
        let mut solver = solver(vec![water.clone()], domain, monaghan_form(form));
        let start = State::new(parts);
        let mut state = start.clone();
        for _ in 0..50 {
            let report = solver.step(&mut state, f64::INFINITY).unwrap();
            assert!(report.dt > 0.0 && report.dt.is_finite());
        }
        assert_eq!(state.step, 50);
        spheres::assert_same_bits(&start, &state, &format!("monaghan {form:?} rest"));
    }
}

/// Water and gold side by side at one pressure (1 GPa) at rest, 1D, fixed walls: an
/// equilibrium. The volume form's pressure term is (2 P / rho_i) sum_j V_j W' k n,
/// zero on the equal-volume lattice (as contact SPH's): every acceleration is round-off,
/// below 1e-12 of the scale a = P / (rho_water dx). The standard form pushes the water
/// particle at the interface off the gold by a sizeable fraction of that scale (its
/// m_j P / rho_i^2 weights the gold side 19.3 times): printed, and asserted above 1e-3.
#[test]
fn volume_form_keeps_uniform_pressure_across_a_density_jump() {
    const DX: f64 = 1e-6;
    let p0 = 1e9;
    let materials = vec![Material::water(), Material::gold()];
    let n = 40;
    let scale = p0 / (1000.0 * DX);
    let worst = |form: MonaghanForm| {
        let parts = column::<1>(DX, n, 1)
            .fill(&Materials(materials.clone()), |x| {
                if x[0] < 20.0 * DX {
                    at(0, 1000.0, p0, 0.0)
                } else {
                    at(1, 19320.0, p0, 0.0)
                }
            })
            .unwrap();
        let domain = walled_x::<1>(Wall::fixed(0.0), Wall::fixed(n as f64 * DX), DX);
        let mut solver = solver(materials.clone(), domain, monaghan_form(form));
        let state = State::new(parts);
        let (rates, _) = solver.rates(&state).unwrap();
        let a = rates.iter().map(|r| r.dv.norm()).fold(0.0, f64::max);
        println!(
            "uniform 1 GPa across water|gold, monaghan {form:?}: max |dv/dt| / (P / rho dx) = {:.3e}",
            a / scale
        );
        a / scale
    };
    assert!(worst(MonaghanForm::Volume) < 1e-12);
    assert!(worst(MonaghanForm::Standard) > 1e-3);
}

/// The spheres scene of tests/threads_bitwise.rs (9600 particles, three chunks, gold
/// and water) with the baseline: state and every step's report bit-identical on one
/// and two threads.
#[test]
fn monaghan_identical_on_one_and_two_threads() {
    let (a, ra) = spheres::run_on(1, "monaghan", monaghan());
    let (b, rb) = spheres::run_on(2, "monaghan", monaghan());
    let n = a.particles.len();
    let rho_max = (0..n)
        .filter(|&i| a.particles.material[i] == 0)
        .map(|i| a.particles.rho[i])
        .fold(0.0f64, f64::max);
    let gold_moved = (0..n)
        .filter(|&i| a.particles.material[i] == 1)
        .map(|i| (a.particles.v[i][0] - spheres::V0).abs())
        .fold(0.0f64, f64::max);
    println!(
        "monaghan: t = {:.4e} s, max water rho {rho_max:.1}, max gold |dv| {gold_moved:.1} m/s",
        a.t
    );
    assert!(rho_max > 1300.0, "no shock: max rho {rho_max}");
    assert!(gold_moved > 1.0, "the shock never reached the gold");
    spheres::assert_same_reports(&ra, &rb, "monaghan");
    spheres::assert_same_bits(&a, &b, "monaghan");
}
