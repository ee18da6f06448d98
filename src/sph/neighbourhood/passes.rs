//! The pair passes a second-order scheme needs before its rates: the consistency
//! tensors (normalisers) and the corrected gradients of pressure and velocity, each
//! from one visit of every pair, ghosts mirrored from their sources.

use super::traversal::{OpenSums, PairVisitor};
use super::{Neighbourhood, clear_to_fit};
use crate::physics::kernel::WendlandC2;
use crate::sph::consistency::{Normaliser, SOLVE_LANES, Symmetric};
use crate::sph::pair_batch::{LANES, PairBatch};
use crate::sph::wide::{wide_or_portable, wide_vectors};
use crate::sph::{Matrix, Vector};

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

impl<const D: usize> Neighbourhood<D> {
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
}
