//! Guards (src/sph/guard.rs; src/lib.rs invariant: "an unphysical state stops the run
//! with an error naming step, time, particle, material and values, never NaN
//! output"). One test per guard, each on a scene built to trip it, checking the
//! error's fields and its Display line "step N, t = ... s, particle I (material):
//! reason". Most scenes run a few healthy steps first, so the step number and time
//! the error names are not trivially those of the first step.

mod common;

use common::*;
use mesoshock::physics::eos::EosLimit;
use mesoshock::physics::material::Material;
use mesoshock::sph::Vector;
use mesoshock::sph::domain::Wall;
use mesoshock::sph::guard::{Failure, PhysicsError};
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::ContactSph;
use mesoshock::sph::solver::{Integrator, Solver};
use mesoshock::sph::timestep::TimeStepRule;

const DX: f64 = 1e-6;
/// Particles of the 1D scenes: three chunks, so the lowest-index rule is tested
/// across chunk boundaries.
const N: usize = 3000;
/// Gold occupies nodes GOLD.0 .. GOLD.1 of the 1D scenes.
const GOLD: (usize, usize) = (1400, 1600);
/// Healthy steps before the fault is injected.
const HEALTHY: u64 = 3;

fn materials() -> Vec<Material> {
    vec![Material::water(), Material::gold()]
}

/// A 1D water column with a gold block, a piston at +500 m/s at the low end and a
/// fixed wall at the high end, after `HEALTHY` steps.
fn piston_scene() -> (Solver<1>, State<1>) {
    let parts = column::<1>(DX, N, 1)
        .fill(&Materials(materials()), |x| {
            let i = (x[0] / DX) as usize;
            if (GOLD.0..GOLD.1).contains(&i) {
                at(1, 19320.0, 0.0, 0.0)
            } else {
                at(0, 1000.0, 0.0, 0.0)
            }
        })
        .unwrap();
    let domain = walled_x::<1>(
        Wall {
            x0: 0.0,
            velocity: 500.0,
        },
        Wall::fixed(N as f64 * DX),
        DX,
    );
    let mut solver = solver(materials(), domain, first_order());
    let mut state = State::new(parts);
    for _ in 0..HEALTHY {
        solver.step(&mut state, f64::INFINITY).unwrap();
    }
    assert!(state.t > 0.0);
    (solver, state)
}

/// Step once and return the error the step must end with.
fn failing_step<const D: usize>(solver: &mut Solver<D>, state: &mut State<D>) -> PhysicsError {
    match solver.step(state, f64::INFINITY) {
        Ok(r) => panic!("step {} succeeded (dt {:e} s)", r.step, r.dt),
        Err(e) => {
            println!("{e}");
            e
        }
    }
}

/// The located part of the error: step, time, particle and material, and the Display
/// line built from them with `reason`.
fn check_location(
    err: &PhysicsError,
    step: u64,
    time: f64,
    particle: usize,
    material: &str,
    reason: &str,
) {
    assert_eq!(err.step, step, "step");
    assert_eq!(
        err.time.to_bits(),
        time.to_bits(),
        "time {} vs {time}",
        err.time
    );
    assert_eq!(err.particle, Some(particle), "particle");
    assert_eq!(err.material.as_deref(), Some(material), "material");
    let expected =
        format!("step {step}, t = {time:.6e} s, particle {particle} ({material}): {reason}");
    assert_eq!(err.to_string(), expected);
}

/// A NaN velocity at a gold particle (1500, second chunk) and at a water particle
/// (2600, third chunk): the error names step 4, the step's start time, particle 1500
/// (the lowest index, whatever the thread split) and gold, and prints the value.
#[test]
fn nan_velocity_is_named_with_step_particle_and_material() {
    let (mut solver, mut state) = piston_scene();
    let t = state.t;
    state.particles.v[1500][0] = f64::NAN;
    state.particles.v[2600][0] = f64::NAN;
    let err = failing_step(&mut solver, &mut state);
    assert_eq!(
        err.failure,
        Failure::NotFinite {
            field: "velocity",
            value: "[NaN]".into()
        }
    );
    check_location(
        &err,
        HEALTHY + 1,
        t,
        1500,
        "gold",
        "velocity is not finite ([NaN])",
    );
}

