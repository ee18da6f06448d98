//! Average: the impact's snapshots reduced to profiles along x, averaged over the
//! periodic cross-section in bins of a given width (in D) spanning the box
//! -L_f < x < L_fM. In each bin and for each phase: the volume-weighted pressure, the
//! density (mass over volume), the mass-weighted x velocity (u_f, u_M) and the volume
//! fraction; and the same for the mixture. Particle volume is m / rho. These are the
//! quantities of the paper's Fig. 5, and what the analysis reads. Beside them it
//! carries over the impact's dense time series of the same fields (`series_*` on
//! (series_time, series_x)), which the x-t diagram is drawn from.

use super::{as_pairs, output_attributes, scene};
use crate::config::{AverageParams, PipelineConfig};
use crate::engine::stage::{Stage, StageContext};
use crate::io::particle_states::{read_snapshot, snapshot_times};
use crate::io::profiles::{ProfileSet, read_series, write_profiles};
use crate::io::results::Scalar;
use crate::io::schema::PROFILE_VARS;
use crate::sph::particles::{Materials, State};

/// The average stage.
pub struct AverageStage {
    /// Its parameters.
    pub params: AverageParams,
    /// The whole configuration (box and materials; they reach the key through inputs).
    pub config: PipelineConfig,
}

/// Bins along x: `count` bins of `width` from `lo`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bins {
    /// Left edge of the first bin, m.
    pub lo: f64,
    /// Bin width, m.
    pub width: f64,
    /// Number of bins.
    pub count: usize,
}

impl Bins {
    /// The bins of a configuration: the whole box, `bin_width` D wide (the last bin may
    /// reach past the right wall).
    pub fn of(c: &PipelineConfig, bin_width: f64) -> Self {
        let g = &c.geometry;
        let width = bin_width * g.diameter;
        let length = g.fluid_length + g.suspension_length;
        Self {
            lo: -g.fluid_length,
            width,
            count: ((length / width) - 1e-9).ceil().max(1.0) as usize,
        }
    }

    /// Bin centres.
    pub fn centres(&self) -> Vec<f64> {
        (0..self.count)
            .map(|b| self.lo + (b as f64 + 0.5) * self.width)
            .collect()
    }

    /// The bin of position `x`, clamped to the range.
    fn index(&self, x: f64) -> usize {
        (((x - self.lo) / self.width).floor().max(0.0) as usize).min(self.count - 1)
    }
}

/// Sums over one bin for one phase.
#[derive(Clone, Copy, Default)]
struct Sums {
    volume: f64,
    mass: f64,
    pressure_volume: f64,
    momentum_x: f64,
}

impl Sums {
    fn add(&mut self, o: &Sums) {
        self.volume += o.volume;
        self.mass += o.mass;
        self.pressure_volume += o.pressure_volume;
        self.momentum_x += o.momentum_x;
    }
    fn ratio(a: f64, b: f64) -> f64 {
        if b > 0.0 { a / b } else { f64::NAN }
    }
    fn pressure(&self) -> f64 {
        Self::ratio(self.pressure_volume, self.volume)
    }
    fn density(&self) -> f64 {
        Self::ratio(self.mass, self.volume)
    }
    fn velocity(&self) -> f64 {
        Self::ratio(self.momentum_x, self.mass)
    }
}

/// The profiles of one state: one array per entry of [`PROFILE_VARS`], each one value
/// per bin. Sums run in particle order, so the result does not depend on threads.
pub fn section_average<const D: usize>(
    state: &State<D>,
    materials: &Materials,
    bins: &Bins,
) -> Result<Vec<Vec<f64>>, String> {
    let p = &state.particles;
    let mut sums = vec![[Sums::default(); 2]; bins.count];
    for i in (0..p.len()).filter(|&i| p.is_present(i)) {
        let id = p.material[i];
        let e = p.internal_energy(i);
        let pressure = materials
            .get(id)
            .eos
            .state(p.rho[i], e)
            .map_err(|err| {
                format!(
                    "particle {i} ({}) at t = {:e} s: rho {} kg/m3, e {e} J/kg: {err:?}",
                    materials.get(id).name,
                    state.t,
                    p.rho[i]
                )
            })?
            .p;
        let volume = p.m[i] / p.rho[i];
        let s = &mut sums[bins.index(p.x[i][0])][(id as usize).min(1)];
        s.volume += volume;
        s.mass += p.m[i];
        s.pressure_volume += pressure * volume;
        s.momentum_x += p.m[i] * p.v[i][0];
    }
    let mut out = vec![Vec::with_capacity(bins.count); PROFILE_VARS.len()];
    for [fluid, metal] in &sums {
        let mut mixture = *fluid;
        mixture.add(metal);
        let values = [
            fluid.pressure(),
            metal.pressure(),
            mixture.pressure(),
            fluid.density(),
            metal.density(),
            mixture.density(),
            fluid.velocity(),
            metal.velocity(),
            mixture.velocity(),
            Sums::ratio(fluid.volume, mixture.volume),
            Sums::ratio(metal.volume, mixture.volume),
        ];
        for (column, v) in out.iter_mut().zip(values) {
            column.push(v);
        }
    }
    Ok(out)
}

