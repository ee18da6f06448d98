//! A cached particle file as VTK for ParaView, read from the artifact alone: the state
//! of geometry or relax as one `.vtu`, the snapshots of impact as one `.vtu` each plus a
//! `.pvd` that lists them with their times. Each particle carries what the state holds
//! (density, velocity, specific internal energy, mass, material) and what a user colours
//! by that the state does not hold but its EOS gives (pressure, sound speed), computed
//! here as the solver computes them, from (rho, e).

use crate::io::particle_states::{read_snapshot, read_state, snapshot_times};
use crate::io::schema::{self, VarSpec};
use crate::io::vtk_xml::{ParticleSet, PointArray, Values, write_pvd, write_vtu};
use crate::sph::particles::{Materials, State};
use std::path::{Path, PathBuf};

/// What the particle file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One state (geometry, relax): `state.vtu`.
    State,
    /// Snapshots on a `snapshot` dimension (impact): `snapshot_NNN.vtu` and
    /// `snapshots.pvd`.
    Snapshots,
}

/// Pressure from the EOS.
const PRESSURE: VarSpec<'static> = VarSpec {
    name: "pressure",
    units: "Pa",
    long_name: "pressure from the EOS at (density, specific internal energy)",
};
/// Sound speed from the EOS.
const SOUND_SPEED: VarSpec<'static> = VarSpec {
    name: "sound_speed",
    units: "m s-1",
    long_name: "sound speed from the EOS at (density, specific internal energy)",
};
/// Specific internal energy e = E - |v|^2 / 2.
const INTERNAL_ENERGY: VarSpec<'static> = VarSpec {
    name: "specific_internal_energy",
    units: "J kg-1",
    long_name: "specific internal energy (total minus kinetic)",
};

/// A scalar array named as the NetCDF variable it comes from, with its unit.
fn scalars(spec: &VarSpec, units: &str, data: Vec<f64>) -> PointArray {
    PointArray {
        name: spec.name.to_string(),
        units: units.to_string(),
        values: Values::Float64 {
            components: 1,
            data,
        },
    }
}

/// A D-vector padded with zeros to 3 components.
fn pad<const D: usize>(v: &crate::sph::Vector<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    out[..D].copy_from_slice(v.as_slice());
    out
}

/// The VTK particle set of `state`: points padded to 3D, then density, pressure,
/// velocity, specific internal energy, sound speed, mass and material (the field data's
/// `material_<name>` says which id is which material). An EOS that has no state at a particle's (rho, e) is an error
/// naming the particle: a stored state always has one, so it means a corrupt file or
/// the wrong materials.
pub fn particle_set<const D: usize>(
    state: &State<D>,
    materials: &Materials,
    comment: &str,
) -> Result<ParticleSet, String> {
    let p = &state.particles;
    let n = p.len();
    let (mut pressure, mut sound, mut energy) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for i in 0..n {
        let m = materials.get(p.material[i]);
        let e = p.internal_energy(i);
        let s = m.eos.state(p.rho[i], e).map_err(|err| {
            format!(
                "particle {i} ({}) at t = {:e} s: rho {} kg/m3, e {e} J/kg: {err:?}",
                m.name, state.t, p.rho[i]
            )
        })?;
        pressure.push(s.p);
        sound.push(s.c);
        energy.push(e);
    }
    // Mass is per unit area in 1D and per unit length in 2D.
    let mass_units = ["kg m-2", "kg m-1", "kg"][D - 1];
    let ids: Vec<(String, i32)> = (0..)
        .zip(&materials.0)
        .map(|(k, m)| (format!("material_{}", m.name), k))
        .collect();
    Ok(ParticleSet {
        time: state.t,
        points: p.x.iter().map(pad).collect(),
        arrays: vec![
            scalars(&schema::DENSITY, schema::DENSITY.units, p.rho.clone()),
            scalars(&PRESSURE, PRESSURE.units, pressure),
            PointArray {
                name: schema::VELOCITY.name.to_string(),
                units: schema::VELOCITY.units.to_string(),
                values: Values::Float64 {
                    components: 3,
                    data: p.v.iter().flat_map(pad).collect(),
                },
            },
            scalars(&INTERNAL_ENERGY, INTERNAL_ENERGY.units, energy),
            scalars(&SOUND_SPEED, SOUND_SPEED.units, sound),
            scalars(&schema::MASS, mass_units, p.m.clone()),
            PointArray {
                name: schema::MATERIAL.name.to_string(),
                units: String::new(),
                values: Values::Int32(p.material.iter().map(|&m| i32::from(m)).collect()),
            },
        ],
        ids,
        comment: comment.to_string(),
    })
}