/// A negative density (-5 kg/m3) at water particle 2100.
#[test]
fn negative_density_is_named_with_its_value() {
    let (mut solver, mut state) = piston_scene();
    let t = state.t;
    state.particles.rho[2100] = -5.0;
    let err = failing_step(&mut solver, &mut state);
    assert_eq!(err.failure, Failure::NonPositiveDensity { rho: -5.0 });
    check_location(
        &err,
        HEALTHY + 1,
        t,
        2100,
        "water",
        "density is not positive (rho = -5.000000e0)",
    );
}

/// A particle put a quarter spacing beyond the fixed high wall (x = 3000 um) is
/// refused when the next step starts, naming the side, its x and the wall position.
#[test]
fn particle_beyond_a_wall_is_refused() {
    let (mut solver, mut state) = piston_scene();
    let t = state.t;
    let i = N - 2;
    let wall = N as f64 * DX;
    let x = wall + 0.25 * DX;
    state.particles.x[i][0] = x;
    let err = failing_step(&mut solver, &mut state);
    assert_eq!(
        err.failure,
        Failure::ThroughWall {
            x,
            wall,
            side: "high"
        }
    );
    check_location(
        &err,
        HEALTHY + 1,
        t,
        i,
        "water",
        &format!("passed through the high wall (x = {x:.6e} m, wall at {wall:.6e} m)"),
    );
}

/// Particle 5 of a 3D water column (8 x 4 x 4, periodic y, z, at rest) is in the first
/// layer, half a spacing from the fixed low wall. After three healthy steps it is
/// given -1e5 m/s toward the wall, and the rule is opened (CFL 1, no pair or density
/// limit). The signal limit then allows dt = d / (c + s V) (its mirror image gives
/// u* = 0), in which it travels V dt = d V / (c + s V) = 0.547 d, more than the 0.5 d
/// to the wall: it must be caught through the low wall.
fn wall_crossing(integrator: Integrator) -> (PhysicsError, State<3>, f64) {
    let water = Material::water();
    let parts = column::<3>(DX, 8, 4)
        .fill(&Materials(vec![water.clone()]), |_| at(0, 1000.0, 0.0, 0.0))
        .unwrap();
    let rule = TimeStepRule {
        cfl: 1.0,
        max_pair_closing: 1e6,
        max_density_change: 1e6,
        ..TimeStepRule::default()
    };
    let domain = walled_x::<3>(Wall::fixed(0.0), Wall::fixed(8.0 * DX), 4.0 * DX);
    let mut solver = Solver::new(
        Materials(vec![water]),
        domain,
        Box::new(ContactSph::default()),
        integrator,
        rule,
    )
    .unwrap();
    let mut state = State::new(parts);
    for _ in 0..HEALTHY {
        solver.step(&mut state, f64::INFINITY).unwrap();
    }
    let t = state.t;
    let i = 5;
    assert_eq!(
        state.particles.x[i][0],
        0.5 * DX,
        "particle 5 is in the first layer"
    );
    let e = state.particles.internal_energy(i);
    let v = Vector::<3>::new(-1e5, 0.0, 0.0);
    state.particles.v[i] = v;
    state.particles.e_tot[i] = e + 0.5 * v.norm_squared();
    // The state changed between steps: the leapfrog's carried rates no longer hold.
    solver.discard_carried();
    let err = failing_step(&mut solver, &mut state);
    (err, state, t)
}

