//! Forward neighbour lists (for each real particle i, its neighbours j > i, ascending),
//! stored compactly. They are the largest scratch of a step after the points, so each
//! build chunk of CHUNK particles keeps its lists as 16-bit offsets j - i where every
//! offset of the chunk fits (in the lattice order neighbours lie within a few layers,
//! a few thousand indices), and as 32-bit indices otherwise (wall ghosts, numbered
//! after every real particle, or a cross-section wider than about 65 000 / 3 particles).
//! Both forms give the same neighbours in the same order, so which one a chunk takes
//! never changes a result. Each chunk refills its own buffer in place: a rebuild never
//! holds a second copy of the lists.

use rayon::prelude::*;

use super::CHUNK;

/// One build chunk's concatenated lists.
#[derive(Clone, Debug)]
enum ChunkLists {
    /// Offsets j - i.
    Narrow(Vec<u16>),
    /// Indices j.
    Wide(Vec<u32>),
}

impl Default for ChunkLists {
    fn default() -> Self {
        Self::Narrow(Vec::new())
    }
}

impl ChunkLists {
    fn capacity_bytes(&self) -> usize {
        match self {
            Self::Narrow(v) => 2 * v.capacity(),
            Self::Wide(v) => 4 * v.capacity(),
        }
    }
}

/// Refill `v` with `items`, keeping its buffer unless it is too small or holds far
/// more than they need (a buffer grown by doubling holds up to twice its lists).
fn refill<T: Copy>(v: &mut Vec<T>, items: impl ExactSizeIterator<Item = T>) {
    let needed = items.len();
    v.clear();
    if v.capacity() < needed || v.capacity() > needed + needed / 4 {
        *v = Vec::new();
        v.reserve_exact(needed + needed / 16);
    }
    v.extend(items);
}

/// One particle's listed neighbours ([`ForwardLists::iter`]).
pub enum Listed<'a> {
    /// Offsets from particle i.
    Narrow(usize, std::slice::Iter<'a, u16>),
    /// Indices.
    Wide(std::slice::Iter<'a, u32>),
}

impl Iterator for Listed<'_> {
    type Item = usize;

    #[inline(always)]
    fn next(&mut self) -> Option<usize> {
        match self {
            Listed::Narrow(i, offsets) => offsets.next().map(|&d| *i + d as usize),
            Listed::Wide(indices) => indices.next().map(|&j| j as usize),
        }
    }
}

/// The forward lists of n real particles.
#[derive(Clone, Debug, Default)]
pub struct ForwardLists {
    chunks: Vec<ChunkLists>,
    /// Where the list of particle i ends in its chunk's buffer; it starts where that
    /// of i - 1 ends, or at 0 for the first particle of a chunk.
    ends: Vec<u32>,
}

impl ForwardLists {
    /// Number of particles listed.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether no particle is listed.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Rebuild the lists of particles 0..n, in parallel over build chunks:
    /// `scan(i, out)` pushes the neighbours j > i of particle i onto `out`, which the
    /// lists then keep in ascending order.
    pub fn rebuild(&mut self, n: usize, scan: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.chunks
            .resize_with(n.div_ceil(CHUNK), ChunkLists::default);
        self.ends.clear();
        self.ends.resize(n, 0);
        self.chunks
            .par_iter_mut()
            .zip(self.ends.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each_init(Vec::new, |scratch: &mut Vec<u32>, (c, (lists, ends))| {
                scratch.clear();
                let first = c * CHUNK;
                let mut narrow = true;
                for (k, end) in ends.iter_mut().enumerate() {
                    let i = first + k;
                    let before = scratch.len();
                    scan(i, scratch);
                    // Ascending j: the pair order (and so every sum) then depends on
                    // the set of neighbours alone, not on the cells that found them.
                    scratch[before..].sort_unstable();
                    if let Some(&last) = scratch[before..].last() {
                        narrow &= last as usize - i <= u16::MAX as usize;
                    }
                    *end = scratch.len() as u32;
                }
                let mut i = first;
                let mut k = 0;
                // Offsets from each list's own particle: walk the ends alongside.
                let offsets = scratch.iter().enumerate().map(|(slot, &j)| {
                    while slot as u32 >= ends[k] {
                        k += 1;
                        i += 1;
                    }
                    (j as usize - i) as u16
                });
                match (narrow, &mut *lists) {
                    (true, ChunkLists::Narrow(v)) => refill(v, offsets),
                    (true, _) => {
                        let mut v = Vec::new();
                        refill(&mut v, offsets);
                        *lists = ChunkLists::Narrow(v);
                    }
                    (false, ChunkLists::Wide(v)) => refill(v, scratch.iter().copied()),
                    (false, _) => {
                        let mut v = Vec::new();
                        refill(&mut v, scratch.iter().copied());
                        *lists = ChunkLists::Wide(v);
                    }
                }
            });
    }

    /// The listed neighbours j > i of particle i, ascending, as an iterator: a loop
    /// over it keeps its body in place (a closure called from both forms' loops would
    /// be a call of its own).
    #[inline(always)]
    pub fn iter(&self, i: usize) -> Listed<'_> {
        let start = if i.is_multiple_of(CHUNK) {
            0
        } else {
            self.ends[i - 1] as usize
        };
        let end = self.ends[i] as usize;
        match &self.chunks[i / CHUNK] {
            ChunkLists::Narrow(v) => Listed::Narrow(i, v[start..end].iter()),
            ChunkLists::Wide(v) => Listed::Wide(v[start..end].iter()),
        }
    }

