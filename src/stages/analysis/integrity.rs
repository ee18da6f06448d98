//! How whole the inclusions still are in a snapshot: a relaxation length read where a
//! deformed sphere is a sheet or a filament one or two particles thick is limited by
//! the resolution, not by the physics, and the analysis must be able to say so. Three
//! measures over the metal particles of a region (ahead of or behind the front):
//!
//! - the metal share of their neighbours within a radius (a whole sphere of a few
//!   particles per D has about half; an interior particle of a one-particle sheet on a
//!   cubic lattice 4/9 at 1.5 spacings, of a filament 1/9);
//! - the share of them with at most a few metal neighbours (nearly isolated);
//! - the number of fragments each inclusion has become: connected groups of its
//!   particles, two of them joined when they are closer than the radius.
//!
//! Each metal particle belongs to the inclusion it was placed in ([`owners`]);
//! particles keep their index through a run, so that holds at every snapshot.

use crate::sph::Vector;
use crate::sph::cell_grid::CellGrid;
use crate::sph::domain::Domain;

/// No inclusion: a fluid particle.
pub const NO_INCLUSION: u32 = u32::MAX;

/// The measures over the metal particles of one region.
#[derive(Clone, Debug, PartialEq)]
pub struct Integrity {
    /// Metal particles counted.
    pub metal: usize,
    /// Mean over them of the metal share of their neighbours within the radius (NaN
    /// with none).
    pub metal_share: f64,
    /// Share of them with at most `few` metal neighbours.
    pub isolated: f64,
    /// Share of them with no fluid neighbour (and at least one neighbour): the gold
    /// more than the radius from the fluid.
    pub interior: f64,
    /// Inclusions with particles in the region.
    pub inclusions: usize,
    /// Mean number of fragments those inclusions form within the region.
    pub fragments: f64,
}

/// The inclusion of each of `n` particles, from the members of each inclusion
/// ([`super::inclusions::Membership`]); [`NO_INCLUSION`] for the fluid.
pub fn owners(members: &[Vec<usize>], n: usize) -> Vec<u32> {
    let mut owner = vec![NO_INCLUSION; n];
    for (k, m) in members.iter().enumerate() {
        for &i in m {
            owner[i] = k as u32;
        }
    }
    owner
}

impl Integrity {
    /// Nothing measured: no metal particle in the region.
    pub fn none() -> Self {
        Self {
            metal: 0,
            metal_share: f64::NAN,
            isolated: f64::NAN,
            interior: f64::NAN,
            inclusions: 0,
            fragments: f64::NAN,
        }
    }
}

/// Union-find root of `i`, with path halving.
fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The measures over the particles with `in_region[i]` of a snapshot: positions `x`,
/// inclusion `owner` ([`owners`]), neighbours within `radius` (m); a particle with at
/// most `few` metal neighbours counts as isolated.
pub fn measure<const D: usize>(
    x: &[Vector<D>],
    owner: &[u32],
    in_region: &[bool],
    radius: f64,
    few: usize,
    domain: &Domain<D>,
) -> Result<Integrity, String> {
    let n = x.len();
    let mut grid = CellGrid::<D>::default();
    grid.build(x, radius, radius, domain)?;
    let is_metal = |i: usize| owner[i] != NO_INCLUSION;
    let (mut all, mut metal) = (vec![0usize; n], vec![0usize; n]);
    let mut parent: Vec<usize> = (0..n).collect();
    let r2 = radius * radius;
    for i in 0..n {
        grid.for_each_candidate_above(i, x, radius, |j, d| {
            if d.norm_squared() >= r2 {
                return;
            }
            all[i] += 1;
            all[j] += 1;
            if is_metal(j) {
                metal[i] += 1;
            }
            if is_metal(i) {
                metal[j] += 1;
            }
            // Fragments: links inside one inclusion, both ends in the region.
            if is_metal(i) && owner[i] == owner[j] && in_region[i] && in_region[j] {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                if a != b {
                    parent[a.max(b)] = a.min(b);
                }
            }
        });
    }
    let counted: Vec<usize> = (0..n).filter(|&i| is_metal(i) && in_region[i]).collect();
    if counted.is_empty() {
        return Ok(Integrity::none());
    }
    let share: f64 = counted
        .iter()
        .map(|&i| {
            if all[i] == 0 {
                0.0
            } else {
                metal[i] as f64 / all[i] as f64
            }
        })
        .sum();
    let isolated = counted.iter().filter(|&&i| metal[i] <= few).count();
    let interior = counted
        .iter()
        .filter(|&&i| all[i] > 0 && metal[i] == all[i])
        .count();
    let mut groups: Vec<(u32, usize)> = counted
        .iter()
        .map(|&i| (owner[i], root(&mut parent, i)))
        .collect();
    groups.sort_unstable();
    groups.dedup();
    let mut inclusions: Vec<u32> = groups.iter().map(|g| g.0).collect();
    inclusions.dedup();
    let m = counted.len() as f64;
    Ok(Integrity {
        metal: counted.len(),
        metal_share: share / m,
        isolated: isolated as f64 / m,
        interior: interior as f64 / m,
        inclusions: inclusions.len(),
        fragments: groups.len() as f64 / inclusions.len() as f64,
    })
}

