//! The NetCDF names, CF units and long names of every particle variable, in one table,
//! so writer, reader and documentation cannot drift apart.

/// One variable of a particle file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VarSpec<'a> {
    /// NetCDF variable name.
    pub name: &'a str,
    /// CF units string.
    pub units: &'a str,
    /// CF long_name.
    pub long_name: &'a str,
}

/// Position, one column per axis (dimension `dim`).
pub const POSITION: VarSpec<'static> = VarSpec {
    name: "position",
    units: "m",
    long_name: "particle position",
};
/// Velocity, one column per axis.
pub const VELOCITY: VarSpec<'static> = VarSpec {
    name: "velocity",
    units: "m s-1",
    long_name: "particle velocity",
};
/// Mass (per unit area in 1D, per unit length in 2D; [`mass`] gives each its units).
pub const MASS: VarSpec<'static> = VarSpec {
    name: "mass",
    units: "kg",
    long_name: "particle mass (per unit cross-section area in 1D, per unit depth in 2D)",
};

/// [`MASS`] with the units of a `dims`-dimensional scene: kg m-2 in 1D, kg m-1 in 2D,
/// kg in 3D.
pub fn mass(dims: usize) -> VarSpec<'static> {
    VarSpec {
        units: per_extent(dims, MASS_UNITS),
        ..MASS
    }
}

/// The units of a mass in 1D, 2D and 3D (per m^2, per m, whole), for [`per_extent`].
pub const MASS_UNITS: [&str; 3] = ["kg m-2", "kg m-1", "kg"];
/// Density.
pub const DENSITY: VarSpec<'static> = VarSpec {
    name: "density",
    units: "kg m-3",
    long_name: "density from the continuity equation",
};
/// Total specific energy.
pub const TOTAL_ENERGY: VarSpec<'static> = VarSpec {
    name: "total_specific_energy",
    units: "J kg-1",
    long_name: "specific internal plus kinetic energy",
};
/// Material id (index into the file's `materials` attribute; the variable also carries
/// CF's flag_values and flag_meanings, so a reader sees the names).
pub const MATERIAL: VarSpec<'static> = VarSpec {
    name: "material",
    units: "1",
    long_name: "material of each particle",
};

/// The dimension of the snapshots: named for its coordinate variable
/// [`SNAPSHOT_TIME`], so that xarray selects a snapshot by its time.
pub const SNAPSHOT_DIM: &str = "time";

/// The dimension of the dense time series, named for its coordinate [`SERIES_TIME`].
pub const SERIES_DIM: &str = "series_time";
/// Simulated time of the state.
pub const TIME: VarSpec<'static> = VarSpec {
    name: "time",
    units: "s",
    long_name: "simulated time",
};

/// Centres of the inclusions (spheres, cylinders or layers).
pub const INCLUSION_CENTRES: VarSpec<'static> = VarSpec {
    name: "inclusion_centre",
    units: "m",
    long_name: "centre of each metal inclusion",
};

/// The metal volume fraction the geometry was asked for.
pub const PHI_REQUESTED: VarSpec<'static> = VarSpec {
    name: "phi_requested",
    units: "1",
    long_name: "metal volume fraction requested",
};

/// The metal volume fraction of the particles placed (the lattice rounds each sphere).
pub const PHI_REALISED: VarSpec<'static> = VarSpec {
    name: "phi_realised",
    units: "1",
    long_name: "metal volume fraction of the particles placed",
};

/// The damped steps the relaxation took.
pub const RELAX_STEPS: VarSpec<'static> = VarSpec {
    name: "relax_steps",
    units: "1",
    long_name: "damped steps the relaxation took",
};

/// What the relaxation left: kinetic energy per unit mass.
pub const RELAX_RESIDUAL: VarSpec<'static> = VarSpec {
    name: "residual_specific_kinetic_energy",
    units: "J kg-1",
    long_name: "kinetic energy per unit mass left when the relaxation stopped",
};

