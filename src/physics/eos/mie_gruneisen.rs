//! Mie-Grueneisen equation of state with a linear Hugoniot Us = c0 + s Up as reference
//! (docs/method.md, "Equations of state"; the seed paper, section 2.3):
//!
//! x = 1 - rho0/rho, P_H = rho0 c0^2 x / (1 - s x)^2, e_H = P_H (1/rho0 - 1/rho) / 2,
//! P = P_H + G (e - e_H), with G = gamma rho (the seed's form) or gamma rho0.
//!
//! The sound speed is the isentropic derivative c^2 = dP/drho|_e + (P/rho^2) dP/de|_rho,
//! written out in closed form. Two physical limits are errors, never NaN: the Hugoniot
//! singularity at x = 1/s, and c^2 < 0 (gold in the seed's form on its Hugoniot at
//! rho/rho0 = 1.842).

use super::{EosLimit, EosState};

/// How the Grueneisen term scales with density.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GruneisenForm {
    /// gamma rho (e - e_H): the seed paper's form, gamma constant.
    GammaRho,
    /// gamma0 rho0 (e - e_H): the common form with gamma rho constant.
    GammaRho0,
}

/// Mie-Grueneisen parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MieGruneisen {
    /// Reference density, kg/m3.
    pub rho0: f64,
    /// Bulk sound speed of the Hugoniot fit (Us intercept), m/s.
    pub c0: f64,
    /// Hugoniot slope dUs/dUp (dimensionless).
    pub s: f64,
    /// Grueneisen coefficient (dimensionless).
    pub gamma: f64,
    /// Which Grueneisen form.
    pub form: GruneisenForm,
    /// Optional cavitation floor, Pa: pressure never drops below it.
    pub p_min: Option<f64>,
}

/// The reference curve and its density derivatives at one density.
struct Reference {
    p_h: f64,
    e_h: f64,
    dp_h: f64,
    de_h: f64,
}

impl MieGruneisen {
    /// Largest compression rho/rho0 the linear Hugoniot allows (x = 1/s).
    pub fn max_compression(&self) -> f64 {
        if self.s > 1.0 {
            1.0 / (1.0 - 1.0 / self.s)
        } else {
            f64::INFINITY
        }
    }

    fn reference(&self, rho: f64) -> Result<Reference, EosLimit> {
        let x = 1.0 - self.rho0 / rho;
        let one_minus_sx = 1.0 - self.s * x;
        if one_minus_sx <= 1e-9 {
            return Err(EosLimit::PastHugoniotSingularity {
                max_compression: self.max_compression(),
            });
        }
        let k = self.rho0 * self.c0 * self.c0;
        let p_h = k * x / (one_minus_sx * one_minus_sx);
        let e_h = 0.5 * p_h * x / self.rho0;
        let dp_h = k * (1.0 + self.s * x) / (one_minus_sx * one_minus_sx * one_minus_sx)
            * self.rho0
            / (rho * rho);
        let de_h = 0.5 * dp_h * x / self.rho0 + 0.5 * p_h / (rho * rho);
        Ok(Reference {
            p_h,
            e_h,
            dp_h,
            de_h,
        })
    }

    /// The Grueneisen coefficient times density, dP/de at constant rho.
    #[inline]
    fn dp_de(&self, rho: f64) -> f64 {
        match self.form {
            GruneisenForm::GammaRho => self.gamma * rho,
            GruneisenForm::GammaRho0 => self.gamma * self.rho0,
        }
    }

    #[inline]
    pub(super) fn state(&self, rho: f64, e: f64) -> Result<EosState, EosLimit> {
        let r = self.reference(rho)?;
        let g = self.dp_de(rho);
        let p = r.p_h + g * (e - r.e_h);
        // dP/drho at constant e: the reference slope, minus G de_H/drho, plus dG/drho (e - e_H).
        let dg_drho = match self.form {
            GruneisenForm::GammaRho => self.gamma,
            GruneisenForm::GammaRho0 => 0.0,
        };
        let dp_drho_e = r.dp_h - g * r.de_h + dg_drho * (e - r.e_h);
        let c_squared = dp_drho_e + p * g / (rho * rho);
        if c_squared.is_nan() || c_squared < 0.0 {
            return Err(EosLimit::ImaginarySoundSpeed { c_squared });
        }
        let p = match self.p_min {
            Some(floor) => p.max(floor),
            None => p,
        };
        Ok(EosState {
            p,
            c: c_squared.sqrt(),
        })
    }

    pub(super) fn energy_at(&self, rho: f64, p: f64) -> Result<f64, EosLimit> {
        let r = self.reference(rho)?;
        Ok(r.e_h + (p - r.p_h) / self.dp_de(rho))
    }

