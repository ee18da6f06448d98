//! Scene builders and measurements shared by the physics tests.
#![allow(dead_code)]

pub mod process;
pub mod python;
pub mod slurm;
pub mod spheres;
pub mod study;

use mesoshock::physics::exact_riemann::{GasState, l1_error, sod};
use mesoshock::physics::hugoniot::wall_reflection;
use mesoshock::physics::material::Material;
use mesoshock::sph::Vector;
use mesoshock::sph::domain::{Axis, Domain, Wall};
use mesoshock::sph::lattice::{Initial, Lattice};
use mesoshock::sph::neighbourhood::Neighbourhood;
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::{ContactConfig, ContactSph, Limiter, Order, Scheme};
use mesoshock::sph::solver::{Integrator, NoObserver, Solver};
use mesoshock::sph::timestep::TimeStepRule;

/// Contact scheme options by name: first order, second order with minmod or van Leer.
pub fn contact(order: Order, limiter: Limiter) -> Box<ContactSph> {
    Box::new(ContactSph::new(ContactConfig {
        order,
        limiter,
        ..ContactConfig::default()
    }))
}

pub fn first_order() -> Box<ContactSph> {
    contact(Order::First, Limiter::Minmod)
}

/// A solver with the default rule and integrator.
pub fn solver<const D: usize>(
    materials: Vec<Material>,
    domain: Domain<D>,
    scheme: Box<dyn Scheme<D>>,
) -> Solver<D> {
    Solver::new(
        Materials(materials),
        domain,
        scheme,
        Integrator::SspRk2,
        TimeStepRule::default(),
    )
    .expect("valid solver")
}

/// Step to t, panicking with the physics error if one occurs.
pub fn run<const D: usize>(solver: &mut Solver<D>, state: &mut State<D>, t: f64) {
    if let Err(e) = solver.advance_to(state, t, &mut NoObserver) {
        panic!("run failed: {e}");
    }
}

/// Walls on x at lo and hi (with velocities), periodic in the other axes with the
/// given cross-section length.
pub fn walled_x<const D: usize>(lo: Wall, hi: Wall, cross: f64) -> Domain<D> {
    let mut axes = [Axis::Periodic {
        lo: 0.0,
        length: cross,
    }; D];
    axes[0] = Axis::Walls {
        lo: Some(lo),
        hi: Some(hi),
    };
    Domain { axes }
}

/// A lattice column along x: `nx` nodes from x = 0, `n_cross` nodes across each other axis.
pub fn column<const D: usize>(spacing: f64, nx: usize, n_cross: usize) -> Lattice<D> {
    let mut counts = [n_cross; D];
    counts[0] = nx;
    Lattice {
        spacing,
        lo: Vector::zeros(),
        counts,
    }
}

/// Initial state helper.
pub fn at<const D: usize>(material: u8, rho: f64, p: f64, vx: f64) -> Initial<D> {
    let mut v = Vector::zeros();
    v[0] = vx;
    Initial {
        material,
        rho,
        p,
        v,
    }
}