/// Every particle variable, in file order.
pub const PARTICLE_VARS: [VarSpec<'static>; 6] =
    [POSITION, VELOCITY, MASS, DENSITY, TOTAL_ENERGY, MATERIAL];

/// `units` of an extensive quantity of a `dims`-dimensional scene, which is per m^2
/// of cross-section in 1D and per m of depth in 2D: the three units in 1D, 2D, 3D order.
pub fn per_extent(dims: usize, units: [&'static str; 3]) -> &'static str {
    units[dims.clamp(1, 3) - 1]
}

/// The per-step history of the impact, one variable per column on dimension `step`.
pub fn history_columns(dims: usize) -> [VarSpec<'static>; 8] {
    let force = per_extent(dims, ["N m-2", "N m-1", "N"]);
    let energy = per_extent(dims, ["J m-2", "J m-1", "J"]);
    [
        VarSpec {
            name: "step_time",
            units: "s",
            long_name: "simulated time at the end of each step",
        },
        VarSpec {
            name: "step_dt",
            units: "s",
            long_name: "time step",
        },
        VarSpec {
            name: "wall_force_low",
            units: force,
            long_name: "mean x force on the particles from the wall at low x over the step",
        },
        VarSpec {
            name: "wall_force_high",
            units: force,
            long_name: "mean x force on the particles from the wall at high x over the step",
        },
        VarSpec {
            name: "wall_work_low",
            units: energy,
            long_name: "work done on the particles by the wall at low x during the step",
        },
        VarSpec {
            name: "wall_work_high",
            units: energy,
            long_name: "work done on the particles by the wall at high x during the step",
        },
        VarSpec {
            name: "total_energy",
            units: energy,
            long_name: "total energy of the particles",
        },
        VarSpec {
            name: "total_momentum_x",
            units: per_extent(dims, ["kg m-1 s-1", "kg s-1", "kg m s-1"]),
            long_name: "total x momentum of the particles",
        },
    ]
}

/// The identity (order of entry) of each particle a window holds.
pub const WINDOW_IDENTITY: VarSpec<'static> = VarSpec {
    name: "window_identity",
    units: "1",
    long_name: "identity of each particle in the window: its index on the particle axis of the impact output",
};

/// The velocity a leapfrog step's end set a window's piston, or its buffer's edge, to
/// move at over the next step (impact checkpoints of a leapfrog window).
pub const WINDOW_NEXT_VELOCITY: VarSpec<'static> = VarSpec {
    name: "window_next_velocity",
    units: "m s-1",
    long_name: "x velocity of the window's piston or buffer edge over the step after the checkpoint, as the last step's end set it",
};

/// The pressure a leapfrog step's end set a window's buffer edge to be held at over
/// the next step (NaN while the piston stands).
pub const WINDOW_NEXT_PRESSURE: VarSpec<'static> = VarSpec {
    name: "window_next_pressure",
    units: "Pa",
    long_name: "pressure the window's buffer edge is held at over the step after the checkpoint, as the last step's end set it (NaN while the piston stands)",
};

/// The rates a leapfrog step ended with, which start the next (impact checkpoints
/// only), one row per particle.
pub const CARRIED_RATES: VarSpec<'static> = VarSpec {
    name: "carried_rates",
    units: "mixed (see long_name)",
    long_name: "per particle, the leapfrog's rates at the end of the last step: drho/dt (kg m-D s-1), dv/dt (m s-2, one per axis), dE/dt (W kg-1)",
};

/// The time scales and wall exchange of [`CARRIED_RATES`].
pub const CARRIED_SUMMARY: VarSpec<'static> = VarSpec {
    name: "carried_summary",
    units: "mixed (see long_name)",
    long_name: "of the carried rates: signal, pair and density time scales (s), each with its particle (-1 for none), then each wall's force (N per m^(3-D), one per axis) and power (W per m^(3-D))",
};

/// Times of the time-series records: the coordinate variable of [`SERIES_DIM`].
pub const SERIES_TIME: VarSpec<'static> = VarSpec {
    name: "series_time",
    units: "s",
    long_name: "simulated time of each time-series record (the end of the first step at or after each requested time)",
};

