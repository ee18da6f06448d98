//! The physical checks serde cannot make. Each returns the dotted field and the reason.

use super::params::{
    EnergySplitName, LimiterName, MaterialKind, MaterialSpec, MonaghanFormName, OrderName,
    PipelineConfig, SchemeKind, SchemeParams, resolve,
};
use crate::physics::eos::Eos;
use crate::physics::kernel::WendlandC2;
use crate::physics::material::Material;
use crate::physics::mixture::contact_time;

/// Jamming limits of random sequential addition (Renyi's parking constant in 1D; disks
/// and spheres from Torquato & Uche, Phys. Rev. E 74 (2006) 061308, and Zhang &
/// Torquato, Phys. Rev. E 88 (2013) 053312): no seeded random addition reaches beyond.
pub fn rsa_limit(dims: u8) -> f64 {
    match dims {
        1 => 0.747_597_9,
        2 => 0.547_070_6,
        _ => 0.384_130_7,
    }
}

type Problem = (String, String);

/// A number as a person writes it: plain in the usual range, else in e-notation.
/// The fastest impact accepted, m/s.
const MAX_V0: f64 = 1.0e5;

fn num(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn fail(field: &str, message: impl Into<String>) -> Result<(), Problem> {
    Err((field.to_string(), message.into()))
}

fn positive(field: &str, v: f64, what: &str) -> Result<(), Problem> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(
            field,
            format!("{what} must be a positive number, got {}", num(v)),
        )
    }
}

/// A custom material: its parameters, by kind. A Mie-Grueneisen material needs c and
/// s; an ideal gas takes neither (nor a Grueneisen form) and needs gamma > 1, or its
/// energy would not give it a pressure.
fn material(k: usize, m: &MaterialSpec) -> Result<(), Problem> {
    let f = |name: &str| format!("materials[{k}].{name}");
    if Material::preset(&m.name).is_some() {
        return fail(
            &f("name"),
            format!("'{}' is a preset and cannot be redefined", m.name),
        );
    }
    positive(&f("rho0"), m.rho0, "reference density (kg/m3)")?;
    match m.kind {
        MaterialKind::MieGruneisen => {
            for (name, v, what) in [
                ("c", m.c, "Hugoniot intercept (m/s)"),
                ("s", m.s, "Hugoniot slope"),
            ] {
                let Some(v) = v else {
                    return fail(
                        &f(name),
                        format!("a Mie-Grueneisen material needs its {what} '{name}'"),
                    );
                };
                positive(&f(name), v, what)?;
            }
            positive(&f("gamma"), m.gamma, "Grueneisen coefficient")
        }
        MaterialKind::IdealGas => {
            for (name, given) in [
                ("c", m.c.is_some()),
                ("s", m.s.is_some()),
                ("form", m.form.is_some()),
            ] {
                if given {
                    return fail(
                        &f(name),
                        format!(
                            "'{name}' is a Mie-Grueneisen parameter; an ideal gas takes gamma and rho0"
                        ),
                    );
                }
            }
            if !(m.gamma.is_finite() && m.gamma > 1.0) {
                return fail(
                    &f("gamma"),
                    format!(
                        "the ratio of specific heats of an ideal gas must be above 1, got {}",
                        num(m.gamma)
                    ),
                );
            }
            Ok(())
        }
    }
}

/// geometry.initial: a shock tube of one ideal gas, phi = 0 (the analysis compares it
/// with the exact ideal-gas Riemann solution), each region at a density and pressure
/// the gas has a state at, nothing relaxed and nothing hit.
fn shock_tube(c: &PipelineConfig, fluid: &Material) -> Result<(), Problem> {
    let g = &c.geometry;
    let Some(initial) = &g.initial else {
        return Ok(());
    };
    if g.phi != 0.0 {
        return fail(
            "geometry.phi",
            format!(
                "a shock tube (geometry.initial) holds the fluid alone: phi must be 0, got {}",
                g.phi
            ),
        );
    }
    if !matches!(fluid.eos, Eos::IdealGas(_)) {
        return fail(
            "geometry.fluid",
            format!(
                "a shock tube (geometry.initial) needs an ideal-gas fluid, the one its exact Riemann solution is known for; '{}' is Mie-Grueneisen",
                fluid.name
            ),
        );
    }
    for (region, st) in [("fluid", initial.fluid), ("suspension", initial.suspension)] {
        let field = |name: &str| format!("geometry.initial.{region}.{name}");
        positive(&field("rho"), st.rho, "the density (kg/m3)")?;
        if !(st.p.is_finite() && st.p > 0.0) {
            return fail(
                &field("p"),
                format!(
                    "an ideal gas in a shock tube needs a positive pressure, got {}",
                    num(st.p)
                ),
            );
        }
    }
    if c.relax.p0 != 0.0 {
        return fail(
            "relax.p0",
            format!(
                "the shock tube's states come from geometry.initial, not from relaxation: p0 must be 0, got {}",
                num(c.relax.p0)
            ),
        );
    }
    if c.impact.v0 != 0.0 {
        return fail(
            "impact.v0",
            format!(
                "a shock tube (geometry.initial) starts at rest: v0 must be 0, got {}",
                num(c.impact.v0)
            ),
        );
    }
    if c.impact.snapshots_from_contact {
        return fail(
            "impact.snapshots_from_contact",
            "a shock tube has no wall shock to reach the suspension: snapshot times count from t = 0",
        );
    }
    Ok(())
}

