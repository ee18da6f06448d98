//! Everything one right-hand-side evaluation needs about particles and their
//! neighbours, rebuilt from the state at each evaluation: a compact view of each point
//! (real particles first, then wall ghosts) with its derived pressure, sound speed and
//! size, the cell grid over those points, and, for second-order schemes, the corrected
//! gradients. Building the views is also where the state guards run.

use rayon::prelude::*;

use super::boundary::{Ghost, Side, WallPlane, mirror_ghosts, wall_planes};
use super::consistency::{Normaliser, SOLVE_LANES, Symmetric};
use super::domain::Domain;
use super::forward_lists::ForwardLists;
use super::guard::{Failure, ParticleFailure, first_failure};
use super::neighbours::{CellGrid, Positioned};
use super::pair_batch::{LANES, PairBatch};
use super::particles::{Materials, Particles};
use super::wide::{wide_or_portable, wide_vectors};
use super::{CHUNK, Matrix, Vector};

/// Extra reach of the neighbour lists and ghosts, as a fraction of the support, so the
/// lists of a step's first stage still hold at its second.
pub const SKIN: f64 = 0.15;
use crate::physics::kernel::WendlandC2;
use crate::physics::riemann::{RiemannSide, Vertex};

/// One point as its neighbours see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point<const D: usize> {
    /// Position, m.
    pub x: Vector<D>,
    /// Velocity, m/s.
    pub v: Vector<D>,
    /// Density, kg/m^D.
    pub rho: f64,
    /// Volume m / rho, m^D.
    pub vol: f64,
    /// Pressure, Pa.
    pub p: f64,
    /// Sound speed (Dukowicz A), m/s.
    pub c: f64,
    /// Hugoniot slope (Dukowicz B).
    pub b: f64,
    /// Smoothing size eta (m/rho)^(1/D), m: the particle's share of the smoothing
    /// length ([`Smoothing`]); the particle's own size is this over eta.
    pub d: f64,
    /// The vertex offsets of the particle's two-shock curve, for the pair solver.
    pub vertex: Vertex,
}

impl<const D: usize> Point<D> {
    /// This point as one side of a pair's Riemann problem, with normal velocity `u` and
    /// pressure `p` (its own, or reconstructed to the contact point).
    #[inline]
    pub fn riemann_side(&self, u: f64, p: f64) -> RiemannSide {
        RiemannSide {
            rho: self.rho,
            u,
            p,
            a: self.c,
            b: self.b,
        }
    }
}

impl<const D: usize> Positioned<D> for Point<D> {
    #[inline]
    fn position(&self) -> &Vector<D> {
        &self.x
    }
}

/// The sums behind one point's corrected gradients: M = sum V (x_j - x_i) (x) grad W,
/// and the uncorrected gradients of P and v.
#[derive(Clone, Copy, Debug)]
struct GradientSums<const D: usize> {
    m: Matrix<D>,
    p: Vector<D>,
    v: Matrix<D>,
}

impl<const D: usize> Default for GradientSums<D> {
    fn default() -> Self {
        Self {
            m: Matrix::zeros(),
            p: Vector::zeros(),
            v: Matrix::zeros(),
        }
    }
}

impl<const D: usize> GradientSums<D> {
    /// One neighbour's terms: its offset `dx` (the same from both ends: (x_j - x_i)
    /// (x) grad_i W_ij equals (x_i - x_j) (x) grad_j W_ji), `wv` = grad W times the
    /// neighbour's volume, and the differences of P and v along it.
    #[inline]
    fn add(&mut self, dx: &Vector<D>, wv: &Vector<D>, dp: f64, dv: &Vector<D>) {
        self.m += dx * wv.transpose();
        self.p += wv * dp;
        self.v += dv * wv.transpose();
    }
}

/// Which ends of a pair (i < j) a pair chunk's visit updates
/// ([`Neighbourhood::for_each_chunk_pair`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ends {
    /// Both are in the chunk.
    Both,
    /// Only i: j is in a later chunk (which visits the pair for j) or a ghost.
    Low,
    /// Only j: i is in an earlier chunk.
    High,
}