    /// `f(j)` for each listed neighbour j > i of particle i, ascending.
    #[inline]
    pub fn for_each(&self, i: usize, f: impl FnMut(usize)) {
        self.iter(i).for_each(f);
    }

    /// The largest listed neighbour of particle i below `bound` (i if none).
    pub fn farthest_below(&self, i: usize, bound: usize) -> usize {
        let mut far = i;
        self.for_each(i, |j| {
            if j < bound {
                far = j;
            }
        });
        far
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.chunks
            .iter()
            .map(ChunkLists::capacity_bytes)
            .sum::<usize>()
            + 4 * self.ends.capacity()
    }

    /// Build chunks in the 16-bit form, and all build chunks.
    pub fn narrow_chunks(&self) -> (usize, usize) {
        let narrow = self
            .chunks
            .iter()
            .filter(|c| matches!(c, ChunkLists::Narrow(_)))
            .count();
        (narrow, self.chunks.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lists of a made-up neighbourhood: each particle's neighbours at the given
    /// offsets, plus a "ghost" more than 16 bits above for every 1000th particle.
    fn lists(n: usize, offsets: &[usize]) -> (ForwardLists, Vec<Vec<usize>>) {
        let expected: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                let mut v: Vec<usize> = offsets.iter().map(|d| i + d).collect();
                if i % 1000 == 0 {
                    v.push(n + 70_000 + i);
                }
                v
            })
            .collect();
        let mut fl = ForwardLists::default();
        fl.rebuild(n, |i, out| {
            // Pushed out of order: the lists sort them.
            for &j in expected[i].iter().rev() {
                out.push(j as u32);
            }
        });
        (fl, expected)
    }

    fn listed(fl: &ForwardLists, i: usize) -> Vec<usize> {
        let mut v = vec![];
        fl.for_each(i, |j| v.push(j));
        v
    }

    #[test]
    fn both_forms_return_every_neighbour_in_order() {
        let n = 3 * CHUNK + 17;
        let (fl, expected) = lists(n, &[1, 7, 3600, 65_535]);
        // The "ghosts" make chunks 0..=2 wide; chunk 3 (12 288..) has none.
        assert_eq!(fl.narrow_chunks(), (1, 4));
        for (i, want) in expected.iter().enumerate() {
            assert_eq!(&listed(&fl, i), want, "particle {i}");
        }
        assert_eq!(fl.farthest_below(5, n), 5 + 3600);
        assert_eq!(fl.farthest_below(5, usize::MAX), 5 + 65_535);
        let (fl, expected) = lists(n, &[2, 40_000]);
        for (i, want) in expected.iter().enumerate() {
            assert_eq!(&listed(&fl, i), want, "particle {i}");
        }
    }

    #[test]
    fn chunks_without_far_neighbours_are_narrow_and_the_rest_wide() {
        let n = 4 * CHUNK;
        let mut fl = ForwardLists::default();
        // Chunk 2 has one offset past 16 bits.
        fl.rebuild(n, |i, out| {
            out.push((i + 1) as u32);
            if i == 2 * CHUNK + 5 {
                out.push((i + 65_536) as u32);
            }
        });
        assert_eq!(fl.narrow_chunks(), (3, 4));
        assert_eq!(
            listed(&fl, 2 * CHUNK + 5),
            vec![2 * CHUNK + 6, 2 * CHUNK + 65_541]
        );
        assert_eq!(listed(&fl, 3 * CHUNK), vec![3 * CHUNK + 1]);
        // A rebuild without it turns the chunk narrow again, in place of the wide one.
        fl.rebuild(n, |i, out| out.push((i + 1) as u32));
        assert_eq!(fl.narrow_chunks(), (4, 4));
        assert_eq!(listed(&fl, 2 * CHUNK + 5), vec![2 * CHUNK + 6]);
        // Narrow: 2 bytes an entry (and a little slack), plus 4 for each end.
        assert!(fl.bytes() <= n * (2 + 4) + n / 4, "{} bytes", fl.bytes());
    }

    #[test]
    fn empty_lists_and_particles_without_neighbours() {
        let mut fl = ForwardLists::default();
        fl.rebuild(0, |_, _| {});
        assert!(fl.is_empty());
        fl.rebuild(10, |i, out| {
            if i % 2 == 0 {
                out.push((i + 3) as u32)
            }
        });
        assert_eq!(fl.len(), 10);
        assert_eq!(listed(&fl, 1), Vec::<usize>::new());
        assert_eq!(listed(&fl, 4), vec![7]);
        assert_eq!(fl.farthest_below(1, 10), 1);
        assert_eq!(fl.farthest_below(8, 10), 8);
    }
}
