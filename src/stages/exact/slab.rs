//! The exact whole-box solution of a slab scene (phi = 1: fluid for -L_f < x < 0, a
//! solid slab of metal for 0 < x < L_fM, all moving at -v0 onto the fixed wall at
//! x = -L_f; the right wall moves with the metal), so that the slab gets L1 errors of
//! its particles as the column ([`super::column`]) and the shock tube
//! ([`super::tube`]) do, and not only the plateaus of [`super::waves`].
//!
//! Until the wall shock reaches the metal ([`Waves::contact_time`]) the fluid is the
//! column ([`ColumnExact`]) and the metal is untouched. After it, the contact is a
//! Riemann problem between fluid at rest at the wall state and metal at -v0, solved
//! by the impedance match of [`crate::physics::mixture::transmitted_shock`] (the
//! equilibrium mixture at phi = 1 is the metal): a shock reflected back into the
//! once-shocked fluid and one transmitted into the metal, both from the contact, with
//! uniform states between them. From the wall:
//!
//! 1. fluid shocked once, at rest (p1, rho1: the wall reflection);
//! 2. the reflected shock, left-going at W = -j / rho1 in the wall frame, with mass
//!    flux j = sqrt((p* - p1) / (1/rho1 - 1/rho2)) ([`shock_from_state`] from the wall
//!    state to the contact pressure p*);
//! 3. fluid shocked twice, at the contact velocity u* = -(p* - p1) / j and p*, rho2;
//! 4. the contact, moving at u*;
//! 5. metal shocked once, at p*, u* and its Hugoniot density;
//! 6. the transmitted shock ([`Waves::front_position`]);
//! 7. metal at rest in its own frame: rho0, P = 0, -v0, up to the right wall.
//!
//! The reflected shock is fast (it runs into fluid already compressed): in
//! experiments/validation/water-gold.yaml it reaches the wall 2.15 ns after the
//! contact time, at 7.02 ns, before the snapshot at 8 ns the slab's plateaus are
//! measured on. So the solution goes one wave further: the fixed wall stops the
//! twice-shocked fluid, which moves at u* towards it, with a third shock
//! ([`shock_at_velocity`] from (rho2, e2) with particle velocity |u*|), right-going at
//! u* + Us3 in the wall frame, behind it fluid at rest at (p3, rho3), replacing
//! region 1. That is exact until the first of two events: the third shock meets the
//! contact (new waves start there), or the transmitted shock meets the right wall
//! ([`Waves::right_wall_time`]); [`SlabExact::until`] is the earlier. The analysis
//! flags its snapshots with its own bound (a signal from the contact to the wall and
//! back at the fastest sound speed, [`Waves::reflected`]), which only looks at the
//! slab and not at the fluid behind the contact.

use super::column::ColumnExact;
use super::waves::Waves;
use crate::config::PipelineConfig;
use crate::physics::exact_riemann::GasState;
use crate::physics::hugoniot::ShockState;
use crate::physics::mixture::{shock_at_velocity, shock_from_state};
use crate::stages::scene;

/// The exact solution of a slab scene, before and after the wall shock reaches the
/// metal, until a shock meets a wall.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabExact {
    /// The fluid column before the contact time (and the once-shocked fluid after it).
    pub column: ColumnExact,
    /// The wave pattern: contact time, contact pressure, velocity and metal density,
    /// the transmitted shock.
    pub waves: Waves,
    /// Density of the unshocked metal, kg/m3.
    pub metal_rho0: f64,
    /// The fluid behind the reflected shock, in the frame of the once-shocked fluid
    /// (at rest): `up` = -u*, `us` = -W, `rho` the twice-shocked density.
    pub reflected: ShockState,
    /// Mass flux through the reflected shock, kg/(m2 s).
    pub mass_flux: f64,
    /// Wall-frame speed of the reflected shock, -j / rho1 (negative: left-going), m/s.
    pub reflected_speed: f64,
    /// When the reflected shock reaches the fixed wall, s.
    pub left_wall_time: f64,
    /// The fluid behind the third shock, which brings the twice-shocked fluid to rest
    /// at the wall, in the frame of the twice-shocked fluid: `up` = |u*|, `rho` the
    /// thrice-shocked density.
    pub wall_reshock: ShockState,
    /// Wall-frame speed of the third shock, u* + Us3 (positive: right-going), m/s.
    pub wall_reshock_speed: f64,
    /// When the third shock reaches the contact, s.
    pub reshock_contact_time: f64,
    /// Until when the solution is exact: the earlier of the third shock reaching the
    /// contact and the transmitted one reaching the right wall, s.
    pub until: f64,
}

