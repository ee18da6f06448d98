//! Everything one right-hand-side evaluation needs about particles and their
//! neighbours, derived from the state at each evaluation (the neighbour lists kept
//! from an earlier build while they provably hold): a compact view of each point
//! (real particles first, then wall ghosts) with its derived pressure, sound speed and
//! size, the cell grid over those points, and, for second-order schemes, the corrected
//! gradients. Building the views is also where the state guards run.
//!
//! The rooms: [`points`] (derived state and ghosts), [`traversal`] (the order pairs
//! are visited in: lists, chunks, batches), [`passes`] (the normalisers and gradients
//! of second order); this file builds and refreshes the whole.

mod passes;
mod points;
mod traversal;

pub use passes::Gradient;
pub use points::{Point, check_state};
pub(crate) use traversal::OpenSums;
pub use traversal::{Ends, PairVisitor};

use rayon::prelude::*;

use super::boundary::{Ghost, WallPlane, mirror_ghosts, wall_planes};
use super::cell_grid::CellGrid;
use super::consistency::Symmetric;
use super::domain::Domain;
use super::forward_lists::ForwardLists;
use super::guard::{Failure, ParticleFailure, first_failure};
use super::particles::{Materials, Particles};
use super::wide::{wide_or_portable, wide_vectors};
use super::{CHUNK, Vector};
use crate::physics::kernel::WendlandC2;
use crate::physics::riemann::Vertex;
use points::derive;

/// Extra reach of the neighbour lists and ghosts, as a fraction of the support, so a
/// build's lists hold over the evaluations that follow it until the particles have
/// moved this far relative to each other ([`Neighbourhood::refresh`]). A larger skin
/// means fewer builds and longer lists; it changes no result.
pub const SKIN: f64 = 0.15;

/// Empty `v` with room for `needed` items and not much more: a buffer grown by doubling
/// (or left from a larger build) would hold up to twice what the lists need. The old
/// buffer is freed before the new one is taken, so the two never coexist.
fn clear_to_fit<T>(v: &mut Vec<T>, needed: usize) {
    v.clear();
    if v.capacity() < needed || v.capacity() > needed + needed / 4 {
        *v = Vec::new();
        v.reserve_exact(needed);
    }
}

/// Particles per pair chunk for n real particles: large, so few pairs cross a chunk
/// boundary (those are visited by both chunks), yet at least eight chunks where n
/// allows, for the threads. A function of n alone, so the chunking (and every sum)
/// is the same for any thread count.
pub fn pair_chunk(n: usize) -> usize {
    (n / 8).clamp(CHUNK, 16 * CHUNK)
}

/// The smoothing length as a multiple of the particle size: h_ij = eta (d_i + d_j) / 2.
/// 1 is the seed's h = d; more neighbours (eta 1.3: about 2.2x the pairs in 3D) keep a
/// lattice compressed along one axis from rearranging sideways, which at eta = 1
/// grows from round-off within a few ns behind a strong shock (tests/smoothing.rs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Smoothing(pub f64);

impl Default for Smoothing {
    fn default() -> Self {
        Self(1.0)
    }
}

/// How far the points moved between two evaluations, as [`Neighbourhood::refresh`]
/// needs it: the box of their displacements, the largest deviation from one reference
/// displacement, the largest growth of a size, and the largest change of each wall gap.
#[derive(Clone, Copy, Debug)]
struct Moves<const D: usize> {
    lo: Vector<D>,
    hi: Vector<D>,
    from_reference: f64,
    grow: f64,
    gap: [f64; 2],
}

impl<const D: usize> Moves<D> {
    fn none() -> Self {
        Self {
            lo: Vector::repeat(f64::INFINITY),
            hi: Vector::repeat(f64::NEG_INFINITY),
            from_reference: 0.0,
            grow: f64::NEG_INFINITY,
            gap: [0.0; 2],
        }
    }

    fn add(&mut self, moved: Vector<D>, reference: Vector<D>) {
        self.lo = self.lo.inf(&moved);
        self.hi = self.hi.sup(&moved);
        let deviation = (moved - reference).norm();
        // A displacement that is not a number must not pass for no move.
        self.from_reference = if deviation.is_finite() {
            self.from_reference.max(deviation)
        } else {
            f64::INFINITY
        };
    }