impl AverageStage {
    fn run_dim<const D: usize>(&self, ctx: &StageContext) -> Result<(), String> {
        let materials = scene::materials(&self.config)?;
        let bins = Bins::of(&self.config, self.params.bin_width);
        let impact = &ctx.inputs[0];
        let times = snapshot_times(impact)?;
        let mut fields = vec![Vec::new(); PROFILE_VARS.len()];
        for k in 0..times.len() {
            let state = read_snapshot::<D>(impact, k)?;
            for (all, one) in fields
                .iter_mut()
                .zip(section_average(&state, &materials, &bins)?)
            {
                all.extend(one);
            }
        }
        let set = ProfileSet {
            times,
            x: bins.centres(),
            fields,
        };
        let series = read_series(impact)?;
        let attrs = output_attributes(self.name(), ctx.key, &self.params, &[])?;
        let width = Scalar {
            name: "bin_width".into(),
            units: "m".into(),
            long_name: "width of the averaging bins along x".into(),
            value: bins.width,
            comment: None,
        };
        write_profiles(
            &ctx.output_path(self),
            &set,
            &series,
            &as_pairs(&attrs),
            &[width],
        )
    }
}

impl Stage for AverageStage {
    fn name(&self) -> &str {
        "average"
    }
    fn version(&self) -> u32 {
        // 2: CF layout: time coordinates, the bin width as a variable (CHANGELOG.md).
        2
    }
    fn params(&self) -> serde_yaml::Value {
        serde_yaml::to_value(&self.params).expect("parameters serialise")
    }
    fn inputs(&self) -> Vec<String> {
        vec!["impact".into()]
    }
    fn run(&self, ctx: &StageContext) -> Result<(), String> {
        in_dimension!(self.config.geometry.dims, self, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;
    use crate::sph::Vector;
    use crate::sph::lattice::{Initial, Lattice};

    /// Two bins, each with fluid and metal in known states: every field is the value
    /// worked out by hand.
    #[test]
    fn averages_are_the_weighted_means_by_hand() {
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let lattice = Lattice::<2> {
            spacing: 1.0,
            lo: Vector::<2>::new(0.0, 0.0),
            counts: [4, 2],
        };
        // Columns x = 0.5, 1.5 in bin 0 and 2.5, 3.5 in bin 1; y = 0.5 is fluid, 1.5 metal.
        let p_of = |x: f64| 1e8 * (1.0 + x);
        let parts = lattice
            .fill(&materials, |x| {
                let metal = x[1] > 1.0;
                Initial {
                    material: metal as u8,
                    rho: if metal { 19400.0 } else { 1100.0 },
                    p: p_of(x[0]) * if metal { 2.0 } else { 1.0 },
                    v: Vector::<2>::new(if metal { 10.0 } else { 30.0 } * x[0], 0.0),
                }
            })
            .unwrap();
        let state = State::new(parts);
        let bins = Bins {
            lo: 0.0,
            width: 2.0,
            count: 2,
        };
        let out = section_average(&state, &materials, &bins).unwrap();
        let field = |name: &str| &out[PROFILE_VARS.iter().position(|v| v.name == name).unwrap()];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        // Equal volumes (m = rho * 1): the volume-weighted pressure is the plain mean.
        let (pf0, pm0) = (
            0.5 * (p_of(0.5) + p_of(1.5)),
            2.0 * 0.5 * (p_of(0.5) + p_of(1.5)),
        );
        assert!(close(field("pressure_fluid")[0], pf0));
        assert!(close(field("pressure_metal")[0], pm0));
        assert!(close(field("pressure_mixture")[0], 0.5 * (pf0 + pm0)));
        assert!(close(field("density_fluid")[1], 1100.0));
        assert!(close(field("density_mixture")[1], 0.5 * (1100.0 + 19400.0)));
        // Mass-weighted velocity of the mixture in bin 1: (1100*30 + 19400*10) * 3 / 20500.
        assert!(close(field("velocity_x_fluid")[1], 90.0));
        assert!(close(field("velocity_x_metal")[1], 30.0));
        assert!(close(
            field("velocity_x_mixture")[1],
            (1100.0 * 90.0 + 19400.0 * 30.0) / 20500.0
        ));
        assert!(close(field("volume_fraction_metal")[0], 0.5));
        assert!(close(field("volume_fraction_fluid")[1], 0.5));
    }

    #[test]
    fn a_bin_without_a_phase_gives_nan_for_that_phase() {
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let lattice = Lattice::<1> {
            spacing: 1.0,
            lo: Vector::<1>::new(0.0),
            counts: [2],
        };
        let parts = lattice
            .fill(&materials, |_| Initial {
                material: 0,
                rho: 998.0,
                p: 0.0,
                v: Vector::<1>::new(0.0),
            })
            .unwrap();
        let out = section_average(
            &State::new(parts),
            &materials,
            &Bins {
                lo: 0.0,
                width: 1.0,
                count: 2,
            },
        )
        .unwrap();
        assert!(out[1].iter().all(|v| v.is_nan()), "metal pressure");
        assert_eq!(out[10], vec![0.0, 0.0], "metal volume fraction");
    }
}
