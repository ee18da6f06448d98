//! Wave speeds fitted to a front's trajectory.

/// Least-squares slope of x over t; with one point, the slope from `origin` (t, x).
pub(super) fn speed(points: &[(f64, f64)], origin: (f64, f64)) -> f64 {
    match points {
        [] => f64::NAN,
        [(t, x)] => (x - origin.1) / (t - origin.0),
        _ => {
            let n = points.len() as f64;
            let (mt, mx) = points
                .iter()
                .fold((0.0, 0.0), |(a, b), (t, x)| (a + t / n, b + x / n));
            let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (t, x)| {
                (a + (t - mt) * (x - mx), b + (t - mt) * (t - mt))
            });
            num / den
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_fits_a_line_or_uses_the_origin() {
        let pts = [(1.0, 3.0), (2.0, 5.0), (3.0, 7.0)];
        assert!((speed(&pts, (0.0, 0.0)) - 2.0).abs() < 1e-12);
        assert!((speed(&pts[..1], (0.0, -1.0)) - 4.0).abs() < 1e-12);
        assert!(speed(&[], (0.0, 0.0)).is_nan());
    }
}
