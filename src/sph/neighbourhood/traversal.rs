//! Traversal: the order every pair pass visits pairs in. Forward lists (each pair
//! once, from its lower end), pair chunks with their halos (so threads never write
//! the same particle), batches of pairs for the lane loops, and the ring of open
//! per-particle sums a chunk needs.

use rayon::prelude::*;

use super::points::Point;
use super::{Neighbourhood, SKIN};
use crate::physics::kernel::WendlandC2;
use crate::sph::Vector;
use crate::sph::pair_batch::PairBatch;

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
    pub(super) fn scan_neighbours(&self, i: usize, mut f: impl FnMut(usize, Vector<D>, f64, f64)) {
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
}