impl Ends {
    /// Whether the visit updates i.
    #[inline]
    pub fn low(self) -> bool {
        self != Ends::High
    }

    /// Whether the visit updates j.
    #[inline]
    pub fn high(self) -> bool {
        self != Ends::Low
    }
}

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

/// Corrected gradients of one point (second order only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gradient<const D: usize> {
    /// Pressure gradient, Pa/m.
    pub p: Vector<D>,
    /// Velocity gradient dv_a/dx_b, 1/s.
    pub v: Matrix<D>,
}

impl<const D: usize> Default for Gradient<D> {
    fn default() -> Self {
        Self {
            p: Vector::zeros(),
            v: Matrix::zeros(),
        }
    }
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

/// Derived quantities of particle i, or the reason it is unphysical.
#[inline]
fn derive<const D: usize>(
    parts: &Particles<D>,
    materials: &Materials,
    planes: &[WallPlane],
    i: usize,
    eta: f64,
) -> Result<Point<D>, Failure> {
    let x = parts.x[i];
    let v = parts.v[i];
    let rho = parts.rho[i];
    if !x.iter().all(|c| c.is_finite()) {
        return Err(Failure::NotFinite {
            field: "position",
            value: format!("{:?}", x.as_slice()),
        });
    }
    if !v.iter().all(|c| c.is_finite()) {
        return Err(Failure::NotFinite {
            field: "velocity",
            value: format!("{:?}", v.as_slice()),
        });
    }
    if !parts.e_tot[i].is_finite() {
        return Err(Failure::NotFinite {
            field: "energy",
            value: format!("{}", parts.e_tot[i]),
        });
    }
    if rho.is_nan() || rho <= 0.0 {
        return Err(Failure::NonPositiveDensity { rho });
    }
    for w in planes {
        let xa = x[w.axis];
        let through = match w.side {
            Side::Low => xa < w.x,
            Side::High => xa > w.x,
        };
        if through {
            return Err(Failure::ThroughWall {
                x: xa,
                wall: w.x,
                side: if w.side == Side::Low { "low" } else { "high" },
            });
        }
    }
    let eos = &materials.get(parts.material[i]).eos;
    let e = parts.internal_energy(i);
    let st = eos
        .state(rho, e)
        .map_err(|limit| Failure::Eos { limit, rho, e })?;
    let vol = parts.m[i] / rho;
    let d = match D {
        1 => vol,
        2 => vol.sqrt(),
        _ => vol.cbrt(),
    } * eta;
    let b = eos.hugoniot_slope();
    let vertex = Vertex::new(rho, st.c, b);
    Ok(Point {
        x,
        v,
        rho,
        vol,
        p: st.p,
        c: st.c,
        b,
        d,
        vertex,
    })
}

/// Check every particle of `parts` at time t: finite, positive density, inside the
/// walls, accepted by its EOS. Returns the lowest-index failure.
pub fn check_state<const D: usize>(
    parts: &Particles<D>,
    materials: &Materials,
    domain: &Domain<D>,
    t: f64,
) -> Result<(), ParticleFailure> {
    let planes = wall_planes(domain, t);
    let n = parts.len();
    let fail = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            (c * CHUNK..((c + 1) * CHUNK).min(n)).find_map(|i| {
                derive(parts, materials, &planes, i, 1.0)
                    .err()
                    .map(|f| (i, f))
            })
        })
        .reduce(|| None, first_failure);
    match fail {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

/// The open per-particle sums of one pair chunk, particle i in slot (i - first) mod
/// the ring's length ([`Neighbourhood::open_sums`]).
pub(crate) struct OpenSums<T> {
    slots: Vec<T>,
    first: usize,
    mask: usize,
}

/// What a pair chunk's batches go to ([`Neighbourhood::for_each_chunk_batch`]).
pub trait PairVisitor<const D: usize> {
    /// Take one batch of pairs.
    fn batch(&mut self, batch: &PairBatch<D>);
    /// Every pair of particle i has been handed over.
    fn done(&mut self, i: usize);
}

/// The moment sums of one pair chunk ([`Neighbourhood::compute_normalisers`]).
struct NormaliserVisitor<'a, const D: usize> {
    hood: &'a Neighbourhood<D>,
    acc: OpenSums<Normaliser<D>>,
    first: usize,
    out: &'a mut [Symmetric<D>],
    /// Finished sums of the last particles done, in order, waiting to be solved
    /// together ([`Normaliser::finish_all`]).
    pending: [Normaliser<D>; SOLVE_LANES],
    pending_len: usize,
}