/// Checks of `wall_crossing`'s error: particle 5, low wall at 0, x below it.
fn check_crossing(err: &PhysicsError, state: &State<3>, t: f64, integrator: Integrator) {
    let Failure::ThroughWall { x, wall, side } = err.failure else {
        panic!("wrong failure {:?}", err.failure);
    };
    assert_eq!((wall, side), (0.0, "low"));
    assert!(x < 0.0 && x > -0.5 * DX, "x = {x}");
    match integrator {
        // Euler/Pade leaves the state where the guard caught it.
        Integrator::EulerPade => assert_eq!(x.to_bits(), state.particles.x[5][0].to_bits()),
        // SSP-RK2 (and the leapfrog) put the state back to the start of the failed step.
        Integrator::SspRk2 | Integrator::Leapfrog => {
            assert_eq!(state.particles.x[5][0], 0.5 * DX);
            assert_eq!(state.t.to_bits(), t.to_bits());
        }
    }
    check_location(
        err,
        HEALTHY + 1,
        t,
        5,
        "water",
        &format!("passed through the low wall (x = {x:.6e} m, wall at {wall:.6e} m)"),
    );
}

/// Forward Euler (one evaluation per step): the crossing is found by the check after
/// the step, which names the step being taken and its start time.
#[test]
fn particle_crossing_a_wall_in_one_step_is_caught() {
    let (err, state, t) = wall_crossing(Integrator::EulerPade);
    check_crossing(&err, &state, t, Integrator::EulerPade);
}

/// The same crossing under SSP-RK2: it happens in the first (Euler) stage, so the
/// second evaluation finds it. The error must still report the time at the start of
/// the step (PhysicsError::time: "Simulated time at the start of that step"), as the
/// end-of-step check does.
#[test]
fn particle_crossing_a_wall_in_the_rk2_stage_reports_the_step_start_time() {
    let (err, state, t) = wall_crossing(Integrator::SspRk2);
    check_crossing(&err, &state, t, Integrator::SspRk2);
}

/// The same kick under the leapfrog: its drift adds a dt^2 / 2 to every move, far
/// from small around the kicked particle, and its one evaluation fails on a kernel
/// support grown past half the cross-section before it sees the crossing; whatever
/// fails, the error names the step and its start time, and the state is put back to
/// that time.
#[test]
fn a_failed_leapfrog_step_reports_its_start_time_and_puts_the_state_back() {
    let (err, state, t) = wall_crossing(Integrator::Leapfrog);
    assert!(
        matches!(err.failure, Failure::Neighbours(_)),
        "{:?}",
        err.failure
    );
    assert_eq!((err.step, err.time.to_bits()), (HEALTHY + 1, t.to_bits()));
    assert_eq!(state.particles.x[5][0], 0.5 * DX);
    assert_eq!(state.t.to_bits(), t.to_bits());
}

/// Water particle 1000 compressed to 2.3 rho0, past the linear Hugoniot's singularity
/// at rho/rho0 = 1 / (1 - 1/s) = 2.25 (s = 1.8): an EOS error naming the limit, the
/// density and the particle's internal energy, never a NaN pressure.
#[test]
fn compression_past_the_hugoniot_singularity_is_named() {
    let (mut solver, mut state) = piston_scene();
    let t = state.t;
    let i = 1000;
    let rho = 2.3 * 1000.0;
    state.particles.rho[i] = rho;
    let e = state.particles.internal_energy(i);
    let err = failing_step(&mut solver, &mut state);
    let Failure::Eos {
        limit: EosLimit::PastHugoniotSingularity { max_compression },
        rho: r,
        e: ee,
    } = err.failure
    else {
        panic!("wrong failure {:?}", err.failure);
    };
    assert!((max_compression - 2.25).abs() < 1e-12, "{max_compression}");
    assert_eq!((r.to_bits(), ee.to_bits()), (rho.to_bits(), e.to_bits()));
    check_location(
        &err,
        HEALTHY + 1,
        t,
        i,
        "water",
        &format!(
            "compression past the Hugoniot singularity (rho/rho0 must stay below 2.2500) \
             at rho = 2.300000e3 kg/m3, e = {e:.6e} J/kg"
        ),
    );
    assert!(err.to_string().contains("Hugoniot singularity"));
}

