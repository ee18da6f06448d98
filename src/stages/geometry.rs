//! Geometry (docs/method.md, "The scene"): the Cartesian lattice over -L_f < x < L_fM with
//! D / n spacing, periodic cross-section, and non-overlapping inclusions of diameter D
//! placed by seeded random sequential addition in the suspension 0 < x < L_fM; a node
//! inside an inclusion is metal, else fluid. Inclusions are layers in 1D, cylinders in
//! 2D, spheres in 3D, so a scene models no more than it needs. The realised volume
//! fraction (the lattice staircase) is reported beside the requested one.
//!
//! Two limits need no random addition: phi = 0 is the fluid alone, phi = 1 a solid slab
//! of metal filling the suspension region (the exact validation scenes). A shock tube
//! (geometry.initial) fills each region at its own density and pressure instead of the
//! reference state.

use super::inclusions::CentreIndex;
use super::{as_pairs, output_attributes};
use crate::config::{GeometryParams, PipelineConfig};
use crate::engine::stage::{Stage, StageContext};
use crate::io::particle_states::{Table, TableColumn, write_state_with};
use crate::io::schema;
use crate::physics::material::Material;
use crate::sph::Vector;
use crate::sph::lattice::{Initial, Lattice};
use crate::sph::particles::{Materials, Particles, State};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// The geometry stage.
pub struct GeometryStage {
    /// Its parameters.
    pub params: GeometryParams,
    /// The fluid and metal, resolved (preset or custom).
    pub fluid: Material,
    /// See `fluid`.
    pub metal: Material,
}

impl GeometryStage {
    /// From a checked configuration.
    pub fn new(c: &PipelineConfig) -> Result<Self, String> {
        let [fluid, metal]: [Material; 2] = super::scene::materials(c)?
            .0
            .try_into()
            .expect("scene::materials gives fluid and metal");
        Ok(Self {
            params: c.geometry.clone(),
            fluid,
            metal,
        })
    }
}

/// Inclusion centres by random sequential addition; an error when the volume fraction
/// cannot be reached (the addition stalls).
pub fn place_inclusions<const D: usize>(
    g: &GeometryParams,
    seed: u64,
) -> Result<Vec<Vector<D>>, String> {
    let d = g.diameter;
    let r = 0.5 * d;
    let ly = g.cross_section;
    let cross: f64 = (1..D).map(|_| ly).product();
    let unit = match D {
        1 => d,
        2 => std::f64::consts::PI / 4.0 * d * d,
        _ => std::f64::consts::PI / 6.0 * d * d * d,
    };
    let target = (g.phi * g.suspension_length * cross / unit).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let span = g.suspension_length - d;
    if target > 0 && span < 0.0 {
        return Err(format!(
            "the suspension ({} m) is shorter than one inclusion",
            g.suspension_length
        ));
    }
    let mut centres: Vec<Vector<D>> = Vec::with_capacity(target);
    let max_tries = 2000 * target.max(1) + 100_000;
    let mut tries = 0;
    while centres.len() < target {
        tries += 1;
        if tries > max_tries {
            let reached = centres.len() as f64 * unit / (g.suspension_length * cross);
            return Err(format!(
                "random sequential addition stalled at phi = {reached:.4} after {tries} tries: phi = {} is not reachable here",
                g.phi
            ));
        }
        let mut c = Vector::<D>::zeros();
        c[0] = r + span * uniform();
        for k in 1..D {
            c[k] = ly * uniform();
        }
        let free = centres.iter().all(|q| {
            let mut dx = c - q;
            for k in 1..D {
                dx[k] -= ly * (dx[k] / ly).round();
            }
            dx.norm_squared() >= d * d
        });
        if free {
            centres.push(c);
        }
    }
    Ok(centres)
}