/// Bin centres of the time series.
pub const SERIES_X: VarSpec<'static> = VarSpec {
    name: "series_x",
    units: "m",
    long_name: "centre of the time-series bin along x",
};

/// Whether each relaxation length is only a lower bound.
pub const RELAXATION_LENGTH_AT_LEAST: VarSpec<'static> = VarSpec {
    name: "relaxation_length_is_lower_bound",
    units: "1",
    long_name: "1 where the slip still exceeds the threshold at the end of the shocked suspension, so the relaxation length is at least the value given",
};

/// The front at each record of the impact's dense time series.
pub const SERIES_FRONT: VarSpec<'static> = VarSpec {
    name: "series_front_position",
    units: "m",
    long_name: "shock front position at each time-series record (mixture u_x halfway between the states ahead and behind)",
};

/// The analytic front at each record of the dense time series.
pub const SERIES_FRONT_EXACT: VarSpec<'static> = VarSpec {
    name: "series_front_position_exact",
    units: "m",
    long_name: "shock front position from the Hugoniots at each time-series record",
};

/// Snapshot times: the coordinate variable of [`SNAPSHOT_DIM`].
pub const SNAPSHOT_TIME: VarSpec<'static> = VarSpec {
    name: "time",
    units: "s",
    long_name: "simulated time of each snapshot",
};

/// Centre of each averaging bin along x.
pub const BIN_CENTRE: VarSpec<'static> = VarSpec {
    name: "x",
    units: "m",
    long_name: "centre of the averaging bin along x",
};

/// The section-averaged profiles, on (snapshot, x), in the order
/// [`crate::stages::average`] computes them. NaN where a bin holds none of the phase.
pub const PROFILE_VARS: [VarSpec<'static>; 11] = [
    VarSpec {
        name: "pressure_fluid",
        units: "Pa",
        long_name: "volume-weighted pressure of the fluid phase",
    },
    VarSpec {
        name: "pressure_metal",
        units: "Pa",
        long_name: "volume-weighted pressure of the metal phase",
    },
    VarSpec {
        name: "pressure_mixture",
        units: "Pa",
        long_name: "volume-weighted pressure of the mixture",
    },
    VarSpec {
        name: "density_fluid",
        units: "kg m-3",
        long_name: "density of the fluid phase (its mass over its volume)",
    },
    VarSpec {
        name: "density_metal",
        units: "kg m-3",
        long_name: "density of the metal phase (its mass over its volume)",
    },
    VarSpec {
        name: "density_mixture",
        units: "kg m-3",
        long_name: "density of the mixture (mass over volume)",
    },
    VarSpec {
        name: "velocity_x_fluid",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the fluid phase (u_f)",
    },
    VarSpec {
        name: "velocity_x_metal",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the metal phase (u_M)",
    },
    VarSpec {
        name: "velocity_x_mixture",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the mixture",
    },
    VarSpec {
        name: "volume_fraction_fluid",
        units: "1",
        long_name: "volume fraction of the fluid phase",
    },
    VarSpec {
        name: "volume_fraction_metal",
        units: "1",
        long_name: "volume fraction of the metal phase",
    },
];