/// Gold particle 1450 at rho/rho0 = 1.9 with e = 0: in the seed's Mie-Grueneisen form
/// c^2 turns negative there (at e = 0 already from 1.756, src/physics/eos). The error
/// carries c^2, which must match the closed form of docs/method.md, "Equations of state"
/// c^2 = dP_H/drho + gamma (e - e_H) - gamma rho de_H/drho + gamma P / rho, evaluated
/// here independently (to 1e-12 relative: a handful of roundings of O(1) terms).
#[test]
fn imaginary_sound_speed_is_named() {
    let (mut solver, mut state) = piston_scene();
    let t = state.t;
    let i = 1450;
    assert_eq!(state.particles.material[i], 1);
    let (rho0, c0, s, gamma) = (19320.0f64, 1593.0f64, 1.477f64, 2.05f64);
    let rho = 1.9 * rho0;
    state.particles.rho[i] = rho;
    state.particles.e_tot[i] = 0.5 * state.particles.v[i].norm_squared();
    assert_eq!(state.particles.internal_energy(i), 0.0);
    let err = failing_step(&mut solver, &mut state);
    let Failure::Eos {
        limit: EosLimit::ImaginarySoundSpeed { c_squared },
        rho: r,
        e,
    } = err.failure
    else {
        panic!("wrong failure {:?}", err.failure);
    };
    assert_eq!((r, e), (rho, 0.0));
    // docs/method.md, "Equations of state", at e = 0.
    let x = 1.0 - rho0 / rho;
    let p_h = rho0 * c0 * c0 * x / (1.0 - s * x).powi(2);
    let e_h = 0.5 * p_h * (1.0 / rho0 - 1.0 / rho);
    let p = p_h + gamma * rho * (0.0 - e_h);
    let dp_h = rho0 * c0 * c0 * (1.0 + s * x) / (1.0 - s * x).powi(3) * rho0 / (rho * rho);
    let de_h = dp_h * (1.0 / rho0 - 1.0 / rho) / 2.0 + p_h / (2.0 * rho * rho);
    let c2 = dp_h + gamma * (0.0 - e_h) - gamma * rho * de_h + gamma * p / rho;
    println!("gold at 1.9 rho0, e = 0: c^2 = {c_squared:.6e} m2/s2 (docs/method.md form {c2:.6e})");
    assert!(c2 < 0.0 && c_squared < 0.0);
    assert!(rel(c_squared, c2) < 1e-12, "{c_squared} vs {c2}");
    check_location(
        &err,
        HEALTHY + 1,
        t,
        i,
        "gold",
        &format!(
            "sound speed is imaginary (c^2 = {c_squared:.6e} m2/s2) at rho = {rho:.6e} kg/m3, \
             e = 0.000000e0 J/kg"
        ),
    );
    assert!(err.to_string().contains("imaginary"));
}

/// A floor of 1 s on the step: the first step collapses. Water at rest with one
/// particle (1700) at P = 1 GPa at rho0: its sound speed c_I (about 3030 m/s) and the
/// velocity jump its pairs solve make it the signal limit, so the error names it, the
/// "signal" rule, the floor and the dt, which must lie in
/// [C d / (c_I + s P / (rho0 c0)), C d / c_I]: the signal speed is c_I plus s times
/// |u* - u_i|, and |u* - u_i| is at most the acoustic P / Z (a two-shock solve with the
/// pair's own impedances gives less).
#[test]
fn time_step_collapse_is_named() {
    let water = Material::water();
    let i = 1700;
    let p_i = 1e9;
    let parts = column::<1>(DX, N, 1)
        .fill(&Materials(vec![water.clone()]), |x| {
            let k = (x[0] / DX) as usize;
            at(0, 1000.0, if k == i { p_i } else { 0.0 }, 0.0)
        })
        .unwrap();
    let c_i = water.eos.state(1000.0, parts.internal_energy(i)).unwrap().c;
    let rule = TimeStepRule {
        dt_min: 1.0,
        ..TimeStepRule::default()
    };
    let domain = walled_x::<1>(Wall::fixed(0.0), Wall::fixed(N as f64 * DX), DX);
    let mut solver = Solver::new(
        Materials(vec![water]),
        domain,
        Box::new(ContactSph::default()),
        Integrator::SspRk2,
        rule,
    )
    .unwrap();
    let mut state = State::new(parts);
    let err = failing_step(&mut solver, &mut state);
    let Failure::TimeStepCollapse { dt, floor, limiter } = err.failure else {
        panic!("wrong failure {:?}", err.failure);
    };
    assert_eq!((floor, limiter), (1.0, "signal"));
    let (hi, lo) = (
        0.3 * DX / c_i,
        0.3 * DX / (c_i + 1.8 * p_i / (1000.0 * 2560.0)),
    );
    println!("c_I = {c_i:.1} m/s, dt = {dt:.4e} s in [{lo:.4e}, {hi:.4e}]");
    assert!(dt >= lo && dt <= hi, "dt {dt}");
    check_location(
        &err,
        1,
        0.0,
        i,
        "water",
        &format!(
            "time step collapsed to {dt:.3e} s, below the floor 1.000e0 s (limited by signal)"
        ),
    );
}