/// The lattice of a geometry: spacing D / n, nodes along x and across each periodic
/// axis (shared with the cost estimate of `run --dry-run`).
pub fn lattice_shape(g: &GeometryParams) -> (f64, usize, usize) {
    let spacing = g.diameter / g.particles_per_diameter as f64;
    let nx = ((g.fluid_length + g.suspension_length) / spacing).round() as usize;
    let ny = (g.cross_section / spacing).round() as usize;
    (spacing, nx, ny)
}

/// The whole lattice of a geometry (the virtual box, for a window).
pub fn lattice_of<const D: usize>(g: &GeometryParams) -> Lattice<D> {
    let (spacing, nx, ny) = lattice_shape(g);
    let mut counts = [ny; D];
    counts[0] = nx;
    let mut lo = Vector::<D>::zeros();
    lo[0] = -g.fluid_length;
    Lattice {
        spacing,
        lo,
        counts,
    }
}

/// The first x-layer of the suspension (the nodes with x > 0).
pub fn first_suspension_layer(g: &GeometryParams) -> usize {
    let (spacing, nx, _) = lattice_shape(g);
    (0..nx)
        .find(|&k| -g.fluid_length + (k as f64 + 0.5) * spacing > 0.0)
        .unwrap_or(nx)
}

/// The x-layers that hold particles at the start: the whole lattice, or for a window
/// the water column it keeps and the unshocked suspension ahead of the contact.
pub fn initial_layers(g: &GeometryParams) -> std::ops::Range<usize> {
    let (spacing, nx, _) = lattice_shape(g);
    match &g.window {
        None => 0..nx,
        Some(w) => {
            let first = first_suspension_layer(g);
            let fluid = ((w.fluid / spacing).round() as usize).clamp(1, first);
            let ahead = ((w.ahead / spacing).ceil() as usize).max(1);
            first - fluid..(first + ahead).min(nx)
        }
    }
}

/// The particles of lattice layers `layers` at the start (fluid id 0, metal id 1):
/// metal where a node lies inside an inclusion of `index` (or anywhere in a slab),
/// each region's fluid state elsewhere. The window takes the layers that enter it from
/// here, so they are the nodes of the whole box.
pub fn fill_layers<const D: usize>(
    g: &GeometryParams,
    fluid: &Material,
    metal: &Material,
    index: &CentreIndex<'_, D>,
    layers: std::ops::Range<usize>,
) -> Result<Particles<D>, String> {
    let slab = g.is_slab();
    let in_suspension = |x: &Vector<D>| x[0] > 0.0 && x[0] < g.suspension_length;
    let inside = |x: &Vector<D>| in_suspension(x) && (slab || index.containing(x).is_some());
    let reference = |m: &Material| {
        m.eos
            .reference_density()
            .ok_or_else(|| format!("'{}' has no reference density to fill the scene at", m.name))
    };
    // (density, pressure) of the fluid in each region and of the metal.
    let (fluid_left, fluid_right, metal_state) = match &g.initial {
        Some(s) => (
            (s.fluid.rho, s.fluid.p),
            (s.suspension.rho, s.suspension.p),
            (f64::NAN, f64::NAN),
        ),
        None => {
            let rho_f = reference(fluid)?;
            ((rho_f, 0.0), (rho_f, 0.0), (reference(metal)?, 0.0))
        }
    };
    let materials = Materials(vec![fluid.clone(), metal.clone()]);
    lattice_of::<D>(g).fill_layers(layers, &materials, |x| {
        let (material, (rho, p)) = if inside(x) {
            (1, metal_state)
        } else if in_suspension(x) {
            (0, fluid_right)
        } else {
            (0, fluid_left)
        };
        Initial {
            material,
            rho,
            p,
            v: Vector::zeros(),
        }
    })
}

