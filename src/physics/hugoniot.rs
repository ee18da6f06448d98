//! Analytic shock states: the exact answers the solver is tested against and the
//! analysis prints beside simulated values. For a Mie-Grueneisen material at its
//! reference state (rho0, P = 0, e = 0) the reference curve is the Hugoniot itself, so
//! the Rankine-Hugoniot jump for particle velocity Up is exact: Us = c0 + s Up,
//! P = rho0 Us Up, rho = rho0 Us / (Us - Up), e = Up^2 / 2. An ideal gas at its
//! reference state (rho0, P = 0) is Noh's cold gas: Us = (gamma + 1) Up / 2, the same
//! formulas, rho = rho0 (gamma + 1) / (gamma - 1).

use super::eos::Eos;
use super::material::Material;
use super::roots::bisect;

/// The state behind a steady shock, in the frame of the unshocked material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShockState {
    /// Particle velocity jump, m/s.
    pub up: f64,
    /// Shock speed relative to the unshocked material, m/s.
    pub us: f64,
    /// Pressure behind the shock, Pa.
    pub p: f64,
    /// Density behind the shock, kg/m3.
    pub rho: f64,
    /// Specific internal energy behind the shock, J/kg.
    pub e: f64,
}

/// The shocked state of a material hit from its reference state (rho0, P = 0, e = 0)
/// with particle velocity `up` >= 0: Mie-Grueneisen on its linear Hugoniot, or an ideal
/// gas with a reference density (the strong-shock jump from zero pressure, exact).
pub fn shock_from_reference(material: &Material, up: f64) -> Result<ShockState, String> {
    let (rho0, c0, s) = match material.eos {
        Eos::MieGruneisen(mg) => (mg.rho0, mg.c0, mg.s),
        Eos::IdealGas(g) => match g.rho0 {
            Some(rho0) => (rho0, 0.0, 0.5 * (g.gamma + 1.0)),
            None => {
                return Err(format!(
                    "material '{}' has no reference state: give the initial state (ideal_gas_shock)",
                    material.name
                ));
            }
        },
    };
    if up.is_nan() || up < 0.0 {
        return Err(format!(
            "particle velocity {up} m/s is not a compression of '{}'",
            material.name
        ));
    }
    let us = c0 + s * up;
    Ok(ShockState {
        up,
        us,
        p: rho0 * us * up,
        rho: rho0 * us / (us - up),
        e: 0.5 * up * up,
    })
}

/// The shocked state of an ideal gas (gamma) at rest with density `rho1` and pressure
/// `p1`, hit with particle velocity `up` > 0 (Rankine-Hugoniot for a perfect gas).
pub fn ideal_gas_shock(gamma: f64, rho1: f64, p1: f64, up: f64) -> ShockState {
    let c1 = (gamma * p1 / rho1).sqrt();
    let k = 0.25 * (gamma + 1.0) * up;
    let us = k + (k * k + c1 * c1).sqrt();
    let p = p1 + rho1 * us * up;
    let rho = rho1 * us / (us - up);
    let e1 = p1 / ((gamma - 1.0) * rho1);
    ShockState {
        up,
        us,
        p,
        rho,
        e: e1 + 0.5 * (p + p1) * (1.0 / rho1 - 1.0 / rho),
    }
}

/// A column of `material` moving at `v0` onto a fixed rigid wall: the material comes to
/// rest behind the reflected shock. Returns the shocked state and the shock speed in the
/// wall frame (Us - v0).
pub fn wall_reflection(material: &Material, v0: f64) -> Result<(ShockState, f64), String> {
    let s = shock_from_reference(material, v0)?;
    Ok((s, s.us - s.up))
}

