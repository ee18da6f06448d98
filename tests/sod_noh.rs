//! Ideal-gas problems with exact solutions (docs/validation.md; the method's validation step 4): Sod's
//! shock tube (gamma 1.4) and the planar Noh problem (gamma 5/3). The L1 errors of
//! density, velocity and pressure must fall with every doubling of resolution at an
//! observed order log(e1 / e2) / log(n2 / n1) above a bound set from the measured order
//! (printed with `--nocapture`). Expected: about 1 for Sod's smooth parts and below 1
//! overall (shocks and contacts are captured over a few particles), and below 1 for
//! Noh, whose wall-heating dip does not shrink in particle count.

mod common;

use common::*;
use mesoshock::physics::exact_riemann::PlanarNoh;
use mesoshock::physics::material::Material;
use mesoshock::sph::domain::{Axis, Domain, Wall};
use mesoshock::sph::particles::{Materials, State};
use mesoshock::sph::scheme::{Limiter, Order};

fn noh_errors(n: usize, order: Order) -> [f64; 3] {
    let gas = Material::ideal_gas("gas", 5.0 / 3.0);
    let dx = 1.0 / n as f64;
    let parts = column::<1>(dx, n, 1)
        .fill(&Materials(vec![gas.clone()]), |_| at(0, 1.0, 0.0, -1.0))
        .unwrap();
    let domain = Domain {
        axes: [Axis::Walls {
            lo: Some(Wall::fixed(0.0)),
            hi: Some(Wall {
                x0: 1.0,
                velocity: -1.0,
            }),
        }],
    };
    let mut solver = solver(vec![gas.clone()], domain, contact(order, Limiter::Minmod));
    let mut state = State::new(parts);
    run(&mut solver, &mut state, 0.6);
    let exact = PlanarNoh {
        gamma: 5.0 / 3.0,
        rho0: 1.0,
        v0: 1.0,
        x_wall: 0.0,
    };
    gas_errors(&gas, &state, |x| exact.at(x, 0.6))
}

/// The resolutions of both problems.
const NS: [usize; 3] = [100, 200, 400];

/// Sod's L1 errors fall with each doubling at an observed order above the bound of
/// each variable (rho, u, P): 0.8 times the lowest of the two measured orders, rounded
/// down to 0.01. Measured, 100 -> 200 -> 400 particles: first order rho 0.718, 0.692,
/// u 0.743, 0.768, P 0.737, 0.756; second order (minmod) rho 0.806, 0.658, u 1.078,
/// 0.981, P 0.925, 0.899.
#[test]
fn sod_l1_errors_fall_with_resolution() {
    for (order, bounds) in [
        (Order::First, [0.55, 0.59, 0.58]),
        (Order::Second, [0.52, 0.78, 0.71]),
    ] {
        let errs = NS.map(|n| sod_errors(n, contact(order, Limiter::Minmod)));
        assert_orders(&format!("Sod {order:?}"), &NS, &errs, bounds);
    }
}

/// Noh's L1 errors, likewise. The velocity converges at order 1; density and pressure
/// slowly, because the plateau's 5.4 % bias does not shrink with resolution
/// (tests/validation.rs, `noh_plateau_is_known_short`): measured, first order rho
/// 0.163, 0.097, u 1.000, 1.000, P 0.174, 0.096; second order rho 0.156, 0.080, u
/// 0.993, 1.003, P 0.161, 0.087.
#[test]
fn noh_l1_errors_fall_with_resolution() {
    for (order, bounds) in [
        (Order::First, [0.07, 0.8, 0.07]),
        (Order::Second, [0.06, 0.79, 0.06]),
    ] {
        let errs = NS.map(|n| noh_errors(n, order));
        assert_orders(&format!("Noh {order:?}"), &NS, &errs, bounds);
    }
}