/// Mean over particles with x in [a, b] of f(i).
pub fn mean_in<const D: usize>(state: &State<D>, a: f64, b: f64, f: impl Fn(usize) -> f64) -> f64 {
    let (mut s, mut n) = (0.0, 0);
    for i in 0..state.particles.len() {
        let x = state.particles.x[i][0];
        if x >= a && x <= b {
            s += f(i);
            n += 1;
        }
    }
    assert!(n > 0, "no particle in [{a}, {b}]");
    s / n as f64
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Pressure of every particle (derived through the solver's own neighbourhood build).
pub fn pressures<const D: usize>(
    materials: &[Material],
    state: &State<D>,
    domain: &Domain<D>,
) -> Vec<f64> {
    let mut hood = Neighbourhood::<D>::default();
    hood.build(
        &state.particles,
        &Materials(materials.to_vec()),
        domain,
        state.t,
    )
    .unwrap();
    hood.points[..state.particles.len()]
        .iter()
        .map(|p| p.p)
        .collect()
}

/// Front position: the largest x with P above `half`.
pub fn front<const D: usize>(state: &State<D>, p: &[f64], half: f64) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for (pi, x) in p.iter().zip(&state.particles.x) {
        if *pi > half {
            best = best.max(x[0]);
        }
    }
    best
}

/// Least-squares slope of y over x.
pub fn slope(samples: &[(f64, f64)]) -> f64 {
    let n = samples.len() as f64;
    let mx = samples.iter().map(|s| s.0).sum::<f64>() / n;
    let my = samples.iter().map(|s| s.1).sum::<f64>() / n;
    let sxy: f64 = samples.iter().map(|s| (s.0 - mx) * (s.1 - my)).sum();
    let sxx: f64 = samples.iter().map(|s| (s.0 - mx) * (s.0 - mx)).sum();
    sxy / sxx
}

/// L1 errors (rho, u, P) of a 1D state against `exact(x)`, weighted by particle volume.
pub fn gas_errors(
    material: &Material,
    state: &State<1>,
    exact: impl Fn(f64) -> GasState,
) -> [f64; 3] {
    let p = &state.particles;
    let n = p.len();
    let w: Vec<f64> = (0..n).map(|i| p.m[i] / p.rho[i]).collect();
    let sim_p: Vec<f64> = (0..n)
        .map(|i| {
            material
                .eos
                .state(p.rho[i], p.internal_energy(i))
                .unwrap()
                .p
        })
        .collect();
    let ex: Vec<GasState> = (0..n).map(|i| exact(p.x[i][0])).collect();
    let e = |sim: &[f64], f: &dyn Fn(&GasState) -> f64| {
        let exact: Vec<f64> = ex.iter().map(f).collect();
        l1_error(&w, sim, &exact).unwrap()
    };
    let vx: Vec<f64> = p.v.iter().map(|v| v[0]).collect();
    [e(&p.rho, &|g| g.rho), e(&vx, &|g| g.u), e(&sim_p, &|g| g.p)]
}

/// The observed order of convergence between resolutions `n1` < `n2` with errors `e1`
/// and `e2`: log(e1 / e2) / log(n2 / n1).
pub fn observed_order(e1: f64, e2: f64, n1: f64, n2: f64) -> f64 {
    (e1 / e2).ln() / (n2 / n1).ln()
}

/// The L1 errors (rho, u, P) of `name` at the resolutions `ns` (coarsest first): each
/// step's observed order is printed and must exceed the bound of its variable.
pub fn assert_orders(name: &str, ns: &[usize], errs: &[[f64; 3]], bounds: [f64; 3]) {
    for (k, var) in ["rho", "u", "P"].iter().enumerate() {
        let e: Vec<f64> = errs.iter().map(|e| e[k]).collect();
        let orders: Vec<f64> = (1..ns.len())
            .map(|j| observed_order(e[j - 1], e[j], ns[j - 1] as f64, ns[j] as f64))
            .collect();
        let shown = |v: &[f64], f: &dyn Fn(f64) -> String| {
            v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(" ")
        };
        println!(
            "{name} {var}: L1 {}; observed order {} (bound {})",
            shown(&e, &|x| format!("{x:.4e}")),
            shown(&orders, &|x| format!("{x:.3}")),
            bounds[k]
        );
        for (j, o) in orders.iter().enumerate() {
            assert!(
                *o > bounds[k],
                "{name} {var}: observed order {o:.3} from {} to {} particles, not above {} \
                 (errors {} and {})",
                ns[j],
                ns[j + 1],
                bounds[k],
                e[j],
                e[j + 1]
            );
        }
    }
}

/// What a piston run measured.
pub struct PistonRun<const D: usize> {
    pub steps: u64,
    pub t: f64,
    pub dp: Vector<D>,
    pub impulse: Vector<D>,
    pub de: f64,
    pub work: f64,
    pub work_low: f64,
    /// Largest |momentum| and |energy| the particles held during the run, the scale
    /// the round-off acts on.
    pub p_scale: f64,
    pub e_scale: f64,
}

/// Water at rest (rho0, P = 0) in a column of `nx` x `n_cross`^(D-1) nodes; the low wall
/// is a piston at +`u_piston`, the high wall fixed; `steps` steps of `Solver::step` with
/// `scheme`, summing what the walls report.
pub fn piston<const D: usize>(
    nx: usize,
    n_cross: usize,
    scheme: Box<dyn Scheme<D>>,
    u_piston: f64,
    steps: u64,
) -> PistonRun<D> {
    piston_with(nx, n_cross, scheme, Integrator::SspRk2, u_piston, steps)
}

/// [`piston`] with another integrator.
pub fn piston_with<const D: usize>(
    nx: usize,
    n_cross: usize,
    scheme: Box<dyn Scheme<D>>,
    integrator: Integrator,
    u_piston: f64,
    steps: u64,
) -> PistonRun<D> {
    const DX: f64 = 1e-6;
    let water = Material::water();
    let parts = column::<D>(DX, nx, n_cross)
        .fill(&Materials(vec![water.clone()]), |_| at(0, 1000.0, 0.0, 0.0))
        .unwrap();
    let domain = walled_x::<D>(
        Wall {
            x0: 0.0,
            velocity: u_piston,
        },
        Wall::fixed(nx as f64 * DX),
        n_cross as f64 * DX,
    );
    let mut solver = solver(vec![water], domain, scheme);
    solver.integrator = integrator;
    let mut state = State::new(parts);
    let t0 = state.particles.totals();
    let mut impulse = Vector::<D>::zeros();
    let (mut work, mut work_low) = (0.0, 0.0);
    let (mut p_scale, mut e_scale) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        let report = match solver.step(&mut state, f64::INFINITY) {
            Ok(r) => r,
            Err(e) => panic!("piston run failed: {e}"),
        };
        impulse += report.walls.force[0] + report.walls.force[1];
        work += report.walls.power[0] + report.walls.power[1];
        work_low += report.walls.power[0];
        let t = state.particles.totals();
        p_scale = p_scale.max(t.momentum.norm());
        e_scale = e_scale.max(t.energy.abs());
    }
    let t1 = state.particles.totals();
    PistonRun {
        steps: state.step,
        t: state.t,
        dp: t1.momentum - t0.momentum,
        impulse,
        de: t1.energy - t0.energy,
        work,
        work_low,
        p_scale,
        e_scale,
    }
}