/// Planar impact of `left` moving at `u_left` onto `right` moving at `u_right` (both
/// Mie-Grueneisen at their reference state, u_left > u_right): the contact velocity
/// (m/s) and pressure (Pa) where the two Hugoniots intersect.
pub fn impedance_match(
    left: &Material,
    u_left: f64,
    right: &Material,
    u_right: f64,
) -> Result<(f64, f64), String> {
    if u_left.partial_cmp(&u_right) != Some(std::cmp::Ordering::Greater) {
        return Err("impedance match needs the left body to approach the right one".into());
    }
    let p_left = |u: f64| shock_from_reference(left, u_left - u).map(|s| s.p);
    let p_right = |u: f64| shock_from_reference(right, u - u_right).map(|s| s.p);
    // p_right - p_left increases in u; bisect on [u_right, u_left] to machine precision.
    let (lo, hi) = bisect(u_right, u_left, |u| {
        Ok::<_, String>(p_right(u)? - p_left(u)? <= 0.0)
    })?;
    let u = 0.5 * (lo + hi);
    Ok((u, p_right(u)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The method's validation numbers, step 2 (docs/validation.md).
    #[test]
    fn water_at_2000_on_wall() {
        let (s, speed) = wall_reflection(&Material::water(), 2000.0).unwrap();
        assert!((s.p - 12.32e9).abs() < 1e-9 * 12.32e9);
        assert!((s.rho - 1480.769).abs() < 1e-3);
        assert!((speed - 4160.0).abs() < 1e-9);
    }

    #[test]
    fn gold_at_2000_on_wall() {
        let (s, _) = wall_reflection(&Material::gold(), 2000.0).unwrap();
        assert!((s.p - 175.7e9).abs() < 0.05e9, "P {}", s.p);
    }

    /// The shocked state lies on the EOS: P(rho, e) equals the Rankine-Hugoniot pressure.
    #[test]
    fn shocked_state_is_on_the_equation_of_state() {
        for m in [Material::water(), Material::gold()] {
            let s = shock_from_reference(&m, 1500.0).unwrap();
            let p = m.eos.state(s.rho, s.e).unwrap().p;
            assert!((p - s.p).abs() < 1e-9 * s.p, "{}", m.name);
        }
    }

    /// Noh's gas (gamma 5/3, rho0 1) at 1 onto the wall: rho 4, P 4/3, shock speed 1/3,
    /// as the exact planar Noh solution has it.
    #[test]
    fn cold_gas_on_wall_is_planar_noh() {
        let gas = Material::ideal_gas_at("gas", 5.0 / 3.0, 1.0);
        let (s, speed) = wall_reflection(&gas, 1.0).unwrap();
        assert!((s.rho - 4.0).abs() < 1e-12, "rho {}", s.rho);
        assert!((s.p - 4.0 / 3.0).abs() < 1e-12, "P {}", s.p);
        assert!((speed - 1.0 / 3.0).abs() < 1e-12, "speed {speed}");
        let p = gas.eos.state(s.rho, s.e).unwrap().p;
        assert!((p - s.p).abs() < 1e-12, "on the EOS: {p}");
        assert!(wall_reflection(&Material::ideal_gas("gas", 1.4), 1.0).is_err());
    }

    #[test]
    fn water_onto_gold_intersection() {
        let (u, p) = impedance_match(&Material::water(), 1000.0, &Material::gold(), 0.0).unwrap();
        assert!((u - 109.380).abs() < 5e-4, "u {u}");
        assert!((p - 3.7078e9).abs() < 5e5, "p {p}");
    }

    #[test]
    fn ideal_gas_shock_conserves_mass_momentum_energy() {
        let (g, rho1, p1, up) = (1.4, 1.0, 1.0, 0.8);
        let s = ideal_gas_shock(g, rho1, p1, up);
        // Mass: rho1 Us = rho (Us - up). Momentum: p - p1 = rho1 Us up.
        assert!((rho1 * s.us - s.rho * (s.us - up)).abs() < 1e-12);
        assert!((s.p - p1 - rho1 * s.us * up).abs() < 1e-12);
        // The state lies on the ideal-gas EOS.
        let p = Eos::IdealGas(crate::physics::eos::IdealGas {
            gamma: g,
            rho0: None,
        })
        .state(s.rho, s.e)
        .unwrap()
        .p;
        assert!((p - s.p).abs() < 1e-12);
    }
}
