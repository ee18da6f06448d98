//! Derived state and ghosts: each point as its neighbours see it (the state with its
//! pressure, sound speed, size and two-shock vertex), derived and checked by the
//! state guards, and a wall ghost as its source mirrored through its wall.

use rayon::prelude::*;

use super::Neighbourhood;
use crate::physics::riemann::{RiemannSide, Vertex};
use crate::sph::boundary::{Ghost, Side, WallPlane, wall_planes};
use crate::sph::cell_grid::Positioned;
use crate::sph::domain::Domain;
use crate::sph::guard::{Failure, ParticleFailure, first_failure};
use crate::sph::particles::{Materials, Particles};
use crate::sph::{CHUNK, Vector};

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

/// Derived quantities of particle i, or the reason it is unphysical.
#[inline]
pub(super) fn derive<const D: usize>(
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

impl<const D: usize> Neighbourhood<D> {
    /// The view of a ghost: its source's, mirrored through its wall.
    pub(super) fn ghost_point(&self, g: &Ghost) -> Point<D> {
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
}
