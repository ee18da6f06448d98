//! Pairs handed to a pair loop in batches of up to [`LANES`] that share their lower
//! end i, in the order the lists give them, the geometry stored lane by lane: a loop
//! over the lanes of a batch has a fixed trip count and no loads it cannot hoist, so
//! the compiler runs it as SIMD vectors, and the loop then adds each lane's terms to
//! the particles' sums in pair order, so every sum is the same as pair by pair.

pub use crate::physics::riemann::lanes::LANES;

use super::neighbourhood::Ends;

/// Up to [`LANES`] pairs (i, j[k]) of one particle i.
#[derive(Clone, Copy, Debug)]
pub struct PairBatch<const D: usize> {
    /// The lower end, shared by every pair.
    pub i: usize,
    /// Pairs held: lanes 0..len.
    pub len: usize,
    /// The upper ends.
    pub j: [usize; LANES],
    /// x_j - x_i (minimum image), component by component.
    pub dx: [[f64; LANES]; D],
    /// |x_j - x_i|, m.
    pub r: [f64; LANES],
    /// Pair smoothing length h_ij, m.
    pub h: [f64; LANES],
    /// Which ends each pair updates.
    pub ends: [Ends; LANES],
}

impl<const D: usize> Default for PairBatch<D> {
    /// An empty batch whose unused lanes hold a benign pair (unit distance and length
    /// along the first axis), so lane loops compute finite numbers there.
    fn default() -> Self {
        let mut dx = [[0.0; LANES]; D];
        dx[0] = [1.0; LANES];
        Self {
            i: 0,
            len: 0,
            j: [0; LANES],
            dx,
            r: [1.0; LANES],
            h: [1.0; LANES],
            ends: [Ends::Both; LANES],
        }
    }
}

impl<const D: usize> PairBatch<D> {
    /// Whether another pair fits.
    #[inline]
    pub fn is_full(&self) -> bool {
        self.len == LANES
    }

    /// Append pair (self.i, j).
    #[inline]
    pub fn push(&mut self, j: usize, dx: &super::Vector<D>, r: f64, h: f64, ends: Ends) {
        let k = self.len;
        self.j[k] = j;
        for (c, lane) in self.dx.iter_mut().enumerate() {
            lane[k] = dx[c];
        }
        self.r[k] = r;
        self.h[k] = h;
        self.ends[k] = ends;
        self.len = k + 1;
    }

    /// The offset of lane k as a vector.
    #[inline]
    pub fn offset(&self, k: usize) -> super::Vector<D> {
        super::Vector::<D>::from_fn(|c, _| self.dx[c][k])
    }

    /// The unit vector from i to j of lane k: the offset over the distance, as
    /// `offset(k) / r[k]` gives it.
    #[inline]
    pub fn normal(&self, k: usize) -> super::Vector<D> {
        super::Vector::<D>::from_fn(|c, _| self.dx[c][k] / self.r[k])
    }
}
