//! Conservation (docs/validation.md; the method's validation step 1, and the crate invariant in
//! src/lib.rs): mass is constant per particle; momentum and total energy are exchanged
//! pairwise, so they change only by the impulse and work the walls report; a uniform
//! state at rest stays at rest; a periodic box conserves both to round-off and keeps
//! an acoustic wave.
//!
//! The round-off tolerances below follow from one figure: each step changes every
//! particle's v and E by one rounded addition, relative error 2^-53 = 1.1e-16 of the
//! quantity, and the pair sums cancel up to the rounding of their prefactors, again a
//! few ulps. Over S steps and N particles the drift is at most ~ S N eps of the scale
//! (a random walk gives far less). A real leak (one pair flux missing, a ghost counted
//! on one side only) is of the order of one step's exchange, ~ 1/S of the total.

mod common;

use common::*;
use mesoshock::physics::hugoniot::shock_from_reference;
use mesoshock::physics::material::Material;
use mesoshock::sph::Vector;
use mesoshock::sph::domain::{Axis, Domain, Wall};
use mesoshock::sph::lattice::{Initial, Lattice};
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::{Limiter, Order};
use mesoshock::sph::solver::Integrator;
use std::f64::consts::PI;

const DX: f64 = 1e-6;

/// A 1D water wall impact (water at 2000 m/s onto a fixed wall, the far wall moving
/// with the column, as in tests/exact_wall.rs) leaves the total mass bit-identical:
/// masses are never integrated, so any change at all (a particle lost or added, a
/// mass rescaled) is a bug. Tolerance: zero, compared by bits.
#[test]
fn mass_is_exact() {
    let water = Material::water();
    let nx = 400;
    let parts = column::<1>(DX, nx, 1)
        .fill(&Materials(vec![water.clone()]), |_| {
            at(0, 1000.0, 0.0, -2000.0)
        })
        .unwrap();
    let m0: Vec<u64> = parts.m.iter().map(|m| m.to_bits()).collect();
    let mass0 = parts.totals().mass;
    let domain = walled_x::<1>(
        Wall::fixed(0.0),
        Wall {
            x0: nx as f64 * DX,
            velocity: -2000.0,
        },
        DX,
    );
    let mut solver = solver(vec![water], domain, first_order());
    let mut state = State::new(parts);
    // A quarter of the time the reflected shock (4160 m/s) needs to cross the column.
    run(&mut solver, &mut state, 0.25 * nx as f64 * DX / 6160.0);
    println!("mass_is_exact: {} steps", state.step);
    assert!(state.step > 20, "only {} steps", state.step);
    assert_eq!(state.particles.len(), nx);
    let m1: Vec<u64> = state.particles.m.iter().map(|m| m.to_bits()).collect();
    assert_eq!(m0, m1, "a particle mass changed");
    assert_eq!(
        state.particles.totals().mass.to_bits(),
        mass0.to_bits(),
        "total mass changed"
    );
}

/// Piston at 500 m/s into water at rest: (1) momentum and energy change by exactly the
/// impulse and work the walls report (to round-off, see `check_books`), in 1D first
/// order and in a 3D column (periodic y, z) at first and second order, and with the
/// leapfrog at first order in both; (2) the work
/// the piston did matches P U t with P = rho0 (c0 + s U) U = 1.73 GPa, the exact
/// Rankine-Hugoniot pressure (physics::hugoniot): the steady shocked state is reached
/// by the first particle at once (a particle and its mirror image solve to u* = U and
/// P* = P exactly, docs/method.md, "Walls and periodic axes"), so what remains is the start-up of the first
/// layers, a fraction ~ (a few spacings) / (shock run, ~50 spacings) of the work; 2 %
/// bounds that. Checked in 1D; the 3D ratios are printed only (tests/exact_wall.rs
/// documents the known 3D column shortfall; the 40-node 3D column is also short
/// enough that the shock reflects off the fixed far wall, which the books must and do
/// include: that wall's impulse is nonzero, its work zero).
#[test]
fn momentum_and_energy_change_equal_wall_impulse_and_work() {
    let u = 500.0;
    let p_piston = shock_from_reference(&Material::water(), u).unwrap().p;
    assert!(rel(p_piston, 1.73e9) < 1e-12, "P {p_piston}");

    let r1 = piston::<1>(150, 1, first_order(), u, 200);
    check_books("1D first order", &r1);
    // The shock (3460 m/s) must still be inside the column, or the far wall joins in.
    let us = 2560.0 + 1.8 * u;
    assert!(us * r1.t < 150.0 * DX, "shock reached the far wall");
    let ratio = r1.work_low / (p_piston * u * r1.t);
    println!("1D first order: piston work / (P U t) = {ratio:.5}");
    assert!((ratio - 1.0).abs() < 0.02, "work / (P U t) = {ratio}");

    // The leapfrog's books: each step's wall exchange is the mean of the rates it
    // starts with (carried from the last step) and ends with, as its update is.
    let r1 = piston_with::<1>(150, 1, first_order(), Integrator::Leapfrog, u, 200);
    check_books("1D first order, leapfrog", &r1);
    let ratio = r1.work_low / (p_piston * u * r1.t);
    println!("1D first order, leapfrog: piston work / (P U t) = {ratio:.5}");
    assert!(
        (ratio - 1.0).abs() < 0.02,
        "leapfrog: work / (P U t) = {ratio}"
    );
    let r3 = piston_with::<3>(40, 4, first_order(), Integrator::Leapfrog, u, 200);
    check_books("3D first order, leapfrog", &r3);

    for order in [Order::First, Order::Second] {
        let r3 = piston::<3>(40, 4, contact(order, Limiter::Minmod), u, 200);
        check_books(&format!("3D {order:?} order"), &r3);
        let area = (4.0 * DX) * (4.0 * DX);
        let ratio = r3.work_low / (p_piston * u * r3.t * area);
        println!("3D {order:?} order: piston work / (P U A t) = {ratio:.5}");
    }
}

