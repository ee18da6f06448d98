//! Neighbour search by cell lists. Cells are at least half a reach wide, so all
//! neighbours of a point lie in its 5^D block of cells, of which only those whose box
//! comes within the reach of the point are scanned: in 3D at most 15.6 reach^3 of
//! space, less after that cut, against 27 reach^3 for the 3^D block of reach-wide
//! cells. Periodic axes wrap, with the minimum-image displacement. Points are bucketed
//! by a stable counting sort, so the order in which a point meets its candidates is
//! fixed by the input order alone.

use super::Vector;
use super::domain::{Axis, Domain};

/// Anything with a position: the grid buckets positions or richer point records alike.
pub trait Positioned<const D: usize> {
    /// Position, m.
    fn position(&self) -> &Vector<D>;
}

impl<const D: usize> Positioned<D> for Vector<D> {
    #[inline]
    fn position(&self) -> &Vector<D> {
        self
    }
}

/// Cells per reach along each axis: the stencil spans -SUB..=SUB cells.
const SUB: usize = 2;

/// Cell `c` of a periodic axis of `n` cells, brought into 0..n: `c.rem_euclid(n)`,
/// without its integer division where one period's shift suffices (every call but on
/// an axis of fewer cells than the stencil spans): the list scan does this for every
/// cell of every particle's block.
#[inline]
fn wrap_cell(c: i64, n: i64) -> i64 {
    if (0..n).contains(&c) {
        c
    } else if (-n..0).contains(&c) {
        c + n
    } else if (n..2 * n).contains(&c) {
        c - n
    } else {
        c.rem_euclid(n)
    }
}

/// Cell lists over a set of points.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    width: [f64; D],
    n: [usize; D],
    period: [Option<f64>; D],
    /// Per axis, the period and half of it (0 and infinity on an axis that does not
    /// wrap), for a minimum image without branches.
    wrap: [(f64, f64); D],
    /// start[c]..start[c+1] index `order` for the points of cell c.
    start: Vec<u32>,
    order: Vec<u32>,
    cell: Vec<u32>,
}

impl<const D: usize> Default for CellGrid<D> {
    fn default() -> Self {
        Self {
            origin: [0.0; D],
            width: [1.0; D],
            n: [1; D],
            period: [None; D],
            wrap: [(0.0, f64::INFINITY); D],
            start: Vec::new(),
            order: Vec::new(),
            cell: Vec::new(),
        }
    }
}

impl<const D: usize> CellGrid<D> {
    /// Bucket `points` into cells no narrower than `reach` / 2 (m), `reach` being the
    /// largest distance a caller asks about. Periodic axes must be at least two kernel
    /// supports long (`support`, m), so each interacting pair meets through one image
    /// only.
    pub fn build<P: Positioned<D>>(
        &mut self,
        points: &[P],
        support: f64,
        reach: f64,
        domain: &Domain<D>,
    ) -> Result<(), String> {
        if !(support > 0.0 && support.is_finite() && reach >= support) {
            return Err(format!(
                "support radius {support} m is not positive (reach {reach} m)"
            ));
        }
        for k in 0..D {
            match domain.axes[k] {
                Axis::Periodic { lo, length } => {
                    if length < 2.0 * support {
                        return Err(format!(
                            "periodic axis {k} is {length:.4e} m long, less than two kernel supports ({:.4e} m)",
                            2.0 * support
                        ));
                    }
                    let n = ((SUB as f64 * length / reach).floor() as usize).max(1);
                    self.origin[k] = lo;
                    self.width[k] = length / n as f64;
                    self.n[k] = n;
                    self.period[k] = Some(length);
                    self.wrap[k] = (length, 0.5 * length);
                }
                Axis::Open | Axis::Walls { .. } => {
                    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                    for p in points {
                        lo = lo.min(p.position()[k]);
                        hi = hi.max(p.position()[k]);
                    }
                    if points.is_empty() {
                        (lo, hi) = (0.0, 0.0);
                    }
                    let width = reach / SUB as f64;
                    let n = (((hi - lo) / width).floor() as usize + 1).min(1 << 24);
                    self.origin[k] = lo;
                    self.width[k] = width;
                    self.n[k] = n;
                    self.period[k] = None;
                    self.wrap[k] = (0.0, f64::INFINITY);
                }
            }
        }
        let n_cells: usize = self.n.iter().product();
        if n_cells > u32::MAX as usize / 2 {
            return Err(format!(
                "{n_cells} cells: the particle cloud is too sparse for cell lists"
            ));
        }
        let mut cell = std::mem::take(&mut self.cell);
        cell.clear();
        cell.extend(points.iter().map(|p| self.cell_index(p.position()) as u32));
        self.cell = cell;
        self.start.clear();
        self.start.resize(n_cells + 1, 0);
        for &c in &self.cell {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            self.start[c + 1] += self.start[c];
        }
        self.order.clear();
        self.order.resize(points.len(), 0);
        let mut fill = self.start.clone();
        for (i, &c) in self.cell.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        Ok(())
    }