/// The impact's dense time series of [`PROFILE_VARS`], on (series_time, series_x),
/// as the impact and the average stage write it.
pub const SERIES_VARS: [VarSpec<'static>; 11] = [
    VarSpec {
        name: "series_pressure_fluid",
        units: "Pa",
        long_name: "volume-weighted pressure of the fluid phase (time series)",
    },
    VarSpec {
        name: "series_pressure_metal",
        units: "Pa",
        long_name: "volume-weighted pressure of the metal phase (time series)",
    },
    VarSpec {
        name: "series_pressure_mixture",
        units: "Pa",
        long_name: "volume-weighted pressure of the mixture (time series)",
    },
    VarSpec {
        name: "series_density_fluid",
        units: "kg m-3",
        long_name: "density of the fluid phase (its mass over its volume) (time series)",
    },
    VarSpec {
        name: "series_density_metal",
        units: "kg m-3",
        long_name: "density of the metal phase (its mass over its volume) (time series)",
    },
    VarSpec {
        name: "series_density_mixture",
        units: "kg m-3",
        long_name: "density of the mixture (mass over volume) (time series)",
    },
    VarSpec {
        name: "series_velocity_x_fluid",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the fluid phase (u_f) (time series)",
    },
    VarSpec {
        name: "series_velocity_x_metal",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the metal phase (u_M) (time series)",
    },
    VarSpec {
        name: "series_velocity_x_mixture",
        units: "m s-1",
        long_name: "mass-weighted x velocity of the mixture (time series)",
    },
    VarSpec {
        name: "series_volume_fraction_fluid",
        units: "1",
        long_name: "volume fraction of the fluid phase (time series)",
    },
    VarSpec {
        name: "series_volume_fraction_metal",
        units: "1",
        long_name: "volume fraction of the metal phase (time series)",
    },
];

/// Analysis: slip threshold as a fraction of v0.
pub const THRESHOLD: VarSpec<'static> = VarSpec {
    name: "threshold",
    units: "1",
    long_name: "slip threshold as a fraction of v0",
};

/// Analysis: shock front position (mixture velocity halfway between the states ahead and behind).
pub const FRONT_POSITION: VarSpec<'static> = VarSpec {
    name: "front_position",
    units: "m",
    long_name: "shock front position (mixture velocity halfway between the states ahead and behind)",
};

/// Analysis: shock front position from the Hugoniots.
pub const FRONT_POSITION_EXACT: VarSpec<'static> = VarSpec {
    name: "front_position_exact",
    units: "m",
    long_name: "shock front position from the Hugoniots",
};

/// Analysis: distance behind the front over which |u_f - u_M| exceeds threshold * v0,
/// in sphere diameters D (the file gives it the units of D in metres).
pub const RELAXATION_LENGTH: VarSpec<'static> = VarSpec {
    name: "relaxation_length",
    units: "1",
    long_name: "distance behind the front over which |u_f - u_M| exceeds threshold * v0, in sphere diameters",
};

/// Analysis: [`RELAXATION_LENGTH`] at the reference snapshot.
pub const REFERENCE_RELAXATION_LENGTH: VarSpec<'static> = VarSpec {
    name: "reference_relaxation_length",
    units: "1",
    long_name: "relaxation length at the reference snapshot, in sphere diameters",
};

/// Analysis: whether [`REFERENCE_RELAXATION_LENGTH`] is only a lower bound.
pub const REFERENCE_RELAXATION_LENGTH_AT_LEAST: VarSpec<'static> = VarSpec {
    name: "reference_relaxation_length_is_lower_bound",
    units: "1",
    long_name: "1 where the reference snapshot's relaxation length is only a lower bound",
};

/// Analysis: the mean relaxation length over the clean snapshots that see the zone.
pub const RELAXATION_LENGTH_MEAN: VarSpec<'static> = VarSpec {
    name: "relaxation_length_mean",
    units: "1",
    long_name: "mean relaxation length over the clean snapshots that see the whole zone, in sphere diameters",
};

/// Analysis: the standard deviation of those snapshots' lengths.
pub const RELAXATION_LENGTH_SD: VarSpec<'static> = VarSpec {
    name: "relaxation_length_sd",
    units: "1",
    long_name: "standard deviation of the relaxation length over those snapshots, in sphere diameters",
};

/// Analysis: how many snapshots the mean is over.
pub const RELAXATION_LENGTH_SNAPSHOTS: VarSpec<'static> = VarSpec {
    name: "relaxation_length_snapshots",
    units: "1",
    long_name: "number of clean snapshots that see the whole zone",
};

/// Analysis: 1 where a wave reflected from a wall may have reached the front or the zone behind it.
pub const AFTER_REFLECTION: VarSpec<'static> = VarSpec {
    name: "after_reflection",
    units: "1",
    long_name: "1 where a wave reflected from a wall may have reached the front or the zone behind it",
};

