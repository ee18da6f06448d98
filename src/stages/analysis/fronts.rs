//! Where the front is: the level crossings of a velocity profile.

use crate::stages::exact::waves::Waves;

/// Where `u` (bins at `x`, scanned from the right, NaN bins skipped) first rises above
/// `level`, interpolated between bin centres; None if the first bin already does or
/// none does.
pub fn front_position(x: &[f64], u: &[f64], level: f64) -> Option<f64> {
    let mut ahead: Option<usize> = None;
    for b in (0..x.len()).rev().filter(|&b| u[b].is_finite()) {
        if u[b] > level {
            let a = ahead?;
            let w = (level - u[b]) / (u[a] - u[b]);
            return Some(x[b] + w * (x[a] - x[b]));
        }
        ahead = Some(b);
    }
    None
}

/// The front of the mixture velocity profile `u` at time `t`: where it crosses halfway
/// between the state ahead (-v0) and the one behind (at rest in the fluid, the mixture
/// velocity once the shock is in the suspension).
pub(super) fn front_at(waves: &Waves, x: &[f64], u: &[f64], t: f64) -> f64 {
    front_position(x, u, 0.5 * (velocity_behind(waves, t) - waves.v0)).unwrap_or(f64::NAN)
}

/// The leading edge of the mixture velocity profile `u` at time `t`: where it first
/// departs from the state ahead (-v0) by 1 % of the jump to the state behind (as in
/// [`front_at`]); the state ahead is uniform to round-off, so 1 % is well clear of it.
pub(super) fn leading_edge(waves: &Waves, x: &[f64], u: &[f64], t: f64) -> f64 {
    let level = -waves.v0 + 0.01 * (velocity_behind(waves, t) + waves.v0);
    front_position(x, u, level).unwrap_or(f64::NAN)
}

/// The velocity behind the wave at time `t`: at rest in the fluid, the mixture's once
/// the shock is in the suspension.
fn velocity_behind(waves: &Waves, t: f64) -> f64 {
    if t > waves.contact_time {
        waves.mixture_velocity
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_is_interpolated_where_the_velocity_crosses_the_level() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let u = [0.0, 0.0, -500.0, -2000.0, f64::NAN];
        // Halfway level -1000 lies between x = 2 (-500) and x = 3 (-2000): at 2 + 1/3.
        let f = front_position(&x, &u, -1000.0).unwrap();
        assert!((f - (2.0 + 1.0 / 3.0)).abs() < 1e-12, "{f}");
        assert_eq!(front_position(&x, &[0.0; 5], -1000.0), None);
        assert_eq!(front_position(&x, &[-2000.0; 5], -1000.0), None);
    }
}