/// geometry.window: lengths that hold at least a few lattice layers, a water column
/// within the virtual one, and the things a window starts from: the lattice at rest at
/// P0 = 0 (the undisturbed suspension that enters is the lattice itself) and the moment
/// the wall shock reaches the suspension (its first instant), so snapshot times count
/// from it.
fn window(c: &PipelineConfig) -> Result<(), Problem> {
    let g = &c.geometry;
    let Some(w) = &g.window else {
        return Ok(());
    };
    let spacing = g.diameter / g.particles_per_diameter as f64;
    for (name, v, what) in [
        ("fluid", w.fluid, "the water column at the start (m)"),
        (
            "ahead",
            w.ahead,
            "the unshocked suspension kept ahead of the front (m)",
        ),
        ("behind", w.behind, "the material kept behind the front (m)"),
    ] {
        let field = format!("geometry.window.{name}");
        positive(&field, v, what)?;
        if v < 2.0 * spacing * (1.0 - 1e-9) {
            return fail(
                &field,
                format!(
                    "{} m is under two lattice spacings ({} m): the window's edges need a few layers",
                    num(v),
                    num(2.0 * spacing)
                ),
            );
        }
    }
    if w.fluid > g.fluid_length * (1.0 + 1e-9) {
        return fail(
            "geometry.window.fluid",
            format!(
                "{} m of water is more than the virtual column (geometry.fluid_length = {} m)",
                num(w.fluid),
                num(g.fluid_length)
            ),
        );
    }
    if w.ahead > g.suspension_length {
        return fail(
            "geometry.window.ahead",
            format!(
                "{} m is more than the whole suspension (geometry.suspension_length = {} m)",
                num(w.ahead),
                num(g.suspension_length)
            ),
        );
    }
    if w.behind < g.diameter {
        return fail(
            "geometry.window.behind",
            format!(
                "{} m is less than one inclusion diameter ({} m): the relaxation zone would leave through the piston",
                num(w.behind),
                num(g.diameter)
            ),
        );
    }
    if g.initial.is_some() {
        return fail(
            "geometry.window",
            "a shock tube (geometry.initial) has no transmitted shock to follow",
        );
    }
    if c.relax.p0 != 0.0 {
        return fail(
            "relax.p0",
            format!(
                "a window lets the undisturbed lattice in as it stands at P0 = 0; p0 must be 0, got {}",
                num(c.relax.p0)
            ),
        );
    }
    if !c.impact.snapshots_from_contact {
        return fail(
            "impact.snapshots_from_contact",
            "a window starts when the wall shock reaches the suspension: its snapshot times count from then (set it true)",
        );
    }
    Ok(())
}

