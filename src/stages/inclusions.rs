//! How the metal inclusions deform: each metal particle of the initial lattice belongs to
//! the inclusion whose centre is nearest (periodic cross-section); the shape of an
//! inclusion at a later time is the second-moment tensor of its particles' positions.
//! Particles keep their index through the run, so the membership found once holds.

use crate::sph::Vector;
use crate::sph::particles::State;
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// The particles of every inclusion.
#[derive(Clone, Debug, PartialEq)]
pub struct Membership {
    /// Particle indices of each inclusion, in index order.
    pub members: Vec<Vec<usize>>,
    /// Cross-section length of the periodic axes, m.
    pub period: f64,
}

/// Displacement `a - b` with the minimum image on the periodic axes (1..D).
fn separation<const D: usize>(a: &Vector<D>, b: &Vector<D>, period: f64) -> Vector<D> {
    let mut d = a - b;
    for k in 1..D {
        d[k] -= period * (d[k] / period).round();
    }
    d
}

/// Inclusion centres bucketed by x, one diameter per bucket, so that a point finds the
/// inclusion it lies in by looking at three buckets. Geometry marks lattice nodes with
/// it, and the analysis finds each inclusion's particles with it.
pub struct CentreIndex<'a, const D: usize> {
    centres: &'a [Vector<D>],
    buckets: BTreeMap<i64, Vec<usize>>,
    diameter: f64,
    radius_squared: f64,
    period: f64,
}

impl<'a, const D: usize> CentreIndex<'a, D> {
    /// Inclusions of `diameter` at `centres`, periodic with `period` across x.
    pub fn new(centres: &'a [Vector<D>], diameter: f64, period: f64) -> Self {
        let mut buckets: BTreeMap<i64, Vec<usize>> = BTreeMap::new();
        for (k, c) in centres.iter().enumerate() {
            buckets
                .entry((c[0] / diameter).floor() as i64)
                .or_default()
                .push(k);
        }
        Self {
            centres,
            buckets,
            diameter,
            radius_squared: 0.25 * diameter * diameter,
            period,
        }
    }

    /// The inclusion whose interior holds `x` (inclusions never overlap), if any.
    pub fn containing(&self, x: &Vector<D>) -> Option<usize> {
        let b = (x[0] / self.diameter).floor() as i64;
        self.buckets
            .range(b - 1..=b + 1)
            .flat_map(|(_, ks)| ks)
            .copied()
            .find(|&k| {
                separation(x, &self.centres[k], self.period).norm_squared() < self.radius_squared
            })
    }
}

impl Membership {
    /// Assign every metal particle (id 1) of `initial` to the inclusion of `index` that
    /// holds it (on the lattice every metal particle lies in one).
    pub fn find<const D: usize>(initial: &State<D>, index: &CentreIndex<D>) -> Self {
        let mut members = vec![Vec::new(); index.centres.len()];
        let p = &initial.particles;
        for i in (0..p.len()).filter(|&i| p.material[i] == 1) {
            if let Some(k) = index.containing(&p.x[i]) {
                members[k].push(i);
            }
        }
        Self {
            members,
            period: index.period,
        }
    }

    /// Centroid and second-moment tensor (covariance, m^2) of inclusion `k` in `state`;
    /// None with fewer than two particles.
    pub fn moments<const D: usize>(
        &self,
        state: &State<D>,
        k: usize,
    ) -> Option<(Vector<D>, DMatrix<f64>)> {
        let idx = &self.members[k];
        if idx.len() < 2 {
            return None;
        }
        let x = &state.particles.x;
        let origin = x[idx[0]];
        let rel: Vec<Vector<D>> = idx
            .iter()
            .map(|&i| separation(&x[i], &origin, self.period))
            .collect();
        let n = rel.len() as f64;
        let mean = rel.iter().fold(Vector::<D>::zeros(), |a, r| a + r) / n;
        let mut cov = DMatrix::<f64>::zeros(D, D);
        for r in &rel {
            let d = r - mean;
            for a in 0..D {
                for b in 0..D {
                    cov[(a, b)] += d[a] * d[b] / n;
                }
            }
        }
        let mut centroid = origin + mean;
        for a in 1..D {
            centroid[a] -= self.period * (centroid[a] / self.period).floor();
        }
        Some((centroid, cov))
    }
}

/// The shape measure of a second-moment tensor: the aspect ratio sqrt(lambda_max /
/// lambda_min) in 2 and 3 D (1 for a circle or sphere, larger as it flattens); in 1D,
/// where a layer can only get thinner, the thickness relative to `initial` (the 1x1
/// tensor of the same layer at t = 0).
pub fn shape(cov: &DMatrix<f64>, initial: &DMatrix<f64>) -> f64 {
    if cov.nrows() == 1 {
        return (cov[(0, 0)] / initial[(0, 0)]).sqrt();
    }
    let eig = cov.clone().symmetric_eigen().eigenvalues;
    let (lo, hi) = (eig.min(), eig.max());
    if lo > 0.0 {
        (hi / lo).sqrt()
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::Material;
    use crate::sph::lattice::{Initial, Lattice};
    use crate::sph::particles::Materials;

    /// A disc of lattice particles straddling the periodic edge, then squeezed to half
    /// its width along x: aspect ratio 1 before (to the lattice staircase), 2 after.
    #[test]
    fn a_disc_squeezed_along_x_has_aspect_ratio_two() {
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let (period, r) = (40.0, 8.0);
        let centre = Vector::<2>::new(20.0, 1.0);
        let lattice = Lattice::<2> {
            spacing: 0.5,
            lo: Vector::<2>::new(0.0, 0.0),
            counts: [80, 80],
        };
        let parts = lattice
            .fill(&materials, |x| {
                let inside = separation(x, &centre, period).norm() < r;
                Initial {
                    material: inside as u8,
                    rho: if inside { 19320.0 } else { 1000.0 },
                    p: 0.0,
                    v: Vector::<2>::zeros(),
                }
            })
            .unwrap();
        let mut state = State::new(parts);
        let centres = [centre];
        let m = Membership::find(&state, &CentreIndex::new(&centres, 2.0 * r, period));
        assert!(m.members[0].len() > 700, "{} particles", m.members[0].len());
        let (c0, cov0) = m.moments(&state, 0).unwrap();
        assert!(
            separation(&c0, &centre, period).norm() < 0.3,
            "centroid {c0}"
        );
        let a0 = shape(&cov0, &cov0);
        assert!((a0 - 1.0).abs() < 0.02, "initial aspect {a0}");
        for x in state.particles.x.iter_mut() {
            x[0] = centre[0] + 0.5 * (x[0] - centre[0]);
        }
        let (_, cov) = m.moments(&state, 0).unwrap();
        let a = shape(&cov, &cov0);
        assert!((a - 2.0).abs() < 0.04, "squeezed aspect {a}");
    }

    #[test]
    fn a_layer_compressed_to_two_thirds_reports_two_thirds() {
        let cov0 = DMatrix::from_element(1, 1, 9.0);
        let cov = DMatrix::from_element(1, 1, 4.0);
        assert!((shape(&cov, &cov0) - 2.0 / 3.0).abs() < 1e-15);
    }
}