/// A particle pressed against the fixed wall (1e-9 spacings from it, moving into it at
/// 100 m/s) against its own mirror ghost: the pair rule would shrink the step without
/// end (the ghost's push vanishes with the distance), so the step falls below 1e-6 of
/// the signal-speed step and the run stops naming the particle and the pair rule,
/// instead of standing still.
#[test]
fn pair_collapse_at_a_wall_stops_the_run() {
    let water = Material::water();
    let mut parts = column::<1>(DX, N, 1)
        .fill(&Materials(vec![water.clone()]), |_| at(0, 1000.0, 0.0, 0.0))
        .unwrap();
    parts.x[0][0] = 1e-9 * DX;
    parts.v[0][0] = -100.0;
    let domain = walled_x::<1>(Wall::fixed(0.0), Wall::fixed(N as f64 * DX), DX);
    let mut solver = Solver::new(
        Materials(vec![water]),
        domain,
        Box::new(ContactSph::default()),
        Integrator::SspRk2,
        TimeStepRule::default(),
    )
    .unwrap();
    let mut state = State::new(parts);
    let err = failing_step(&mut solver, &mut state);
    let Failure::TimeStepCollapse { dt, floor, limiter } = err.failure else {
        panic!("wrong failure {:?}", err.failure);
    };
    assert_eq!(limiter, "pair");
    // The mirror is 2e-9 DX away and closes at 200 m/s: the pair rule allows a quarter.
    let pair_dt = 0.25 * 2e-9 * DX / 200.0;
    assert!(
        (dt - pair_dt).abs() <= 1e-6 * pair_dt,
        "dt {dt} against {pair_dt}"
    );
    assert!(
        floor > dt && floor < 1e-6 * 0.3 * DX / 2560.0,
        "floor {floor}"
    );
    check_location(
        &err,
        1,
        0.0,
        0,
        "water",
        &format!(
            "time step collapsed to {dt:.3e} s, below the floor {floor:.3e} s (limited by pair)"
        ),
    );
}

/// The solver refuses a CFL number outside (0, 1] (the signal limit is a stability
/// bound: above 1 a wave crosses a particle in one step), and accepts 1 itself.
#[test]
fn solver_refuses_cfl_above_one() {
    let make = |cfl: f64| {
        Solver::<1>::new(
            Materials(materials()),
            walled_x::<1>(Wall::fixed(0.0), Wall::fixed(1.0), 1.0),
            Box::new(ContactSph::default()),
            Integrator::SspRk2,
            TimeStepRule {
                cfl,
                ..TimeStepRule::default()
            },
        )
    };
    for cfl in [1.5, 1.0 + 1e-12, 0.0, -0.3, f64::NAN] {
        match make(cfl) {
            Ok(_) => panic!("CFL {cfl} accepted"),
            Err(msg) => {
                println!("{msg}");
                assert!(msg.contains(&format!("CFL number {cfl}")), "{msg}");
            }
        }
    }
    assert!(make(1.0).is_ok());
    assert!(make(0.3).is_ok());
}
