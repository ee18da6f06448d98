//! Exact analytic wave states for the suspension experiment, printed by the analysis
//! beside the simulated ones.
//!
//! The experiment: a water column of length L_f moving at -v0 hits a fixed wall at
//! x = -L_f. The wall shock runs right through the water and brings it to rest
//! ([`super::hugoniot::wall_reflection`]); at [`contact_time`] it reaches the contact with
//! a suspension of metal spheres (volume fraction phi) in water, which starts at x = 0
//! and moves at -v0. There a shock is transmitted into the suspension and a wave is
//! reflected back into the shocked water ([`transmitted_shock`]).
//!
//! Two pieces of physics are needed beyond [`super::hugoniot`]:
//!
//! * The Rankine-Hugoniot jump from an arbitrary state, not just the reference state:
//!   the reflected wave runs into water that is already shocked ([`shock_from_state`]).
//! * The Hugoniot of the suspension as an equilibrium mixture: every phase is shocked
//!   to the same pressure and moves with the same velocity behind the front, and the
//!   mixture's specific volume is the mass-weighted sum of the phases' volumes, each
//!   on its own Hugoniot (the additive rule, [`mixture_hugoniot`]). This is the state
//!   the particle-resolved simulation relaxes to far enough behind the front, once
//!   the reverberations between spheres have died out.
//!
//! Every function finds its root by bisection to machine precision: slower than Newton,
//! but the EOS limits (the Hugoniot singularity of Mie-Grueneisen) can never make it
//! diverge, and the answers are reference values, so round-off is all they may differ by.

use super::eos::{Eos, EosLimit, EosState, GruneisenForm};
use super::hugoniot::{ShockState, wall_reflection};
use super::material::Material;
use super::roots::bisect;

/// Most doublings (or halvings) of a bracket before a root find gives up.
const MAX_BRACKET_STEPS: usize = 200;

/// Densities scanned between rho1 and the limiting compression for the first one on
/// the Hugoniot that reaches the shock pressure.
const SCAN_STEPS: usize = 256;

/// The EOS state a jump starts from, or an error naming the material and the state.
fn initial_state(material: &Material, rho1: f64, e1: f64) -> Result<EosState, String> {
    material.eos.state(rho1, e1).map_err(|err| {
        format!(
            "initial state of '{}' (rho {rho1} kg/m3, e {e1} J/kg): {err}",
            material.name
        )
    })
}