/// The share of the suspension's lattice nodes that are metal (the lattice staircase
/// of phi), over every node of the (possibly virtual) suspension.
fn realised_phi<const D: usize>(g: &GeometryParams, index: &CentreIndex<'_, D>) -> f64 {
    let lattice = lattice_of::<D>(g);
    let per_layer: usize = lattice.counts[1..].iter().product();
    let (mut in_susp, mut metal_nodes) = (0usize, 0usize);
    for i in first_suspension_layer(g) * per_layer..lattice.len() {
        let x = lattice.node(i);
        if x[0] > 0.0 && x[0] < g.suspension_length {
            in_susp += 1;
            metal_nodes += (g.is_slab() || index.containing(&x).is_some()) as usize;
        }
    }
    if in_susp > 0 {
        metal_nodes as f64 / in_susp as f64
    } else {
        0.0
    }
}

/// The lattice state (fluid id 0, metal id 1) and the realised volume fraction of metal
/// in the suspension. A window's state holds its initial layers only; the volume
/// fraction is that of the whole virtual suspension.
pub fn build_scene<const D: usize>(
    g: &GeometryParams,
    fluid: &Material,
    metal: &Material,
    centres: &[Vector<D>],
) -> Result<(State<D>, f64), String> {
    let index = CentreIndex::new(centres, g.diameter, g.cross_section);
    let parts = fill_layers(g, fluid, metal, &index, initial_layers(g))?;
    let realised = if g.is_window() {
        realised_phi(g, &index)
    } else {
        let (mut in_susp, mut metal_nodes) = (0usize, 0usize);
        for (x, &m) in parts.x.iter().zip(&parts.material) {
            if x[0] > 0.0 && x[0] < g.suspension_length {
                in_susp += 1;
                metal_nodes += m as usize;
            }
        }
        if in_susp > 0 {
            metal_nodes as f64 / in_susp as f64
        } else {
            0.0
        }
    };
    Ok((State::new(parts), realised))
}

impl GeometryStage {
    fn run_dim<const D: usize>(&self, ctx: &StageContext) -> Result<(), String> {
        let g = &self.params;
        let centres = if g.has_inclusions() {
            place_inclusions::<D>(g, g.seed)?
        } else {
            vec![]
        };
        let (state, realised) = build_scene::<D>(g, &self.fluid, &self.metal, &centres)?;
        let flat: Vec<f64> = centres.iter().flat_map(|c| c.iter().copied()).collect();
        let attrs = output_attributes(self.name(), ctx.key, &self.params(), &[])?;
        write_state_with(
            &ctx.output_path(self),
            &state,
            &[&self.fluid.name, &self.metal.name],
            &as_pairs(&attrs),
            &[Table {
                row_dim: "inclusion",
                columns: vec![TableColumn::wide(schema::INCLUSION_CENTRES, "dim", D)],
                data: &flat,
            }],
            &[
                (schema::PHI_REQUESTED, g.phi),
                (schema::PHI_REALISED, realised),
            ],
        )
    }
}