/// impact.scheme: the viscosity coefficients finite and >= 0, and each option only with
/// the scheme it belongs to (contact SPH has no artificial viscosity; the Monaghan
/// baseline has no reconstruction, limiter or shock switch), so a file never carries a
/// setting that silently does nothing.
fn scheme(s: &SchemeParams) -> Result<(), Problem> {
    for (name, v) in [("alpha", s.alpha), ("beta", s.beta)] {
        if !(v.is_finite() && v >= 0.0) {
            return fail(
                &format!("impact.scheme.{name}"),
                format!(
                    "the artificial-viscosity coefficient {name} must be a finite number >= 0, got {}",
                    num(v)
                ),
            );
        }
    }
    match s.kind {
        SchemeKind::Contact => {
            let usual = SchemeParams::default();
            for (name, given) in [
                ("alpha", s.alpha != usual.alpha),
                ("beta", s.beta != usual.beta),
                ("form", s.form != MonaghanFormName::default()),
            ] {
                if given {
                    return fail(
                        &format!("impact.scheme.{name}"),
                        format!(
                            "'{name}' is an option of kind monaghan (the artificial-viscosity baseline); contact SPH (the default kind) has no artificial viscosity"
                        ),
                    );
                }
            }
        }
        SchemeKind::Monaghan => {
            for (name, given, what) in [
                (
                    "order",
                    s.order != OrderName::First,
                    "second order (reconstruction to the contact point)",
                ),
                (
                    "limiter",
                    s.limiter != LimiterName::Minmod,
                    "the slope limiter",
                ),
                ("shock_switch", !s.shock_switch, "the shock switch"),
                (
                    "energy",
                    s.energy != EnergySplitName::Star,
                    "the energy split",
                ),
            ] {
                if given {
                    return fail(
                        &format!("impact.scheme.{name}"),
                        format!(
                            "{what} is a contact-SPH option and does not apply to kind monaghan (standard SPH, no reconstruction)"
                        ),
                    );
                }
            }
        }
    }
    Ok(())
}

/// The periodic cross-section must span two kernel supports of the lattice's particles
/// (the neighbour search finds each neighbour once only then): the same rule the
/// solver applies at its first step, said here before anything runs. The support is
/// that of the uncompressed lattice, the largest a particle has (compression shrinks
/// it).
fn cross_section_holds_the_kernel(c: &PipelineConfig) -> Result<(), Problem> {
    let g = &c.geometry;
    let h_over_d = c.impact.smoothing;
    if g.dims < 2 || h_over_d.is_nan() || h_over_d <= 0.0 || g.particles_per_diameter == 0 {
        return Ok(());
    }
    let h = c.impact.smoothing * g.diameter / g.particles_per_diameter as f64;
    let support = match g.dims {
        2 => WendlandC2::<2>::support(h),
        _ => WendlandC2::<3>::support(h),
    };
    if g.cross_section < 2.0 * support {
        return fail(
            "geometry.cross_section",
            format!(
                "a periodic cross-section of {} m is less than two kernel supports ({:.3e} m \
                 at {} particles per D with smoothing {}): widen it, or use more particles per D",
                num(g.cross_section),
                2.0 * support,
                g.particles_per_diameter,
                num(c.impact.smoothing)
            ),
        );
    }
    Ok(())
}