/// The state behind a steady shock that takes `material` from the state (`rho1` kg/m3,
/// `e1` J/kg; its pressure p1 comes from the EOS) to pressure `p2` (Pa), for any EOS.
///
/// The density behind solves the Hugoniot, P_eos(rho2, e1 + (p1 + p2)/2 (1/rho1 -
/// 1/rho2)) = p2. It is found as the root of e_eos(rho2, p2) - e1 - (p1 + p2)/2
/// (1/rho1 - 1/rho2) (the same root, with [`Eos::energy_at`], so that trial densities
/// where the sound speed is imaginary cannot stop the search), bisected to machine
/// precision between rho1 and the strong-shock limit (a compression), or between rho1
/// and a density low enough (an expansion). From the reference state of a
/// Mie-Grueneisen material the root is that of the reference curve, P_ref(rho2) = p2.
/// The returned energy is the Rankine-Hugoniot energy itself, so the energy jump
/// condition holds to round-off and the state lies on the EOS to the precision of the
/// root. A pressure the Hugoniot does not reach below its limiting compression is an
/// error.
///
/// In the frame of the material ahead: up = sqrt((p2 - p1)(1/rho1 - 1/rho2)), with the
/// sign of p2 - p1, and us = (1/rho1) sqrt((p2 - p1)/(1/rho1 - 1/rho2)). For p2 < p1
/// the jump is an expansion shock, up < 0: the two-shock approximation of a
/// rarefaction, which errs only at third order in the pressure jump (the Hugoniot and
/// the isentrope through a state touch to second order) and is what an impedance match
/// against a softer material uses. For p2 = p1 it returns the state itself with us = c1.
pub fn shock_from_state(
    material: &Material,
    rho1: f64,
    e1: f64,
    p2: f64,
) -> Result<ShockState, String> {
    if !p2.is_finite() {
        return Err(format!(
            "pressure {p2} Pa behind a shock in '{}' is not finite",
            material.name
        ));
    }
    let start = initial_state(material, rho1, e1)?;
    if let Eos::MieGruneisen(mg) = material.eos
        && let Some(floor) = mg.p_min
        && p2 < floor
    {
        return Err(format!(
            "pressure {p2} Pa is below the cavitation floor {floor} Pa of '{}'",
            material.name
        ));
    }
    let p1 = start.p;
    if p2 == p1 {
        return Ok(ShockState {
            up: 0.0,
            us: start.c,
            p: p2,
            rho: rho1,
            e: e1,
        });
    }
    let v1 = 1.0 / rho1;
    let fail = |rho: f64, err: EosLimit| {
        format!(
            "Hugoniot of '{}' from rho {rho1} kg/m3 to {p2} Pa: at trial density {rho} kg/m3, {err}",
            material.name
        )
    };
    // From the reference state of a Mie-Grueneisen material the Hugoniot is the
    // reference curve itself, and the energy residual vanishes identically where the
    // strong-shock limit would be (see `compression_limit`): use the curve there.
    let reference_curve = match material.eos {
        Eos::MieGruneisen(mg) if rho1 == mg.rho0 && e1 == 0.0 => Some(mg),
        _ => None,
    };
    // The residual falls through zero as rho2 grows, on both branches: positive when
    // the trial density is too low, negative when it is too high.
    let residual = |rho2: f64| -> Result<f64, EosLimit> {
        if let Some(mg) = reference_curve {
            return Ok(p2 - mg.hugoniot_pressure(rho2)?);
        }
        let e_eos = material.eos.energy_at(rho2, p2)?;
        Ok(e_eos - (e1 + 0.5 * (p1 + p2) * (v1 - 1.0 / rho2)))
    };
    // Past the Hugoniot singularity the residual has no value, but only densities above
    // the root lie there (the residual tends to -infinity as the singularity nears).
    let too_dense = |rho2: f64| -> Result<bool, String> {
        match residual(rho2) {
            Ok(r) if r.is_nan() => Err(format!(
                "Hugoniot of '{}' from rho {rho1} kg/m3 to {p2} Pa: residual is NaN at {rho2} kg/m3",
                material.name
            )),
            Ok(r) => Ok(r < 0.0),
            Err(EosLimit::PastHugoniotSingularity { .. }) => Ok(true),
            Err(err) => Err(fail(rho2, err)),
        }
    };
    let (lo, hi) = if p2 > p1 {
        let top = compression_limit(&material.eos, rho1, reference_curve.is_some());
        if top <= rho1 {
            return Err(format!(
                "'{}' at rho {rho1} kg/m3 is already at its limiting compression",
                material.name
            ));
        }
        if top.is_finite() {
            // The shock is the first density on the Hugoniot that reaches p2, so scan up
            // from rho1 for it: the Hugoniot pressure need not rise all the way to the
            // limit (from a shocked state of gold in the gamma rho form it peaks and
            // falls before the singularity). `top` itself is never evaluated: where no
            // scanned density reaches p2 the bisection ends against it, and the
            // residual check below rejects that end unless the pressure diverges there.
            let (mut lo, mut hi) = (rho1, top);
            for k in 1..SCAN_STEPS {
                let rho = rho1 + (top - rho1) * (k as f64 / SCAN_STEPS as f64);
                if too_dense(rho)? {
                    hi = rho;
                    break;
                }
                lo = rho;
            }
            (lo, hi)
        } else {
            let (mut lo, mut hi) = (rho1, 2.0 * rho1);
            let mut steps = 0;
            while !too_dense(hi)? {
                lo = hi;
                hi *= 2.0;
                steps += 1;
                if steps > MAX_BRACKET_STEPS {
                    return Err(format!(
                        "no density of '{}' reaches {p2} Pa on the Hugoniot from rho {rho1} kg/m3",
                        material.name
                    ));
                }
            }
            (lo, hi)
        }
    } else {
        let (mut lo, mut hi) = (0.5 * rho1, rho1);
        let mut steps = 0;
        while too_dense(lo)? {
            hi = lo;
            lo *= 0.5;
            steps += 1;
            if steps > MAX_BRACKET_STEPS {
                return Err(format!(
                    "no density of '{}' expands to {p2} Pa on the Hugoniot from rho {rho1} kg/m3",
                    material.name
                ));
            }
        }
        (lo, hi)
    };
    let (lo, hi) = bisect(lo, hi, |rho| Ok::<_, String>(!too_dense(rho)?))?;
    // Of the two adjacent densities, the one with the smaller residual; it must vanish
    // (a bracket without a sign change, against the limit, leaves a large one).
    let (rho2, r) = match (residual(lo), residual(hi)) {
        (Ok(a), Ok(b)) if b.abs() < a.abs() => (hi, b),
        (Ok(a), _) => (lo, a),
        (Err(err), _) => return Err(fail(lo, err)),
    };
    // The residual's scale, with the round-off of a density resolved to one ulp
    // (rho c^2 in pressure, c^2 in energy) as its floor.
    let c1_squared = start.c * start.c;
    let scale = match reference_curve {
        Some(_) => p2.abs() + rho1 * c1_squared,
        None => {
            e1.abs() + (0.5 * (p1 + p2) * (v1 - 1.0 / rho2)).abs() + p2.abs() / rho2 + c1_squared
        }
    };
    if r.is_nan() || r.abs() > 1e-8 * scale {
        return Err(format!(
            "no state on the Hugoniot of '{}' from rho {rho1} kg/m3, e {e1} J/kg reaches {p2} Pa \
             below its limiting compression {:.6} kg/m3",
            material.name,
            compression_limit(&material.eos, rho1, reference_curve.is_some())
        ));
    }
    let dv = v1 - 1.0 / rho2;
    let dp = p2 - p1;
    let e2 = e1 + 0.5 * (p1 + p2) * dv;
    let (up, us) = if dp * dv > 0.0 {
        (dp.signum() * (dp * dv).sqrt(), v1 * (dp / dv).sqrt())
    } else {
        // A jump so weak that the densities on either side round to the same value:
        // the acoustic limit.
        (dp / (rho1 * start.c), start.c)
    };
    Ok(ShockState {
        up,
        us,
        p: p2,
        rho: rho2,
        e: e2,
    })
}

/// The density (kg/m3) that no shock from density `rho1` can reach, however strong: the
/// lower of the strong-shock limit, where the Hugoniot pressure from rho1 diverges
/// because (dP/de)_rho (1/rho1 - 1/rho) / 2 = 1 (rho1 (gamma + 1)/(gamma - 1) for an ideal
/// gas, rho1 (1 + 2/gamma) for Mie-Grueneisen in the gamma rho form), and the singularity
/// of the linear reference Hugoniot. Infinite where neither exists.
///
/// From the reference state of Mie-Grueneisen (`on_reference`) the Hugoniot is the
/// reference curve: the Rankine-Hugoniot pressure there is a ratio whose numerator
/// vanishes with its denominator at the strong-shock limit, so only the singularity
/// counts. From any other state, past the strong-shock limit the energy residual has a
/// second, spurious root (gold), which the bracket must not reach.
fn compression_limit(eos: &Eos, rho1: f64, on_reference: bool) -> f64 {
    match eos {
        Eos::MieGruneisen(mg) if on_reference => mg.rho0 * mg.max_compression(),
        Eos::MieGruneisen(mg) => {
            let strong = match mg.form {
                GruneisenForm::GammaRho if mg.gamma > 0.0 => rho1 * (1.0 + 2.0 / mg.gamma),
                GruneisenForm::GammaRho => f64::INFINITY,
                GruneisenForm::GammaRho0 => {
                    let v = 1.0 / rho1 - 2.0 / (mg.gamma * mg.rho0);
                    if mg.gamma > 0.0 && v > 0.0 {
                        1.0 / v
                    } else {
                        f64::INFINITY
                    }
                }
            };
            strong.min(mg.rho0 * mg.max_compression())
        }
        Eos::IdealGas(g) if g.gamma > 1.0 => rho1 * (g.gamma + 1.0) / (g.gamma - 1.0),
        Eos::IdealGas(_) => f64::INFINITY,
    }
}