/// Water at its reference state (rho0, P = 0, e = 0, at rest) between two fixed walls,
/// periodic in y and z, stays exactly as it started for 50 steps: every pair's Riemann
/// problem has equal states at rest, so u* = 0 and P* = 0, every rate is zero and
/// every update adds zero. Tolerance: zero, compared by bits, because any nonzero
/// rate (a residual P* from the closed-form solver, a ghost with the wrong velocity)
/// moves some particle by at least one ulp.
#[test]
fn uniform_rest_state_stays_at_rest_bit_for_bit() {
    let water = Material::water();
    let (nx, n_cross) = (12, 4);
    let parts = column::<3>(DX, nx, n_cross)
        .fill(&Materials(vec![water.clone()]), |_| at(0, 1000.0, 0.0, 0.0))
        .unwrap();
    let domain = walled_x::<3>(
        Wall::fixed(0.0),
        Wall::fixed(nx as f64 * DX),
        n_cross as f64 * DX,
    );
    let mut solver = solver(vec![water], domain, first_order());
    let start = State::new(parts);
    let mut state = start.clone();
    for _ in 0..50 {
        let report = solver.step(&mut state, f64::INFINITY).unwrap();
        assert!(report.dt > 0.0 && report.dt.is_finite());
    }
    println!(
        "rest state: t = {:.4e} s after {} steps",
        state.t, state.step
    );
    let (a, b) = (&start.particles, &state.particles);
    for i in 0..a.len() {
        for k in 0..3 {
            assert_eq!(a.x[i][k].to_bits(), b.x[i][k].to_bits(), "x[{i}][{k}]");
            assert_eq!(a.v[i][k].to_bits(), b.v[i][k].to_bits(), "v[{i}][{k}]");
        }
        assert_eq!(a.rho[i].to_bits(), b.rho[i].to_bits(), "rho[{i}]");
        assert_eq!(a.e_tot[i].to_bits(), b.e_tot[i].to_bits(), "e_tot[{i}]");
    }
}

/// The measured run of a periodic box.
struct BoxRun {
    p_err: f64,
    e_err: f64,
    amplitude_ratio: f64,
    steps: u64,
    wave_periods: f64,
}

/// Amplitude of the x-velocity wave: the first Fourier coefficient of v_x - mean over
/// the current positions (the lattice stays uniform to O(amplitude)).
fn wave_amplitude(state: &State<3>, k: f64) -> f64 {
    let p = &state.particles;
    let n = p.len() as f64;
    let mean = p.v.iter().map(|v| v[0]).sum::<f64>() / n;
    let (mut a, mut b) = (0.0, 0.0);
    for i in 0..p.len() {
        let (s, c) = (k * p.x[i][0]).sin_cos();
        a += (p.v[i][0] - mean) * s;
        b += (p.v[i][0] - mean) * c;
    }
    2.0 / n * (a * a + b * b).sqrt()
}