impl Stage for GeometryStage {
    fn name(&self) -> &str {
        "geometry"
    }
    fn version(&self) -> u32 {
        // 2: CF layout: phi as numbers, mass units by dimension, material flags
        //    (CHANGELOG.md).
        2
    }
    fn params(&self) -> serde_yaml::Value {
        let mut v = serde_yaml::to_value(&self.params).expect("parameters serialise");
        // The materials' parameters change the masses, so they belong to the key.
        if let serde_yaml::Value::Mapping(m) = &mut v {
            for (slot, mat) in [("fluid_eos", &self.fluid), ("metal_eos", &self.metal)] {
                m.insert(
                    slot.into(),
                    serde_yaml::Value::String(format!("{:?}", mat.eos)),
                );
            }
        }
        v
    }
    fn inputs(&self) -> Vec<String> {
        vec![]
    }
    fn run(&self, ctx: &StageContext) -> Result<(), String> {
        in_dimension!(self.params.dims, self, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(dims: u8, n: u32, phi: f64) -> GeometryParams {
        GeometryParams {
            dims,
            diameter: 1e-6,
            particles_per_diameter: n,
            fluid_length: 2e-6,
            suspension_length: 12e-6,
            cross_section: 4e-6,
            phi,
            seed: 7,
            fluid: "water".into(),
            metal: "gold".into(),
            initial: None,
            window: None,
        }
    }

    fn realised<const D: usize>(g: &GeometryParams) -> (usize, f64) {
        let c = place_inclusions::<D>(g, g.seed).unwrap();
        let (_, phi) = build_scene::<D>(g, &Material::water(), &Material::gold(), &c).unwrap();
        (c.len(), phi)
    }

    #[test]
    fn inclusions_do_not_overlap_and_stay_in_the_suspension() {
        let g = params(3, 6, 0.3);
        let c = place_inclusions::<3>(&g, 7).unwrap();
        assert!(!c.is_empty());
        for (i, a) in c.iter().enumerate() {
            assert!(a[0] >= 0.5e-6 && a[0] <= 11.5e-6);
            for b in &c[i + 1..] {
                let mut d = a - b;
                for k in 1..3 {
                    d[k] -= 4e-6 * (d[k] / 4e-6).round();
                }
                assert!(d.norm() >= 1e-6 * (1.0 - 1e-12));
            }
        }
    }

    #[test]
    fn realised_volume_fraction_follows_the_request() {
        // Long enough that one inclusion more or less moves phi by under 0.003.
        for (dims, n, length) in [
            (1u8, 15u32, 400e-6),
            (2, 15, 100e-6),
            (3, 15, 12e-6),
            (3, 10, 12e-6),
        ] {
            let g = GeometryParams {
                suspension_length: length,
                ..params(dims, n, 0.3)
            };
            let (count, phi) = match dims {
                1 => realised::<1>(&g),
                2 => realised::<2>(&g),
                _ => realised::<3>(&g),
            };
            println!("{dims}D, {n} per D: {count} inclusions, realised phi {phi:.4}");
            assert!((phi - 0.3).abs() < 0.01, "{dims}D n={n}: phi {phi}");
        }
    }

    #[test]
    fn unreachable_volume_fraction_is_an_error() {
        let e = place_inclusions::<3>(&params(3, 6, 0.38), 7).unwrap_err();
        assert!(e.contains("not reachable"), "{e}");
    }

    /// phi = 1: every node of the suspension region is metal at its reference density,
    /// every other node fluid, with no inclusion placed.
    #[test]
    fn a_slab_fills_the_suspension_region_with_metal() {
        let g = params(1, 10, 1.0);
        assert!(g.is_slab() && !g.has_inclusions());
        let (state, phi) =
            build_scene::<1>(&g, &Material::water(), &Material::gold(), &[]).unwrap();
        assert_eq!(phi, 1.0);
        let p = &state.particles;
        for i in 0..p.len() {
            let metal = p.x[i][0] > 0.0;
            assert_eq!(p.material[i], metal as u8, "x {}", p.x[i][0]);
            assert_eq!(p.rho[i], if metal { 19320.0 } else { 1000.0 });
        }
    }

    /// geometry.initial: each region gets its own density and the energy of its pressure.
    #[test]
    fn a_shock_tube_fills_each_region_at_its_state() {
        use crate::config::{InitialStates, RegionState};
        let g = GeometryParams {
            phi: 0.0,
            initial: Some(InitialStates {
                fluid: RegionState { rho: 1.0, p: 1.0 },
                suspension: RegionState { rho: 0.125, p: 0.1 },
            }),
            ..params(1, 10, 0.0)
        };
        let gas = Material::ideal_gas("gas", 1.4);
        let (state, phi) = build_scene::<1>(&g, &gas, &gas, &[]).unwrap();
        assert_eq!(phi, 0.0);
        let p = &state.particles;
        for i in 0..p.len() {
            let (rho, pressure) = if p.x[i][0] < 0.0 {
                (1.0, 1.0)
            } else {
                (0.125, 0.1)
            };
            assert_eq!(p.rho[i], rho);
            let got = gas.eos.state(p.rho[i], p.internal_energy(i)).unwrap().p;
            assert!((got - pressure).abs() < 1e-15, "P {got}");
            assert_eq!(p.v[i][0], 0.0);
        }
    }
}