/// The state behind a shock that takes `material` from the state (`rho1` kg/m3, `e1`
/// J/kg) to particle velocity `up` >= 0 (m/s, in the frame of the material ahead): the
/// pressure is found by bisection on [`shock_from_state`]. From the reference state this
/// is [`super::hugoniot::shock_from_reference`]; from any other state (a column at a
/// nonzero initial pressure hitting the wall) only this form exists.
pub fn shock_at_velocity(
    material: &Material,
    rho1: f64,
    e1: f64,
    up: f64,
) -> Result<ShockState, String> {
    if !(up.is_finite() && up >= 0.0) {
        return Err(format!(
            "particle velocity {up} m/s is not a compression of '{}'",
            material.name
        ));
    }
    let start = initial_state(material, rho1, e1)?;
    let p1 = start.p;
    if up == 0.0 {
        return shock_from_state(material, rho1, e1, p1);
    }
    let up_at = |p: f64| shock_from_state(material, rho1, e1, p).map(|s| s.up);
    // The acoustic estimate; for a convex Hugoniot it lies below the answer.
    let (mut lo, mut hi) = (p1, p1 + rho1 * up * start.c.max(up));
    let mut steps = 0;
    while up_at(hi)? < up {
        lo = hi;
        hi = p1 + 2.0 * (hi - p1);
        steps += 1;
        if steps > MAX_BRACKET_STEPS {
            return Err(format!(
                "no pressure gives particle velocity {up} m/s in '{}'",
                material.name
            ));
        }
    }
    let (lo, hi) = bisect(lo, hi, |p| Ok::<_, String>(up_at(p)? < up))?;
    let (a, b) = (
        shock_from_state(material, rho1, e1, lo)?,
        shock_from_state(material, rho1, e1, hi)?,
    );
    Ok(if (b.up - up).abs() < (a.up - up).abs() {
        b
    } else {
        a
    })
}

/// One phase of an equilibrium mixture, in its state ahead of the shock.
#[derive(Clone, Copy, Debug)]
pub struct Phase<'a> {
    /// The phase's material.
    pub material: &'a Material,
    /// Mass fraction of the phase in the mixture, in [0, 1]; the fractions sum to 1.
    pub mass_fraction: f64,
    /// Density of the phase ahead of the shock, kg/m3.
    pub rho: f64,
    /// Specific internal energy of the phase ahead of the shock, J/kg.
    pub e: f64,
}

/// The state behind a shock in an equilibrium mixture, in the frame of the mixture ahead.
#[derive(Clone, Debug, PartialEq)]
pub struct MixtureShock {
    /// Particle velocity jump, m/s (negative for an expansion shock).
    pub up: f64,
    /// Shock speed relative to the mixture ahead, m/s.
    pub us: f64,
    /// Pressure behind the shock, Pa.
    pub p: f64,
    /// Mixture density behind the shock, kg/m3.
    pub rho: f64,
    /// Mixture specific internal energy behind the shock (mass-weighted), J/kg.
    pub e: f64,
    /// Mixture density ahead of the shock, kg/m3.
    pub rho1: f64,
    /// Mixture specific internal energy ahead of the shock, J/kg.
    pub e1: f64,
    /// Volume fraction of each phase behind the shock, in the order of the phases.
    pub volume_fractions: Vec<f64>,
    /// Each phase's own jump to the common pressure, in the frame of the mixture ahead
    /// (its `up` and `us` are the phase's own, not the mixture's).
    pub phases: Vec<ShockState>,
}

/// Mass fractions (fluid, metal) of a suspension with metal volume fraction `phi_metal`,
/// fluid density `rho_fluid` and metal density `rho_metal` (kg/m3).
pub fn mass_fractions_from_volume_fraction(
    phi_metal: f64,
    rho_fluid: f64,
    rho_metal: f64,
) -> Result<(f64, f64), String> {
    if !(0.0..=1.0).contains(&phi_metal) {
        return Err(format!(
            "metal volume fraction {phi_metal} is not in [0, 1]"
        ));
    }
    if !(rho_fluid.is_finite() && rho_fluid > 0.0 && rho_metal.is_finite() && rho_metal > 0.0) {
        return Err(format!(
            "densities {rho_fluid} and {rho_metal} kg/m3 are not positive finite numbers"
        ));
    }
    let metal = phi_metal * rho_metal;
    let fluid = (1.0 - phi_metal) * rho_fluid;
    let x_metal = metal / (metal + fluid);
    Ok((1.0 - x_metal, x_metal))
}

