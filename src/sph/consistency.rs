//! Kernel-gradient consistency with conservation kept. On a lattice the bare Wendland
//! sum A_i = sum_j V_j r |W'| n (x) n is not the identity (0.924 in 1D, 0.964 in 3D, and
//! anisotropic once a shock compresses the lattice along x: A_xx 1.02, A_yy 0.83 at
//! rho/rho0 = 1.48), so every pair equation under- or over-states gradients and
//! divergences by that factor. Scaling each pair's W' by a scalar k_ij that is
//! symmetric in i and j keeps momentum and energy exchanged pairwise; choosing
//!
//!   k_ij = n . (B_i + B_j) n / 2,   with B_i solving  sum_j w_j (n (x) n) (n . B_i n) = I,
//!
//! (w_j = V_j r |W'|, a D(D+1)/2 linear system of fourth kernel moments) makes the
//! pair sums exact for linear fields on any uniform, affinely deformed lattice, in any
//! dimension. In 1D it reduces to k = 1 / sum_j w_j.

use super::{Matrix, Vector};
use nalgebra::{SMatrix, SVector};

/// Components (a, b) of a symmetric D x D tensor, diagonal first.
fn components(d: usize) -> &'static [(usize, usize)] {
    match d {
        1 => &[(0, 0)],
        2 => &[(0, 0), (1, 1), (0, 1)],
        _ => &[(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)],
    }
}

/// A symmetric D x D tensor by its components (diagonal first, as [`components`]
/// orders them): B_i is symmetric, so a particle keeps 6 numbers of its 9 in 3D (24 B).
/// Unused slots are zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Symmetric<const D: usize>([f64; 6]);

impl<const D: usize> Symmetric<D> {
    /// The upper triangle of `m`, which must be symmetric: B is built so, exactly.
    pub fn from_matrix(m: &Matrix<D>) -> Self {
        debug_assert!(m == &m.transpose(), "not symmetric: {m}");
        let mut c = [0.0; 6];
        for (k, &(a, b)) in components(D).iter().enumerate() {
            c[k] = m[(a, b)];
        }
        Self(c)
    }

    /// The full tensor.
    #[inline]
    pub fn to_matrix(&self) -> Matrix<D> {
        let mut m = Matrix::<D>::zeros();
        for (k, &(a, b)) in components(D).iter().enumerate() {
            m[(a, b)] = self.0[k];
            m[(b, a)] = self.0[k];
        }
        m
    }
}

/// Accumulates one particle's fourth moments; `finish` solves for B.
#[derive(Clone, Copy, Debug, Default)]
pub struct Normaliser<const D: usize> {
    /// Upper triangle, row by row, of G = sum_j w_j psi psi^T with psi the
    /// components of n (x) n.
    gram: [f64; 21],
}

impl<const D: usize> Normaliser<D> {
    /// Add neighbour direction `n` (unit) with weight w = V_j r |W'| (dimensionless).
    #[inline]
    pub fn add(&mut self, n: &Vector<D>, w: f64) {
        let comps = components(D);
        let mut psi = [0.0; 6];
        for (k, &(a, b)) in comps.iter().enumerate() {
            psi[k] = n[a] * n[b];
        }
        let mut slot = 0;
        let m = comps.len();
        for r in 0..m {
            let wr = w * psi[r];
            for p in &psi[r..m] {
                self.gram[slot] += wr * p;
                slot += 1;
            }
        }
    }

    /// B with sum_j w_j (n (x) n)(n . B n) = I; falls back to the inverse of the second
    /// moment, then to the identity, when the neighbourhood is too sparse to fix B.
    pub fn finish(&self) -> Symmetric<D> {
        Symmetric::from_matrix(&self.solve())
    }

