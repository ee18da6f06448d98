//! The exact wave pattern of the impact scene, from the Hugoniots alone: when the wall
//! shock reaches the water/suspension contact, where the front is at any time, the
//! transmitted equilibrium-mixture state, and when waves reflected from either wall can
//! first reach the zone behind the front. The impact places event-aligned snapshots
//! with it; the analysis prints it beside what was simulated and flags later results.

use crate::config::PipelineConfig;
use crate::physics::hugoniot::wall_reflection;
use crate::physics::mixture;
use crate::stages::scene;

/// The analytic wave pattern of one configuration (P0 = 0, both materials at their
/// reference state before the impact).
#[derive(Clone, Debug, PartialEq)]
pub struct Waves {
    /// Impact velocity, m/s.
    pub v0: f64,
    /// Fluid length L_f, m.
    pub fluid_length: f64,
    /// Suspension length L_fM, m.
    pub suspension_length: f64,
    /// Pressure behind the wall shock in the fluid, Pa.
    pub fluid_pressure: f64,
    /// Density behind the wall shock in the fluid, kg/m3.
    pub fluid_density: f64,
    /// Wall-frame speed of the wall shock in the fluid, m/s.
    pub fluid_shock_speed: f64,
    /// When the wall shock reaches the suspension, s.
    pub contact_time: f64,
    /// Pressure behind the transmitted shock (equilibrium mixture), Pa.
    pub mixture_pressure: f64,
    /// Velocity of the contact and of the mixture behind the transmitted shock, m/s.
    pub mixture_velocity: f64,
    /// Density of the equilibrium mixture behind the transmitted shock, kg/m3.
    pub mixture_density: f64,
    /// Metal volume fraction ahead of the transmitted shock (the realised phi).
    pub metal_fraction_ahead: f64,
    /// Metal volume fraction behind it, each phase compressed to the common pressure
    /// on its own Hugoniot (no compaction).
    pub metal_fraction_behind: f64,
    /// Wall-frame speed of the transmitted shock, m/s.
    pub mixture_shock_speed: f64,
    /// The fastest signal speed behind the shocks, m/s: the largest sound speed of the
    /// shocked phases (on their principal Hugoniots at either shock pressure) plus the
    /// contact speed. Reflected waves are taken to move at it, so the times below
    /// estimate the earliest they can arrive.
    pub signal_speed: f64,
    /// When the transmitted shock meets the right wall, s.
    pub right_wall_time: f64,
    /// Whether the fluid ends at a wall that reflects the wall shock's waves back. A
    /// window has none: the far end of its water is the piston, an outflow that sends
    /// back under 1 % of a wave (docs/window.md); what leaves through it is bounded
    /// apart, as the analysis' rear disturbance.
    pub left_wall: bool,
}

impl Waves {
    /// The wave pattern of `c` with a realised metal volume fraction `phi`.
    pub fn of(c: &PipelineConfig, phi: f64) -> Result<Self, String> {
        let materials = scene::materials(c)?;
        let (fluid, metal) = (&materials.0[0], &materials.0[1]);
        let (g, v0) = (&c.geometry, c.impact.v0);
        let rho = |m: &crate::physics::material::Material| {
            m.eos
                .reference_density()
                .ok_or_else(|| format!("{}: the analysis needs a Mie-Grueneisen EOS", m.name))
        };
        let (rho_f, rho_m) = (rho(fluid)?, rho(metal)?);
        let (wall, fluid_shock_speed) = wall_reflection(fluid, v0)?;
        let contact_time = mixture::contact_time(fluid, v0, g.fluid_length)?;
        let t = mixture::transmitted_shock_at_reference(fluid, metal, phi, v0)?;
        // Each phase at its own shock pressure must be a state of its EOS; at the other
        // phase's (a bound only: a metal lighter than the shocked water never sees the
        // wall pressure) a state beyond the EOS's limit is left out of the bound.
        let mut fastest: f64 = 0.0;
        for (m, r, own) in [(fluid, rho_f, wall.p), (metal, rho_m, t.p)] {
            for p in [wall.p, t.p] {
                let c = mixture::shock_from_state(m, r, 0.0, p).and_then(|s| {
                    m.eos
                        .state(s.rho, s.e)
                        .map(|st| st.c)
                        .map_err(|e| format!("{}: {e:?}", m.name))
                });
                match c {
                    Ok(c) => fastest = fastest.max(c),
                    Err(e) if p == own => return Err(e),
                    Err(_) => {}
                }
            }
        }
        let x_contact = -v0 * contact_time;
        let speed = t.transmitted_speed;
        // Front x_c + speed (t - t_c) meets the right wall L_fM - v0 t.
        let right_wall_time =
            (g.suspension_length - x_contact + speed * contact_time) / (speed + v0);
        Ok(Self {
            v0,
            fluid_length: g.fluid_length,
            suspension_length: g.suspension_length,
            fluid_pressure: wall.p,
            fluid_density: wall.rho,
            fluid_shock_speed,
            contact_time,
            mixture_pressure: t.p,
            mixture_velocity: t.u_contact,
            mixture_density: t.mixture.rho,
            metal_fraction_ahead: phi,
            metal_fraction_behind: t.mixture.volume_fractions[1],
            mixture_shock_speed: speed,
            signal_speed: fastest + t.u_contact.abs(),
            right_wall_time,
            left_wall: !g.is_window(),
        })
    }

    /// Where the contact is at time `t`.
    pub fn contact_position(&self, t: f64) -> f64 {
        if t <= self.contact_time {
            -self.v0 * t
        } else {
            -self.v0 * self.contact_time + self.mixture_velocity * (t - self.contact_time)
        }
    }

    /// Where the shock front is at time `t`.
    pub fn front_position(&self, t: f64) -> f64 {
        if t <= self.contact_time {
            -self.fluid_length + self.fluid_shock_speed * t
        } else {
            -self.v0 * self.contact_time + self.mixture_shock_speed * (t - self.contact_time)
        }
    }

    /// The furthest a wave reflected at the left wall can have come by time `t`: the
    /// reflection leaves the contact when the shock crosses it, runs to the wall and
    /// back, at the bound [`Self::signal_speed`]. None before it has left the wall, and
    /// without a left wall (a window).
    pub fn left_reflection_position(&self, t: f64) -> Option<f64> {
        if !self.left_wall {
            return None;
        }
        let s = self.signal_speed;
        let at_wall =
            self.contact_time + (self.contact_position(self.contact_time) + self.fluid_length) / s;
        (t > at_wall).then(|| -self.fluid_length + s * (t - at_wall))
    }

    /// Whether a result at time `t` that reaches `behind` m behind the front may
    /// already feel a wave reflected from a wall.
    pub fn reflected(&self, t: f64, behind: f64) -> bool {
        t >= self.right_wall_time
            || self
                .left_reflection_position(t)
                .is_some_and(|x| x >= self.front_position(t) - behind)
    }
}