/// A suspension of `metal` in `fluid` at metal volume fraction `phi_metal`, both at
/// their reference state (P = 0, e = 0): the phases [fluid, metal] for
/// [`mixture_hugoniot`].
pub fn suspension_at_reference<'a>(
    fluid: &'a Material,
    metal: &'a Material,
    phi_metal: f64,
) -> Result<[Phase<'a>; 2], String> {
    let reference = |m: &Material| {
        m.eos
            .reference_density()
            .ok_or_else(|| format!("material '{}' has no reference state", m.name))
    };
    let (rho_f, rho_m) = (reference(fluid)?, reference(metal)?);
    let (x_f, x_m) = mass_fractions_from_volume_fraction(phi_metal, rho_f, rho_m)?;
    Ok([
        Phase {
            material: fluid,
            mass_fraction: x_f,
            rho: rho_f,
            e: 0.0,
        },
        Phase {
            material: metal,
            mass_fraction: x_m,
            rho: rho_m,
            e: 0.0,
        },
    ])
}

/// The equilibrium-mixture Hugoniot (additive rule): `phases` (each at its own density
/// and energy, all at the common pressure `p1`) shocked to the common pressure `p` and
/// a common velocity.
///
/// Each phase k jumps on its own Hugoniot ([`shock_from_state`]) to V_k(p); the mixture
/// has V = sum x_k V_k and V1 = sum x_k / rho1_k, so up = sqrt((p - p1)(V1 - V)) and
/// us = V1 sqrt((p - p1)/(V1 - V)). Both are computed from S = sum x_k (V1_k/us_k)^2
/// (V1 - V = (p - p1) S, exactly, phase by phase): up = (p - p1) sqrt(S), us =
/// V1/sqrt(S), which at p = p1 is Wood's equilibrium sound speed, 1/(rho c^2) = sum
/// phi_k/(rho_k c_k^2). Because each phase's energy obeys its own jump condition, the
/// mass-weighted energy obeys the mixture's, e - e1 = (p + p1)/2 (V1 - V), exactly.
pub fn mixture_hugoniot(phases: &[Phase], p1: f64, p: f64) -> Result<MixtureShock, String> {
    if phases.is_empty() {
        return Err("a mixture needs at least one phase".into());
    }
    if !(p1.is_finite() && p.is_finite()) {
        return Err(format!("pressures {p1} and {p} Pa are not finite"));
    }
    let mut total = 0.0;
    for ph in phases {
        if !(0.0..=1.0).contains(&ph.mass_fraction) {
            return Err(format!(
                "mass fraction {} of '{}' is not in [0, 1]",
                ph.mass_fraction, ph.material.name
            ));
        }
        total += ph.mass_fraction;
    }
    if (total - 1.0).abs() > 1e-12 {
        return Err(format!("mass fractions sum to {total}, not 1"));
    }
    let tolerance = 1e-9 * p1.abs().max((p - p1).abs()).max(1.0);
    let mut states = Vec::with_capacity(phases.len());
    let (mut v1, mut v, mut e1, mut e, mut s) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ph in phases {
        let ahead = ph.material.eos.state(ph.rho, ph.e).map_err(|err| {
            format!(
                "phase '{}' (rho {} kg/m3, e {} J/kg): {err}",
                ph.material.name, ph.rho, ph.e
            )
        })?;
        if (ahead.p - p1).abs() > tolerance {
            return Err(format!(
                "phase '{}' is at {} Pa, not at the mixture's {p1} Pa",
                ph.material.name, ahead.p
            ));
        }
        let st = shock_from_state(ph.material, ph.rho, ph.e, p)?;
        let x = ph.mass_fraction;
        v1 += x / ph.rho;
        v += x / st.rho;
        e1 += x * ph.e;
        e += x * st.e;
        s += x * (1.0 / (ph.rho * st.us)).powi(2);
        states.push(st);
    }
    let volume_fractions = phases
        .iter()
        .zip(&states)
        .map(|(ph, st)| ph.mass_fraction / st.rho / v)
        .collect();
    Ok(MixtureShock {
        up: (p - p1) * s.sqrt(),
        us: v1 / s.sqrt(),
        p,
        rho: 1.0 / v,
        e,
        rho1: 1.0 / v1,
        e1,
        volume_fractions,
        phases: states,
    })
}

/// The waves at the water/suspension contact, all velocities in the wall frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TransmittedShock {
    /// The water behind the wall shock (at rest), in the frame of the unshocked water.
    pub wall: ShockState,
    /// Speed of the wall shock in the wall frame (right-going), m/s.
    pub wall_speed: f64,
    /// Pressure on both sides of the contact after the interaction, Pa.
    pub p: f64,
    /// Velocity of the contact (and of the material on both sides of it), m/s.
    pub u_contact: f64,
    /// The suspension behind the transmitted shock, in the frame of the suspension ahead
    /// (which moves at -v0).
    pub mixture: MixtureShock,
    /// The water behind the reflected wave, in the frame of the wall-shocked water (at
    /// rest); `up` > 0 is a left-going shock, `up` < 0 the two-shock approximation of a
    /// rarefaction.
    pub reflected: ShockState,
    /// Speed of the transmitted shock in the wall frame, -v0 + us (right-going), m/s.
    pub transmitted_speed: f64,
    /// Speed of the reflected wave in the wall frame, -us (left-going, negative), m/s.
    pub reflected_speed: f64,
}

