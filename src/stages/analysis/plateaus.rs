//! Plateaus: the mean of a profile over a stretch of bins, and how far it strays.

/// Mean of the finite values of `f` over bins with centres in [lo, hi].
pub(super) fn plateau(x: &[f64], f: &[f64], lo: f64, hi: f64) -> f64 {
    let (sum, n) = x
        .iter()
        .zip(f)
        .filter(|(x, v)| **x >= lo && **x <= hi && v.is_finite())
        .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
    if n > 0 { sum / n as f64 } else { f64::NAN }
}

/// How far the bins of `f` with centres in [lo, hi] stray from their plateau (their
/// mean, [`plateau`]): max |f - plateau| / |plateau|. Behind a shock it measures the
/// post-shock oscillations a scheme leaves (a stability study's criterion); NaN where
/// there is no plateau.
pub fn oscillation(x: &[f64], f: &[f64], lo: f64, hi: f64) -> f64 {
    let level = plateau(x, f, lo, hi);
    let worst = x
        .iter()
        .zip(f)
        .filter(|(x, v)| **x >= lo && **x <= hi && v.is_finite())
        .map(|(_, v)| (v - level).abs())
        .fold(f64::NAN, f64::max);
    worst / level.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oscillation_is_the_largest_departure_from_the_plateau() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        // A plateau of 10 with a ringing of +-1 (and a NaN bin), then the front.
        let p = [10.0, 11.0, 9.0, f64::NAN, 10.0, 0.0];
        let a = oscillation(&x, &p, 0.0, 4.0);
        assert!((a - 0.1).abs() < 1e-12, "{a}");
        assert_eq!(oscillation(&x, &[10.0; 6], 0.0, 4.0), 0.0);
        assert!(oscillation(&x, &p, 6.0, 7.0).is_nan());
        // The front inside the window would count: the window must end before it.
        assert!(oscillation(&x, &p, 0.0, 5.0) > 0.9);
    }
}
