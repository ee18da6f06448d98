//! Rigid walls by mirror ghosts (docs/method.md, "Walls and periodic axes"): every
//! particle within one support of a wall gets an image at the mirrored position with
//! normal velocity 2 U_w - u_n and everything else copied. A particle and its own image
//! then solve to u* = U_w and the piston pressure exactly. Ghosts are neighbours, never
//! integrated; what they exchange with real particles is the wall's impulse and work.

use super::domain::Domain;
use super::{Matrix, Vector};

/// Which end of the walled axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The low-coordinate wall.
    Low = 0,
    /// The high-coordinate wall.
    High = 1,
}

/// One mirror image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ghost {
    /// The real particle it images.
    pub source: u32,
    /// Which wall.
    pub side: Side,
}

/// A wall plane at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallPlane {
    /// Axis normal to the wall.
    pub axis: usize,
    /// Position, m.
    pub x: f64,
    /// Velocity along the axis, m/s.
    pub u: f64,
    /// Which end.
    pub side: Side,
}

impl WallPlane {
    /// Mirror a position through the plane.
    #[inline]
    pub fn mirror_position<const D: usize>(&self, x: &Vector<D>) -> Vector<D> {
        let mut y = *x;
        y[self.axis] = 2.0 * self.x - x[self.axis];
        y
    }

    /// Mirror a velocity: normal component 2 U_w - u_n, tangential ones copied.
    #[inline]
    pub fn mirror_velocity<const D: usize>(&self, v: &Vector<D>) -> Vector<D> {
        let mut w = *v;
        w[self.axis] = 2.0 * self.u - v[self.axis];
        w
    }

    /// Mirror a gradient (of a scalar).
    #[inline]
    pub fn mirror_gradient<const D: usize>(&self, g: &Vector<D>) -> Vector<D> {
        let mut h = *g;
        h[self.axis] = -g[self.axis];
        h
    }

    /// Mirror a velocity gradient dv_a/dx_b: R J R with R the reflection.
    #[inline]
    pub fn mirror_tensor<const D: usize>(&self, j: &Matrix<D>) -> Matrix<D> {
        let mut k = *j;
        for b in 0..D {
            if b != self.axis {
                k[(self.axis, b)] = -j[(self.axis, b)];
                k[(b, self.axis)] = -j[(b, self.axis)];
            }
        }
        k
    }
}

/// The wall planes of `domain` at time t.
pub fn wall_planes<const D: usize>(domain: &Domain<D>, t: f64) -> Vec<WallPlane> {
    let mut planes = Vec::new();
    if let Some((axis, lo, hi)) = domain.walls() {
        for (wall, side) in [(lo, Side::Low), (hi, Side::High)] {
            if let Some(w) = wall {
                planes.push(WallPlane {
                    axis,
                    x: w.position(t),
                    u: w.velocity,
                    side,
                });
            }
        }
    }
    planes
}

/// Ghosts of every particle closer than `reach` (m) to a wall, in a fixed order (wall
/// by wall, particle index ascending).
pub fn mirror_ghosts<const D: usize>(
    x: &[Vector<D>],
    planes: &[WallPlane],
    reach: f64,
    out: &mut Vec<Ghost>,
) {
    out.clear();
    for plane in planes {
        for (i, xi) in x.iter().enumerate() {
            let gap = (xi[plane.axis] - plane.x).abs();
            if gap < reach {
                out.push(Ghost {
                    source: i as u32,
                    side: plane.side,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_tensor_is_reflection_conjugate() {
        let plane = WallPlane {
            axis: 0,
            x: 0.0,
            u: 0.0,
            side: Side::Low,
        };
        let j = Matrix::<3>::from_fn(|a, b| (3 * a + b) as f64 + 1.0);
        let mut r = Matrix::<3>::identity();
        r[(0, 0)] = -1.0;
        assert_eq!(plane.mirror_tensor(&j), r * j * r);
    }
}