/// The impedance match at the water/suspension contact when the wall shock arrives.
///
/// The water column starts at (`water_rho`, `water_e`) and moves at -`v0` onto the wall;
/// the suspension `phases` start at the same pressure P0 and also move at -v0. Left of
/// the contact the water is at rest behind the wall shock; a left-going wave takes it to
/// pressure p and velocity u_left(p) = 0 - up_water(p) ([`shock_from_state`] from the
/// wall state). Right of it the transmitted shock takes the suspension to
/// u_right(p) = -v0 + up_mix(p) ([`mixture_hugoniot`]). The contact pressure solves
/// u_left(p) = u_right(p); v0 - up_water(p) - up_mix(p) falls strictly with p, so
/// bisection finds it to machine precision.
pub fn transmitted_shock(
    water: &Material,
    water_rho: f64,
    water_e: f64,
    phases: &[Phase],
    v0: f64,
) -> Result<TransmittedShock, String> {
    if !(v0.is_finite() && v0 > 0.0) {
        return Err(format!("impact velocity {v0} m/s is not positive"));
    }
    let p0 = initial_state(water, water_rho, water_e)?.p;
    let wall = shock_at_velocity(water, water_rho, water_e, v0)?;
    let reflected_at = |p: f64| shock_from_state(water, wall.rho, wall.e, p);
    let mixture_at = |p: f64| mixture_hugoniot(phases, p0, p);
    let mismatch =
        |p: f64| -> Result<f64, String> { Ok(v0 - reflected_at(p)?.up - mixture_at(p)?.up) };
    // At p0 the mismatch is v0 - up_water(p0) >= v0 > 0 (the water expands back there).
    let (mut lo, mut hi) = (p0, wall.p);
    let mut steps = 0;
    while mismatch(hi)? > 0.0 {
        lo = hi;
        hi = p0 + 2.0 * (hi - p0);
        steps += 1;
        if steps > MAX_BRACKET_STEPS {
            return Err("no contact pressure brings the two sides to one velocity".into());
        }
    }
    let (lo, hi) = bisect(lo, hi, |p| Ok::<_, String>(mismatch(p)? > 0.0))?;
    let p = if mismatch(lo)?.abs() < mismatch(hi)?.abs() {
        lo
    } else {
        hi
    };
    let reflected = reflected_at(p)?;
    let mixture = mixture_at(p)?;
    Ok(TransmittedShock {
        wall,
        wall_speed: wall.us - v0,
        p,
        u_contact: -reflected.up,
        transmitted_speed: -v0 + mixture.us,
        reflected_speed: -reflected.us,
        mixture,
        reflected,
    })
}

/// [`transmitted_shock`] for the experiment as run: `water` and a suspension of `metal`
/// in `water` at metal volume fraction `phi_metal`, all at their reference state (P0 = 0).
pub fn transmitted_shock_at_reference(
    water: &Material,
    metal: &Material,
    phi_metal: f64,
    v0: f64,
) -> Result<TransmittedShock, String> {
    let rho = water
        .eos
        .reference_density()
        .ok_or_else(|| format!("material '{}' has no reference state", water.name))?;
    let phases = suspension_at_reference(water, metal, phi_metal)?;
    transmitted_shock(water, rho, 0.0, &phases, v0)
}

