//! Wendland C2 kernel in the convention of Dehnen & Aly (MNRAS 425 (2012) 1068),
//! docs/method.md, "Kernel and smoothing length": support radius H = alpha_D h with h the pair smoothing
//! length, q = r / H, W = C_D / H^D (1 - q)^4 (1 + 4 q) for q < 1.
//!
//! The seed prints q = alpha r / h and a 1 / (15 h^3) prefactor; those are read as
//! typesetting slips (docs/method.md): with q = r / (alpha h) a simple cubic lattice sees its
//! full 3x3x3 block and the consistency sum is 0.964 (see the tests).

use std::f64::consts::PI;

/// The Wendland C2 kernel in `D` dimensions (1, 2 or 3).
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC2<const D: usize>;

impl<const D: usize> WendlandC2<D> {
    /// Support radius over smoothing length: sqrt(14)/2, sqrt(3.6), sqrt(15)/2 for D = 1, 2, 3.
    pub const ALPHA: f64 = match D {
        1 => 1.870_828_693_386_970_7,
        2 => 1.897_366_596_101_027_5,
        3 => 1.936_491_673_103_708_5,
        _ => panic!("the kernel exists for 1, 2 and 3 dimensions"),
    };

    /// Normalisation on the unit support: 3/2, 7/pi, 21/(2 pi).
    pub const NORM: f64 = match D {
        1 => 1.5,
        2 => 7.0 / PI,
        3 => 21.0 / (2.0 * PI),
        _ => panic!("the kernel exists for 1, 2 and 3 dimensions"),
    };

    /// Support radius H (m) of smoothing length `h` (m).
    #[inline]
    pub fn support(h: f64) -> f64 {
        Self::ALPHA * h
    }

    /// W(r, h), 1/m^D.
    #[inline]
    pub fn w(r: f64, h: f64) -> f64 {
        let big_h = Self::support(h);
        let q = r / big_h;
        if q >= 1.0 {
            return 0.0;
        }
        let t = 1.0 - q;
        Self::NORM / big_h.powi(D as i32) * t * t * t * t * (1.0 + 4.0 * q)
    }

    /// dW/dr (<= 0), 1/m^(D+1).
    #[inline]
    pub fn dw_dr(r: f64, h: f64) -> f64 {
        let big_h = Self::support(h);
        let q = r / big_h;
        if q >= 1.0 {
            return 0.0;
        }
        let t = 1.0 - q;
        -Self::NORM / big_h.powi(D as i32 + 1) * 20.0 * q * t * t * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Midpoint-rule integral of W over its support must be 1 in each dimension.
    fn integral<const D: usize>() -> f64 {
        let n = 20000;
        let h = 0.7;
        let big_h = WendlandC2::<D>::support(h);
        let dr = big_h / n as f64;
        (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                let shell = match D {
                    1 => 2.0,
                    2 => 2.0 * PI * r,
                    _ => 4.0 * PI * r * r,
                };
                WendlandC2::<D>::w(r, h) * shell * dr
            })
            .sum()
    }

    #[test]
    fn normalised_in_every_dimension() {
        assert!((integral::<1>() - 1.0).abs() < 1e-7);
        assert!((integral::<2>() - 1.0).abs() < 1e-7);
        assert!((integral::<3>() - 1.0).abs() < 1e-7);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        for r in [0.1, 0.5, 1.0, 1.3] {
            let e = 1e-6;
            let fd = (WendlandC2::<3>::w(r + e, 1.0) - WendlandC2::<3>::w(r - e, 1.0)) / (2.0 * e);
            assert!((fd - WendlandC2::<3>::dw_dr(r, 1.0)).abs() < 1e-7);
        }
    }

    /// Simple cubic lattice, spacing 1, h = 1: the full 3x3x3 block (26 neighbours) and
    /// -(1/3) sum_j V_j r W' = 0.964 (docs/method.md; 1 would be exact consistency).
    #[test]
    fn simple_cubic_lattice_sees_26_neighbours_and_sum_0_964() {
        let mut count = 0;
        let mut sum = 0.0;
        for i in -3i32..=3 {
            for j in -3i32..=3 {
                for k in -3i32..=3 {
                    let r = ((i * i + j * j + k * k) as f64).sqrt();
                    if r == 0.0 || r >= WendlandC2::<3>::support(1.0) {
                        continue;
                    }
                    count += 1;
                    sum += r * WendlandC2::<3>::dw_dr(r, 1.0);
                }
            }
        }
        assert_eq!(count, 26);
        let figure = -sum / 3.0;
        assert!((figure - 0.964).abs() < 5e-4, "figure {figure}");
    }
}
