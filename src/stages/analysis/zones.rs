//! The relaxation zone: how far behind the front the phases' velocities still differ.

use super::findings::{Findings, SnapshotResult};

/// A relaxation length over the snapshots that measure it: one snapshot's length moves
/// by 15-30 % from the next as the zone's tail passes single spheres, so a steady
/// zone's length is best read as the mean over every snapshot that sees all of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneSpread {
    /// Mean, in D (NaN when no snapshot counts).
    pub mean: f64,
    /// Sample standard deviation, in D (NaN with fewer than two snapshots).
    pub sd: f64,
    /// How many snapshots count: those no reflected wave may have reached whose zone
    /// for this threshold ends inside the shocked suspension (not a lower bound).
    pub count: usize,
}

/// The spread of threshold `i`'s relaxation length over `snapshots`.
pub fn zone_spread(snapshots: &[SnapshotResult], i: usize) -> ZoneSpread {
    let lengths: Vec<f64> = snapshots
        .iter()
        .filter(|s| !s.reflected && !s.at_least[i] && s.lengths[i].is_finite())
        .map(|s| s.lengths[i])
        .collect();
    let n = lengths.len();
    // 0 / 0 with no snapshot: NaN, as documented.
    let mean = lengths.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (lengths.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    ZoneSpread { mean, sd, count: n }
}

/// Each threshold's [`zone_spread`] over the findings' snapshots, for the report and the
/// output alike; none where the scene has no inclusions.
pub(super) fn zone_spreads(f: &Findings, thresholds: usize) -> Vec<ZoneSpread> {
    if !f.inclusions {
        return vec![];
    }
    (0..thresholds)
        .map(|i| zone_spread(&f.snapshots, i))
        .collect()
}

/// A relaxation length and whether it is only a lower bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneLength {
    /// Distance behind the front, in the caller's units.
    pub length: f64,
    /// The slip still exceeds the limit in the last bin looked at: the zone reaches
    /// back to the end of the shocked suspension, so it is at least `length` long and
    /// a longer run (or more suspension) would measure more.
    pub at_least: bool,
}