/// Write the particles of `input` (a stage output of `layout`, `D`-dimensional) into
/// `out` (created if need be); the files written, the `.pvd` last. `provenance` heads
/// each file's comment (program, stage, key).
pub fn export<const D: usize>(
    input: &Path,
    layout: Layout,
    materials: &Materials,
    out: &Path,
    provenance: &str,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    match layout {
        Layout::State => {
            let state: State<D> = read_state(input)?;
            let path = out.join("state.vtu");
            let comment = format!("{provenance}; t = {:e} s", state.t);
            write_vtu(&path, &particle_set(&state, materials, &comment)?)?;
            Ok(vec![path])
        }
        Layout::Snapshots => {
            let times = snapshot_times(input)?;
            let names: Vec<String> = (0..times.len())
                .map(|k| format!("snapshot_{k:03}.vtu"))
                .collect();
            let mut written = vec![];
            for (k, name) in names.iter().enumerate() {
                let state: State<D> = read_snapshot(input, k)?;
                let comment = format!("{provenance}; snapshot {k}, t = {:e} s", state.t);
                let path = out.join(name);
                write_vtu(&path, &particle_set(&state, materials, &comment)?)?;
                written.push(path);
            }
            let pvd = out.join("snapshots.pvd");
            let entries: Vec<(f64, &str)> = times
                .iter()
                .zip(&names)
                .map(|(&t, n)| (t, n.as_str()))
                .collect();
            write_pvd(&pvd, &entries)?;
            written.push(pvd);
            Ok(written)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::particle_states::write_snapshots;
    use crate::physics::material::Material;
    use crate::sph::Vector;
    use crate::sph::particles::Particles;

    fn materials() -> Materials {
        Materials(vec![Material::water(), Material::gold()])
    }

    /// Two particles in 2D, one of each material, the water compressed and moving.
    fn state(t: f64) -> State<2> {
        let mut p = Particles::<2>::default();
        p.push(
            Vector::<2>::new(1e-7, 2e-7),
            Vector::<2>::new(-1500.0, 3.0),
            1e-9,
            1300.0,
            5e5,
            0,
        );
        p.push(
            Vector::<2>::new(3e-7, 0.0),
            Vector::<2>::zeros(),
            2e-8,
            19320.0,
            0.0,
            1,
        );
        State {
            particles: p,
            t,
            step: 0,
        }
    }

    #[test]
    fn particle_set_pads_to_3d_and_takes_pressure_from_the_eos() {
        let s = state(1e-10);
        let m = materials();
        let set = particle_set(&s, &m, "c").unwrap();
        assert_eq!(set.points, [[1e-7, 2e-7, 0.0], [3e-7, 0.0, 0.0]]);
        let get = |name: &str| {
            set.arrays
                .iter()
                .find(|a| a.name == name)
                .unwrap_or_else(|| panic!("no {name}"))
                .values
                .clone()
        };
        let eos = m
            .get(0)
            .eos
            .state(1300.0, s.particles.internal_energy(0))
            .unwrap();
        match get("pressure") {
            Values::Float64 { data, .. } => {
                assert_eq!(data[0], eos.p);
                assert!(eos.p > 1e8, "compressed water: {}", eos.p);
                assert_eq!(data[1], 0.0, "gold at rho0, e = 0");
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(
            get("velocity"),
            Values::Float64 {
                components: 3,
                data: vec![-1500.0, 3.0, 0.0, 0.0, 0.0, 0.0]
            }
        );
        let units = |name: &str| {
            set.arrays
                .iter()
                .find(|a| a.name == name)
                .unwrap()
                .units
                .clone()
        };
        assert_eq!(units("mass"), "kg m-1", "mass per unit length in 2D");
        assert_eq!(units("pressure"), "Pa");
        assert_eq!(
            get("mass"),
            Values::Float64 {
                components: 1,
                data: vec![1e-9, 2e-8]
            }
        );
        assert_eq!(get("material"), Values::Int32(vec![0, 1]));
        assert_eq!(
            set.ids,
            [
                ("material_water".to_string(), 0),
                ("material_gold".to_string(), 1)
            ]
        );
    }

    #[test]
    fn snapshots_export_one_file_each_and_a_pvd_with_their_times() {
        let dir = tempfile::tempdir().unwrap();
        let nc = dir.path().join("impact.nc");
        let times = [2e-10, 4e-10, 6.5e-10];
        let snaps: Vec<State<2>> = times.iter().map(|&t| state(t)).collect();
        write_snapshots(
            &nc,
            snaps.len(),
            |k| Ok(snaps[k].clone()),
            &["water", "gold"],
            &[],
            &[],
        )
        .unwrap();
        let out = dir.path().join("vtk");
        let written = export::<2>(&nc, Layout::Snapshots, &materials(), &out, "p").unwrap();
        let names: Vec<_> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "snapshot_000.vtu",
                "snapshot_001.vtu",
                "snapshot_002.vtu",
                "snapshots.pvd"
            ]
        );
        let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
        for (k, t) in times.iter().enumerate() {
            let want = format!(r#"timestep="{t:e}" group="" part="0" file="{}""#, names[k]);
            assert!(pvd.contains(&want), "{want} not in {pvd}");
            let vtu = std::fs::read(&written[k]).unwrap();
            assert!(
                String::from_utf8_lossy(&vtu[..200])
                    .contains(&format!("<!-- p; snapshot {k}, t = {t:e} s -->"))
            );
        }
        // The wrong dimension is the reader's error, not a garbled file.
        let e = export::<3>(&nc, Layout::Snapshots, &materials(), &out, "p").unwrap_err();
        assert!(e.contains("expected 3D"), "{e}");
    }
}
