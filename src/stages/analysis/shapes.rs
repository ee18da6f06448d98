//! What the inclusions look like: their aspect ratio and integrity either side of
//! the front.

use super::integrity::{self, Integrity};
use crate::sph::Vector;
use crate::sph::domain::Domain;
use crate::sph::particles::State;
use crate::stages::inclusions::{Membership, shape};
use nalgebra::DMatrix;

/// Mean aspect ratio of the inclusions wholly behind and wholly ahead of `front` in
/// `state` (NaN where there are none), against their shapes `initial` at t = 0 (None
/// for an inclusion that has no shape to compare with). In a window, an inclusion
/// some of whose particles are not in it at that moment (they have left, or not yet
/// entered) has no shape there and does not count.
pub(super) fn mean_shapes<const D: usize>(
    membership: &Membership,
    initial: &[Option<DMatrix<f64>>],
    state: &State<D>,
    front: f64,
    d: f64,
) -> (f64, f64) {
    let (mut behind, mut ahead) = ((0.0, 0usize), (0.0, 0usize));
    for (i, s0) in initial.iter().enumerate() {
        if membership.members[i]
            .iter()
            .any(|&j| !state.particles.is_present(j))
        {
            continue;
        }
        let (Some(s0), Some((centroid, cov))) = (s0, membership.moments(state, i)) else {
            continue;
        };
        let a = shape(&cov, s0);
        if centroid[0] < front - 0.5 * d {
            behind = (behind.0 + a, behind.1 + 1);
        } else if centroid[0] > front + 0.5 * d {
            ahead = (ahead.0 + a, ahead.1 + 1);
        }
    }
    let mean = |(s, n): (f64, usize)| if n > 0 { s / n as f64 } else { f64::NAN };
    (mean(behind), mean(ahead))
}

/// The inclusions' integrity behind and ahead of the front (more than D / 2 from it),
/// with neighbours within 1.5 lattice spacings. A particle is isolated with at most two
/// metal neighbours (a filament one particle thick, in 2D and 3D), in 1D with none (a
/// layer one particle thick).
pub(super) fn integrity_around<const D: usize>(
    state: &State<D>,
    owner: &[u32],
    front: f64,
    d: f64,
    spacing: f64,
    domain: &Domain<D>,
) -> Result<[Integrity; 2], String> {
    // Only the particles there (a window's output has slots for those not in it).
    let p = &state.particles;
    let present: Vec<usize> = (0..p.len()).filter(|&i| p.is_present(i)).collect();
    let x: Vec<Vector<D>> = present.iter().map(|&i| p.x[i]).collect();
    let owner: Vec<u32> = present.iter().map(|&i| owner[i]).collect();
    let side = |keep: &dyn Fn(f64) -> bool| -> Result<Integrity, String> {
        let region: Vec<bool> = x.iter().map(|p| keep(p[0])).collect();
        let few = if D == 1 { 0 } else { 2 };
        integrity::measure(&x, &owner, &region, 1.5 * spacing, few, domain)
    };
    Ok([
        side(&|x| x < front - 0.5 * d)?,
        side(&|x| x > front + 0.5 * d)?,
    ])
}

#[cfg(test)]
mod tests {
    use super::mean_shapes;
    use crate::sph::Vector;
    use crate::stages::analysis::test_states::at_rest;
    use crate::stages::inclusions::Membership;

    #[test]
    fn an_inclusion_with_particles_out_of_the_window_has_no_shape() {
        // 1D: two inclusions of two particles each, both behind the front at x = 10;
        // the first stretched to twice its initial spread, the second with one
        // particle not in the window (NaN), which must not count.
        let at = |x: f64| Vector::<1>::new(x);
        let initial = at_rest(&[0.0, 1.0, 3.0, 4.0], &[1.0; 4], &[1; 4]);
        let membership = Membership {
            members: vec![vec![0, 1], vec![2, 3]],
            period: 1.0,
        };
        let shapes0: Vec<_> = (0..2)
            .map(|k| membership.moments(&initial, k).map(|m| m.1))
            .collect();
        let mut now = initial.clone();
        now.particles.x = vec![at(0.0), at(2.0), at(3.0), at(f64::NAN)];
        let (behind, ahead) = mean_shapes(&membership, &shapes0, &now, 10.0, 1.0);
        assert_eq!(behind, 2.0);
        assert!(ahead.is_nan());
    }
}