/// How far behind `front` the slip |u_f - u_M| last exceeds `limit`, looking at bins
/// between `back` and the front: 0 if it never does, NaN if no bin lies there (the
/// front has only just passed `back`: nothing is measured yet). The crossing is interpolated
/// linearly between the last bin above the limit and the finite bin behind it, so the
/// length is not rounded to the bin width (a quarter D is 15 % of the paper scene's
/// L(0.1), three times the 5 % a sensitivity study asks to resolve).
pub fn relaxation_length(
    x: &[f64],
    uf: &[f64],
    um: &[f64],
    front: f64,
    back: f64,
    limit: f64,
) -> ZoneLength {
    let slip = |b: usize| (uf[b] - um[b]).abs();
    let looked: Vec<usize> = (0..x.len())
        .filter(|&b| x[b] > back && x[b] <= front)
        .collect();
    if looked.is_empty() {
        return ZoneLength {
            length: f64::NAN,
            at_least: false,
        };
    }
    let Some(k) = looked.iter().position(|&b| slip(b) > limit) else {
        return ZoneLength {
            length: 0.0,
            at_least: false,
        };
    };
    let above = looked[k];
    // The nearest finite bin behind it is at or below the limit (it was looked at
    // first); with none, the zone reaches back to where the looking began.
    let below = looked[..k].iter().rev().find(|&&b| slip(b).is_finite());
    let crossing = match below {
        Some(&b) => x[b] + (limit - slip(b)) / (slip(above) - slip(b)) * (x[above] - x[b]),
        None => x[above],
    };
    // Where no finite bin lies behind the first one above the limit, the zone reaches
    // back past what the profiles hold (the contact, or a window's piston).
    ZoneLength {
        length: front - crossing,
        at_least: below.is_none(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relaxation_length_is_the_last_exceedance_behind_the_front() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let uf = [0.0, 0.0, 0.0, 0.0, 0.0, -2000.0];
        let um = [0.0, 5.0, 30.0, 100.0, 800.0, -2000.0];
        let front = 4.5;
        let zone = |back, limit| {
            let z = relaxation_length(&x, &uf, &um, front, back, limit);
            (z.length, z.at_least)
        };
        let close = |(a, a_least): (f64, bool), (b, b_least): (f64, bool)| {
            assert!((a - b).abs() < 1e-12 && a_least == b_least, "{a} {b}");
        };
        // 50 is crossed between x = 2 (slip 30) and x = 3 (100): at 2 + 20 / 70.
        close(zone(-1.0, 50.0), (4.5 - (2.0 + 20.0 / 70.0), false));
        // 20 between x = 1 (5) and x = 2 (30): at 1 + 15 / 25.
        close(zone(-1.0, 20.0), (4.5 - 1.6, false));
        // Every bin looked at (x = 3, 4) exceeds the limit: only a lower bound, from
        // the first bin looked at.
        close(zone(2.5, 1.0), (1.5, true));
        assert_eq!(zone(-1.0, 1000.0), (0.0, false));
        // The slip exceeds 4 from x = 1 on: the zone starts in the first bin looked at.
        close(zone(0.5, 4.0), (3.5, true));
        // Looking from x = 0 (slip 0), the crossing of 4 is at x = 0.8.
        close(zone(-1.0, 4.0), (3.7, false));
        // No bin between back and front: no measurement, not a zone of length 0.
        let none = relaxation_length(&x, &uf, &um, front, 4.2, 1.0);
        assert!(none.length.is_nan() && !none.at_least);
    }

    #[test]
    fn relaxation_length_of_an_exponential_slip_is_exact_at_any_bin_width() {
        // Slip 0.3 v0 exp(-(front - x) / 1.5): it falls to 0.1 v0 at 1.5 ln 3 behind
        // the front. Rounded to the bin, half a D would give 1.25 (-24 %); the linear
        // interpolation between bin centres errs by a small part of a bin.
        let (v0, decay, front) = (2000.0, 1.5, 10.0);
        let exact = decay * 3.0_f64.ln();
        for width in [0.05, 0.25, 0.5] {
            let x: Vec<f64> = (0..(front / width) as usize)
                .map(|b| (b as f64 + 0.5) * width)
                .collect();
            let uf: Vec<f64> = x
                .iter()
                .map(|x| -v0 + 0.3 * v0 * (-(front - x) / decay).exp())
                .collect();
            let um = vec![-v0; x.len()];
            let z = relaxation_length(&x, &uf, &um, front, 0.0, 0.1 * v0);
            assert!(!z.at_least);
            assert!(
                (z.length - exact).abs() < 0.01 * exact,
                "bin {width}: {} against {exact}",
                z.length
            );
        }
    }

    #[test]
    fn zone_spread_counts_only_clean_snapshots_that_see_the_whole_zone() {
        let snap = |l: f64, at_least: bool, reflected: bool| SnapshotResult {
            lengths: vec![l],
            at_least: vec![at_least],
            reflected,
            ..SnapshotResult::without_zone(0.0, 0.0, false, 1)
        };
        let snapshots = [
            snap(f64::NAN, false, false), // before the contact
            snap(1.0, true, false),       // the zone fills the shocked suspension
            snap(2.0, false, false),
            snap(3.0, false, false),
            snap(4.0, false, false),
            snap(9.0, false, true), // after a reflection
        ];
        let z = zone_spread(&snapshots, 0);
        assert_eq!((z.mean, z.count), (3.0, 3));
        assert!((z.sd - 1.0).abs() < 1e-12, "{}", z.sd);
        let one = zone_spread(&snapshots[..3], 0);
        assert_eq!((one.mean, one.count), (2.0, 1));
        assert!(one.sd.is_nan());
        let none = zone_spread(&snapshots[..2], 0);
        assert!(none.mean.is_nan() && none.count == 0);
    }
}
