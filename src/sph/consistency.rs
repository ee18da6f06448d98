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
use nalgebra::SMatrix;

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
        let mut out = [Symmetric::default()];
        Self::finish_all(std::slice::from_ref(self), &mut out);
        out[0]
    }

    /// [`Self::finish`] of up to [`SOLVE_LANES`] normalisers at once, into `out`: the
    /// same bits, their solves run side by side in SIMD lanes.
    #[inline(always)]
    pub fn finish_all(normalisers: &[Self], out: &mut [Symmetric<D>]) {
        assert!(normalisers.len() <= SOLVE_LANES && out.len() == normalisers.len());
        // Unused lanes solve the identity.
        let mut a = [[[0.0; SOLVE_LANES]; 6]; 6];
        for (k, row) in a.iter_mut().enumerate() {
            row[k] = [1.0; SOLVE_LANES];
        }
        let mut b = [[0.0; SOLVE_LANES]; 6];
        for (l, nm) in normalisers.iter().enumerate() {
            let (s, rhs) = nm.system();
            for r in 0..6 {
                for c in 0..6 {
                    a[r][c][l] = s[(r, c)];
                }
                b[r][l] = rhs[r];
            }
        }
        let solved = lu_solve_lanes(&mut a, &mut b);
        for (l, nm) in normalisers.iter().enumerate() {
            let x = solved[l].then(|| std::array::from_fn(|k| b[k][l]));
            out[l] = Symmetric::from_matrix(&nm.accept(x));
        }
    }

    /// G = sum_j w_j psi psi^T as a full matrix (zero past the D(D+1)/2 components).
    fn gram_matrix(&self) -> SMatrix<f64, 6, 6> {
        let m = components(D).len();
        let mut g = SMatrix::<f64, 6, 6>::zeros();
        let mut slot = 0;
        for r in 0..m {
            for c in r..m {
                g[(r, c)] = self.gram[slot];
                g[(c, r)] = self.gram[slot];
                slot += 1;
            }
        }
        g
    }

    /// The system S b = e for B's components: S = G with the off-diagonal components'
    /// columns doubled, e = 1 on the diagonal components, the identity past them.
    fn system(&self) -> (SMatrix<f64, 6, 6>, [f64; 6]) {
        let comps = components(D);
        let m = comps.len();
        // S = G diag(twice): n . B n counts each off-diagonal component of B twice.
        let mut s = self.gram_matrix();
        for (c, &(p, q)) in comps.iter().enumerate() {
            if p != q {
                for r in 0..m {
                    s[(r, c)] *= 2.0;
                }
            }
        }
        let mut rhs = [0.0; 6];
        for k in 0..6 {
            if k >= m {
                s[(k, k)] = 1.0;
            } else if comps[k].0 == comps[k].1 {
                rhs[k] = 1.0;
            }
        }
        (s, rhs)
    }

    /// B from the system's solution `x` (None where S is singular) when it is finite
    /// and positive definite; otherwise the fallbacks of [`Self::finish`].
    fn accept(&self, x: Option<[f64; 6]>) -> Matrix<D> {
        let comps = components(D);
        let m = comps.len();
        if let Some(b) = x {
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
        let g = self.gram_matrix();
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

/// Systems [`Normaliser::finish_all`] solves at once. One 6 x 6 LU is a single chain
/// of dependent divisions and eliminations, too long for the CPU to overlap with the
/// next particle's: four in the lanes of one vector take about the time of one.
pub const SOLVE_LANES: usize = 4;

/// The solutions of `SOLVE_LANES` systems `a x = b`, lane l holding system l
/// (`a[r][c][l]`, `b[r][l]`), into `b`; false in the lanes where `a` is singular.
/// Each lane is nalgebra's `a.lu().solve(&b)` operation for operation (partial
/// pivoting on the first largest |a_ri|, multipliers scaled by the pivot's
/// reciprocal, then the unit-lower and upper solves), so the same bits
/// (`lanes_solve_as_nalgebra_bit_for_bit`); its branches are selects, so the lanes
/// vectorise. nalgebra swaps b's rows after the factorisation, in the order of the
/// steps; nothing else touches b until then, so swapping them at each step is the same.
#[inline(always)]
// Rows i and r and lane l are indexed together: iterators would hide the lanes.
#[allow(clippy::needless_range_loop)]
fn lu_solve_lanes(
    a: &mut [[[f64; SOLVE_LANES]; 6]; 6],
    b: &mut [[f64; SOLVE_LANES]; 6],
) -> [bool; SOLVE_LANES] {
    const L: usize = SOLVE_LANES;
    for i in 0..6 {
        // The pivot: the first row of the largest |a_ri|, r >= i.
        let mut piv = [i; L];
        let mut largest: [f64; L] = std::array::from_fn(|l| a[i][i][l].abs());
        for r in i + 1..6 {
            for l in 0..L {
                let v = a[r][i][l].abs();
                let bigger = v > largest[l];
                largest[l] = if bigger { v } else { largest[l] };
                piv[l] = if bigger { r } else { piv[l] };
            }
        }
        let mut diag = a[i][i];
        for r in i + 1..6 {
            for l in 0..L {
                diag[l] = if piv[l] == r { a[r][i][l] } else { diag[l] };
            }
        }
        // nalgebra skips a step whose pivot is zero; this eliminates with it instead.
        // Either way that zero stays on U's diagonal (later steps swap only rows below
        // i), so the lane is found singular and its values are not used.
        // A moment matrix's largest entry of a column is nearly always its diagonal:
        // most steps swap nothing in any lane, and skip the selects.
        let swaps = piv.iter().any(|&p| p != i);
        for r in (i + 1..6).filter(|_| swaps) {
            let swap: [bool; L] = std::array::from_fn(|l| piv[l] == r);
            for c in 0..6 {
                for l in 0..L {
                    let (x, y) = (a[i][c][l], a[r][c][l]);
                    a[i][c][l] = if swap[l] { y } else { x };
                    a[r][c][l] = if swap[l] { x } else { y };
                }
            }
            for l in 0..L {
                let (x, y) = (b[i][l], b[r][l]);
                b[i][l] = if swap[l] { y } else { x };
                b[r][l] = if swap[l] { x } else { y };
            }
        }
        let inv_diag: [f64; L] = std::array::from_fn(|l| 1.0 / diag[l]);
        let pivot_row = a[i];
        for row in a.iter_mut().skip(i + 1) {
            for l in 0..L {
                row[i][l] *= inv_diag[l];
            }
            // nalgebra's axpy: y = (-p) x + y, which is y - p x exactly.
            for k in i + 1..6 {
                for l in 0..L {
                    row[k][l] -= pivot_row[k][l] * row[i][l];
                }
            }
        }
    }
    // Unit lower triangle (nalgebra divides by the unit diagonal: exact).
    for i in 0..5 {
        for r in i + 1..6 {
            for l in 0..L {
                b[r][l] -= b[i][l] * a[r][i][l];
            }
        }
    }
    let mut solved = [true; L];
    for i in (0..6).rev() {
        for l in 0..L {
            let diag = a[i][i][l];
            solved[l] &= diag != 0.0;
            b[i][l] /= diag;
        }
        for r in 0..i {
            for l in 0..L {
                b[r][l] -= b[i][l] * a[r][i][l];
            }
        }
    }
    solved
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
        let mut next = crate::test_random::uniform(0x9e37_79b9_7f4a_7c15u64);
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

    /// The lanes solve against nalgebra's LU on random systems, a different kind in
    /// each lane: well and badly conditioned, with pivot ties (equal |a_ri| in a
    /// column, so the first must win), zero and repeated columns (singular), moment
    /// matrices, and non-finite entries. Same bits, same singular verdicts.
    #[test]
    fn lanes_solve_as_nalgebra_bit_for_bit() {
        use nalgebra::SVector;
        let mut next = crate::test_random::uniform(0x2545_f491_4f6c_dd1du64);
        let mut singular = 0;
        for group in 0..5_000 {
            let mut systems = vec![];
            for l in 0..SOLVE_LANES {
                let case = group * SOLVE_LANES + l;
                let mut a = [[0.0; 6]; 6];
                for row in a.iter_mut() {
                    for v in row.iter_mut() {
                        *v = next() - 0.5;
                    }
                }
                match (group + 3 * l) % 8 {
                    // Entries of one magnitude, either sign, so pivots tie.
                    1 => {
                        for row in a.iter_mut() {
                            for v in row.iter_mut() {
                                *v = if *v < 0.0 { -0.25 } else { 0.25 }
                                    * (1.0 + (*v * 4.0).round());
                            }
                        }
                    }
                    // A zero column: singular.
                    2 => a.iter_mut().for_each(|row| row[case % 6] = 0.0),
                    // Two equal columns: singular up to round-off.
                    3 => a.iter_mut().for_each(|row| row[5] = row[1]),
                    // A moment matrix: symmetric positive semi-definite.
                    4 => {
                        let v: [f64; 6] = std::array::from_fn(|_| next() - 0.5);
                        for (r, row) in a.iter_mut().enumerate() {
                            for (c, x) in row.iter_mut().enumerate() {
                                *x = v[r] * v[c] + if r == c { 1e-12 * next() } else { 0.0 };
                            }
                        }
                    }
                    5 => a[case % 6][(case / 6) % 6] = f64::INFINITY,
                    6 => a[case % 6][(case / 6) % 6] = f64::NAN,
                    _ => {}
                }
                let b: [f64; 6] = std::array::from_fn(|k| if k < 3 { 1.0 } else { next() });
                systems.push((a, b));
            }
            let mut a = [[[0.0; SOLVE_LANES]; 6]; 6];
            let mut b = [[0.0; SOLVE_LANES]; 6];
            for (l, (sa, sb)) in systems.iter().enumerate() {
                for r in 0..6 {
                    for c in 0..6 {
                        a[r][c][l] = sa[r][c];
                    }
                    b[r][l] = sb[r];
                }
            }
            let solved = lu_solve_lanes(&mut a, &mut b);
            for (l, (sa, sb)) in systems.iter().enumerate() {
                let m = SMatrix::<f64, 6, 6>::from_fn(|r, c| sa[r][c]);
                let reference = m.lu().solve(&SVector::<f64, 6>::from(*sb));
                assert_eq!(
                    reference.is_some(),
                    solved[l],
                    "group {group}, lane {l}: {m}"
                );
                match reference {
                    Some(x) => {
                        for k in 0..6 {
                            let y = b[k][l];
                            assert!(
                                x[k].to_bits() == y.to_bits() || (x[k].is_nan() && y.is_nan()),
                                "group {group}, lane {l}, component {k}: {} against {y}",
                                x[k]
                            );
                        }
                    }
                    None => singular += 1,
                }
            }
        }
        assert!(singular > 1000, "the singular paths ran {singular} times");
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
