//! Ideal-gas problems with exact solutions (docs/validation.md; the method's validation step 4): Sod's
//! shock tube (gamma 1.4) and the planar Noh problem (gamma 5/3). The L1 errors of
//! density, velocity and pressure must fall with every doubling of resolution; the
//! observed orders are printed. Expected: about 1 for Sod's smooth parts and below 1
//! overall (shocks and contacts are captured over a few particles), and below 1 for Noh,
//! whose wall-heating dip does not shrink in particle count.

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

/// Errors at three resolutions must each fall; returns the observed orders.
fn assert_converges(name: &str, errs: &[[f64; 3]; 3]) {
    for (k, var) in ["rho", "u", "P"].iter().enumerate() {
        let (e1, e2, e3) = (errs[0][k], errs[1][k], errs[2][k]);
        let o1 = (e1 / e2).log2();
        let o2 = (e2 / e3).log2();
        println!("{name} {var}: L1 {e1:.4e} {e2:.4e} {e3:.4e}; observed order {o1:.2}, {o2:.2}");
        assert!(
            e2 < e1 && e3 < e2,
            "{name} {var}: errors do not fall: {e1} {e2} {e3}"
        );
    }
}

#[test]
fn sod_l1_errors_fall_with_resolution() {
    for order in [Order::First, Order::Second] {
        let errs = [100, 200, 400].map(|n| sod_errors(n, contact(order, Limiter::Minmod)));
        assert_converges(&format!("Sod {order:?}"), &errs);
    }
}

#[test]
fn noh_l1_errors_fall_with_resolution() {
    for order in [Order::First, Order::Second] {
        let errs = [100, 200, 400].map(|n| noh_errors(n, order));
        assert_converges(&format!("Noh {order:?}"), &errs);
    }
}