/// Check a piston run's books: momentum change against the summed wall impulse and
/// energy change against the summed wall work, both to 1e-9 relative. Round-off bound:
/// S = 200 steps x N <= 640 particles x eps = 1.4e-11 of the momentum (energy) scale,
/// the particles' peak momentum (energy), which stays within a few times the impulse
/// (work) (printed, and asserted below 10): 1e-9 sits above that worst case and six
/// orders below a leak of one step's exchange (1/S = 5e-3).
pub fn check_books<const D: usize>(name: &str, r: &PistonRun<D>) {
    let p_err = (r.dp - r.impulse).norm() / r.impulse.norm();
    let e_err = (r.de - r.work).abs() / r.work.abs();
    println!(
        "{name}: {} steps, t = {:.4e} s, impulse {:.6e} N s, work {:.6e} J, \
         |dp - I|/|I| = {p_err:.3e}, |dE - W|/|W| = {e_err:.3e}",
        r.steps,
        r.t,
        r.impulse.norm(),
        r.work
    );
    assert!(
        r.impulse.norm() > 0.0 && r.work > 0.0,
        "{name}: the piston did nothing"
    );
    // The scale the round-off acts on is the particles' own momentum and energy; the
    // bound in the doc comment assumes it is within a small factor of the exchange.
    let (ps, es) = (r.p_scale / r.impulse.norm(), r.e_scale / r.work);
    println!("{name}: peak |p| / |I| = {ps:.3}, peak |E| / W = {es:.3}");
    assert!(ps < 10.0 && es < 10.0, "{name}: round-off scale {ps}, {es}");
    assert!(
        p_err < 1e-9,
        "{name}: momentum change {:?} vs impulse {:?}",
        r.dp,
        r.impulse
    );
    assert!(
        e_err < 1e-9,
        "{name}: energy change {} vs work {}",
        r.de,
        r.work
    );
}

/// The plateau behind a wall shock and the front's speed.
pub struct WallResult {
    /// Mean pressure over the middle half of the shocked column, Pa.
    pub p: f64,
    /// Mean density there, kg/m^D.
    pub rho: f64,
    /// Front speed in the wall frame (least squares over five samples), m/s.
    pub speed: f64,
}

/// Relative difference `sim / exact - 1` printed (in %, with the tolerance) and
/// asserted within `tolerance`.
pub fn assert_close(name: &str, sim: f64, exact: f64, tolerance: f64) {
    let d = sim / exact - 1.0;
    let tol = percent(tolerance);
    println!(
        "{name}: {sim:.6e} against {exact:.6e} ({:+.4} %, tolerance {tol} %)",
        100.0 * d
    );
    assert!(
        d.abs() < tolerance,
        "{name}: {sim} against {exact} ({:+.4} %, tolerance {tol} %)",
        100.0 * d
    );
}