impl<const D: usize> NormaliserVisitor<'_, D> {
    /// Solve the pending sums into `out`, whose first `done` particles are finished:
    /// particles finish in order (`for_each_chunk_batch`), so the pending ones are the
    /// last of those.
    #[inline(always)]
    fn flush(&mut self, done: usize) {
        let len = self.pending_len;
        Normaliser::finish_all(&self.pending[..len], &mut self.out[done - len..done]);
        self.pending_len = 0;
    }
}

impl<const D: usize> PairVisitor<D> for NormaliserVisitor<'_, D> {
    #[inline(always)]
    fn batch(&mut self, batch: &PairBatch<D>) {
        let points = &self.hood.points;
        let i = batch.i;
        let vol_i = points[i].vol;
        // The moment weight w = V r |W'| of each lane, at each end: each end weighs
        // the other's volume (a loop without branches, vectorised).
        let mut vol_j = [0.0; LANES];
        for k in 0..batch.len {
            vol_j[k] = points[batch.j[k]].vol;
        }
        let (mut w_i, mut w_j) = ([0.0; LANES], [0.0; LANES]);
        for k in 0..LANES {
            let w = -WendlandC2::<D>::dw_dr(batch.r[k], batch.h[k]) * batch.r[k];
            w_i[k] = w * vol_j[k];
            w_j[k] = w * vol_i;
        }
        // n (x) n is the same from both ends. The lower end's sums stay local over the
        // batch (j > i: no lane touches them).
        let mut low = *self.acc.at(i);
        for k in 0..batch.len {
            let n = batch.normal(k);
            if batch.ends[k].low() {
                low.add(&n, w_i[k]);
            }
            if batch.ends[k].high() {
                self.acc.at(batch.j[k]).add(&n, w_j[k]);
            }
        }
        *self.acc.at(i) = low;
    }

    #[inline(always)]
    fn done(&mut self, i: usize) {
        self.pending[self.pending_len] = self.acc.take(i);
        self.pending_len += 1;
        if self.pending_len == SOLVE_LANES {
            self.flush(i + 1 - self.first);
        }
    }
}

/// The gradient sums of one pair chunk ([`Neighbourhood::compute_gradients`]).
struct GradientVisitor<'a, const D: usize> {
    hood: &'a Neighbourhood<D>,
    acc: OpenSums<GradientSums<D>>,
    first: usize,
    out: &'a mut [Gradient<D>],
}

impl<const D: usize> PairVisitor<D> for GradientVisitor<'_, D> {
    #[inline(always)]
    fn batch(&mut self, batch: &PairBatch<D>) {
        // W' / r of each lane.
        let slope: [f64; LANES] =
            std::array::from_fn(|k| WendlandC2::<D>::dw_dr(batch.r[k], batch.h[k]) / batch.r[k]);
        let i = batch.i;
        let pi = &self.hood.points[i];
        // The lower end's sums stay local over the batch (j > i: no lane touches them).
        let mut low = *self.acc.at(i);
        for (k, &slope) in slope.iter().enumerate().take(batch.len) {
            let j = batch.j[k];
            let pj = &self.hood.points[j];
            let dx = batch.offset(k);
            // grad_i W_ij = W' (x_i - x_j) / r.
            let grad_w = -dx * slope;
            let (dp, dv) = (pj.p - pi.p, pj.v - pi.v);
            if batch.ends[k].low() {
                low.add(&dx, &(grad_w * pj.vol), dp, &dv);
            }
            if batch.ends[k].high() {
                self.acc.at(j).add(&dx, &(grad_w * pi.vol), dp, &dv);
            }
        }
        *self.acc.at(i) = low;
    }

    #[inline(always)]
    fn done(&mut self, i: usize) {
        let a = self.acc.take(i);
        self.out[i - self.first] = match a.m.try_inverse() {
            Some(minv) if minv.iter().all(|c| c.is_finite()) => Gradient {
                p: minv.transpose() * a.p,
                v: a.v * minv,
            },
            _ => Gradient::default(),
        };
    }
}

