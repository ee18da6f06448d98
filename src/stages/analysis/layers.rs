//! The density that mass conservation gives a shocked region, from how far apart the
//! initial lattice's layers (planes of particles normal to x) now lie: the mass of
//! some consecutive layers over the volume they span. The particles' own densities
//! are integrated by the continuity equation, and through a strong shock those need
//! not add up to the volume the particles fill (the planar Noh plateau is 5.4 % above
//! its spacing density at every resolution); beside the bin averages, this measures by
//! how much, and so how much of a plateau's EOS pressure is that offset. It holds where
//! the layers stay planes (columns, slabs); where the flow mixes them, as round the
//! spheres of a suspension, a layer's position is no longer one number.

use std::collections::BTreeMap;

/// One initial layer: its particles' summed mass and position along x.
#[derive(Clone, Copy, Default)]
struct Layer {
    count: usize,
    mass: f64,
    x_sum: f64,
}

impl Layer {
    fn mean_x(&self) -> f64 {
        self.x_sum / self.count as f64
    }
}

/// Where the initial lattice's layers are now, and what they weigh.
pub struct Layers {
    layers: BTreeMap<i64, Layer>,
    area: f64,
}

impl Layers {
    /// The layers of a lattice with planes `spacing` apart from `origin` (a layer holds
    /// the particles whose initial x lies in [origin + l spacing, origin + (l + 1)
    /// spacing)), from the initial positions `x0`, the current ones `x` and the masses
    /// `m` (all along x); `area` is the cross-section (1 in 1D, its length in 2D).
    pub fn new(x0: &[f64], x: &[f64], m: &[f64], origin: f64, spacing: f64, area: f64) -> Self {
        let mut layers: BTreeMap<i64, Layer> = BTreeMap::new();
        for ((&x0, &x), &m) in x0.iter().zip(x).zip(m) {
            let layer = layers
                .entry(((x0 - origin) / spacing).floor() as i64)
                .or_default();
            layer.count += 1;
            layer.mass += m;
            layer.x_sum += x;
        }
        Self { layers, area }
    }

    /// Mass over volume of the consecutive layers whose mean position now lies in
    /// [lo, hi]. Each layer fills the space halfway to its neighbours, so the volume
    /// runs from halfway between the first and the one before it to halfway between the
    /// last and the one after it. NaN without two such layers with neighbours on both
    /// sides, or if the layers have crossed (those in the window are not consecutive,
    /// or their positions, with the neighbours', do not increase).
    pub fn density(&self, lo: f64, hi: f64) -> f64 {
        let inside: Vec<i64> = self
            .layers
            .iter()
            .filter(|(_, l)| (lo..=hi).contains(&l.mean_x()))
            .map(|(&k, _)| k)
            .collect();
        let (Some(&first), Some(&last)) = (inside.first(), inside.last()) else {
            return f64::NAN;
        };
        let consecutive = (last - first) as usize + 1 == inside.len();
        // The window's layers with a neighbour on each side (None if one is missing).
        let Some(positions) = (first - 1..=last + 1)
            .map(|k| self.layers.get(&k).map(Layer::mean_x))
            .collect::<Option<Vec<f64>>>()
        else {
            return f64::NAN;
        };
        let ordered = positions.windows(2).all(|w| w[0] < w[1]);
        if !consecutive || !ordered || inside.len() < 2 {
            return f64::NAN;
        }
        let n = positions.len();
        let span =
            0.5 * (positions[n - 2] + positions[n - 1]) - 0.5 * (positions[0] + positions[1]);
        let mass: f64 = inside.iter().map(|k| self.layers[k].mass).sum();
        mass / (span * self.area)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2D lattice of 10 x 3 nodes at spacing 0.1 from x = 0, unit density (mass
    /// 0.01 each), the part x > 0.5 squeezed towards x = 0.5 by `ratio`.
    fn squeezed(ratio: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut x0, mut x, mut m) = (vec![], vec![], vec![]);
        for i in 0..10 {
            for _ in 0..3 {
                let xi = 0.05 + 0.1 * i as f64;
                x0.push(xi);
                x.push(if xi > 0.5 {
                    0.5 + (xi - 0.5) / ratio
                } else {
                    xi
                });
                m.push(0.01);
            }
        }
        (x0, x, m)
    }

    #[test]
    fn a_uniformly_squeezed_region_has_the_squeezed_density() {
        let (x0, x, m) = squeezed(1.5);
        let layers = Layers::new(&x0, &x, &m, 0.0, 0.1, 0.3);
        // Layers 6..8 lie at 0.5 + (0.15, 0.25, 0.35) / 1.5; their neighbours 5 and 9
        // are squeezed alike, so the span is 3 x 0.1 / 1.5 exactly.
        let rho = layers.density(0.55, 0.75);
        assert!((rho - 1.5).abs() < 1e-12, "{rho}");
        // Where nothing is squeezed, the lattice's own density.
        let rho = layers.density(0.1, 0.4);
        assert!((rho - 1.0).abs() < 1e-12, "{rho}");
    }

    #[test]
    fn a_window_without_neighbours_or_two_layers_has_no_density() {
        let (x0, x, m) = squeezed(1.0);
        let layers = Layers::new(&x0, &x, &m, 0.0, 0.1, 0.3);
        // Layer 0 has no neighbour before it, layer 9 none after it.
        assert!(layers.density(0.0, 0.3).is_nan());
        assert!(layers.density(0.8, 1.0).is_nan());
        // One layer only.
        assert!(layers.density(0.44, 0.46).is_nan());
        assert!(layers.density(2.0, 3.0).is_nan());
    }

    #[test]
    fn layers_that_crossed_have_no_density() {
        let (x0, mut x, m) = squeezed(1.0);
        // Layer 5 (at 0.55) moves to 0.7, past layer 6 (0.65).
        for xi in &mut x[15..18] {
            *xi = 0.7;
        }
        let layers = Layers::new(&x0, &x, &m, 0.0, 0.1, 0.3);
        // The window holds layers 2, 3, 4 and 6: not consecutive.
        assert!(layers.density(0.2, 0.68).is_nan());
        // It holds 2 to 7, but 5 lies beyond 6.
        assert!(layers.density(0.2, 0.76).is_nan());
        assert!((layers.density(0.1, 0.4) - 1.0).abs() < 1e-12);
    }
}
