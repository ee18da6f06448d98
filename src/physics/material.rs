//! Materials as data: a name and an equation of state. The paper's Table 1 (water and
//! gold, the paper, section 2.3) are named presets; any other material is built
//! from its parameters.

use super::eos::{Eos, GruneisenForm, IdealGas, MieGruneisen};

/// A material: what the solver needs to know about one kind of particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name used in error messages and output files.
    pub name: String,
    /// Equation of state.
    pub eos: Eos,
}

impl Material {
    /// Water of the paper's Table 1: rho0 1000 kg/m3, c 2560 m/s, s 1.8, gamma 1.6.
    pub fn water() -> Self {
        Self::mie_gruneisen("water", 1000.0, 2560.0, 1.8, 1.6, GruneisenForm::GammaRho)
    }

    /// Liquid gold of the paper's Table 1: rho0 19320 kg/m3, c 1593 m/s, s 1.477, gamma 2.05.
    pub fn gold() -> Self {
        Self::mie_gruneisen(
            "gold",
            19320.0,
            1593.0,
            1.477,
            2.05,
            GruneisenForm::GammaRho,
        )
    }

    /// A Mie-Grueneisen material from its linear Hugoniot (rho0 kg/m3, c m/s, s) and
    /// Grueneisen coefficient.
    pub fn mie_gruneisen(
        name: &str,
        rho0: f64,
        c0: f64,
        s: f64,
        gamma: f64,
        form: GruneisenForm,
    ) -> Self {
        Self {
            name: name.to_string(),
            eos: Eos::MieGruneisen(MieGruneisen {
                rho0,
                c0,
                s,
                gamma,
                form,
                p_min: None,
            }),
        }
    }

    /// An ideal gas with ratio of specific heats `gamma`, for the classic gas tests,
    /// with no reference density: every state of it must be given explicitly.
    pub fn ideal_gas(name: &str, gamma: f64) -> Self {
        Self {
            name: name.to_string(),
            eos: Eos::IdealGas(IdealGas { gamma, rho0: None }),
        }
    }

    /// An ideal gas (`gamma`) that a scene fills at density `rho0` (kg/m3), P = 0,
    /// e = 0 before the impact: Noh's cold gas.
    pub fn ideal_gas_at(name: &str, gamma: f64, rho0: f64) -> Self {
        Self {
            name: name.to_string(),
            eos: Eos::IdealGas(IdealGas {
                gamma,
                rho0: Some(rho0),
            }),
        }
    }

    /// A named preset ("water", "gold"), or None.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "water" => Some(Self::water()),
            "gold" => Some(Self::gold()),
            _ => None,
        }
    }
}