/// When the wall shock reaches the water/suspension contact (s), for a column of `water`
/// of length `fluid_length` (m) at its reference state moving at -`v0` (m/s) onto the
/// wall at x = -L_f. The shock starts at the wall at t = 0 and runs at Us - v0 in the
/// wall frame; the contact starts at x = 0 and moves at -v0, so they meet at
/// t_c = L_f / Us, Us = c0 + s v0. The transmitted and reflected waves start there.
pub fn contact_time(water: &Material, v0: f64, fluid_length: f64) -> Result<f64, String> {
    if !(fluid_length.is_finite() && fluid_length > 0.0) {
        return Err(format!("fluid length {fluid_length} m is not positive"));
    }
    let (shock, wall_speed) = wall_reflection(water, v0)?;
    if !(shock.us > 0.0 && wall_speed > 0.0) {
        return Err(format!(
            "the wall shock in '{}' at {v0} m/s does not leave the wall",
            water.name
        ));
    }
    Ok(fluid_length / shock.us)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::hugoniot::{ideal_gas_shock, shock_from_reference};

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn from_reference_equals_linear_hugoniot() {
        for m in [Material::water(), Material::gold()] {
            let rho0 = m.eos.reference_density().unwrap();
            for up in [10.0, 500.0, 2000.0, 4000.0] {
                let exact = shock_from_reference(&m, up).unwrap();
                let s = shock_from_state(&m, rho0, 0.0, exact.p).unwrap();
                assert!(rel(s.up, exact.up) < 1e-10, "{} up {up}: {s:?}", m.name);
                assert!(rel(s.us, exact.us) < 1e-10, "{} up {up}: {s:?}", m.name);
                assert!(rel(s.rho, exact.rho) < 1e-12, "{} up {up}: {s:?}", m.name);
                assert!(rel(s.e, exact.e) < 1e-10, "{} up {up}: {s:?}", m.name);
                let v = shock_at_velocity(&m, rho0, 0.0, up).unwrap();
                assert!(rel(v.p, exact.p) < 1e-12, "{} up {up}: {v:?}", m.name);
                assert!(rel(v.up, up) < 1e-12, "{} up {up}: {v:?}", m.name);
            }
        }
    }

    /// From a shocked state, further compression and an expansion back: the jump lies
    /// on the EOS and satisfies mass, momentum and energy conservation.
    #[test]
    fn jump_from_a_shocked_state_is_on_the_eos_and_conserves() {
        for m in [Material::water(), Material::gold()] {
            let first = shock_from_reference(&m, 1500.0).unwrap();
            for p2 in [0.3 * first.p, 1.2 * first.p, 1.3 * first.p] {
                let s = shock_from_state(&m, first.rho, first.e, p2).unwrap();
                let p1 = m.eos.state(first.rho, first.e).unwrap().p;
                let p_eos = m.eos.state(s.rho, s.e).unwrap().p;
                assert!(rel(p_eos, p2) < 1e-10, "{} p2 {p2}: {p_eos}", m.name);
                assert!(rel(first.rho * s.us, s.rho * (s.us - s.up)) < 1e-12);
                assert!(rel(p2 - p1, first.rho * s.us * s.up) < 1e-12);
                let de = 0.5 * (p1 + p2) * (1.0 / first.rho - 1.0 / s.rho);
                assert!((s.e - first.e - de).abs() < 1e-12 * s.e);
                assert_eq!(s.up < 0.0, p2 < p1, "{} p2 {p2}", m.name);
            }
        }
    }

    /// From gold shocked to 110 GPa (up = 1500 m/s) the Hugoniot of the gamma rho form
    /// peaks at 144.2 GPa, rho/rho0 = 1.903, and falls to -infinity before the
    /// singularity: below the peak the shock is the first crossing, above it an error.
    #[test]
    fn gold_hugoniot_from_a_shocked_state_peaks() {
        let gold = Material::gold();
        let first = shock_from_reference(&gold, 1500.0).unwrap();
        let s = shock_from_state(&gold, first.rho, first.e, 140.0e9).unwrap();
        assert!(s.rho < 1.903 * 19320.0, "{s:?}");
        let e_eos = gold.eos.energy_at(s.rho, 140.0e9).unwrap();
        assert!(rel(e_eos, s.e) < 1e-10);
        let err = shock_from_state(&gold, first.rho, first.e, 145.0e9).unwrap_err();
        assert!(err.contains("no state on the Hugoniot"), "{err}");
    }

    /// The Hugoniot energy condition is symmetric in its two states, so the expansion
    /// shock from a shocked state back to the starting pressure returns the starting
    /// state, with the particle velocity reversed.
    #[test]
    fn expansion_shock_back_returns_the_start() {
        for m in [Material::water(), Material::gold()] {
            let rho0 = m.eos.reference_density().unwrap();
            let forward = shock_from_state(&m, rho0, 0.0, 20.0e9).unwrap();
            let back = shock_from_state(&m, forward.rho, forward.e, 0.0).unwrap();
            assert!(rel(back.rho, rho0) < 1e-12, "{}: {back:?}", m.name);
            assert!(back.e.abs() < 1e-10 * forward.e, "{}: {back:?}", m.name);
            assert!(rel(-back.up, forward.up) < 1e-9, "{}: {back:?}", m.name);
        }
    }

    #[test]
    fn ideal_gas_matches_closed_form() {
        let (g, rho1, p1) = (1.4, 1.0, 1.0);
        let gas = Material::ideal_gas("gas", g);
        let e1 = p1 / ((g - 1.0) * rho1);
        for up in [0.01, 0.8, 5.0, 100.0] {
            let exact = ideal_gas_shock(g, rho1, p1, up);
            let s = shock_from_state(&gas, rho1, e1, exact.p).unwrap();
            assert!(rel(s.up, exact.up) < 1e-10, "up {up}: {s:?} vs {exact:?}");
            assert!(rel(s.us, exact.us) < 1e-10, "up {up}: {s:?} vs {exact:?}");
            assert!(rel(s.rho, exact.rho) < 1e-12, "up {up}: {s:?} vs {exact:?}");
            assert!(rel(s.e, exact.e) < 1e-12, "up {up}: {s:?} vs {exact:?}");
            let v = shock_at_velocity(&gas, rho1, e1, up).unwrap();
            assert!(rel(v.p, exact.p) < 1e-12, "up {up}: {v:?}");
        }
        let expansion = shock_from_state(&gas, rho1, e1, 0.5).unwrap();
        assert!(expansion.up < 0.0 && expansion.rho < rho1);
        let p = gas.eos.state(expansion.rho, expansion.e).unwrap().p;
        assert!(rel(p, 0.5) < 1e-12);
    }

    #[test]
    fn equal_pressure_is_the_acoustic_limit() {
        let w = Material::water();
        let s = shock_from_state(&w, 1000.0, 0.0, 0.0).unwrap();
        assert_eq!((s.up, s.rho, s.e), (0.0, 1000.0, 0.0));
        assert!(rel(s.us, 2560.0) < 1e-12);
        // Weak jumps, from the reference and from a shocked state: acoustic.
        let first = shock_from_reference(&w, 1500.0).unwrap();
        let c1 = w.eos.state(first.rho, first.e).unwrap().c;
        for (rho1, e1, p1, c) in [
            (1000.0, 0.0, 0.0, 2560.0),
            (first.rho, first.e, first.p, c1),
        ] {
            for dp in [1e-3, 1.0, 1e3, -1e3] {
                let s = shock_from_state(&w, rho1, e1, p1 + dp).unwrap();
                assert!(rel(s.up, dp / (rho1 * c)) < 1e-3, "dp {dp}: {s:?}");
                assert!(rel(s.us, c) < 1e-3, "dp {dp}: {s:?}");
            }
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let w = Material::water();
        assert!(shock_at_velocity(&w, 1000.0, 0.0, -1.0).is_err());
        assert!(shock_from_state(&w, -1.0, 0.0, 1e9).is_err());
        assert!(shock_from_state(&w, 1000.0, 0.0, f64::NAN).is_err());
        assert!(mass_fractions_from_volume_fraction(1.1, 1000.0, 19320.0).is_err());
        let gold = Material::gold();
        let mut phases = suspension_at_reference(&w, &gold, 0.3).unwrap();
        phases[0].mass_fraction = 0.5;
        assert!(mixture_hugoniot(&phases, 0.0, 1e9).is_err());
        let phases = suspension_at_reference(&w, &gold, 0.3).unwrap();
        assert!(mixture_hugoniot(&phases, 1e8, 1e9).is_err(), "P1 mismatch");
        assert!(contact_time(&w, 2000.0, 0.0).is_err());
        assert!(transmitted_shock_at_reference(&w, &gold, 0.3, 0.0).is_err());
    }

    #[test]
    fn mass_fractions_of_gold_in_water() {
        let (xf, xm) = mass_fractions_from_volume_fraction(0.3, 1000.0, 19320.0).unwrap();
        assert!((xm - 5796.0 / 6496.0).abs() < 1e-15);
        assert!((xf + xm - 1.0).abs() < 1e-15);
        assert_eq!(
            mass_fractions_from_volume_fraction(0.0, 1000.0, 19320.0).unwrap(),
            (1.0, 0.0)
        );
        assert_eq!(
            mass_fractions_from_volume_fraction(1.0, 1000.0, 19320.0).unwrap(),
            (0.0, 1.0)
        );
    }

    /// The mixture obeys its own Rankine-Hugoniot relations, from the reference state and
    /// from a pre-compressed one.
    #[test]
    fn mixture_satisfies_its_jump_conditions() {
        let (w, g) = (Material::water(), Material::gold());
        let reference = suspension_at_reference(&w, &g, 0.3).unwrap();
        let p0 = 2.0e9;
        let mut compressed = reference;
        for ph in compressed.iter_mut() {
            let s = shock_from_state(ph.material, ph.rho, 0.0, p0).unwrap();
            (ph.rho, ph.e) = (s.rho, s.e);
        }
        for (phases, p1) in [(reference, 0.0), (compressed, p0)] {
            for p in [0.5e9, 5.0e9, 20.0e9, 60.0e9] {
                if p <= p1 {
                    continue;
                }
                let m = mixture_hugoniot(&phases, p1, p).unwrap();
                let (v1, v) = (1.0 / m.rho1, 1.0 / m.rho);
                assert!(rel(m.rho1 * m.us, m.rho * (m.us - m.up)) < 1e-12);
                assert!(rel(p - p1, m.rho1 * m.us * m.up) < 1e-12);
                let de = 0.5 * (p + p1) * (v1 - v);
                assert!((m.e - m.e1 - de).abs() < 1e-13 * (m.e - m.e1), "p {p}");
                assert!(rel(m.up, ((p - p1) * (v1 - v)).sqrt()) < 1e-10);
                assert!(rel(m.us, v1 * ((p - p1) / (v1 - v)).sqrt()) < 1e-10);
                let sum: f64 = m.volume_fractions.iter().sum();
                assert!((sum - 1.0).abs() < 1e-14);
                // Water is softer than gold: it gives up volume to the metal.
                assert!(m.volume_fractions[1] > phases[1].mass_fraction / phases[1].rho / v1);
                for (ph, st) in phases.iter().zip(&m.phases) {
                    let p_eos = ph.material.eos.state(st.rho, st.e).unwrap().p;
                    assert!(rel(p_eos, p) < 1e-10);
                }
            }
        }
    }

    /// A one-phase mixture is the material itself; at p = p1 the mixture speed is Wood's.
    #[test]
    fn mixture_limits() {
        let (w, g) = (Material::water(), Material::gold());
        for phi in [0.0, 1.0] {
            let phases = suspension_at_reference(&w, &g, phi).unwrap();
            let m = mixture_hugoniot(&phases, 0.0, 12.0e9).unwrap();
            let pure = shock_from_state(if phi == 0.0 { &w } else { &g }, m.rho1, 0.0, 12.0e9);
            let pure = pure.unwrap();
            assert!(rel(m.up, pure.up) < 1e-12 && rel(m.us, pure.us) < 1e-12);
            assert!(rel(m.rho, pure.rho) < 1e-14);
        }
        let phi = 0.3;
        let phases = suspension_at_reference(&w, &g, phi).unwrap();
        let m = mixture_hugoniot(&phases, 0.0, 0.0).unwrap();
        let rho = (1.0 - phi) * 1000.0 + phi * 19320.0;
        let compliance =
            (1.0 - phi) / (1000.0 * 2560.0f64.powi(2)) + phi / (19320.0 * 1593.0f64.powi(2));
        let wood = 1.0 / (rho * compliance).sqrt();
        assert!(rel(m.us, wood) < 1e-12, "{} vs {wood}", m.us);
        assert_eq!(m.up, 0.0);
    }

    #[test]
    fn contact_time_of_the_300_um_column() {
        let t = contact_time(&Material::water(), 2000.0, 300e-6).unwrap();
        // Us = 2560 + 1.8 * 2000 = 6160 m/s.
        assert!(rel(t, 300e-6 / 6160.0) < 1e-14);
        assert!((t - 48.70e-9).abs() < 0.01e-9, "t {t}");
    }

    /// phi = 0: the suspension is the column's own water, so nothing happens at the
    /// contact: it stays at rest at the wall pressure and no wave is reflected.
    #[test]
    fn pure_water_suspension_has_no_reflection() {
        let (w, g) = (Material::water(), Material::gold());
        let t = transmitted_shock_at_reference(&w, &g, 0.0, 2000.0).unwrap();
        assert!(rel(t.p, 12.32e9) < 1e-9, "p {}", t.p);
        assert!(t.u_contact.abs() < 1e-9 * 2000.0, "u {}", t.u_contact);
        assert!(rel(t.reflected.p, t.wall.p) < 1e-12);
        assert!(t.reflected.up.abs() < 1e-9 * 2000.0);
        assert!(rel(t.transmitted_speed, 4160.0) < 1e-9);
        assert!(rel(t.wall_speed, 4160.0) < 1e-12);
        let (exact, speed) = wall_reflection(&w, 2000.0).unwrap();
        assert!(rel(t.wall.p, exact.p) < 1e-12 && rel(t.wall_speed, speed) < 1e-12);

        // The same at a nonzero initial pressure: the wall state comes from that state.
        let p0 = 0.1e9;
        let e_w = w.eos.energy_at(1000.0, p0).unwrap();
        let phases = [
            Phase {
                material: &w,
                mass_fraction: 1.0,
                rho: 1000.0,
                e: e_w,
            },
            Phase {
                material: &g,
                mass_fraction: 0.0,
                rho: 19320.0,
                e: g.eos.energy_at(19320.0, p0).unwrap(),
            },
        ];
        let t = transmitted_shock(&w, 1000.0, e_w, &phases, 2000.0).unwrap();
        assert!(rel(t.wall.up, 2000.0) < 1e-12);
        assert!(t.wall.p > 12.32e9);
        assert!(rel(t.p, t.wall.p) < 1e-9, "p {} wall {}", t.p, t.wall.p);
        assert!(t.u_contact.abs() < 1e-9 * 2000.0, "u {}", t.u_contact);
    }

    /// phi = 1: water at rest behind the wall shock against gold at -v0. Checked
    /// independently: gold's Hugoniot from the quadratic rho0 (c0 + s up) up = p, the
    /// water's from the closed-form Mie-Grueneisen Hugoniot through the wall state.
    #[test]
    fn pure_gold_suspension_matches_both_hugoniots() {
        let (w, g) = (Material::water(), Material::gold());
        let v0 = 2000.0;
        let t = transmitted_shock_at_reference(&w, &g, 1.0, v0).unwrap();
        let p = t.p;
        assert!(p > 12.32e9 && -v0 < t.u_contact && t.u_contact < 0.0);
        let (c0, s, rho0) = (1593.0, 1.477, 19320.0);
        let up_gold = (-c0 + (c0 * c0 + 4.0 * s * p / rho0).sqrt()) / (2.0 * s);
        assert!((-v0 + up_gold - t.u_contact).abs() < 1e-9 * v0);
        assert!(rel(t.transmitted_speed, -v0 + c0 + s * up_gold) < 1e-9);

        // Water: P = P_ref + gamma rho (e - e_ref) with e on the Rayleigh line from
        // the wall state; solved for P at the returned density.
        let Eos::MieGruneisen(mg) = w.eos else {
            unreachable!()
        };
        let (rho1, e1, p1) = (t.wall.rho, t.wall.e, t.wall.p);
        let rho = t.reflected.rho;
        let x = 1.0 - mg.rho0 / rho;
        let p_ref = mg.rho0 * mg.c0 * mg.c0 * x / (1.0 - mg.s * x).powi(2);
        let e_ref = 0.5 * p_ref * x / mg.rho0;
        let dv = 1.0 / rho1 - 1.0 / rho;
        let gr = mg.gamma * rho;
        let p_water = (p_ref + gr * (e1 + 0.5 * p1 * dv - e_ref)) / (1.0 - 0.5 * gr * dv);
        assert!(rel(p_water, p) < 1e-9, "{p_water} vs {p}");
        let u_water = -((p - p1) * dv).sqrt();
        assert!((u_water - t.u_contact).abs() < 1e-9 * v0);
        assert!(rel(t.reflected_speed, -(1.0 / rho1) * ((p - p1) / dv).sqrt()) < 1e-9);
    }

    /// The numbers the analysis prints for the method's reference run: gold in water,
    /// phi = 0.3, v0 = 2000 m/s, P0 = 0.
    #[test]
    fn gold_water_phi_0_3_at_2000() {
        let (w, g) = (Material::water(), Material::gold());
        let v0 = 2000.0;
        let t = transmitted_shock_at_reference(&w, &g, 0.3, v0).unwrap();
        println!("transmitted pressure   {:.6e} Pa", t.p);
        println!("contact velocity u_c   {:.6} m/s", t.u_contact);
        println!("mixture density        {:.6} kg/m3", t.mixture.rho);
        println!("mixture density ahead  {:.6} kg/m3", t.mixture.rho1);
        println!(
            "metal volume fraction  {:.6}",
            t.mixture.volume_fractions[1]
        );
        println!(
            "transmitted shock      {:.6} m/s (wall frame)",
            t.transmitted_speed
        );
        println!(
            "reflected wave         {:.6} m/s (wall frame)",
            t.reflected_speed
        );
        println!(
            "reflected jump         up {:.6} m/s, dp {:.6e} Pa",
            t.reflected.up,
            t.p - t.wall.p
        );
        println!(
            "mixture us, up         {:.6}, {:.6} m/s",
            t.mixture.us, t.mixture.up
        );
        println!(
            "contact time (300 um)  {:.6e} s",
            contact_time(&w, v0, 300e-6).unwrap()
        );
        assert!(t.p > 12.32e9);
        assert!(-v0 < t.u_contact && t.u_contact < 0.0);
        assert!((-v0 + t.mixture.up - t.u_contact).abs() < 1e-9 * v0);
        assert!(t.reflected_speed < 0.0 && t.transmitted_speed > 0.0);
        assert!(t.mixture.volume_fractions[1] > 0.3);
        let pure = transmitted_shock_at_reference(&w, &g, 1.0, v0).unwrap();
        assert!(t.p < pure.p);
        // The numbers themselves, as printed above when they were first computed (the
        // roots are solved to machine precision, so the tolerance is the printed
        // digits, 1e-6 relative): a change of the mixture's physics must show here
        // and in the analysis's exact values (tests/analysis_exact.rs).
        for (name, value, printed) in [
            ("transmitted pressure", t.p, 2.371655e10),
            ("contact velocity", t.u_contact, -903.126893),
            ("mixture density", t.mixture.rho, 9688.860381),
            ("mixture density ahead", t.mixture.rho1, 6496.0),
            (
                "metal volume fraction",
                t.mixture.volume_fractions[1],
                0.3489127,
            ),
            ("transmitted shock", t.transmitted_speed, 1328.504576),
            ("reflected wave", t.reflected_speed, -8521.917939),
            ("reflected jump up", t.reflected.up, 903.126893),
            ("reflected jump dp", t.p - t.wall.p, 1.139655e10),
            ("mixture us", t.mixture.us, 3328.504576),
            ("mixture up", t.mixture.up, 1096.873107),
            (
                "contact time",
                contact_time(&w, v0, 300e-6).unwrap(),
                4.870130e-8,
            ),
        ] {
            assert!(
                (value / printed - 1.0).abs() < 1e-6,
                "{name}: {value}, printed before as {printed}"
            );
        }
    }
}