impl SlabExact {
    /// The exact slab of configuration `c`, whose wave pattern is `waves` (a slab: the
    /// metal volume fraction 1). None where the wave reflected into the fluid is not a
    /// shock (a metal of lower impedance than the shocked fluid, p* <= p1): the
    /// impedance match then stands for a rarefaction by its two-shock approximation,
    /// which is not exact.
    pub fn of(c: &PipelineConfig, waves: &Waves) -> Result<Option<Self>, String> {
        let materials = scene::materials(c)?;
        let (fluid, metal) = (&materials.0[0], &materials.0[1]);
        let column = ColumnExact::of(c)?;
        let metal_rho0 = metal
            .eos
            .reference_density()
            .ok_or_else(|| format!("'{}' has no reference density", metal.name))?;
        let once = column.shocked;
        let p_star = waves.mixture_pressure;
        if p_star.is_nan() || p_star <= once.p {
            return Ok(None);
        }
        let reflected = shock_from_state(fluid, once.rho, once.e, p_star)?;
        let dv = 1.0 / once.rho - 1.0 / reflected.rho;
        let dp = p_star - once.p;
        if dv.is_nan() || dv <= 0.0 {
            return Err(format!(
                "the shock reflected from the metal into '{}' (p* {p_star} Pa from {} Pa) \
                 does not compress it",
                fluid.name, once.p
            ));
        }
        let mass_flux = (dp / dv).sqrt();
        let reflected_speed = -mass_flux / once.rho;
        // The reflected shock leaves the contact at the contact time and runs to the wall.
        let x_contact = waves.contact_position(waves.contact_time);
        let left_wall_time = waves.contact_time + (x_contact - column.wall) / -reflected_speed;
        // The wall stops the twice-shocked fluid (at u* < 0) with a right-going shock.
        let u_star = waves.mixture_velocity;
        let wall_reshock = shock_at_velocity(fluid, reflected.rho, reflected.e, -u_star)?;
        let wall_reshock_speed = u_star + wall_reshock.us;
        if wall_reshock_speed.is_nan() || wall_reshock_speed <= 0.0 {
            return Err(format!(
                "the shock from the wall into the twice-shocked '{}' does not leave the wall",
                fluid.name
            ));
        }
        // It leaves the wall at left_wall_time and meets the contact, x_c + u* (t - t_c).
        let reshock_contact_time = (x_contact - column.wall + wall_reshock_speed * left_wall_time
            - u_star * waves.contact_time)
            / (wall_reshock_speed - u_star);
        Ok(Some(Self {
            column,
            waves: waves.clone(),
            metal_rho0,
            reflected,
            mass_flux,
            reflected_speed,
            left_wall_time,
            wall_reshock,
            wall_reshock_speed,
            reshock_contact_time,
            until: reshock_contact_time.min(waves.right_wall_time),
        }))
    }

    /// The contact velocity from the reflected shock's momentum jump, -(p* - p1) / j
    /// (the impedance match's u* to round-off), m/s.
    pub fn contact_velocity_from_jump(&self) -> f64 {
        -(self.waves.mixture_pressure - self.column.shocked.p) / self.mass_flux
    }

    /// Where the reflected shock is at time `t` (after the contact time).
    pub fn reflected_position(&self, t: f64) -> f64 {
        let w = &self.waves;
        w.contact_position(w.contact_time) + self.reflected_speed * (t - w.contact_time)
    }

    /// Where the third shock is at time `t` (after [`Self::left_wall_time`]).
    pub fn wall_reshock_position(&self, t: f64) -> f64 {
        self.column.wall + self.wall_reshock_speed * (t - self.left_wall_time)
    }

