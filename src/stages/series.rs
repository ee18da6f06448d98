//! The dense time series of the impact: section-averaged profiles (the average
//! stage's fields, over the whole box) recorded at evenly spaced times while the run
//! goes, so that the x-t diagram and the front's trajectory rest on a few hundred
//! times rather than on the handful of particle snapshots that fit on disk. A record is
//! taken at the end of the first step at or after each requested time, so recording
//! never changes the steps; rows go into the checkpoints, so a resumed run records the
//! same rows as an uninterrupted one.

use super::average::{Bins, section_average};
use crate::io::schema::PROFILE_VARS;
use crate::sph::particles::{Materials, State};

/// Records rows of [t, field 0 over the bins, field 1 over the bins, ...].
pub struct SeriesRecorder {
    bins: Bins,
    materials: Materials,
    /// Time of the first record, s (0, or a window's first instant).
    start: f64,
    /// Requested spacing in time, s.
    every: f64,
    /// Number of records requested after t = 0 (record k at k * every, k = 0..=count).
    count: u32,
    /// The rows so far, flattened.
    pub rows: Vec<f64>,
}

impl SeriesRecorder {
    /// `count` records over (`start`, `t_end`] (plus the one at `start`, which is 0
    /// unless a window starts later), continuing `rows` from a checkpoint.
    pub fn new(
        bins: Bins,
        materials: Materials,
        (start, t_end): (f64, f64),
        count: u32,
        rows: Vec<f64>,
    ) -> Self {
        Self {
            bins,
            materials,
            start,
            every: if count > 0 {
                (t_end - start) / count as f64
            } else {
                f64::INFINITY
            },
            count,
            rows,
        }
    }

    /// Bins along x.
    pub fn bins(&self) -> usize {
        self.bins.count
    }

    /// Values in one row.
    pub fn row_len(&self) -> usize {
        1 + PROFILE_VARS.len() * self.bins.count
    }

    fn recorded(&self) -> usize {
        self.rows.len() / self.row_len()
    }

    /// Record `state` if its time has reached the next requested one.
    pub fn observe<const D: usize>(&mut self, state: &State<D>) -> Result<(), String> {
        let next = self.recorded();
        if self.count == 0 || next > self.count as usize {
            return Ok(());
        }
        // The comparison allows for the round-off of t accumulated over many steps.
        if state.t < (self.start + next as f64 * self.every) * (1.0 - 1e-12) {
            return Ok(());
        }
        let fields = section_average(state, &self.materials, &self.bins)
            .map_err(|e| format!("time series at t = {:e} s: {e}", state.t))?;
        self.rows.push(state.t);
        for f in fields {
            self.rows.extend(f);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::profiles::ProfileSet;
    use crate::physics::material::Material;
    use crate::sph::Vector;
    use crate::sph::lattice::{Initial, Lattice};

    /// The rows of [`SeriesRecorder`] as a profile set (the layout the impact writes
    /// them out in, as `series_*` variables) on `bins` (times, bin centres and
    /// each field row-major [record][bin]).
    fn decode(rows: &[f64], bins: &Bins) -> Result<ProfileSet, String> {
        let (n_fields, n_bins) = (PROFILE_VARS.len(), bins.count);
        let len = 1 + n_fields * n_bins;
        if !rows.len().is_multiple_of(len) {
            return Err(format!(
                "time series of {} values is not a whole number of rows of {len} ({n_bins} bins)",
                rows.len()
            ));
        }
        let records = rows.len() / len;
        let mut set = ProfileSet {
            times: Vec::with_capacity(records),
            x: bins.centres(),
            fields: vec![Vec::with_capacity(records * n_bins); n_fields],
        };
        for row in rows.chunks_exact(len) {
            set.times.push(row[0]);
            for (f, field) in set.fields.iter_mut().enumerate() {
                field.extend_from_slice(&row[1 + f * n_bins..1 + (f + 1) * n_bins]);
            }
        }
        Ok(set)
    }

    fn state(t: f64) -> State<1> {
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let lattice = Lattice::<1> {
            spacing: 1.0,
            lo: Vector::<1>::new(0.0),
            counts: [4],
        };
        let parts = lattice
            .fill(&materials, |x| Initial {
                material: 0,
                rho: 1000.0,
                p: 0.0,
                v: Vector::<1>::new(x[0]),
            })
            .unwrap();
        let mut s = State::new(parts);
        s.t = t;
        s
    }

    /// Records fall at the first time at or after each requested one, once each, and
    /// decode back to the section averages of those states.
    #[test]
    fn records_once_per_requested_time_and_decodes() {
        let bins = Bins {
            lo: 0.0,
            width: 2.0,
            count: 2,
        };
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let mut rec = SeriesRecorder::new(bins, materials.clone(), (0.0, 1.0), 4, Vec::new());
        for t in [0.0, 0.1, 0.2, 0.26, 0.3, 0.5, 0.74, 0.76, 1.0, 1.1] {
            rec.observe(&state(t)).unwrap();
        }
        let set = decode(&rec.rows, &bins).unwrap();
        assert_eq!(set.times, vec![0.0, 0.26, 0.5, 0.76, 1.0]);
        let expected = section_average(&state(0.5), &materials, &bins).unwrap();
        let u = PROFILE_VARS
            .iter()
            .position(|v| v.name == "velocity_x_fluid")
            .unwrap();
        assert_eq!(set.field("velocity_x_fluid", 2), &expected[u][..]);
        assert_eq!(set.field("velocity_x_fluid", 2), &[1.0, 3.0]);
        assert!(decode(&rec.rows[1..], &bins).is_err());
    }

    #[test]
    fn zero_count_records_nothing() {
        let bins = Bins {
            lo: 0.0,
            width: 2.0,
            count: 2,
        };
        let materials = Materials(vec![Material::water(), Material::gold()]);
        let mut rec = SeriesRecorder::new(bins, materials, (0.0, 1.0), 0, Vec::new());
        rec.observe(&state(0.0)).unwrap();
        assert!(rec.rows.is_empty());
    }
}