    fn join(&self, other: &Self) -> Self {
        Self {
            lo: self.lo.inf(&other.lo),
            hi: self.hi.sup(&other.hi),
            from_reference: self.from_reference.max(other.from_reference),
            grow: self.grow.max(other.grow),
            gap: [self.gap[0].max(other.gap[0]), self.gap[1].max(other.gap[1])],
        }
    }

    /// The most any two points can have come closer: twice the largest deviation
    /// from a common displacement, either the reference's or the box's centre (half
    /// the box's diagonal from every displacement in it).
    fn closing(&self) -> f64 {
        if self.from_reference == f64::INFINITY {
            return f64::INFINITY;
        }
        if self.hi[0] < self.lo[0] {
            return 0.0;
        }
        (2.0 * self.from_reference).min((self.hi - self.lo).norm())
    }
}

/// Views, ghosts, grid and gradients of one evaluation.
#[derive(Debug, Default)]
pub struct Neighbourhood<const D: usize> {
    /// h / d of every pair.
    pub smoothing: Smoothing,
    /// Real particles (0..n_real) then ghosts.
    pub points: Vec<Point<D>>,
    /// The ghosts, in the order of `points[n_real..]`.
    pub ghosts: Vec<Ghost>,
    /// Number of real particles.
    pub n_real: usize,
    /// Wall planes at this evaluation's time.
    pub planes: Vec<WallPlane>,
    /// Cell lists over `points`.
    pub grid: CellGrid<D>,
    /// Largest kernel support of any pair, m.
    pub max_support: f64,
    /// Ghost reach and list radius factor at the last full build: lists hold every pair
    /// within (1 + SKIN) of its support, ghosts every particle within `reach` of a wall.
    reach: f64,
    /// Slack of the lists at the last full build, m: SKIN alpha d_min.
    list_slack: f64,
    /// How much of the slack the evaluations since the last full build have used up
    /// (m): the sum, over them, of the most any two points' separation can have
    /// changed, plus alpha times the growth of the largest size.
    slack_used: f64,
    /// Per wall plane, the sum over the same evaluations of the most any particle's
    /// gap to it can have changed, m.
    gap_used: [f64; 2],
    /// Per-point gradients (empty unless requested).
    pub gradients: Vec<Gradient<D>>,
    /// Forward neighbour lists (only j > i, so each pair is listed once; ghosts come
    /// after every real particle, so a wall pair is always listed).
    lists: ForwardLists,
    /// Particles per pair chunk ([`pair_chunk`]).
    pub pair_chunk: usize,
    /// How far ahead (j - i) the farthest real neighbour in any forward list lies.
    reach_ahead: usize,
    /// Per pair chunk, ascending: the particles of earlier chunks whose forward lists
    /// may reach into it (its halo).
    halo: Vec<Vec<u32>>,
    /// Per-point consistency tensor B_i (empty unless requested).
    pub normalisers: Vec<Symmetric<D>>,
}

impl<const D: usize> Neighbourhood<D> {
    /// Rebuild views, ghosts and grid from `parts` at time t.
    pub fn build(
        &mut self,
        parts: &Particles<D>,
        materials: &Materials,
        domain: &Domain<D>,
        t: f64,
    ) -> Result<(), ParticleFailure> {
        // Until this build is through, nothing may be kept from it.
        self.slack_used = f64::INFINITY;
        self.planes = wall_planes(domain, t);
        let n = parts.len();
        self.n_real = n;
        // Room for the ghosts too (as many as last time, and some), so pushing them
        // does not double the buffer.
        clear_to_fit(
            &mut self.points,
            n + self.ghosts.len() + self.ghosts.len() / 8,
        );
        let planes = &self.planes;
        let eta = self.smoothing.0;
        let fail = {
            // Fill in fixed chunks; each chunk reports its own first failure.
            self.points.resize(
                n,
                Point {
                    x: Vector::zeros(),
                    v: Vector::zeros(),
                    rho: 0.0,
                    vol: 0.0,
                    p: 0.0,
                    c: 0.0,
                    b: 0.0,
                    d: 0.0,
                    vertex: Vertex::default(),
                },
            );
            self.points
                .par_chunks_mut(CHUNK)
                .enumerate()
                .map(|(c, chunk)| {
                    for (k, slot) in chunk.iter_mut().enumerate() {
                        let i = c * CHUNK + k;
                        match derive(parts, materials, planes, i, eta) {
                            Ok(p) => *slot = p,
                            Err(f) => return Some((i, f)),
                        }
                    }
                    None
                })
                .reduce(|| None, first_failure)
        };
        if let Some(f) = fail {
            return Err(f);
        }
        let d_max = self.points.iter().fold(0.0f64, |m, p| m.max(p.d));
        let d_min = self.points.iter().fold(f64::INFINITY, |m, p| m.min(p.d));
        self.max_support = WendlandC2::<D>::support(d_max);
        self.reach = (1.0 + SKIN) * self.max_support;
        self.list_slack = SKIN * WendlandC2::<D>::support(d_min);

        mirror_ghosts(&parts.x, &self.planes, self.reach, &mut self.ghosts);
        self.points.reserve_exact(self.ghosts.len());
        for k in 0..self.ghosts.len() {
            let ghost = self.ghost_point(&self.ghosts[k]);
            self.points.push(ghost);
        }
        let (support, reach) = if self.reach > 0.0 {
            (self.max_support, self.reach)
        } else {
            (1.0, 1.0)
        };
        self.grid
            .build(&self.points, support, reach, domain)
            .map_err(|msg| (0, Failure::Neighbours(msg)))?;
        self.build_lists();
        self.slack_used = 0.0;
        self.gap_used = [0.0; 2];
        Ok(())
    }