    /// The state at `x` and time `t` (exact for 0 <= t <= [`Self::until`]); each
    /// region includes its right edge, as in [`ColumnExact::at`].
    pub fn at(&self, x: f64, t: f64) -> GasState {
        let w = &self.waves;
        let ahead = GasState {
            rho: self.metal_rho0,
            u: -w.v0,
            p: 0.0,
        };
        if t <= w.contact_time {
            return if x <= w.contact_position(t) {
                self.column.at(x, t)
            } else {
                ahead
            };
        }
        let (u, p) = (w.mixture_velocity, w.mixture_pressure);
        if t > self.left_wall_time && x <= self.wall_reshock_position(t) {
            GasState {
                rho: self.wall_reshock.rho,
                u: 0.0,
                p: self.wall_reshock.p,
            }
        } else if x <= self.reflected_position(t) {
            GasState {
                rho: self.column.shocked.rho,
                u: 0.0,
                p: self.column.shocked.p,
            }
        } else if x <= w.contact_position(t) {
            GasState {
                rho: self.reflected.rho,
                u,
                p,
            }
        } else if x <= w.front_position(t) {
            GasState {
                rho: w.mixture_density,
                u,
                p,
            }
        } else {
            ahead
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load;
    use std::path::Path;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The exact slab of experiments/validation/water-gold.yaml, and its configuration.
    fn water_gold() -> (PipelineConfig, SlabExact) {
        let c = load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/validation/water-gold.yaml"),
        )
        .unwrap();
        assert!(c.geometry.is_slab());
        let s = SlabExact::of(&c, &Waves::of(&c, 1.0).unwrap())
            .unwrap()
            .expect("water onto gold reflects a shock");
        (c, s)
    }

    /// A shock moving at `speed` (wall frame) from `ahead` to `behind` conserves mass
    /// and momentum, rho (u - S) and p + rho (u - S)^2, to 1e-9 relative.
    fn jump_conserves(what: &str, ahead: GasState, behind: GasState, speed: f64) {
        let mass = |g: GasState| g.rho * (g.u - speed);
        let momentum = |g: GasState| g.p + g.rho * (g.u - speed).powi(2);
        let (m1, m2) = (mass(ahead), mass(behind));
        assert!(rel(m2, m1) < 1e-9, "{what}: mass flux {m1} {m2}");
        let (f1, f2) = (momentum(ahead), momentum(behind));
        assert!(rel(f2, f1) < 1e-9, "{what}: momentum flux {f1} {f2}");
    }

    /// Every shock of the solution satisfies the Rankine-Hugoniot mass and momentum
    /// conditions in the wall frame: the reflected one (water at rest ahead, at u*
    /// behind; its mass flux j), the transmitted one in gold and the third one from
    /// the wall; both water states behind lie on the EOS with the Hugoniot energy.
    #[test]
    fn shocks_satisfy_rankine_hugoniot() {
        let (c, s) = water_gold();
        let w = &s.waves;
        let (one, two, three) = (s.column.shocked, s.reflected, s.wall_reshock);
        let (u, p) = (w.mixture_velocity, w.mixture_pressure);
        let state = |rho, u, p| GasState { rho, u, p };
        assert!(s.reflected_speed < 0.0 && u < 0.0 && two.rho > one.rho && p > one.p);
        jump_conserves(
            "reflected",
            state(one.rho, 0.0, one.p),
            state(two.rho, u, p),
            s.reflected_speed,
        );
        assert!(rel(one.rho * -s.reflected_speed, s.mass_flux) < 1e-9);
        jump_conserves(
            "transmitted",
            state(s.metal_rho0, -w.v0, 0.0),
            state(w.mixture_density, u, p),
            w.mixture_shock_speed,
        );
        assert!(s.wall_reshock_speed > 0.0 && three.p > p && three.rho > two.rho);
        jump_conserves(
            "from the wall",
            state(two.rho, u, p),
            state(three.rho, 0.0, three.p),
            s.wall_reshock_speed,
        );
        let water = &scene::materials(&c).unwrap().0[0];
        for (what, a, b) in [("twice", one, two), ("thrice", two, three)] {
            let de = 0.5 * (a.p + b.p) * (1.0 / a.rho - 1.0 / b.rho);
            assert!(rel(b.e - a.e, de) < 1e-9, "{what}");
            let on_eos = water.eos.state(b.rho, b.e).unwrap().p;
            assert!(rel(on_eos, b.p) < 1e-9, "{what}: {on_eos} {}", b.p);
        }
    }

    /// u* from the reflected shock's jump is the impedance match's contact velocity.
    #[test]
    fn contact_velocity_agrees_with_the_impedance_match() {
        let (_, s) = water_gold();
        let u = s.waves.mixture_velocity;
        assert!(rel(s.contact_velocity_from_jump(), u) < 1e-12, "{u}");
        assert!(rel(-s.reflected.up, u) < 1e-12);
        assert!(rel(s.reflected_speed, -s.reflected.us) < 1e-12);
        assert!(rel(s.wall_reshock.up, -u) < 1e-12);
        // The numbers of the file's header.
        assert!(rel(s.waves.mixture_pressure, 31.336e9) < 2e-5);
        assert!(rel(u, -1360.74) < 1e-5);
    }

    /// The events in order for water-gold: the reflected shock reaches the wall before
    /// the 8 ns snapshot, the third shock and the transmitted one meet the contact and
    /// the right wall after it.
    #[test]
    fn exact_until_the_third_shock_meets_the_contact() {
        let (_, s) = water_gold();
        let w = &s.waves;
        assert!(w.contact_time < s.left_wall_time && s.left_wall_time < 8.0e-9);
        assert!(8.0e-9 < s.until && s.until < w.right_wall_time);
        assert_eq!(s.until, s.reshock_contact_time);
        let t = s.reshock_contact_time;
        assert!(rel(s.wall_reshock_position(t), w.contact_position(t)) < 1e-9);
        assert!(rel(s.reflected_position(s.left_wall_time), -w.fluid_length) < 1e-12);
    }

    /// A point in each region has that region's state: before the contact (the column
    /// and the gold ahead), between the contact and the reflected shock reaching the
    /// wall (six regions), and after it (the third shock's state by the wall).
    #[test]
    fn each_region_has_its_state() {
        let (_, s) = water_gold();
        let w = &s.waves;
        let (p1, rho1) = (s.column.shocked.p, s.column.shocked.rho);
        let (u, p) = (w.mixture_velocity, w.mixture_pressure);
        let wall = -w.fluid_length;
        let right_wall = |t: f64| w.suspension_length - w.v0 * t;
        let mid = |a: f64, b: f64| 0.5 * (a + b);
        let check = |t: f64, cases: &[(f64, (f64, f64, f64))]| {
            for &(x, (rho, u, p)) in cases {
                let g = s.at(x, t);
                assert_eq!((g.rho, g.u, g.p), (rho, u, p), "t {t} x {x}");
            }
        };
        let metal_ahead = (s.metal_rho0, -w.v0, 0.0);
        let twice = (s.reflected.rho, u, p);
        let gold = (w.mixture_density, u, p);

        // Before the contact: shocked water, water ahead, gold ahead.
        let t = 0.5 * w.contact_time;
        let (front, contact) = (s.column.front(t), w.contact_position(t));
        check(
            t,
            &[
                (mid(wall, front), (rho1, 0.0, p1)),
                (mid(front, contact), (s.column.rho0, -w.v0, 0.0)),
                (mid(contact, right_wall(t)), metal_ahead),
            ],
        );

        // Between the contact and the reflected shock at the wall.
        let t = mid(w.contact_time, s.left_wall_time);
        let (xr, xc, xf) = (
            s.reflected_position(t),
            w.contact_position(t),
            w.front_position(t),
        );
        assert!(wall < xr && xr < xc && xc < xf && xf < right_wall(t));
        check(
            t,
            &[
                (mid(wall, xr), (rho1, 0.0, p1)),
                (xr, (rho1, 0.0, p1)),
                (mid(xr, xc), twice),
                (xc, twice),
                (mid(xc, xf), gold),
                (xf, gold),
                (mid(xf, right_wall(t)), metal_ahead),
            ],
        );

        // At 8 ns: the third shock has left the wall.
        let t = 8.0e-9;
        let (x3, xc, xf) = (
            s.wall_reshock_position(t),
            w.contact_position(t),
            w.front_position(t),
        );
        assert!(wall < x3 && x3 < xc && xc < xf && xf < right_wall(t));
        let thrice = (s.wall_reshock.rho, 0.0, s.wall_reshock.p);
        check(
            t,
            &[
                (mid(wall, x3), thrice),
                (x3, thrice),
                (mid(x3, xc), twice),
                (mid(xc, xf), gold),
                (mid(xf, right_wall(t)), metal_ahead),
            ],
        );

        // Both shocks start at the contact at the contact time.
        let t = w.contact_time * (1.0 + 1e-12);
        assert!((s.reflected_position(t) - w.contact_position(t)).abs() < 1e-15);
        assert!((w.front_position(t) - w.contact_position(t)).abs() < 1e-15);
    }
}