    fn solve(&self) -> Matrix<D> {
        let comps = components(D);
        let m = comps.len();
        // S = G diag(twice): n . B n counts each off-diagonal component of B twice.
        let mut g = SMatrix::<f64, 6, 6>::zeros();
        let mut slot = 0;
        for r in 0..m {
            for c in r..m {
                g[(r, c)] = self.gram[slot];
                g[(c, r)] = self.gram[slot];
                slot += 1;
            }
        }
        let mut s = g;
        for (c, &(p, q)) in comps.iter().enumerate() {
            if p != q {
                for r in 0..m {
                    s[(r, c)] *= 2.0;
                }
            }
        }
        let mut rhs = SVector::<f64, 6>::zeros();
        for k in 0..6 {
            if k >= m {
                s[(k, k)] = 1.0;
            } else if comps[k].0 == comps[k].1 {
                rhs[k] = 1.0;
            }
        }
        if let Some(b) = s.lu().solve(&rhs) {
            let mut out = Matrix::<D>::zeros();
            for (k, &(a, c)) in comps.iter().enumerate() {
                out[(a, c)] = b[k];
                out[(c, a)] = b[k];
            }
            // A usable B is positive definite (every pair factor positive).
            if out.iter().all(|v| v.is_finite()) && out.cholesky().is_some() {
                return out;
            }
        }
        // The second moment sum_j w_j n (x) n: since n . n = 1, row r of G summed over
        // the diagonal components.
        let mut second = Matrix::<D>::zeros();
        for (r, &(a, b)) in comps.iter().enumerate() {
            let v: f64 = (0..m)
                .filter(|&c| comps[c].0 == comps[c].1)
                .map(|c| g[(r, c)])
                .sum();
            second[(a, b)] = v;
            second[(b, a)] = v;
        }
        match second.try_inverse() {
            // The cofactor inverse of a symmetric matrix is symmetric, bit for bit
            // (`inverse_of_symmetric_is_symmetric`).
            Some(inv) if inv.iter().all(|v| v.is_finite()) && inv.cholesky().is_some() => inv,
            _ => Matrix::identity(),
        }
    }
}

/// The symmetric pair factor k_ij for direction n.
#[inline]
pub fn pair_factor<const D: usize>(b_i: &Symmetric<D>, b_j: &Symmetric<D>, n: &Vector<D>) -> f64 {
    0.5 * ((b_i.to_matrix() * n).dot(n) + (b_j.to_matrix() * n).dot(n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::kernel::WendlandC2;

    /// Neighbours (n, w) of a lattice point with spacings `s` and size d.
    fn lattice<const D: usize>(s: [f64; D], d: f64) -> Vec<(Vector<D>, f64)> {
        let vol: f64 = s.iter().product();
        let mut out = vec![];
        let range = -6i32..=6;
        let mut idx = [-6i32; D];
        loop {
            let dx = Vector::<D>::from_fn(|k, _| idx[k] as f64 * s[k]);
            let r = dx.norm();
            let w = -WendlandC2::<D>::dw_dr(r, d) * r * vol;
            if r > 0.0 && w > 0.0 {
                out.push((dx / r, w));
            }
            let mut k = 0;
            loop {
                if k == D {
                    return out;
                }
                idx[k] += 1;
                if range.contains(&idx[k]) {
                    break;
                }
                idx[k] = -6;
                k += 1;
            }
        }
    }

    fn check<const D: usize>(s: [f64; D]) {
        let vol: f64 = s.iter().product();
        let nb = lattice::<D>(s, vol.powf(1.0 / D as f64));
        let mut acc = Normaliser::<D>::default();
        for (n, w) in &nb {
            acc.add(n, *w);
        }
        let b = acc.finish();
        let mut a = Matrix::<D>::zeros();
        for (n, w) in &nb {
            a += n * n.transpose() * (w * pair_factor(&b, &b, n));
        }
        let err = (a - Matrix::<D>::identity()).abs().max();
        assert!(err < 1e-12, "spacings {s:?}: sum = {a}");
    }

    /// The fallback's inverse is stored by its upper triangle: it must be symmetric
    /// exactly, or the stored tensor would differ from the computed one.
    #[test]
    fn inverse_of_symmetric_is_symmetric() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..10_000 {
            let a = Matrix::<3>::from_fn(|_, _| next() - 0.5);
            let m = a * a.transpose() + Matrix::<3>::identity() * next();
            let m = Matrix::<3>::from_fn(|r, c| m[(r.min(c), r.max(c))]);
            let inv = m.try_inverse().expect("positive definite");
            assert_eq!(inv, inv.transpose(), "inverse of {m}");
            let m2 = Matrix::<2>::from_fn(|r, c| m[(r, c)]);
            let inv2 = m2.try_inverse().expect("positive definite");
            assert_eq!(inv2, inv2.transpose(), "inverse of {m2}");
        }
    }

    #[test]
    fn symmetric_storage_round_trips() {
        let m = Matrix::<3>::new(1.0, 2.0, 3.0, 2.0, 4.0, 5.0, 3.0, 5.0, 6.0);
        assert_eq!(Symmetric::from_matrix(&m).to_matrix(), m);
        let m = Matrix::<2>::new(1.0, 2.0, 2.0, 4.0);
        assert_eq!(Symmetric::from_matrix(&m).to_matrix(), m);
    }

    #[test]
    fn pair_sums_are_exact_on_uniform_and_compressed_lattices() {
        check::<1>([1.0]);
        check::<1>([0.6]);
        check::<2>([1.0, 1.0]);
        check::<2>([0.7, 1.0]);
        check::<3>([1.0, 1.0, 1.0]);
        check::<3>([1.0 / 1.48, 1.0, 1.0]);
        check::<3>([0.5, 1.0, 1.0]);
    }
}