    #[inline(always)]
    fn axis_cell(&self, k: usize, x: f64) -> usize {
        let f = ((x - self.origin[k]) / self.width[k]).floor();
        match self.period[k] {
            Some(_) => wrap_cell(f as i64, self.n[k] as i64) as usize,
            None => (f.max(0.0) as usize).min(self.n[k] - 1),
        }
    }

    #[inline(always)]
    fn cell_index(&self, p: &Vector<D>) -> usize {
        // x slowest, like the lattice order, so consecutive particles share cells.
        let mut c = 0;
        for k in 0..D {
            c = c * self.n[k] + self.axis_cell(k, p[k]);
        }
        c
    }

    /// Minimum-image displacement b - a.
    #[inline(always)]
    pub fn displacement(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut dx = b - a;
        for k in 0..D {
            // Positions stay within a fraction of a period of [lo, lo + L) (they are
            // wrapped after every step), so one conditional shift is the minimum image.
            // Selects, not branches: this runs for every candidate pair.
            let (length, half) = self.wrap[k];
            let down = if dx[k] > half { length } else { 0.0 };
            let up = if dx[k] < -half { length } else { 0.0 };
            dx[k] = dx[k] - down + up;
        }
        dx
    }

    /// Call `f(j, x_j - x_i)` for every point j > i in the cells of point i's 5^D
    /// block whose box comes within `reach` (m, at most the build's) of point i, in a
    /// fixed order. The caller filters by distance. Only j > i: the neighbour lists
    /// hold each pair once, and testing the index first spares half the candidates
    /// the load of their position.
    ///
    /// Cells are numbered with the last axis fastest, so the cells of one row along it
    /// hold consecutive points: each row of the block is scanned as one or two (where
    /// it wraps) contiguous runs, cut to the cells the reach allows.
    #[inline(always)]
    pub fn for_each_candidate_above<P: Positioned<D>>(
        &self,
        i: usize,
        points: &[P],
        reach: f64,
        mut f: impl FnMut(usize, Vector<D>),
    ) {
        const SPAN: usize = 2 * SUB + 1;
        let xi = points[i].position();
        // Per axis: the cells of the block, with the squared gap between point i and
        // each; up to five, deduplicated (and not pruned) where a periodic axis has
        // fewer than five cells.
        let mut axis_cells = [[0usize; SPAN]; D];
        let mut axis_gap2 = [[0.0f64; SPAN]; D];
        let mut axis_len = [0usize; D];
        for k in 0..D {
            let w = self.width[k];
            let c = self.axis_cell(k, xi[k]) as i64;
            // Offset of point i from the low face of its cell (any value for a point
            // clamped into an end cell: the gaps below stay exact).
            let f = match self.period[k] {
                Some(_) => xi[k] - self.origin[k] - ((xi[k] - self.origin[k]) / w).floor() * w,
                None => xi[k] - self.origin[k] - c as f64 * w,
            };
            let n = self.n[k] as i64;
            let prune = self.period[k].is_none() || self.n[k] >= SPAN;
            let mut len = 0;
            for off in -(SUB as i64)..=SUB as i64 {
                let mut cc = c + off;
                if self.period[k].is_some() {
                    cc = wrap_cell(cc, n);
                } else if cc < 0 || cc >= n {
                    continue;
                }
                let cc = cc as usize;
                if axis_cells[k][..len].contains(&cc) {
                    continue;
                }
                let gap = match off {
                    0 => 0.0,
                    o if o > 0 => o as f64 * w - f,
                    o => f + (-o - 1) as f64 * w,
                };
                axis_cells[k][len] = cc;
                axis_gap2[k][len] = if prune { gap.max(0.0).powi(2) } else { 0.0 };
                len += 1;
            }
            axis_len[k] = len;
        }
        let reach2 = reach * reach;
        let last = D - 1;
        let (row_cells, row_gap2) = (&axis_cells[last][..axis_len[last]], &axis_gap2[last]);
        let n_last = self.n[last];
        // Odometer over the rows (every axis but the last).
        let mut idx = [0usize; D];
        loop {
            let mut row = 0;
            let mut gap2 = 0.0;
            for k in 0..last {
                row = row * self.n[k] + axis_cells[k][idx[k]];
                gap2 += axis_gap2[k][idx[k]];
            }
            if gap2 < reach2 {
                // The row's cells within reach, as runs of consecutive cell numbers.
                let base = row * n_last;
                let mut run: Option<(usize, usize)> = None;
                for (m, &cc) in row_cells.iter().enumerate() {
                    if gap2 + row_gap2[m] >= reach2 {
                        continue;
                    }
                    run = match run {
                        Some((lo, hi)) if cc == hi + 1 => Some((lo, cc)),
                        Some((lo, hi)) => {
                            self.scan_cells(i, xi, points, base + lo, base + hi, &mut f);
                            Some((cc, cc))
                        }
                        None => Some((cc, cc)),
                    };
                }
                if let Some((lo, hi)) = run {
                    self.scan_cells(i, xi, points, base + lo, base + hi, &mut f);
                }
            }
            let mut k = 0;
            loop {
                if k >= last {
                    return;
                }
                idx[k] += 1;
                if idx[k] < axis_len[k] {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
        }
    }

    /// `f(j, x_j - x_i)` for the points j > i of cells c_lo..=c_hi (one run of a row),
    /// `xi` being point i's position.
    /// A method, not a closure, so that it inlines into the callers' wide twins.
    #[inline(always)]
    fn scan_cells<P: Positioned<D>>(
        &self,
        i: usize,
        xi: &Vector<D>,
        points: &[P],
        c_lo: usize,
        c_hi: usize,
        f: &mut impl FnMut(usize, Vector<D>),
    ) {
        let (s, e) = (self.start[c_lo] as usize, self.start[c_hi + 1] as usize);
        for &j in &self.order[s..e] {
            let j = j as usize;
            if j > i {
                f(j, self.displacement(xi, points[j].position()));
            }
        }
    }

    /// Bytes held by the grid.
    pub fn bytes(&self) -> usize {
        4 * (self.start.capacity() + self.order.capacity() + self.cell.capacity())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pseudo-random cloud, with no dependency on a random crate.
    fn cloud<const D: usize>(n: usize, box_len: f64) -> Vec<Vector<D>> {
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| Vector::<D>::from_fn(|_, _| box_len * next()))
            .collect()
    }

    fn check_against_brute_force<const D: usize>(domain: Domain<D>, support: f64) {
        let pts = cloud::<D>(600, 1.0);
        let mut grid = CellGrid::<D>::default();
        grid.build(&pts, support, support, &domain).unwrap();
        for i in 0..pts.len() {
            let mut found = vec![];
            grid.for_each_candidate_above(i, &pts, support, |j, dx| {
                if dx.norm() < support {
                    found.push((j, dx));
                }
            });
            let mut brute = vec![];
            for j in i + 1..pts.len() {
                let dx = grid.displacement(&pts[i], &pts[j]);
                if dx.norm() < support {
                    brute.push((j, dx));
                }
            }
            found.sort_by_key(|p| p.0);
            assert_eq!(found, brute, "point {i}");
        }
    }

    #[test]
    fn matches_brute_force_open_3d() {
        check_against_brute_force::<3>(
            Domain {
                axes: [Axis::Open; 3],
            },
            0.13,
        );
    }

    #[test]
    fn matches_brute_force_periodic_3d() {
        let p = Axis::Periodic {
            lo: 0.0,
            length: 1.0,
        };
        check_against_brute_force::<3>(
            Domain {
                axes: [Axis::Open, p, p],
            },
            0.17,
        );
        // Two and three cells across a periodic axis: the deduplicated stencil.
        check_against_brute_force::<3>(Domain { axes: [p, p, p] }, 0.45);
        check_against_brute_force::<3>(Domain { axes: [p, p, p] }, 0.33);
    }

    #[test]
    fn matches_brute_force_1d_and_2d() {
        check_against_brute_force::<1>(Domain { axes: [Axis::Open] }, 0.01);
        let p = Axis::Periodic {
            lo: 0.0,
            length: 1.0,
        };
        check_against_brute_force::<2>(
            Domain {
                axes: [Axis::Open, p],
            },
            0.08,
        );
    }

    #[test]
    fn wrapped_cells_are_the_euclidean_remainder() {
        for n in 1..12i64 {
            for c in -40..40i64 {
                assert_eq!(wrap_cell(c, n), c.rem_euclid(n), "cell {c} of {n}");
            }
        }
    }

    #[test]
    fn short_periodic_axis_is_an_error() {
        let p = Axis::Periodic {
            lo: 0.0,
            length: 1.0,
        };
        let mut grid = CellGrid::<2>::default();
        let err = grid
            .build(&cloud::<2>(10, 1.0), 0.6, 0.6, &Domain { axes: [p, p] })
            .unwrap_err();
        assert!(err.contains("two kernel supports"), "{err}");
    }
}