/// Below this share of interior gold behind the front (metal particles with no fluid
/// within the neighbour radius, [`Integrity::interior`]) a relaxation length is
/// resolution-limited: almost all of the gold lies within 1.5 lattice spacings of the
/// water, so the deformed spheres are sheets and filaments at most two particles thick
/// (a flat sheet two layers thick has no interior particle; an intact sphere at 5
/// particles per D has about a tenth of its particles inside, at 15 per D half), and
/// how the water flows past them is set by the lattice more than by their shape.
pub const RESOLVED_INTERIOR: f64 = 0.05;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::domain::Axis;

    /// A cubic lattice of spacing 1, `n` nodes a side, periodic (so every node has the
    /// same 18 neighbours within 1.5).
    fn lattice(n: usize) -> (Vec<Vector<3>>, Domain<3>) {
        let mut x = vec![];
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    x.push(Vector::<3>::new(i as f64, j as f64, k as f64));
                }
            }
        }
        let axis = Axis::Periodic {
            lo: -0.5,
            length: n as f64,
        };
        (x, Domain { axes: [axis; 3] })
    }

    fn run(x: &[Vector<3>], owner: &[u32], domain: &Domain<3>) -> Integrity {
        measure(x, owner, &vec![true; x.len()], 1.5, 2, domain).unwrap()
    }

    #[test]
    fn all_metal_is_whole() {
        let (x, d) = lattice(8);
        let r = run(&x, &vec![0; x.len()], &d);
        assert_eq!(r.metal, 512);
        assert_eq!((r.metal_share, r.isolated, r.fragments), (1.0, 0.0, 1.0));
    }

    /// One plane of metal: 8 of a node's 18 neighbours within 1.5 lie in its plane.
    #[test]
    fn a_sheet_one_particle_thick_has_four_ninths() {
        let (x, d) = lattice(8);
        let owner: Vec<u32> = x
            .iter()
            .map(|p| if p[0] == 3.0 { 0 } else { NO_INCLUSION })
            .collect();
        let r = run(&x, &owner, &d);
        assert_eq!(r.metal, 64);
        assert!((r.metal_share - 4.0 / 9.0).abs() < 1e-12, "{r:?}");
        assert_eq!((r.isolated, r.fragments), (0.0, 1.0));
    }

    /// Slabs 1 to 4 layers thick on the periodic lattice: only their layers with metal
    /// on both sides are interior, none for one or two layers.
    #[test]
    fn interior_counts_the_layers_with_metal_on_both_sides() {
        let (x, d) = lattice(10);
        for n in 1..=4_usize {
            let owner: Vec<u32> = x
                .iter()
                .map(|p| {
                    if p[0] >= 3.0 && p[0] < 3.0 + n as f64 {
                        0
                    } else {
                        NO_INCLUSION
                    }
                })
                .collect();
            let r = run(&x, &owner, &d);
            let expected = n.saturating_sub(2) as f64 / n as f64;
            assert!((r.interior - expected).abs() < 1e-12, "{n} layers: {r:?}");
        }
    }

    /// One line of metal: 2 of 18 neighbours; each particle has 2 metal neighbours, so
    /// with `few` = 2 all are isolated.
    #[test]
    fn a_filament_has_one_ninth_and_is_isolated() {
        let (x, d) = lattice(8);
        let owner: Vec<u32> = x
            .iter()
            .map(|p| {
                if p[1] == 2.0 && p[2] == 5.0 {
                    7
                } else {
                    NO_INCLUSION
                }
            })
            .collect();
        let r = run(&x, &owner, &d);
        assert_eq!(r.metal, 8);
        assert!((r.metal_share - 1.0 / 9.0).abs() < 1e-12, "{r:?}");
        assert_eq!((r.isolated, r.inclusions, r.fragments), (1.0, 1, 1.0));
    }

    /// One inclusion in two blobs far apart is two fragments; a second, whole one is
    /// one: 1.5 fragments an inclusion. The region can leave a blob out.
    #[test]
    fn fragments_are_the_connected_groups_of_each_inclusion() {
        let (x, d) = lattice(10);
        let blob = |p: &Vector<3>, c: [f64; 3]| (0..3).all(|k| (p[k] - c[k]).abs() <= 1.0);
        let owner: Vec<u32> = x
            .iter()
            .map(|p| {
                if blob(p, [2.0, 2.0, 2.0]) || blob(p, [6.0, 6.0, 2.0]) {
                    0
                } else if blob(p, [2.0, 6.0, 7.0]) {
                    1
                } else {
                    NO_INCLUSION
                }
            })
            .collect();
        let r = run(&x, &owner, &d);
        assert_eq!((r.metal, r.inclusions, r.fragments), (81, 2, 1.5));
        let left: Vec<bool> = x.iter().map(|p| p[0] < 4.0).collect();
        let r = measure(&x, &owner, &left, 1.5, 2, &d).unwrap();
        assert_eq!((r.metal, r.inclusions, r.fragments), (54, 2, 1.0));
    }

    /// On jittered points with random owners, the cell-list counts equal a brute-force
    /// loop over all pairs (minimum image).
    #[test]
    fn the_counts_are_those_of_all_pairs() {
        let (mut x, d) = lattice(7);
        let mut u = crate::test_random::uniform(11);
        for p in &mut x {
            for k in 0..3 {
                p[k] += 0.4 * (u() - 0.5);
            }
        }
        let owner: Vec<u32> = x
            .iter()
            .map(|_| {
                if u() < 0.4 {
                    (u() * 3.0) as u32
                } else {
                    NO_INCLUSION
                }
            })
            .collect();
        let region: Vec<bool> = x.iter().map(|p| p[0] < 4.0).collect();
        let r = measure(&x, &owner, &region, 1.5, 3, &d).unwrap();
        let image = |a: f64| a - 7.0 * (a / 7.0).round();
        let (mut share, mut isolated, mut counted) = (0.0, 0, 0);
        for i in 0..x.len() {
            if owner[i] == NO_INCLUSION || !region[i] {
                continue;
            }
            let near: Vec<usize> = (0..x.len())
                .filter(|&j| {
                    j != i
                        && (0..3)
                            .map(|k| image(x[j][k] - x[i][k]).powi(2))
                            .sum::<f64>()
                            < 2.25
                })
                .collect();
            let metal = near.iter().filter(|&&j| owner[j] != NO_INCLUSION).count();
            share += metal as f64 / near.len() as f64;
            isolated += usize::from(metal <= 3);
            counted += 1;
        }
        assert_eq!(r.metal, counted);
        assert!(
            (r.metal_share - share / counted as f64).abs() < 1e-12,
            "{r:?}"
        );
        assert!(
            (r.isolated - isolated as f64 / counted as f64).abs() < 1e-12,
            "{r:?}"
        );
    }
}