/// A fraction in per cent, without trailing zeros: 1.8e-3 is "0.18".
pub fn percent(x: f64) -> String {
    let s = format!("{:.4}", 100.0 * x);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `r` against the exact wall-shock state of `material` hit at `v0`: its pressure,
/// density and wall-frame shock speed, each within its tolerance (relative).
pub fn assert_wall_state(
    name: &str,
    r: &WallResult,
    material: &Material,
    v0: f64,
    [p, rho, speed]: [f64; 3],
) {
    let (exact, us) = wall_reflection(material, v0).unwrap();
    assert_close(&format!("{name}: P"), r.p, exact.p, p);
    assert_close(&format!("{name}: rho"), r.rho, exact.rho, rho);
    assert_close(&format!("{name}: speed"), r.speed, us, speed);
}

/// `material` moving at -v0 onto a fixed wall at x = 0 (spacing 1 um); the far wall moves
/// with it; run with `scheme` to 60 % of the time the shock needs to reach the far end.
pub fn wall_impact<const D: usize>(
    material: Material,
    v0: f64,
    nx: usize,
    n_cross: usize,
    scheme: Box<dyn Scheme<D>>,
) -> WallResult {
    const DX: f64 = 1e-6;
    let rho0 = material.eos.reference_density().unwrap();
    let (shocked, speed) = wall_reflection(&material, v0).unwrap();
    let lattice = column::<D>(DX, nx, n_cross);
    let materials = vec![material];
    let parts = lattice
        .fill(&Materials(materials.clone()), |_| at(0, rho0, 0.0, -v0))
        .unwrap();
    let len = nx as f64 * DX;
    let domain = walled_x::<D>(
        Wall::fixed(0.0),
        Wall {
            x0: len,
            velocity: -v0,
        },
        n_cross as f64 * DX,
    );
    let mut solver = solver(materials.clone(), domain, scheme);
    let mut state = State::new(parts);
    // Shock meets the far end at len / (speed + v0); sample fronts up to 60 % of that.
    let t_meet = len / (speed + v0);
    let mut samples = vec![];
    for k in 1..=6 {
        let t = 0.1 * k as f64 * t_meet;
        run(&mut solver, &mut state, t);
        let p = pressures(&materials, &state, &domain);
        samples.push((t, front(&state, &p, 0.5 * shocked.p)));
    }
    let xs = speed * state.t;
    let p = pressures(&materials, &state, &domain);
    let mean_p = mean_in(&state, 0.25 * xs, 0.75 * xs, |i| p[i]);
    let mean_rho = mean_in(&state, 0.25 * xs, 0.75 * xs, |i| state.particles.rho[i]);
    WallResult {
        p: mean_p,
        rho: mean_rho,
        speed: slope(&samples[1..]),
    }
}

/// Sod's shock tube (gamma 1.4, (1, 0, 1) | (0.125, 0, 0.1) at x = 0.5, fixed walls at 0
/// and 1) on `n` particles with `scheme`, at t = 0.2: the L1 errors (rho, u, P).
pub fn sod_errors(n: usize, scheme: Box<dyn Scheme<1>>) -> [f64; 3] {
    let gas = Material::ideal_gas("gas", 1.4);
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
    let domain = Domain {
        axes: [Axis::Walls {
            lo: Some(Wall::fixed(0.0)),
            hi: Some(Wall::fixed(1.0)),
        }],
    };
    let mut solver = solver(vec![gas.clone()], domain, scheme);
    let mut state = State::new(parts);
    run(&mut solver, &mut state, 0.2);
    let exact = sod();
    gas_errors(&gas, &state, |x| exact.at(x, 0.2, 0.5))
}

/// Water at 1000 m/s (pushed by a piston wall at x = 0) onto gold at rest, 300 + 300
/// particles at 1 um in 1D, with `scheme`, until the water shock has covered 2/3 of the
/// water: the mean velocity and pressure within 40 spacings of the contact (the first
/// gold particle).
pub fn water_onto_gold(scheme: Box<dyn Scheme<1>>) -> (f64, f64) {
    const DX: f64 = 1e-6;
    let n = 600;
    let x_contact = 300.0 * DX;
    let lattice = column::<1>(DX, n, 1);
    let materials = vec![Material::water(), Material::gold()];
    let parts = lattice
        .fill(&Materials(materials.clone()), |x| {
            if x[0] < x_contact {
                at(0, 1000.0, 0.0, 1000.0)
            } else {
                at(1, 19320.0, 0.0, 0.0)
            }
        })
        .unwrap();
    let domain = walled_x::<1>(
        Wall {
            x0: 0.0,
            velocity: 1000.0,
        },
        Wall::fixed(n as f64 * DX),
        DX,
    );
    let mut solver = solver(materials.clone(), domain, scheme);
    let mut state = State::new(parts);
    // The water shock runs left at ~3160 m/s; stop before it covers 2/3 of the water.
    let t = 0.66 * x_contact / 3200.0;
    run(&mut solver, &mut state, t);
    let p = pressures(&materials, &state, &domain);
    let xc = (0..n)
        .filter(|&i| state.particles.material[i] == 1)
        .map(|i| state.particles.x[i][0])
        .fold(f64::INFINITY, f64::min);
    let band = 40.0 * DX;
    let u = mean_in(&state, xc - band, xc + band, |i| state.particles.v[i][0]);
    let pm = mean_in(&state, xc - band, xc + band, |i| p[i]);
    (u, pm)
}