    /// Re-derive the points of `parts` at time t, keeping the ghost set and the
    /// neighbour lists of the last full build while they still hold every pair: no pair
    /// outside the lists can have closed to within its support, and no particle without
    /// a ghost can have come within a support of its wall, over all the evaluations
    /// since that build. Otherwise rebuild. Returns whether the lists were kept.
    ///
    /// Every pass visits the pairs within support alone, in index order, so what it
    /// sums is the same whichever build the lists come from: keeping them changes no
    /// result, and a resumed run (which starts with a build) repeats an uninterrupted
    /// one bit for bit.
    pub fn refresh(
        &mut self,
        parts: &Particles<D>,
        materials: &Materials,
        domain: &Domain<D>,
        t: f64,
    ) -> Result<bool, ParticleFailure> {
        let n = parts.len();
        let planes = wall_planes(domain, t);
        let same_walls = planes.len() == self.planes.len()
            && planes
                .iter()
                .zip(&self.planes)
                .all(|(a, b)| a.axis == b.axis && a.side == b.side);
        if n != self.n_real || n == 0 || self.lists.len() != n || !same_walls {
            self.build(parts, materials, domain, t)?;
            return Ok(false);
        }
        let old_planes = std::mem::replace(&mut self.planes, planes);
        let grid = &self.grid;
        let reference = grid.displacement(&self.points[0].x, &parts.x[0]);
        let planes = &self.planes;
        let eta = self.smoothing.0;
        let wall_shift: Vec<f64> = old_planes
            .iter()
            .zip(planes.iter())
            .map(|(o, p)| p.x - o.x)
            .collect();
        let (fail, mut moves) = self.points[..n]
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut m = Moves::<D>::none();
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let i = c * CHUNK + k;
                    match derive(parts, materials, planes, i, eta) {
                        Ok(p) => {
                            // Across a periodic boundary the wrap is no move.
                            let moved = grid.displacement(&slot.x, &p.x);
                            m.add(moved, reference);
                            m.grow = m.grow.max(p.d - slot.d);
                            for (w, plane) in planes.iter().enumerate() {
                                let change = (moved[plane.axis] - wall_shift[w]).abs();
                                m.gap[w] = m.gap[w].max(change);
                            }
                            *slot = p;
                        }
                        Err(f) => return (Some((i, f)), m),
                    }
                }
                (None, m)
            })
            .reduce(
                || (None, Moves::none()),
                |a, b| (first_failure(a.0, b.0), a.1.join(&b.1)),
            );
        if let Some(f) = fail {
            // Some points are derived, some not: the next evaluation builds afresh.
            self.slack_used = f64::INFINITY;
            return Err(f);
        }
        for k in 0..self.ghosts.len() {
            let new = self.ghost_point(&self.ghosts[k]);
            moves.add(
                self.grid.displacement(&self.points[n + k].x, &new.x),
                reference,
            );
            self.points[n + k] = new;
        }
        let d_max = self.points[..n].iter().fold(0.0f64, |m, p| m.max(p.d));
        let new_support = WendlandC2::<D>::support(d_max);
        let slack_used =
            self.slack_used + moves.closing() + WendlandC2::<D>::ALPHA * moves.grow.max(0.0);
        let gap_used = [
            self.gap_used[0] + moves.gap[0],
            self.gap_used[1] + moves.gap[1],
        ];
        let ghosts_hold = gap_used
            .iter()
            .take(self.planes.len())
            .all(|&change| self.reach - change >= new_support);
        if slack_used <= self.list_slack && ghosts_hold && new_support <= self.reach {
            self.max_support = new_support;
            self.slack_used = slack_used;
            self.gap_used = gap_used;
            return Ok(true);
        }
        self.build(parts, materials, domain, t)?;
        Ok(false)
    }

    /// Forward neighbour lists of the real particles from one cell scan, so the passes
    /// that follow (moments, gradients, pairs) iterate plain lists, each pair once, in
    /// ascending order; and each pair chunk's halo. The lists are the same for any
    /// thread count.
    fn build_lists(&mut self) {
        let n = self.n_real;
        let mut lists = std::mem::take(&mut self.lists);
        let wide = wide_vectors();
        lists.rebuild(n, |i, out| {
            wide_or_portable!(
                wide,
                self.list_neighbours_wide(i, out),
                self.list_neighbours(i, out)
            )
        });
        self.lists = lists;
        self.pair_chunk = pair_chunk(n);
        let size = self.pair_chunk;
        self.halo.clear();
        self.halo.resize(n.div_ceil(size), Vec::new());
        self.reach_ahead = 0;
        for i in 0..n {
            // The farthest real neighbour: ghosts (j >= n) sort after every real one.
            let far = self.lists.farthest_below(i, n);
            self.reach_ahead = self.reach_ahead.max(far - i);
            for halo in &mut self.halo[i / size + 1..=far / size] {
                halo.push(i as u32);
            }
        }
    }

    /// [`Self::list_neighbours`] compiled for AVX2 ([`super::wide`]): the same list.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
    fn list_neighbours_wide(&self, i: usize, out: &mut Vec<u32>) {
        self.list_neighbours(i, out)
    }

    /// Push particle i's forward neighbours within the list radius onto `out`.
    #[inline(always)]
    fn list_neighbours(&self, i: usize, out: &mut Vec<u32>) {
        self.scan_neighbours(i, |j, _, _, _| out.push(j as u32))
    }

    /// Bytes held by this evaluation's scratch, by part (for the benchmark's
    /// memory table).
    pub fn byte_parts(&self) -> [(&'static str, usize); 5] {
        [
            (
                "points",
                self.points.capacity() * std::mem::size_of::<Point<D>>()
                    + self.ghosts.capacity() * std::mem::size_of::<Ghost>(),
            ),
            (
                "gradients",
                self.gradients.capacity() * std::mem::size_of::<Gradient<D>>(),
            ),
            ("cell grid", self.grid.bytes()),
            (
                "neighbour lists",
                self.lists.bytes() + 4 * self.halo.iter().map(Vec::capacity).sum::<usize>(),
            ),
            (
                "normalisers",
                self.normalisers.capacity() * std::mem::size_of::<Symmetric<D>>(),
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;
    use crate::sph::Matrix;
    use crate::sph::domain::{Axis, Wall};
    use crate::sph::lattice::{Initial, Lattice};

    fn scene(shift: f64) -> (Particles<3>, Materials, Domain<3>) {
        let materials = Materials(vec![Material::water()]);
        let lattice = Lattice::<3> {
            spacing: 1.0,
            lo: Vector::zeros(),
            counts: [12, 5, 5],
        };
        let mut parts = lattice
            .fill(&materials, |x| Initial {
                material: 0,
                rho: 1000.0 + 30.0 * (x[0] * 0.7).sin(),
                p: 0.0,
                v: Vector::<3>::new(-(x[0] * 1.3).cos(), 0.2 * x[1].sin(), 0.0),
            })
            .unwrap();
        for i in 0..parts.len() {
            let v = parts.v[i];
            parts.x[i] += v * shift;
        }
        let per = Axis::Periodic {
            lo: 0.0,
            length: 5.0,
        };
        let domain = Domain {
            axes: [
                Axis::Walls {
                    lo: Some(Wall::fixed(0.0)),
                    hi: Some(Wall {
                        x0: 13.0,
                        velocity: -0.5,
                    }),
                },
                per,
                per,
            ],
        };
        (parts, materials, domain)
    }

    fn neighbour_sets(h: &Neighbourhood<3>) -> Vec<Vec<(u32, u64)>> {
        (0..h.n_real)
            .map(|i| {
                let mut v = vec![];
                // Ghosts are identified by source and side, real points by index.
                h.for_each_forward_neighbour(i, |j, _, r, _| {
                    let id = if j < h.n_real {
                        j as u32
                    } else {
                        let g = h.ghosts[j - h.n_real];
                        (1 << 30) + g.source * 2 + g.side as u32
                    };
                    v.push((id, r.to_bits()));
                });
                v.sort();
                v
            })
            .collect()
    }

    /// After a small move, the kept lists give exactly the neighbours (and distances) a
    /// fresh build finds; after a large one, refresh rebuilds.
    #[test]
    fn refresh_keeps_lists_only_while_they_hold() {
        let (p0, materials, domain) = scene(0.0);
        let mut kept = Neighbourhood::<3>::default();
        kept.build(&p0, &materials, &domain, 0.0).unwrap();
        let (p1, ..) = scene(0.02);
        assert!(kept.refresh(&p1, &materials, &domain, 0.02).unwrap());
        let mut fresh = Neighbourhood::<3>::default();
        fresh.build(&p1, &materials, &domain, 0.02).unwrap();
        assert_eq!(neighbour_sets(&kept), neighbour_sets(&fresh));

        let (p2, ..) = scene(0.5);
        assert!(!kept.refresh(&p2, &materials, &domain, 0.5).unwrap());
        fresh.build(&p2, &materials, &domain, 0.5).unwrap();
        assert_eq!(neighbour_sets(&kept), neighbour_sets(&fresh));
    }

    /// Kept over many small moves, the lists give the neighbours a fresh build finds
    /// after each; the moves add up, so refresh rebuilds once their sum could have
    /// brought an unlisted pair within support, though no single move could.
    #[test]
    fn kept_lists_hold_over_many_moves_and_their_sum_forces_a_rebuild() {
        let (p0, materials, domain) = scene(0.0);
        let mut kept = Neighbourhood::<3>::default();
        kept.build(&p0, &materials, &domain, 0.0).unwrap();
        let mut fresh = Neighbourhood::<3>::default();
        let (mut keeps, mut builds) = (0, 0);
        for k in 1..=40 {
            let t = 0.01 * f64::from(k);
            let (p, ..) = scene(t);
            if kept.refresh(&p, &materials, &domain, t).unwrap() {
                keeps += 1;
            } else {
                builds += 1;
            }
            fresh.build(&p, &materials, &domain, t).unwrap();
            assert_eq!(
                neighbour_sets(&kept),
                neighbour_sets(&fresh),
                "after move {k}"
            );
        }
        assert!(keeps > 2 * builds, "{keeps} kept, {builds} built");
        assert!(builds >= 2, "{keeps} kept, {builds} built");
    }

    /// The pair chunks, halos included, update each end of every pair within support
    /// exactly once: on a scene of four pair chunks between two walls, against the
    /// pairs a brute-force search finds.
    #[test]
    fn pair_chunks_update_each_end_of_each_pair_once() {
        let materials = Materials(vec![Material::water()]);
        let lattice = Lattice::<3> {
            spacing: 1.0,
            lo: Vector::zeros(),
            counts: [56, 15, 15],
        };
        let mut parts = lattice
            .fill(&materials, |x| Initial {
                material: 0,
                rho: 1000.0 + 20.0 * (x[0] * 0.3).sin() + 10.0 * (x[1] * 0.9).cos(),
                p: 0.0,
                v: Vector::zeros(),
            })
            .unwrap();
        for i in 0..parts.len() {
            let x = parts.x[i];
            parts.x[i] += Vector::<3>::new(0.1 * (x[1] * 1.7).sin(), 0.1 * (x[0] * 0.7).cos(), 0.0);
        }
        let per = Axis::Periodic {
            lo: 0.0,
            length: 15.0,
        };
        let domain = Domain {
            axes: [
                Axis::Walls {
                    lo: Some(Wall::fixed(-0.5)),
                    hi: Some(Wall::fixed(56.0)),
                },
                per,
                per,
            ],
        };
        let mut h = Neighbourhood::<3>::default();
        h.build(&parts, &materials, &domain, 0.0).unwrap();
        let n = h.n_real;
        assert!(
            n.div_ceil(h.pair_chunk) >= 3,
            "{n} particles, chunk {}",
            h.pair_chunk
        );
        // Ends updated per (i, j): [low, high].
        let mut seen = std::collections::BTreeMap::<(usize, usize), [u32; 2]>::new();
        let mut out = vec![0u8; n];
        let visits: Vec<Vec<(usize, usize, Ends)>> = h.in_pair_chunks(&mut out, |first, o| {
            let mut v = vec![];
            h.for_each_chunk_pair(first, first + o.len(), |i, j, _, _, _, ends| {
                assert!(i < j);
                if ends.low() {
                    assert!((first..first + o.len()).contains(&i));
                }
                if ends.high() {
                    assert!((first..first + o.len()).contains(&j));
                }
                v.push((i, j, ends));
            });
            v
        });
        for (i, j, ends) in visits.into_iter().flatten() {
            let e = seen.entry((i, j)).or_default();
            e[0] += ends.low() as u32;
            e[1] += ends.high() as u32;
        }
        let mut brute = 0;
        for i in 0..n {
            for j in i + 1..h.points.len() {
                let (pi, pj) = (&h.points[i], &h.points[j]);
                let r = h.grid.displacement(&pi.x, &pj.x).norm();
                if r < WendlandC2::<3>::support(0.5 * (pi.d + pj.d)) {
                    brute += 1;
                    let ends = seen.get(&(i, j)).copied().unwrap_or_default();
                    let want = if j < n { [1, 1] } else { [1, 0] };
                    assert_eq!(ends, want, "pair ({i}, {j})");
                }
            }
        }
        assert_eq!(seen.len(), brute, "visited pairs outside the support");
        assert!(seen.keys().any(|&(_, j)| j >= n), "no wall pairs");
    }

    /// The corrected gradient is exact for linear fields on a jittered lattice, for P and
    /// for every velocity component (interior particles with full neighbourhoods).
    #[test]
    fn corrected_gradients_are_exact_for_linear_fields() {
        let (mut parts, materials, _) = scene(0.0);
        let domain = Domain {
            axes: [Axis::Open; 3],
        };
        let g_p = Vector::<3>::new(3.0e9, -1.0e9, 0.5e9);
        let g_v = Matrix::<3>::new(1.0, 2.0, 0.0, -0.5, 0.3, 0.1, 0.2, 0.0, -0.7);
        let mut s: u64 = 12345;
        for i in 0..parts.len() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let jitter = ((s >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.2;
            parts.x[i] += Vector::<3>::new(jitter, -0.5 * jitter, 0.3 * jitter);
            parts.v[i] = g_v * parts.x[i];
            parts.rho[i] = 1000.0;
        }
        // P = 3e9 x - 1e9 y + 0.5e9 z + 1e10 through the energy at constant density.
        let water = &materials.get(0).eos;
        for i in 0..parts.len() {
            let p = g_p.dot(&parts.x[i]) + 1.0e10;
            let e = water.energy_at(1000.0, p).unwrap();
            parts.e_tot[i] = e + 0.5 * parts.v[i].norm_squared();
        }
        let mut h = Neighbourhood::<3>::default();
        h.build(&parts, &materials, &domain, 0.0).unwrap();
        h.compute_gradients();
        // Interior particles (full neighbourhoods; the box is open).
        let mut checked = 0;
        for i in 0..h.n_real {
            let x = parts.x[i];
            if x[0] < 3.0 || x[0] > 9.0 || x[1] < 1.5 || x[1] > 3.5 || x[2] < 1.5 || x[2] > 3.5 {
                continue;
            }
            let g = h.gradients[i];
            assert!(
                (g.p - g_p).norm() < 1e-6 * g_p.norm(),
                "grad P {} at {i}",
                g.p
            );
            assert!((g.v - g_v).norm() < 1e-9, "grad v {} at {i}", g.v);
            checked += 1;
        }
        assert!(checked > 20, "only {checked} interior particles");
    }
}