    /// Pressure on the reference Hugoniot at density rho (Pa).
    pub fn hugoniot_pressure(&self, rho: f64) -> Result<f64, EosLimit> {
        Ok(self.reference(rho)?.p_h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::Eos;
    use crate::physics::material::Material;

    fn mg(m: &Material) -> MieGruneisen {
        match m.eos {
            Eos::MieGruneisen(mg) => mg,
            _ => unreachable!("presets are Mie-Grueneisen"),
        }
    }

    #[test]
    fn reference_state_has_zero_pressure_and_bulk_sound_speed() {
        for m in [Material::water(), Material::gold()] {
            let mg = mg(&m);
            let s = m.eos.state(mg.rho0, 0.0).unwrap();
            assert_eq!(s.p, 0.0);
            assert!(
                (s.c - mg.c0).abs() < 1e-9 * mg.c0,
                "{}: c = {}",
                m.name,
                s.c
            );
        }
    }

    /// c^2 must equal dP/drho along an isentrope, de = (P/rho^2) drho: a central difference.
    #[test]
    fn sound_speed_matches_numerical_isentropic_derivative() {
        for form in [GruneisenForm::GammaRho, GruneisenForm::GammaRho0] {
            for base in [Material::water(), Material::gold()] {
                let mut mg = mg(&base);
                mg.form = form;
                let eos = Eos::MieGruneisen(mg);
                for (ratio, e) in [(1.0, 0.0), (1.3, 2.0e5), (0.9, 1.0e4), (1.2, -5.0e3)] {
                    let rho = ratio * mg.rho0;
                    let st = eos.state(rho, e).unwrap();
                    let h = 1e-5 * rho;
                    let p_at =
                        |dr: f64| eos.state(rho + dr, e + st.p / (rho * rho) * dr).unwrap().p;
                    let numeric = (p_at(h) - p_at(-h)) / (2.0 * h);
                    let rel = (numeric - st.c * st.c).abs() / (st.c * st.c);
                    assert!(
                        rel < 1e-6,
                        "{form:?} {} rho/rho0={ratio}: rel {rel}",
                        base.name
                    );
                }
            }
        }
    }

    #[test]
    fn energy_at_inverts_pressure() {
        let eos = Material::water().eos;
        let e = eos.energy_at(1300.0, 3.0e9).unwrap();
        let p = eos.state(1300.0, e).unwrap().p;
        assert!((p - 3.0e9).abs() < 1e-6 * 3.0e9);
    }

    #[test]
    fn compression_past_singularity_is_an_error() {
        let water = Material::water();
        // Water: x = 1/s = 0.5556, rho/rho0 = 2.25.
        let err = water.eos.state(2.26 * 1000.0, 0.0).unwrap_err();
        match err {
            EosLimit::PastHugoniotSingularity { max_compression } => {
                assert!((max_compression - 2.25).abs() < 1e-12)
            }
            other => panic!("wrong limit {other:?}"),
        }
    }

    /// Gold in the seed's form loses a real sound speed under isentropic compression from
    /// its reference state at rho/rho0 = 1.842 (issue 2). Integrate the isentrope
    /// de/drho = P/rho^2 by RK4 until c^2 turns negative. (On the Hugoniot itself the
    /// crossing is later, at 2.11, and at e = 0 earlier, at 1.756.)
    #[test]
    fn gold_sound_speed_becomes_imaginary_on_isentrope_at_1_842() {
        let gold = mg(&Material::gold());
        let eos = Eos::MieGruneisen(gold);
        let slope = |rho: f64, e: f64| eos.state(rho, e).map(|s| s.p / (rho * rho));
        let (mut rho, mut e) = (gold.rho0, 0.0);
        let d = 1e-4 * gold.rho0;
        let crossing = loop {
            let k1 = slope(rho, e);
            let k2 = k1.and_then(|k| slope(rho + 0.5 * d, e + 0.5 * d * k));
            let k3 = k2.and_then(|k| slope(rho + 0.5 * d, e + 0.5 * d * k));
            let k4 = k3.and_then(|k| slope(rho + d, e + d * k));
            match (k1, k2, k3, k4) {
                (Ok(a), Ok(b), Ok(c), Ok(dd)) => {
                    e += d / 6.0 * (a + 2.0 * b + 2.0 * c + dd);
                    rho += d;
                }
                (Err(EosLimit::ImaginarySoundSpeed { .. }), ..)
                | (_, Err(EosLimit::ImaginarySoundSpeed { .. }), ..)
                | (_, _, Err(EosLimit::ImaginarySoundSpeed { .. }), _)
                | (_, _, _, Err(EosLimit::ImaginarySoundSpeed { .. })) => break rho / gold.rho0,
                other => panic!("unexpected {other:?}"),
            }
            assert!(rho < 3.0 * gold.rho0, "no crossing found");
        };
        assert!((crossing - 1.842).abs() < 1e-3, "crossing at {crossing}");
    }

    #[test]
    fn cavitation_floor_clamps_tension() {
        let mut w = mg(&Material::water());
        w.p_min = Some(-1.0e8);
        let p = Eos::MieGruneisen(w).state(800.0, 0.0).unwrap().p;
        assert_eq!(p, -1.0e8);
    }
}