/// Check a parsed configuration.
pub fn check(c: &PipelineConfig) -> Result<(), Problem> {
    for (k, m) in c.materials.iter().enumerate() {
        material(k, m)?;
    }
    let known =
        |name: &str| Material::preset(name).is_some() || c.materials.iter().any(|m| m.name == name);
    let g = &c.geometry;
    if !(1..=3).contains(&g.dims) {
        return fail(
            "geometry.dims",
            format!("dims must be 1, 2 or 3, got {}", g.dims),
        );
    }
    positive(
        "geometry.diameter",
        g.diameter,
        "the inclusion diameter (m)",
    )?;
    if g.particles_per_diameter < 2 {
        return fail(
            "geometry.particles_per_diameter",
            format!(
                "{} particles per diameter cannot resolve an inclusion (at least 2)",
                g.particles_per_diameter
            ),
        );
    }
    positive(
        "geometry.fluid_length",
        g.fluid_length,
        "the fluid length (m)",
    )?;
    positive(
        "geometry.suspension_length",
        g.suspension_length,
        "the suspension length (m)",
    )?;
    positive(
        "geometry.cross_section",
        g.cross_section,
        "the cross-section (m)",
    )?;
    if g.dims > 1 && g.has_inclusions() && g.cross_section < g.diameter {
        return fail(
            "geometry.cross_section",
            format!(
                "a cross-section of {} m cannot hold an inclusion of diameter {} m",
                num(g.cross_section),
                num(g.diameter)
            ),
        );
    }
    cross_section_holds_the_kernel(c)?;
    if !(g.phi.is_finite() && (0.0..=1.0).contains(&g.phi)) {
        return fail(
            "geometry.phi",
            format!(
                "volume fraction must be in [0, 1] (1: a solid slab), got {}",
                g.phi
            ),
        );
    }
    let limit = rsa_limit(g.dims);
    if g.phi > limit && !g.is_slab() {
        return fail(
            "geometry.phi",
            format!(
                "volume fraction {} is beyond what random sequential addition reaches in {}D (jamming at {limit:.4}); phi = 1 makes the suspension region a solid slab",
                g.phi, g.dims
            ),
        );
    }
    for (field, name) in [("geometry.fluid", &g.fluid), ("geometry.metal", &g.metal)] {
        if !known(name) {
            return fail(
                field,
                format!(
                    "unknown material '{name}' (presets: water, gold; or define it under materials)"
                ),
            );
        }
    }
    if let Some(fluid) = resolve(&g.fluid, &c.materials) {
        shock_tube(c, &fluid)?;
    }
    window(c)?;
    let r = &c.relax;
    if !r.p0.is_finite() {
        return fail("relax.p0", "pressure must be finite");
    }
    positive("relax.tolerance", r.tolerance, "the tolerance")?;
    if !(0.0..1.0).contains(&r.damping) {
        return fail(
            "relax.damping",
            format!("damping must be in [0, 1), got {}", r.damping),
        );
    }
    let i = &c.impact;
    if g.initial.is_none() && !(i.v0.is_finite() && i.v0 > 0.0) {
        return fail(
            "impact.v0",
            format!(
                "the impact velocity (m/s) must be a positive number, got {} (v0 = 0 is for a shock tube at rest, geometry.initial)",
                num(i.v0)
            ),
        );
    }
    if i.v0 > MAX_V0 {
        return fail(
            "impact.v0",
            format!(
                "{} m/s is beyond {} m/s, where the shocked states lie far outside every \
                 equation of state here (the Mie-Grueneisen presets are fitted to a few km/s)",
                num(i.v0),
                num(MAX_V0)
            ),
        );
    }
    positive("impact.t_end", i.t_end, "the end time (s)")?;
    if !(i.cfl > 0.0 && i.cfl <= 1.0) {
        return fail(
            "impact.cfl",
            format!(
                "CFL number {} is outside (0, 1]: above 1 no explicit step is stable",
                i.cfl
            ),
        );
    }
    if !(1.0..=2.0).contains(&i.smoothing) {
        return fail(
            "impact.smoothing",
            format!(
                "smoothing {} is outside [1, 2]: h below the particle size leaves a lattice without its nearest neighbours, above 2 D-wide supports smear every jump",
                i.smoothing
            ),
        );
    }
    scheme(&i.scheme)?;
    // Times relative to the contact are shifted by the moment the wall shock reaches
    // the suspension (as the impact stage shifts them).
    let shift = if i.snapshots_from_contact {
        resolve(&c.geometry.fluid, &c.materials)
            .and_then(|fluid| contact_time(&fluid, i.v0, c.geometry.fluid_length).ok())
    } else {
        Some(0.0)
    };
    for (k, &t) in i.snapshots.iter().enumerate() {
        let Some(shift) = shift else { break };
        let at = t + shift;
        if !(at.is_finite() && at >= 0.0 && at <= i.t_end) {
            let relative = if i.snapshots_from_contact {
                format!(
                    " (the shock reaches the suspension at {shift:.6e} s, so it falls at {at:.6e} s)"
                )
            } else {
                String::new()
            };
            return fail(
                &format!("impact.snapshots[{k}]"),
                format!(
                    "snapshot time {} s is outside [0, t_end = {} s]{relative}",
                    num(t),
                    num(i.t_end)
                ),
            );
        }
    }
    positive(
        "impact.series_bin_width",
        i.series_bin_width,
        "the bin width of the time series (diameters)",
    )?;
    if let Some(dt) = i.checkpoint_interval {
        positive(
            "impact.checkpoint_interval",
            dt,
            "the checkpoint interval (s)",
        )?;
    }
    positive(
        "average.bin_width",
        c.average.bin_width,
        "the bin width (diameters)",
    )?;
    positive(
        "analysis.margin",
        c.analysis.margin,
        "the plateau margin (diameters)",
    )?;
    for (k, &t) in c.analysis.thresholds.iter().enumerate() {
        if !(t > 0.0 && t < 1.0) {
            return fail(
                &format!("analysis.thresholds[{k}]"),
                format!("threshold {t} must be a fraction of v0 in (0, 1)"),
            );
        }
    }
    Ok(())
}