impl<T: Default> OpenSums<T> {
    /// Particle i's sums.
    #[inline]
    pub(crate) fn at(&mut self, i: usize) -> &mut T {
        &mut self.slots[(i - self.first) & self.mask]
    }

    /// Particle i's finished sums, its slot emptied for the particle that reuses it.
    #[inline]
    pub(crate) fn take(&mut self, i: usize) -> T {
        std::mem::take(self.at(i))
    }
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
        Ok(())
    }

    /// Re-derive the points of `parts` at time t, keeping the ghost set and the
    /// neighbour lists of the last full build when they still hold every pair: no pair
    /// outside the lists can have closed to within its support, and no particle without
    /// a ghost can have come within a support of its wall. Otherwise rebuild. Returns
    /// whether the lists were kept. (The step's second stage: positions moved by dt v.)
    pub fn refresh(
        &mut self,
        parts: &Particles<D>,
        materials: &Materials,
        domain: &Domain<D>,
        t: f64,
    ) -> Result<bool, ParticleFailure> {
        let n = parts.len();
        if n != self.n_real || n == 0 || self.lists.len() != n {
            self.build(parts, materials, domain, t)?;
            return Ok(false);
        }
        let old_planes = std::mem::replace(&mut self.planes, wall_planes(domain, t));
        let reference = parts.x[0] - self.points[0].x;
        let planes = &self.planes;
        let eta = self.smoothing.0;
        // Per chunk: first failure, largest deviation from the reference displacement,
        // largest growth of d, largest change of each wall gap.
        type Moves = (Option<ParticleFailure>, f64, f64, [f64; 2]);
        let wall_shift: Vec<f64> = old_planes
            .iter()
            .zip(planes.iter())
            .map(|(o, p)| p.x - o.x)
            .collect();
        let (fail, dev, grow, gap) = self.points[..n]
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut m: Moves = (None, 0.0, 0.0, [0.0; 2]);
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let i = c * CHUNK + k;
                    match derive(parts, materials, planes, i, eta) {
                        Ok(p) => {
                            let moved = p.x - slot.x;
                            m.1 = m.1.max((moved - reference).norm());
                            m.2 = m.2.max(p.d - slot.d);
                            for (w, plane) in planes.iter().enumerate() {
                                let change = (moved[plane.axis] - wall_shift[w]).abs();
                                m.3[w] = m.3[w].max(change);
                            }
                            *slot = p;
                        }
                        Err(f) => {
                            m.0 = Some((i, f));
                            return m;
                        }
                    }
                }
                m
            })
            .reduce(
                || (None, 0.0, 0.0, [0.0; 2]),
                |a, b| {
                    (
                        first_failure(a.0, b.0),
                        a.1.max(b.1),
                        a.2.max(b.2),
                        [a.3[0].max(b.3[0]), a.3[1].max(b.3[1])],
                    )
                },
            );
        if let Some(f) = fail {
            return Err(f);
        }
        let mut dev = dev;
        for k in 0..self.ghosts.len() {
            let new = self.ghost_point(&self.ghosts[k]);
            let slot = &mut self.points[n + k];
            dev = dev.max((new.x - slot.x - reference).norm());
            *slot = new;
        }
        let d_max = self.points[..n].iter().fold(0.0f64, |m, p| m.max(p.d));
        let new_support = WendlandC2::<D>::support(d_max);
        let pairs_hold = 2.0 * dev + WendlandC2::<D>::ALPHA * grow.max(0.0) <= self.list_slack;
        let ghosts_hold = gap
            .iter()
            .take(self.planes.len())
            .all(|&change| self.reach - change >= new_support);
        if pairs_hold && ghosts_hold && new_support <= self.reach {
            self.max_support = new_support;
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

    /// The view of a ghost: its source's, mirrored through its wall.
    fn ghost_point(&self, g: &Ghost) -> Point<D> {
        let plane = self.plane_of(g.side);
        let src = self.points[g.source as usize];
        Point {
            x: plane.mirror_position(&src.x),
            v: plane.mirror_velocity(&src.v),
            ..src
        }
    }

    fn plane_of(&self, side: Side) -> WallPlane {
        *self
            .planes
            .iter()
            .find(|p| p.side == side)
            .expect("a ghost's wall exists")
    }

    /// The wall plane of ghost point `j` (j >= n_real).
    #[inline]
    pub fn ghost_plane(&self, j: usize) -> WallPlane {
        self.plane_of(self.ghosts[j - self.n_real].side)
    }

    /// Visit the forward neighbours j > i of real particle i that lie within the pair
    /// support alpha (d_i + d_j) / 2: `f(j, x_j - x_i, r, h_ij)`, in a fixed order.
    #[inline(always)]
    pub fn for_each_forward_neighbour(
        &self,
        i: usize,
        mut f: impl FnMut(usize, Vector<D>, f64, f64),
    ) {
        let pi = &self.points[i];
        self.lists.for_each(i, |j| {
            if let Some((dx, r, h)) = self.within_support(pi, j) {
                f(j, dx, r, h);
            }
        });
    }

    /// (x_j - x_i, r, h_ij) when point j lies within the pair support of `pi`.
    #[inline(always)]
    fn within_support(&self, pi: &Point<D>, j: usize) -> Option<(Vector<D>, f64, f64)> {
        let pj = &self.points[j];
        let dx = self.grid.displacement(&pi.x, &pj.x);
        let h = 0.5 * (pi.d + pj.d);
        let support = WendlandC2::<D>::support(h);
        let r2 = dx.norm_squared();
        (r2 < support * support).then(|| (dx, r2.sqrt(), h))
    }

    /// Visit every pair that touches the real particles first..end (one pair chunk)
    /// once, as `f(i, j, x_j - x_i, r, h_ij, ends)` with i < j, in the order of
    /// [`Self::for_each_chunk_batch`], one pair at a time.
    #[inline]
    pub fn for_each_chunk_pair(
        &self,
        first: usize,
        end: usize,
        f: impl FnMut(usize, usize, Vector<D>, f64, f64, Ends),
    ) {
        /// The batches handed on pair by pair.
        struct EachPair<F>(F);
        impl<const D: usize, F: FnMut(usize, usize, Vector<D>, f64, f64, Ends)> PairVisitor<D>
            for EachPair<F>
        {
            #[inline(always)]
            fn batch(&mut self, b: &PairBatch<D>) {
                for k in 0..b.len {
                    (self.0)(b.i, b.j[k], b.offset(k), b.r[k], b.h[k], b.ends[k]);
                }
            }

            fn done(&mut self, _: usize) {}
        }
        self.for_each_chunk_batch(first, end, &mut EachPair(f));
    }

    /// Hand every pair that touches the real particles first..end (one pair chunk,
    /// starting at a multiple of [`Self::pair_chunk`]) to `visitor` once, with i < j,
    /// in batches that share their lower end i ([`PairBatch`]; a particle's list of
    /// more than [`super::pair_batch::LANES`] pairs comes as several): first the pairs
    /// from earlier chunks into this one ([`Ends::High`]: the chunk of i visits them
    /// too, for i), then the forward pairs of each particle of the chunk, each followed
    /// by `visitor.done(i)`: every pair touching i has then been handed over (pairs
    /// reach i only from the lists of earlier particles, the halo's first, and from
    /// its own). The order is fixed by the lists and the chunking alone, so sums built
    /// from it do not depend on the thread count. No closure on the way: everything
    /// inlines into the caller, so a caller compiled for wider vectors
    /// ([`super::wide`]) runs the lane loops with them.
    #[inline(always)]
    pub fn for_each_chunk_batch(
        &self,
        first: usize,
        end: usize,
        visitor: &mut impl PairVisitor<D>,
    ) {
        let mut batch = PairBatch::<D>::default();
        for &i in &self.halo[first / self.pair_chunk] {
            self.batch_list(i as usize, &mut batch, visitor, |j| {
                (j >= first && j < end).then_some(Ends::High)
            });
        }
        for i in first..end {
            self.batch_list(i, &mut batch, visitor, |j| {
                Some(if j < end { Ends::Both } else { Ends::Low })
            });
            visitor.done(i);
        }
    }

    /// The pairs of particle i's forward list within support whose upper end `inside`
    /// admits, in batches to `visitor`.
    #[inline(always)]
    fn batch_list(
        &self,
        i: usize,
        batch: &mut PairBatch<D>,
        visitor: &mut impl PairVisitor<D>,
        inside: impl Fn(usize) -> Option<Ends>,
    ) {
        batch.i = i;
        batch.len = 0;
        let pi = &self.points[i];
        for j in self.lists.iter(i) {
            let Some((dx, r, h)) = self.within_support(pi, j) else {
                continue;
            };
            if let Some(ends) = inside(j) {
                if batch.is_full() {
                    visitor.batch(batch);
                    batch.len = 0;
                }
                batch.push(j, &dx, r, h, ends);
            }
        }
        if batch.len > 0 {
            visitor.batch(batch);
        }
    }

    /// `f(first, out_chunk)` over the pair chunks of `out` (one entry per real
    /// particle) in parallel; the results in chunk order.
    pub fn in_pair_chunks<T: Send, S: Send>(
        &self,
        out: &mut [T],
        f: impl Fn(usize, &mut [T]) -> S + Sync,
    ) -> Vec<S> {
        let size = self.pair_chunk.max(1);
        out.par_chunks_mut(size)
            .enumerate()
            .map(|(c, chunk)| f(c * size, chunk))
            .collect()
    }

    /// The cell-list scan behind the neighbour lists: the points j > i within (1 +
    /// SKIN) of their pair support.
    #[inline(always)]
    fn scan_neighbours(&self, i: usize, mut f: impl FnMut(usize, Vector<D>, f64, f64)) {
        let pi = &self.points[i];
        let reach2 = self.reach * self.reach;
        let widen = (1.0 + SKIN) * (1.0 + SKIN);
        self.grid
            .for_each_candidate_above(i, &self.points, self.reach, |j, dx| {
                let r2 = dx.norm_squared();
                // Cheap reject on the largest reach before touching point j's record.
                if r2 >= reach2 {
                    return;
                }
                let pj = &self.points[j];
                let h = 0.5 * (pi.d + pj.d);
                let support = WendlandC2::<D>::support(h);
                if r2 < support * support * widen && r2 > 0.0 {
                    f(j, dx, r2.sqrt(), h);
                }
            });
    }

    /// Corrected gradients of pressure and velocity (docs/method.md, "Second order"):
    /// grad f_i = M_i^-1 sum_j V_j (f_j - f_i) grad_i W_ij with
    /// M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij. Ghosts take their source's gradient,
    /// mirrored. A point whose M is singular gets zero gradients (first order).
    pub fn compute_gradients(&mut self) {
        let n = self.n_real;
        let mut grads = std::mem::take(&mut self.gradients);
        // Sized as the points' buffer (room for some more ghosts): resizing an
        // emptied buffer a few items past its capacity would double it.
        clear_to_fit(&mut grads, self.points.capacity());
        grads.resize(self.points.len(), Gradient::default());
        let wide = wide_vectors();
        self.in_pair_chunks(&mut grads[..n], |first, chunk| {
            wide_or_portable!(
                wide,
                self.chunk_gradients_wide(first, chunk),
                self.chunk_gradients(first, chunk)
            )
        });
        for (k, ghost) in self.ghosts.iter().enumerate() {
            let plane = self.ghost_plane(n + k);
            let src = grads[ghost.source as usize];
            grads[n + k] = Gradient {
                p: plane.mirror_gradient(&src.p),
                v: plane.mirror_tensor(&src.v),
            };
        }
        self.gradients = grads;
    }

    /// The consistency tensor B_i of every point (ghosts mirrored): see
    /// [`super::consistency`].
    pub fn compute_normalisers(&mut self) {
        let n = self.n_real;
        let mut normalisers = std::mem::take(&mut self.normalisers);
        clear_to_fit(&mut normalisers, self.points.capacity());
        normalisers.resize(self.points.len(), Symmetric::default());
        let wide = wide_vectors();
        self.in_pair_chunks(&mut normalisers[..n], |first, out| {
            wide_or_portable!(
                wide,
                self.chunk_normalisers_wide(first, out),
                self.chunk_normalisers(first, out)
            )
        });
        for (k, ghost) in self.ghosts.iter().enumerate() {
            let plane = self.ghost_plane(n + k);
            let source = normalisers[ghost.source as usize].to_matrix();
            normalisers[n + k] = Symmetric::from_matrix(&plane.mirror_tensor(&source));
        }
        self.normalisers = normalisers;
    }

    /// [`Self::chunk_normalisers`] compiled for AVX2 ([`super::wide`]): the same bits.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
    fn chunk_normalisers_wide(&self, first: usize, out: &mut [Symmetric<D>]) {
        self.chunk_normalisers(first, out)
    }

    /// The consistency tensors of the particles first..first + out.len() (one pair
    /// chunk); inlined into its callers, so the wide twin compiles it for AVX2.
    #[inline(always)]
    fn chunk_normalisers(&self, first: usize, out: &mut [Symmetric<D>]) {
        let mut visitor = NormaliserVisitor {
            hood: self,
            acc: self.open_sums::<Normaliser<D>>(first, out.len()),
            first,
            out,
            pending: [Normaliser::default(); SOLVE_LANES],
            pending_len: 0,
        };
        self.for_each_chunk_batch(first, first + visitor.out.len(), &mut visitor);
        visitor.flush(visitor.out.len());
    }

    /// [`Self::chunk_gradients`] compiled for AVX2 ([`super::wide`]): the same bits.
    #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2"))]
    fn chunk_gradients_wide(&self, first: usize, out: &mut [Gradient<D>]) {
        self.chunk_gradients(first, out)
    }

    /// The corrected gradients of the particles first..first + out.len(), from one
    /// visit of each pair: grad_j W_ji = -grad_i W_ij and x_i - x_j = -dx, so both ends'
    /// terms come from one kernel evaluation. Inlined into its callers, so the wide
    /// twin compiles it for AVX2.
    #[inline(always)]
    fn chunk_gradients(&self, first: usize, out: &mut [Gradient<D>]) {
        let mut visitor = GradientVisitor {
            hood: self,
            acc: self.open_sums::<GradientSums<D>>(first, out.len()),
            first,
            out,
        };
        self.for_each_chunk_batch(first, first + visitor.out.len(), &mut visitor);
    }

    /// The open per-particle sums of the pair chunk of `len` particles from `first`:
    /// a particle's sums are complete once its own forward list is visited
    /// ([`Self::for_each_chunk_batch`]), and no pair reaches more than
    /// `reach_ahead` particles ahead, so a ring of a power of two past that reach holds
    /// every open one: a fixed few MB a thread instead of a slot for every particle of
    /// the chunk. The sums are added in the same order either way.
    pub(crate) fn open_sums<T: Clone + Default>(&self, first: usize, len: usize) -> OpenSums<T> {
        let slots = (self.reach_ahead + 1)
            .next_power_of_two()
            .min(len.next_power_of_two());
        OpenSums {
            slots: vec![T::default(); slots],
            first,
            mask: slots - 1,
        }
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