/// Analysis: mean aspect ratio of the inclusions behind the front (thickness ratio in 1D).
pub const ASPECT_RATIO_BEHIND: VarSpec<'static> = VarSpec {
    name: "aspect_ratio_behind",
    units: "1",
    long_name: "mean aspect ratio of the inclusions behind the front (thickness ratio in 1D)",
};

/// Analysis: mean aspect ratio of the inclusions ahead of the front.
pub const ASPECT_RATIO_AHEAD: VarSpec<'static> = VarSpec {
    name: "aspect_ratio_ahead",
    units: "1",
    long_name: "mean aspect ratio of the inclusions ahead of the front",
};

/// Analysis: metal share of metal particles' neighbours behind the front.
pub const METAL_SHARE_BEHIND: VarSpec<'static> = VarSpec {
    name: "metal_neighbour_share_behind",
    units: "1",
    long_name: "mean metal share of the neighbours within 1.5 lattice spacings of the metal particles behind the front",
};

/// Analysis: metal share of metal particles' neighbours ahead of the front.
pub const METAL_SHARE_AHEAD: VarSpec<'static> = VarSpec {
    name: "metal_neighbour_share_ahead",
    units: "1",
    long_name: "mean metal share of the neighbours within 1.5 lattice spacings of the metal particles ahead of the front",
};

/// Analysis: share of metal particles with at most two metal neighbours, behind.
pub const ISOLATED_METAL_BEHIND: VarSpec<'static> = VarSpec {
    name: "isolated_metal_share_behind",
    units: "1",
    long_name: "share of the metal particles behind the front with at most two metal neighbours (in 1D: none)",
};

/// Analysis: share of metal particles with at most two metal neighbours, ahead.
pub const ISOLATED_METAL_AHEAD: VarSpec<'static> = VarSpec {
    name: "isolated_metal_share_ahead",
    units: "1",
    long_name: "share of the metal particles ahead of the front with at most two metal neighbours (in 1D: none)",
};

/// Analysis: fragments an inclusion behind the front has become.
pub const FRAGMENTS_BEHIND: VarSpec<'static> = VarSpec {
    name: "fragments_per_inclusion_behind",
    units: "1",
    long_name: "mean number of connected groups of its particles an inclusion behind the front forms",
};

/// Analysis: fragments an inclusion ahead of the front has become.
pub const FRAGMENTS_AHEAD: VarSpec<'static> = VarSpec {
    name: "fragments_per_inclusion_ahead",
    units: "1",
    long_name: "mean number of connected groups of its particles an inclusion ahead of the front forms",
};

/// Analysis: share of the metal particles behind the front with no fluid neighbour.
pub const INTERIOR_METAL_BEHIND: VarSpec<'static> = VarSpec {
    name: "interior_metal_share_behind",
    units: "1",
    long_name: "share of the metal particles behind the front with no fluid within 1.5 lattice spacings",
};

/// Analysis: the same ahead of the front.
pub const INTERIOR_METAL_AHEAD: VarSpec<'static> = VarSpec {
    name: "interior_metal_share_ahead",
    units: "1",
    long_name: "share of the metal particles ahead of the front with no fluid within 1.5 lattice spacings",
};

/// Analysis: 1 where the relaxation lengths are resolution-limited (almost none of the
/// gold behind the front is away from the water: sheets at most two particles thick).
pub const RESOLUTION_LIMITED: VarSpec<'static> = VarSpec {
    name: "resolution_limited",
    units: "1",
    long_name: "1 where under 5 % of the metal behind the front has no fluid within 1.5 lattice spacings (sheets at most two particles thick), so the relaxation lengths are resolution-limited",
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Each series variable is its profile field's, named and described to match.
    #[test]
    fn series_vars_follow_the_profile_vars() {
        for (s, p) in SERIES_VARS.iter().zip(PROFILE_VARS) {
            assert_eq!(s.name, format!("series_{}", p.name));
            assert_eq!(s.units, p.units);
            assert_eq!(s.long_name, format!("{} (time series)", p.long_name));
        }
    }
}