/// Ideal gas (gamma 1.4, rho 1, P 1, c = sqrt(1.4)) in a box periodic on all three
/// axes, 64 x 4 x 4 nodes, carrying a right-running acoustic wave of amplitude 1e-3
/// along x (v_x = A c sin kx with the matching rho and P), a transverse shear
/// perturbation in v_y and v_z, and a uniform drift (0.3, 0.2, 0.1) c that carries
/// every particle across the periodic faces; 100 steps.
fn periodic_box(order: Order) -> BoxRun {
    let gas = Material::ideal_gas("gas", 1.4);
    let (gamma, rho0, p0): (f64, f64, f64) = (1.4, 1.0, 1.0);
    let c = (gamma * p0 / rho0).sqrt();
    let (nx, n) = (64, 4);
    let dx = 1.0 / nx as f64;
    let len = nx as f64 * dx;
    let k = 2.0 * PI / len;
    let amp = 1e-3;
    let drift = Vector::<3>::new(0.3 * c, 0.2 * c, 0.1 * c);
    let lattice = Lattice::<3> {
        spacing: dx,
        lo: Vector::zeros(),
        counts: [nx, n, n],
    };
    let parts = lattice
        .fill(&Materials(vec![gas.clone()]), |x| {
            let s = (k * x[0]).sin();
            let v = drift
                + Vector::<3>::new(
                    amp * c * s,
                    0.1 * amp * c * (k * x[0]).cos(),
                    0.1 * amp * c * (k * x[0] + 1.0).sin(),
                );
            Initial {
                material: 0,
                rho: rho0 * (1.0 + amp * s),
                p: p0 * (1.0 + gamma * amp * s),
                v,
            }
        })
        .unwrap();
    let axis = |length| Axis::Periodic { lo: 0.0, length };
    let domain = Domain {
        axes: [axis(len), axis(n as f64 * dx), axis(n as f64 * dx)],
    };
    let mut solver = solver(vec![gas], domain, contact(order, Limiter::Minmod));
    let mut state = State::new(parts);
    let a0 = wave_amplitude(&state, k);
    assert!(rel(a0, amp * c) < 1e-9, "initial amplitude {a0}");
    let t0 = state.particles.totals();
    let scale_p: f64 = (0..state.particles.len())
        .map(|i| state.particles.m[i] * state.particles.v[i].norm())
        .sum();
    for _ in 0..100 {
        if let Err(e) = solver.step(&mut state, f64::INFINITY) {
            panic!("periodic box failed: {e}");
        }
    }
    let t1 = state.particles.totals();
    // Every particle must have wrapped inside the box.
    for x in &state.particles.x {
        assert!((0.0..len).contains(&x[0]) && (0.0..n as f64 * dx).contains(&x[1]));
    }
    BoxRun {
        p_err: (t1.momentum - t0.momentum).norm() / scale_p,
        e_err: (t1.energy - t0.energy).abs() / t0.energy,
        amplitude_ratio: wave_amplitude(&state, k) / a0,
        steps: state.step,
        wave_periods: state.t * c / len,
    }
}

/// A box periodic on every axis has no walls, so momentum and total energy may change
/// only by round-off: below 1e-12 of sum m|v| and of the total energy (S = 100 steps x
/// N = 1024 x eps = 1.1e-11 is the worst case of one-ulp errors all of one sign; the
/// measured figures are 3e-15 to 9e-15). The acoustic wave keeps its amplitude
/// roughly: the ratio after 100 steps must lie in [0.5, 1.0 + 1e-3]. Upper end: the
/// pair Riemann solver only dissipates (P* = mean P + Z du / 2 turns kinetic energy
/// into heat), so the wave cannot grow beyond the O(A) = 1e-3 nonlinearity of the
/// measurement. Lower end: a first-order Godunov-type flux diffuses like nu = c H / 2
/// with H the support radius (1.94 spacings), so the amplitude falls by
/// exp(-nu k^2 t) = exp(-0.28) = 0.76 over the c t = 30 spacings these steps cover, a
/// pessimistic estimate (the measured exponent is 0.085, ratio 0.919); 0.5 (exponent
/// 0.69) fails a scheme 2.5 times more dissipative than the estimate. Both orders are
/// run; second order must keep more of the wave than first (measured 0.998).
#[test]
fn periodic_box_conserves_momentum_and_energy_to_round_off() {
    let mut ratios = vec![];
    for order in [Order::First, Order::Second] {
        let r = periodic_box(order);
        println!(
            "periodic box {order:?} order: {} steps ({:.3} acoustic periods), \
             |dp|/sum m|v| = {:.3e}, |dE|/E = {:.3e}, wave amplitude ratio {:.5}",
            r.steps, r.wave_periods, r.p_err, r.e_err, r.amplitude_ratio
        );
        assert!(r.p_err < 1e-12, "{order:?}: momentum drift {}", r.p_err);
        assert!(r.e_err < 1e-12, "{order:?}: energy drift {}", r.e_err);
        assert!(
            (0.5..=1.0 + 1e-3).contains(&r.amplitude_ratio),
            "{order:?}: amplitude ratio {}",
            r.amplitude_ratio
        );
        ratios.push(r.amplitude_ratio);
    }
    // Second order reconstructs P and u_n to the contact point, shrinking the jump
    // whose Z du / 2 is the scheme's only dissipation: it must keep more of the wave.
    assert!(
        ratios[1] > ratios[0],
        "second order ratio {} not above first order {}",
        ratios[1],
        ratios[0]
    );
}
